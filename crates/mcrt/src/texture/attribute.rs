//! `mesh_attribute`: a named per-vertex or per-face quantity of the mesh a point lies on
//! (a PLY file's vertex colours, say), read as a texture. As Mitsuba 3's RGB variants: a
//! `vertex_` attribute is interpolated across each triangle by the point's barycentrics, a
//! `face_` attribute is constant over its triangle; an attribute of one component gives a
//! grey colour or a scalar, one of three components a colour (not a scalar); the value is
//! multiplied by `scale`.
//!
//! The texture is built for one mesh and holds that mesh's attributes (shared, not copied):
//! a material that reads one is built once for every shape that uses it. Where it is looked
//! up, [`TexPoint::mesh`] says on which triangle of the mesh and where on it.

use crate::geometry::{MeshAttribute, MeshAttributes};
use crate::math::{Rgb, Vec2};
use std::sync::Arc;

/// Where a texture is looked up: the texture coordinates, and on a mesh whose material
/// reads its attributes, the point of the mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexPoint {
    pub uv: Vec2,
    pub mesh: Option<MeshPoint>,
}

/// A point of a mesh: its triangle, the triangle's vertices, and the barycentric weights of
/// those (summing to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshPoint {
    pub triangle: u32,
    pub corners: [u32; 3],
    pub bary: [f32; 3],
}

impl From<Vec2> for TexPoint {
    #[inline(always)]
    fn from(uv: Vec2) -> TexPoint {
        TexPoint { uv, mesh: None }
    }
}

/// A `mesh_attribute` texture: attribute `index` of `attributes`, times `scale` (with what a
/// lookup needs of it, read once when the texture is made).
#[derive(Clone, Debug, PartialEq)]
pub struct AttributeTexture {
    attributes: Arc<MeshAttributes>,
    index: usize,
    scale: f32,
    per_face: bool,
    dim: usize,
}

impl AttributeTexture {
    /// Attribute `index` of `attributes` (which must hold it), times `scale`.
    pub fn new(attributes: Arc<MeshAttributes>, index: usize, scale: f32) -> AttributeTexture {
        let a = &attributes.list[index];
        let (per_face, dim) = (a.name.starts_with("face_"), a.dim);
        AttributeTexture { attributes, index, scale, per_face, dim }
    }

    fn attribute(&self) -> &MeshAttribute {
        &self.attributes.list[self.index]
    }

    /// Whether the attribute is per face (else per vertex).
    pub fn per_face(&self) -> bool {
        self.per_face
    }

    /// Components per element: 1 or 3 (the scene builder takes no others).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Component `c` of the attribute at `p`, interpolated for a vertex attribute.
    #[inline]
    fn component(&self, p: &MeshPoint, c: usize) -> f32 {
        let a = self.attribute();
        let v = |e: u32| a.values.get(e as usize * self.dim + c).copied().unwrap_or(0.0);
        if self.per_face {
            v(p.triangle)
        } else {
            let [i, j, k] = p.corners;
            p.bary[0] * v(i) + p.bary[1] * v(j) + p.bary[2] * v(k)
        }
    }

    /// The colour at `at`: a grey for one component, the three for three; black off the
    /// mesh (no point of it given).
    #[inline]
    pub fn eval(&self, at: &TexPoint) -> Rgb {
        let Some(p) = &at.mesh else { return Rgb::BLACK };
        let c = if self.dim == 1 {
            Rgb::splat(self.component(p, 0))
        } else {
            Rgb::new(self.component(p, 0), self.component(p, 1), self.component(p, 2))
        };
        c * self.scale
    }

    /// The scalar at `at` (a one-component attribute); 0 off the mesh.
    #[inline]
    pub fn eval_1(&self, at: &TexPoint) -> f32 {
        at.mesh.as_ref().map_or(0.0, |p| self.component(p, 0) * self.scale)
    }

    /// The least and greatest value of each channel over the mesh, scaled (interpolation
    /// only averages the values, so these are their bounds).
    fn channel_bounds(&self) -> [(f32, f32); 3] {
        let a = self.attribute();
        let mut b = [(f32::INFINITY, f32::NEG_INFINITY); 3];
        for e in a.values.chunks_exact(a.dim.max(1)) {
            for c in 0..3 {
                let v = e[c.min(a.dim - 1)] * self.scale;
                b[c] = (b[c].0.min(v), b[c].1.max(v));
            }
        }
        // an attribute with no elements returns nothing but what off the mesh gives
        b.map(|(lo, hi)| if lo > hi { (0.0, 0.0) } else { (lo, hi) })
    }

    /// The least and the greatest value of any channel.
    pub fn range(&self) -> (f32, f32) {
        self.channel_bounds().iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &(a, b)| (lo.min(a), hi.max(b)))
    }

    /// The greatest value of each channel.
    pub fn max_rgb(&self) -> Rgb {
        let [r, g, b] = self.channel_bounds().map(|c| c.1);
        Rgb::new(r, g, b)
    }

    /// The least and greatest scalar (a one-component attribute).
    pub fn range_1(&self) -> (f32, f32) {
        self.channel_bounds()[0]
    }

    /// The mean over the attribute's elements (vertices or faces), scaled.
    pub fn mean(&self) -> Rgb {
        let a = self.attribute();
        let n = a.values.len() / a.dim.max(1);
        if n == 0 {
            return Rgb::BLACK;
        }
        let mut s = [0f64; 3];
        for e in a.values.chunks_exact(a.dim) {
            for (c, sum) in s.iter_mut().enumerate() {
                *sum += e[c.min(a.dim - 1)] as f64;
            }
        }
        let m = |c: usize| (s[c] / n as f64) as f32 * self.scale;
        Rgb::new(m(0), m(1), m(2))
    }

    /// Bytes of the attribute's values (shared with every other texture of the mesh).
    pub fn bytes(&self) -> usize {
        self.attribute().values.len() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texture(name: &str, dim: usize, values: Vec<f32>, scale: f32) -> AttributeTexture {
        let attributes = Arc::new(MeshAttributes { list: vec![MeshAttribute { name: name.into(), dim, values }] });
        AttributeTexture::new(attributes, 0, scale)
    }

    #[test]
    fn a_vertex_attribute_is_interpolated_by_the_barycentrics() {
        // four vertices' colours; the point on the triangle (3, 1, 2)
        let t = texture("vertex_color", 3, vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], 0.5);
        let at = TexPoint { uv: Vec2::ZERO, mesh: Some(MeshPoint { triangle: 7, corners: [3, 1, 2], bary: [0.5, 0.25, 0.25] }) };
        assert_eq!(t.eval(&at), Rgb::new(0.125, 0.125, 0.25));
        assert_eq!(t.eval(&TexPoint::from(Vec2::ZERO)), Rgb::BLACK, "black off a mesh");
        assert_eq!((t.range(), t.max_rgb()), ((0.0, 0.5), Rgb::splat(0.5)));
        assert_eq!(t.mean(), Rgb::new(0.125, 0.125, 0.125));
    }

    #[test]
    fn a_face_attribute_is_constant_over_its_triangle() {
        let t = texture("face_quality", 1, vec![0.2, 0.9, 0.4], 2.0);
        let on = |triangle: u32, bary: [f32; 3]| TexPoint { uv: Vec2::ZERO, mesh: Some(MeshPoint { triangle, corners: [0, 1, 2], bary }) };
        for bary in [[1.0, 0.0, 0.0], [0.2, 0.3, 0.5]] {
            assert_eq!(t.eval_1(&on(1, bary)), 1.8);
            assert_eq!(t.eval(&on(2, bary)), Rgb::splat(0.8));
        }
        assert_eq!(t.range_1(), (0.4, 1.8));
        assert!(t.per_face() && t.dim() == 1);
    }
}
