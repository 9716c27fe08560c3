//! Textures: what a colour or scalar parameter of a material may hold instead of a constant.
//!
//! A texture is looked up at the surface point's texture coordinates `uv`
//! ([`crate::geometry::SurfaceInteraction::uv`]), first mapped by its own `to_uv`
//! ([`UvTransform`]). As in Mitsuba 3's RGB variants:
//! - [`Bitmap`]: an image file (PNG, JPEG, TGA, BMP, HDR, EXR), decoded once; 8- and 16-bit
//!   files are sRGB-decoded to linear unless `raw`; `filter` nearest or bilinear, `wrap`
//!   repeat, mirror or clamp; `uv = (0, 0)` is the image's top-left corner.
//! - [`Checkerboard`]: `color0` where `frac(u) > ½` and `frac(v) > ½` agree, else `color1`.
//! - [`AttributeTexture`] (`mesh_attribute`): a named per-vertex or per-face quantity of the
//!   mesh, looked up at the point of the mesh rather than at `uv` ([`TexPoint`]).
//!
//! A scalar parameter (a roughness) reads a texture's luminance ([`Texture::eval_1`]).
//!
//! ```toml
//! [materials.wood]
//! type = "diffuse"
//! reflectance = { type = "bitmap", file = "wood.png", filter = "bilinear", wrap = "repeat" }
//!
//! [materials.tiles]
//! type = "diffuse"
//! reflectance = { type = "checkerboard", color0 = 0.8, color1 = 0.2, to_uv = [{ scale = [8, 8, 1] }] }
//! ```

mod attribute;
mod bitmap;
mod checkerboard;

pub use attribute::{AttributeTexture, MeshPoint, TexPoint};
pub use bitmap::{decode_image, image_size, Bitmap, TexelFilter, Texels, Wrap};
pub use checkerboard::Checkerboard;

use crate::math::{Rgb, Vec2};

/// The affine map `uv' = M uv + t` a texture applies to texture coordinates first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Rows `[m00, m01, t0]` and `[m10, m11, t1]`.
    pub rows: [[f32; 3]; 2],
}

impl UvTransform {
    pub const IDENTITY: UvTransform = UvTransform { rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] };

    /// The map a 4x4 `to_uv` matrix stands for (as Mitsuba reads it): its upper-left 2x2
    /// block and the first two entries of its translation column.
    pub fn from_mat4(m: &glam::Mat4) -> UvTransform {
        let r = |i: usize| m.row(i);
        UvTransform { rows: [[r(0).x, r(0).y, r(0).w], [r(1).x, r(1).y, r(1).w]] }
    }

    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let [a, b] = self.rows;
        Vec2::new(a[0] * uv.x + a[1] * uv.y + a[2], b[0] * uv.x + b[1] * uv.y + b[2])
    }
}

/// Any texture (static dispatch over the kinds).
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    Constant(Rgb),
    Bitmap(Bitmap),
    Checkerboard(Checkerboard),
    Attribute(AttributeTexture),
}

impl Texture {
    /// The colour at `at`: texture coordinates (a `Vec2`), or a [`TexPoint`] that also
    /// says where on a mesh the point is. (A caller that holds a [`TexPoint`] passes it by
    /// reference to [`Self::eval_at`].)
    #[inline]
    pub fn eval(&self, at: impl Into<TexPoint>) -> Rgb {
        self.eval_at(&at.into())
    }

    /// [`Self::eval`] at a [`TexPoint`] by reference.
    #[inline]
    pub fn eval_at(&self, at: &TexPoint) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.eval(at.uv),
            Texture::Checkerboard(c) => c.eval(at.uv),
            Texture::Attribute(a) => a.eval(at),
        }
    }

    /// The scalar at `uv`: the colour's luminance (Rec. 709 weights, as Mitsuba's bitmap);
    /// for a checkerboard, Mitsuba's scalar ([`Checkerboard::eval_1`]).
    #[inline]
    pub fn eval_1(&self, at: impl Into<TexPoint>) -> f32 {
        self.eval_1_at(&at.into())
    }

    /// [`Self::eval_1`] at a [`TexPoint`] by reference.
    #[inline]
    pub fn eval_1_at(&self, at: &TexPoint) -> f32 {
        match self {
            Texture::Checkerboard(c) => c.eval_1(at.uv),
            Texture::Attribute(a) => a.eval_1(at),
            t => t.eval_at(at).luminance(),
        }
    }

    /// The gradient of [`Texture::eval_1`] in texture coordinates, `(∂/∂u, ∂/∂v)`: that of a
    /// bilinearly filtered bitmap's interpolant (through its `to_uv`); 0 for the piecewise
    /// constant ones (a constant, a checkerboard, a bitmap read `nearest`), as Mitsuba's
    /// `eval_1_grad`.
    #[inline]
    pub fn grad_1(&self, uv: Vec2) -> Vec2 {
        match self {
            Texture::Bitmap(b) => b.grad_1(uv),
            _ => Vec2::ZERO,
        }
    }

    /// The least and the greatest value of any channel the texture can return (filtering
    /// only averages texels, so these are the texels' bounds).
    pub fn range(&self) -> (f32, f32) {
        match self {
            Texture::Constant(c) => (c.r.min(c.g).min(c.b), c.max_component()),
            Texture::Bitmap(b) => b.texels.range(),
            Texture::Attribute(a) => a.range(),
            Texture::Checkerboard(c) => {
                let lo = |x: Rgb| x.r.min(x.g).min(x.b);
                (lo(c.color0).min(lo(c.color1)), c.color0.max_component().max(c.color1.max_component()))
            }
        }
    }

    /// The greatest value the texture returns in each channel.
    pub fn max_rgb(&self) -> Rgb {
        let m = |a: Rgb, b: Rgb| Rgb::new(a.r.max(b.r), a.g.max(b.g), a.b.max(b.b));
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.texels.max_rgb(),
            Texture::Attribute(a) => a.max_rgb(),
            Texture::Checkerboard(c) => m(c.color0, c.color1),
        }
    }

    /// The least and greatest luminance [`Texture::eval_1`] can return.
    pub fn range_1(&self) -> (f32, f32) {
        match self {
            Texture::Constant(c) => (c.luminance(), c.luminance()),
            Texture::Bitmap(b) => b.texels.range_1(),
            Texture::Attribute(a) => a.range_1(),
            Texture::Checkerboard(c) => {
                let (a, b) = c.scalars();
                (a.min(b), a.max(b))
            }
        }
    }

    /// The mean colour over the unit square of texture coordinates (for a bitmap, of its
    /// texels; for a checkerboard, of its two colours).
    pub fn mean(&self) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.texels.mean(),
            Texture::Attribute(a) => a.mean(),
            Texture::Checkerboard(c) => (c.color0 + c.color1) * 0.5,
        }
    }

    /// Bytes of image data the texture holds (shared data counted in full).
    pub fn bytes(&self) -> usize {
        match self {
            Texture::Bitmap(b) => b.texels.bytes(),
            Texture::Attribute(a) => a.bytes(),
            _ => 0,
        }
    }

    /// The kind's name, as scene files give it.
    pub fn kind(&self) -> &'static str {
        match self {
            Texture::Constant(_) => "constant",
            Texture::Bitmap(_) => "bitmap",
            Texture::Checkerboard(_) => "checkerboard",
            Texture::Attribute(_) => "mesh_attribute",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uv_transform_reads_the_translation_column_of_a_4x4() {
        let m = glam::Mat4::from_translation(glam::Vec3::new(0.25, -0.5, 7.0)) * glam::Mat4::from_scale(glam::Vec3::new(2.0, 3.0, 1.0));
        let t = UvTransform::from_mat4(&m);
        assert_eq!(t.apply(Vec2::new(1.0, 1.0)), Vec2::new(2.25, 2.5));
        assert_eq!(UvTransform::IDENTITY.apply(Vec2::new(0.3, 0.7)), Vec2::new(0.3, 0.7));
    }
}
