//! Triangle meshes in world space, and the unit cube of the scene format.

use super::Triangle;
#[cfg(test)]
use crate::math::Mat4;
use crate::math::{PackedVec3, Transform, Vec2, Vec3};

/// A triangle mesh: world-space positions, triangles as vertex indices, and optional
/// per-vertex shading normals and texture coordinates (both interpolated across each
/// triangle by its barycentrics, [`Mesh::shading`]).
///
/// Everything is stored as `f32` without padding: 12 bytes a position, 12 a normal, 8 a UV
/// pair, 12 a triangle (`[u32; 3]`). A closed mesh has about half as many vertices as
/// triangles, so with normals and UVs it takes about 12 + 32 / 2 = 28 bytes per triangle
/// (22 with normals alone, 18 with positions alone); a UV sphere of 65 024 triangles and
/// 33 153 vertices, whose seam and poles repeat vertices, takes 28.3 (`benches/mesh_load.rs`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<PackedVec3>,
    pub indices: Vec<[u32; 3]>,
    pub normals: Option<Vec<PackedVec3>>,
    pub uvs: Option<Vec<Vec2>>,
}

/// What a mesh says about a point of one of its triangles, [`Mesh::shading`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshShading {
    /// The interpolated texture coordinates; the barycentrics `(b1, b2)` for a mesh without
    /// UVs (as Mitsuba).
    pub uv: Vec2,
    /// The interpolated shading normal, unit length; `None` for a mesh without normals or
    /// where the interpolation gives a zero vector.
    pub normal: Option<Vec3>,
}

/// A named per-vertex or per-face quantity of a mesh file besides positions, normals and UVs
/// (a PLY file's `red green blue`, `quality`, …), named as Mitsuba names it for its
/// `mesh_attribute` texture: `vertex_color`, `face_quality`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshAttribute {
    pub name: String,
    /// Components per element (1 to 4).
    pub dim: usize,
    /// `dim` values per vertex (a `vertex_` attribute) or per triangle (a `face_` one; a
    /// polygon fanned into triangles gives each of them its value).
    pub values: Vec<f32>,
}

/// The attributes read beside a mesh, in the order of the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshAttributes {
    pub list: Vec<MeshAttribute>,
}

impl MeshAttributes {
    /// The attribute called `name`, if any.
    pub fn get(&self, name: &str) -> Option<&MeshAttribute> {
        self.list.iter().find(|a| a.name == name)
    }

    /// Bytes the values take.
    pub fn bytes(&self) -> usize {
        self.list.iter().map(|a| a.values.len() * 4).sum()
    }
}

impl Mesh {
    /// Applies `to_world` to positions and (by the inverse transpose, renormalized) to
    /// normals. Texture coordinates stay as they are.
    pub fn transformed(mut self, t: &Transform) -> Mesh {
        for p in &mut self.positions {
            *p = t.point(Vec3::from(*p)).into();
        }
        if let Some(ns) = &mut self.normals {
            for n in ns {
                *n = t.normal(Vec3::from(*n)).normalize_or_zero().into();
            }
        }
        self
    }

    /// Bytes the mesh's arrays take (their lengths, not their capacities).
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        let v = |n: Option<usize>, each: usize| n.unwrap_or(0) * each;
        self.positions.len() * size_of::<PackedVec3>()
            + self.indices.len() * size_of::<[u32; 3]>()
            + v(self.normals.as_ref().map(Vec::len), size_of::<PackedVec3>())
            + v(self.uvs.as_ref().map(Vec::len), size_of::<Vec2>())
    }

    /// The vertex `i`'s position.
    #[inline]
    pub fn position(&self, i: u32) -> Vec3 {
        Vec3::from(self.positions[i as usize])
    }

    /// The UV and shading normal at the point of triangle `tri` with barycentrics `(b1, b2)`
    /// (the weights of its second and third vertex; the first has `1 - b1 - b2`).
    #[inline]
    pub fn shading(&self, tri: usize, b1: f32, b2: f32) -> MeshShading {
        let [i0, i1, i2] = self.indices[tri].map(|i| i as usize);
        let b0 = 1.0 - b1 - b2;
        let uv = match &self.uvs {
            Some(t) => t[i0] * b0 + t[i1] * b1 + t[i2] * b2,
            None => Vec2::new(b1, b2),
        };
        MeshShading { uv, normal: self.shading_normal(tri, b1, b2) }
    }

    /// The derivative `dp/du` of the position along the first texture coordinate on triangle
    /// `tri` (constant over it), from its corners' positions and texture coordinates; `None`
    /// without texture coordinates or where they are degenerate.
    pub fn dp_du(&self, tri: usize) -> Option<Vec3> {
        self.dp_duv(tri).map(|d| d.0)
    }

    /// `dp/du` and `dp/dv` on triangle `tri`, as [`Mesh::dp_du`].
    pub fn dp_duv(&self, tri: usize) -> Option<(Vec3, Vec3)> {
        let t = self.uvs.as_ref()?;
        let [i0, i1, i2] = self.indices[tri];
        let (p0, p1, p2) = (self.position(i0), self.position(i1), self.position(i2));
        let (d1, d2) = (t[i1 as usize] - t[i0 as usize], t[i2 as usize] - t[i0 as usize]);
        let det = d1.x * d2.y - d1.y * d2.x;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        // p1 - p0 = dp/du d1.x + dp/dv d1.y, p2 - p0 = dp/du d2.x + dp/dv d2.y
        let (e1, e2) = (p1 - p0, p2 - p0);
        Some(((e1 * d2.y - e2 * d1.y) / det, (e2 * d1.x - e1 * d2.x) / det))
    }

    /// The shading normal of [`Mesh::shading`] alone.
    #[inline]
    pub fn shading_normal(&self, tri: usize, b1: f32, b2: f32) -> Option<Vec3> {
        let n = self.normals.as_ref()?;
        let [i0, i1, i2] = self.indices[tri].map(|i| i as usize);
        let b0 = 1.0 - b1 - b2;
        (Vec3::from(n[i0]) * b0 + Vec3::from(n[i1]) * b1 + Vec3::from(n[i2]) * b2).try_normalize()
    }

    #[inline]
    pub fn triangle(&self, i: usize, shape: u32) -> Triangle {
        let [a, b, c] = self.indices[i];
        Triangle::new(self.position(a), self.position(b), self.position(c), shape, i as u32)
    }

    /// The cube `[-1,1]^3`: 6 faces of 4 vertices and 2 triangles each, counter-clockwise seen
    /// from outside, so that `(v1 - v0) x (v2 - v0)` points outwards (as Mitsuba's `cube`).
    pub fn cube() -> Mesh {
        let mut m = Mesh::default();
        for (n, u, v) in Mesh::cube_faces() {
            let base = m.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let p = n + u * su + v * sv;
                m.positions.push(p.into());
                m.uvs.get_or_insert_with(Vec::new).push(Mesh::cube_uv(n, p));
            }
            m.indices.push([base, base + 1, base + 2]);
            m.indices.push([base, base + 2, base + 3]);
        }
        m
    }

    /// Mitsuba's texture coordinates of the point `p` of the cube's face with outward normal
    /// `n` (measured on Mitsuba 3.9.1's `cube`: each face maps to the unit square, a face's
    /// own axes in its own order and sense).
    pub fn cube_uv(n: Vec3, p: Vec3) -> Vec2 {
        let h = |x: f32| 0.5 + 0.5 * x;
        let l = |x: f32| 0.5 - 0.5 * x;
        match (n.x as i32, n.y as i32, n.z as i32) {
            (1, _, _) => Vec2::new(h(p.y), l(p.z)),
            (-1, _, _) => Vec2::new(h(p.y), h(p.z)),
            (_, 1, _) => Vec2::new(l(p.x), l(p.z)),
            (_, -1, _) => Vec2::new(h(p.z), h(p.x)),
            (_, _, 1) => Vec2::new(h(p.y), h(p.x)),
            _ => Vec2::new(l(p.y), h(p.x)),
        }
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

    /// One triangle with a normal and a UV per vertex: the interpolation at barycentrics
    /// (b1, b2) weighs vertex 0 by 1 - b1 - b2, vertex 1 by b1 and vertex 2 by b2.
    fn triangle_with_attributes() -> Mesh {
        Mesh {
            positions: vec![PackedVec3::ZERO, PackedVec3::X, PackedVec3::Y],
            indices: vec![[0, 1, 2]],
            normals: Some(vec![PackedVec3::Z, PackedVec3::X, PackedVec3::Z]),
            uvs: Some(vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(0.5, 1.0)]),
        }
    }

    #[test]
    fn shading_interpolates_uvs_and_normals_by_barycentrics() {
        let m = triangle_with_attributes();
        let s = m.shading(0, 0.25, 0.5);
        // uv: 0.25 * (1, 0) + 0.5 * (0.5, 1) = (0.5, 0.5)
        assert!((s.uv - Vec2::new(0.5, 0.5)).length() < 1e-6, "{:?}", s.uv);
        // normal: 0.75 * z + 0.25 * x, normalized
        let n = s.normal.unwrap();
        let expect = Vec3::new(0.25, 0.0, 0.75).normalize();
        assert!((n - expect).length() < 1e-6, "{n:?}");
        // at a vertex, that vertex's values
        assert_eq!(m.shading(0, 1.0, 0.0).uv, Vec2::new(1.0, 0.0));
        assert!((m.shading(0, 1.0, 0.0).normal.unwrap() - Vec3::X).length() < 1e-6);
        // without UVs the barycentrics, without normals none
        let bare = Mesh { uvs: None, normals: None, ..m.clone() };
        assert_eq!(bare.shading(0, 0.25, 0.5), MeshShading { uv: Vec2::new(0.25, 0.5), normal: None });
        // normals that cancel give none rather than NaN
        let opposed = Mesh { normals: Some(vec![PackedVec3::Z, -PackedVec3::Z, PackedVec3::Z]), ..m };
        assert_eq!(opposed.shading_normal(0, 0.5, 0.0), None);
    }

    #[test]
    fn transformed_moves_positions_turns_normals_and_keeps_uvs() {
        let m = triangle_with_attributes();
        // a non-uniform scale and a translation: normals by the inverse transpose stay
        // perpendicular to the transformed surface, and unit length
        let t = Transform::from_matrix(
            Mat4::from_translation(glam::Vec3::new(1.0, 2.0, 3.0)) * Mat4::from_scale(glam::Vec3::new(2.0, 1.0, 0.5)),
        )
        .unwrap();
        let w = m.clone().transformed(&t);
        assert_eq!(w.positions[1], PackedVec3::new(3.0, 2.0, 3.0));
        assert_eq!(w.uvs, m.uvs);
        let ns = w.normals.as_ref().unwrap();
        let tangent = Vec3::from(w.positions[1] - w.positions[0]);
        for (k, n) in ns.iter().enumerate() {
            assert!((n.length() - 1.0).abs() < 1e-6, "normal {k} is not unit length");
        }
        // the z normal of the xy-plane triangle stays perpendicular to its edges
        assert!(Vec3::from(ns[0]).dot(tangent).abs() < 1e-6);
        assert_eq!(w.bytes(), m.bytes());
        assert_eq!(m.bytes(), 3 * 12 + 12 + 3 * 12 + 3 * 8, "positions, one triangle, normals, UVs");
    }
}
