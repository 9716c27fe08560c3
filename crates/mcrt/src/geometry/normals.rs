//! Vertex normals for meshes that come without them, as Mitsuba computes them: each
//! triangle adds its unit normal to its three vertices, weighted by the triangle's angle at
//! that vertex (Thürmer & Wüthrich 1998, "Computing vertex normals from polygonal facets"),
//! and the sums are normalised. The result does not depend on how the mesh is tessellated
//! around a vertex. A vertex whose triangles are all degenerate gets a zero normal, which
//! shading treats as absent (the geometric normal is used there).

use crate::math::{PackedVec3, Vec3};

/// The angle-weighted vertex normals of the triangles `indices` over `positions`.
pub fn angle_weighted(positions: &[PackedVec3], indices: &[[u32; 3]]) -> Vec<PackedVec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for ix in indices {
        let p = ix.map(|i| Vec3::from(positions[i as usize]));
        let Some(n) = (p[1] - p[0]).cross(p[2] - p[0]).try_normalize() else { continue };
        for k in 0..3 {
            let (a, b) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            let (Some(a), Some(b)) = (a.try_normalize(), b.try_normalize()) else { continue };
            let angle = a.dot(b).clamp(-1.0, 1.0).acos();
            sums[ix[k] as usize] += n * angle;
        }
    }
    sums.into_iter().map(|s| s.normalize_or_zero().into()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::PackedVec3 as Vec3;

    #[test]
    fn a_flat_fan_has_the_plane_normal_everywhere() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let n = angle_weighted(&p, &[[0, 1, 2], [0, 2, 3]]);
        assert!(n.iter().all(|n| (*n - Vec3::Z).length() < 1e-6), "{n:?}");
    }

    #[test]
    fn the_weights_are_the_angles_at_the_vertex() {
        // vertex 0 has a right angle in a triangle facing +z and a 45-degree angle in one
        // facing +x: its normal is (π/4 x + π/2 z), normalised
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, 1.0, 1.0), Vec3::new(0.0, 0.0, 1.0)];
        let n = angle_weighted(&p, &[[0, 1, 2], [0, 2, 3]]);
        let want = (Vec3::X * std::f32::consts::FRAC_PI_4 + Vec3::Z * std::f32::consts::FRAC_PI_2).normalize();
        assert!((n[0] - want).length() < 1e-5, "{:?} vs {want:?}", n[0]);
    }

    #[test]
    fn degenerate_triangles_add_nothing() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0)];
        assert!(angle_weighted(&p, &[[0, 1, 2]]).iter().all(|n| *n == Vec3::ZERO));
    }
}
