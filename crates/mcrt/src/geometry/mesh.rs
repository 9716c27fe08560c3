//! Triangle meshes in world space, and the unit cube of the scene format.

use super::Triangle;
use crate::math::{Transform, Vec3};

/// A triangle mesh: world-space positions, triangles as vertex indices, optional per-vertex
/// shading normals (interpolated across each triangle).
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub indices: Vec<[u32; 3]>,
    pub normals: Option<Vec<Vec3>>,
}

impl Mesh {
    /// Applies `to_world` to positions and (by the inverse transpose) to normals.
    pub fn transformed(mut self, t: &Transform) -> Mesh {
        for p in &mut self.positions {
            *p = t.point(*p);
        }
        if let Some(ns) = &mut self.normals {
            for n in ns {
                *n = t.normal(*n).normalize_or_zero();
            }
        }
        self
    }

    pub fn triangle(&self, i: usize, shape: u32) -> Triangle {
        let [a, b, c] = self.indices[i];
        Triangle::new(self.positions[a as usize], self.positions[b as usize], self.positions[c as usize], shape, i as u32)
    }

    /// The cube `[-1,1]^3`: 6 faces of 4 vertices and 2 triangles each, counter-clockwise seen
    /// from outside, so that `(v1 - v0) x (v2 - v0)` points outwards (as Mitsuba's `cube`).
    pub fn cube() -> Mesh {
        let mut m = Mesh::default();
        for (n, u, v) in Mesh::cube_faces() {
            let base = m.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push(n + u * su + v * sv);
            }
            m.indices.push([base, base + 1, base + 2]);
            m.indices.push([base, base + 2, base + 3]);
        }
        m
    }

    /// The faces of the cube `[-1,1]^3` as `(centre = outward normal, u, v)` with
    /// `u x v` pointing outwards: face `k` is `n + s u + t v` for `s, t` in `[-1, 1]`.
    pub fn cube_faces() -> [(Vec3, Vec3, Vec3); 6] {
        // each face: outward axis, and two in-plane axes (u, v) with u x v = outward
        let faces: [(Vec3, Vec3, Vec3); 6] = [
            (-Vec3::Y, Vec3::Z, Vec3::X),
            (Vec3::Y, Vec3::X, Vec3::Z),
            (-Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (-Vec3::X, Vec3::Y, Vec3::Z),
            (Vec3::X, Vec3::Z, Vec3::Y),
        ];
        // orient (u, v) so that u x v = n
        faces.map(|(n, u0, v0)| if u0.cross(v0).dot(n) > 0.0 { (n, u0, v0) } else { (n, v0, u0) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_faces_point_outwards() {
        let m = Mesh::cube();
        assert_eq!(m.positions.len(), 24);
        assert_eq!(m.indices.len(), 12);
        let mut area = 0.0;
        for i in 0..12 {
            let t = m.triangle(i, 0);
            let centroid = (t.p0() + t.p1() + t.p2()) / 3.0;
            assert!(t.normal_unnormalized().dot(centroid) > 0.0, "face {i} points inwards");
            area += t.area();
        }
        assert!((area - 24.0).abs() < 1e-5);
    }
}
