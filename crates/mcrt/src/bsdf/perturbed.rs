//! Normal and bump maps (Mitsuba's `normalmap` and `bumpmap`): a texture tilts the shading
//! normal, and the BSDF is evaluated in the tilted frame, as Mitsuba 3.9.1 does it.
//!
//! At a point with the shading frame `(s, t, n)` (Mitsuba's: `s` along `dp/du`), the normal
//! `m` in that frame is
//! - for a normal map, `2c - 1` from the texture's colour `c` (so the map should be read
//!   `raw`);
//! - for a bump map with the height `h` and `scale`, `∂p'/∂u × ∂p'/∂v` of the raised surface,
//!   where each tangent `∂p/∂u` keeps its components along `s` and `t` and takes
//!   `scale ∂h/∂u` along `n` (as Mitsuba builds it), turned to the geometric normal's side.
//!
//! Then, with `ωo` towards the viewer and `ωi` towards the light, both in the shading frame:
//! 1. if `flip_invalid_normals` and the viewer is behind `m` (`ωo.z (ωo·m) ≤ 0`), the tilt is
//!    mirrored, `m ← (-m.x, -m.y, m.z)`;
//! 2. `m` is normalised; the tilted frame is `s' = normalize(x - m m.x)` (the old tangent made
//!    orthogonal), `t' = m × s'`, `n' = m`;
//! 3. the nested BSDF sees `ωo` and `ωi` in the tilted frame; a light direction on the other
//!    side of one normal than of the other gives 0;
//! 4. with `use_shadowing_function`, the value (not the density) is multiplied by the
//!    shadow-terminator term of Estévez et al. (Ray Tracing Gems, 2019), with
//!    `α² = min(tan²θ(m) / 8, 1)`: `G = 2 / (1 + sqrt(1 + α² tan²θ(ωi)))` in the old frame.
//!
//! The value is `f'(ωo', ωi') |cos θ'_i| / |cos θ_i| G`, so that the integrators' cosine in the
//! old frame gives the nested model's own, as Mitsuba's `eval` includes the tilted cosine.
//! `pdf` is the nested density (a rotation keeps solid angles), so `weight = f |cos θ_i| / pdf`
//! still holds.
//!
//! ```toml
//! [materials.tiles]
//! type = "normalmap"
//! normalmap = { type = "bitmap", file = "tiles-normal.png", raw = true }
//! bsdf = { type = "roughplastic", diffuse_reflectance = [0.6, 0.5, 0.4] }
//! ```

use super::{Bsdf, BsdfModel, BsdfSample};
use crate::math::{Frame, Rgb, Vec2, Vec3};
use crate::texture::Texture;

/// Where a tilted normal comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum NormalSource {
    /// `normalmap`: the texture's colour `c` is the normal `2c - 1`.
    Map(Texture),
    /// `bumpmap`: a height field, scaled, raises the surface along its normal.
    Bump { height: Texture, scale: f32 },
}

/// A normal map or a bump map around a material (the material holds it).
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMap {
    pub source: NormalSource,
    pub flip_invalid_normals: bool,
    pub use_shadowing_function: bool,
}

impl NormalMap {
    /// The tilted frame at `uv` for a viewer in the shading-frame direction `wo` (module
    /// docs, steps 1 and 2), in shading-frame coordinates. `tangents` gives a bump map
    /// `dp/du`, `dp/dv` and the geometric normal in the shading frame.
    #[inline]
    pub fn tilt_at(&self, uv: Vec2, wo: Vec3, tangents: impl FnOnce() -> (Vec3, Vec3, Vec3)) -> Tilt {
        let mut m = match &self.source {
            NormalSource::Map(t) => {
                let c = t.eval(uv);
                Vec3::new(2.0 * c.r - 1.0, 2.0 * c.g - 1.0, 2.0 * c.b - 1.0)
            }
            NormalSource::Bump { height, scale } => {
                // the tangents' components along the normal replaced by the height's slopes
                let g = height.grad_1(uv) * *scale;
                let (du, dv, ng) = tangents();
                let n = Vec3::new(du.x, du.y, g.x).cross(Vec3::new(dv.x, dv.y, g.y));
                if n.dot(ng) < 0.0 {
                    -n
                } else {
                    n
                }
            }
        };
        if self.flip_invalid_normals && wo.z * wo.dot(m) <= 0.0 {
            m = Vec3::new(-m.x, -m.y, m.z);
        }
        let m = m.try_normalize().unwrap_or(Vec3::Z);
        let alpha2 = if self.use_shadowing_function {
            let z2 = m.z * m.z;
            if z2 > 0.0 {
                (0.125 * (1.0 - z2).max(0.0) / z2).min(1.0)
            } else {
                1.0
            }
        } else {
            0.0
        };
        Tilt { normal: [m.x, m.y, m.z], alpha2 }
    }
}

/// A tilted shading frame, in the coordinates of the old one, and its shadowing: kept as
/// its normal (16 bytes, since every hit's BSDF carries the field), the frame built when
/// used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tilt {
    pub normal: [f32; 3],
    /// `α²` of the shadow-terminator term (0: no shadowing).
    pub alpha2: f32,
}

impl Tilt {
    /// The tilted frame: `s' = normalize(x - m m.x)`, `t' = m × s'`, `n' = m`.
    #[inline]
    pub fn frame(&self) -> Frame {
        let m = Vec3::from(self.normal);
        let s = (Vec3::X - m * m.x).try_normalize().unwrap_or(Vec3::Y);
        Frame { s, t: m.cross(s), n: m }
    }

    /// The shadow-terminator factor for the light direction `wi` (old frame).
    #[inline]
    fn shadowing(&self, wi: Vec3) -> f32 {
        if self.alpha2 <= 0.0 {
            return 1.0;
        }
        let z2 = wi.z * wi.z;
        if z2 <= 0.0 {
            return 0.0;
        }
        let tan2 = (1.0 - z2).max(0.0) / z2;
        2.0 / (1.0 + (1.0 + self.alpha2 * tan2).sqrt())
    }
}

/// The BSDF a surface point scatters by: a model, and the tilt of a normal map if the
/// material has one. The integrators use it through [`BsdfModel`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceBsdf {
    pub bsdf: Bsdf,
    pub tilt: Option<Tilt>,
}

impl From<Bsdf> for SurfaceBsdf {
    fn from(bsdf: Bsdf) -> Self {
        SurfaceBsdf { bsdf, tilt: None }
    }
}

impl SurfaceBsdf {
    /// See [`Bsdf::uses_lobe_number`].
    #[inline]
    pub fn uses_lobe_number(&self) -> bool {
        self.bsdf.uses_lobe_number()
    }

    /// See [`Bsdf::reflectance`].
    pub fn reflectance(&self) -> Rgb {
        self.bsdf.reflectance()
    }
}

impl BsdfModel for SurfaceBsdf {
    #[inline(always)]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match &self.tilt {
            None => self.bsdf.eval(wo, wi),
            Some(t) => tilted_eval(&self.bsdf, t, wo, wi),
        }
    }

    #[inline(always)]
    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        match &self.tilt {
            None => self.bsdf.sample(wo, u_lobe, u),
            Some(t) => tilted_sample(&self.bsdf, t, wo, u_lobe, u),
        }
    }

    #[inline(always)]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match &self.tilt {
            None => self.bsdf.pdf(wo, wi),
            Some(t) => tilted_pdf(&self.bsdf, t, wo, wi),
        }
    }

    /// The nested model's albedo in the tilted frame: an upper bound, since the shadowing
    /// term is at most 1 and the directions refused in step 3 add nothing.
    #[inline]
    fn albedo(&self, wo: Vec3) -> Rgb {
        match &self.tilt {
            None => self.bsdf.albedo(wo),
            Some(t) => self.bsdf.albedo(t.frame().to_local(wo)),
        }
    }

    #[inline]
    fn is_delta(&self) -> bool {
        self.bsdf.is_delta()
    }
}

// The tilted paths, out of line: the untilted ones, which every other material takes, stay
// small where the integrators inline them.

#[inline(never)]
fn tilted_eval(bsdf: &Bsdf, t: &Tilt, wo: Vec3, wi: Vec3) -> Rgb {
    let f = t.frame();
    let (wo_t, wi_t) = (f.to_local(wo), f.to_local(wi));
    if wi.z * wi_t.z <= 0.0 {
        return Rgb::BLACK;
    }
    bsdf.eval(wo_t, wi_t) * (wi_t.z.abs() / wi.z.abs() * t.shadowing(wi))
}

#[inline(never)]
fn tilted_sample(bsdf: &Bsdf, t: &Tilt, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
    let f = t.frame();
    let mut s = bsdf.sample(f.to_local(wo), u_lobe, u)?;
    let wi = f.to_world(s.wi);
    if wi.z * s.wi.z <= 0.0 {
        return None;
    }
    let g = t.shadowing(wi);
    s.f *= s.wi.z.abs() / wi.z.abs() * g;
    s.weight *= g;
    s.wi = wi;
    Some(s)
}

#[inline(never)]
fn tilted_pdf(bsdf: &Bsdf, t: &Tilt, wo: Vec3, wi: Vec3) -> f32 {
    let f = t.frame();
    let wi_t = f.to_local(wi);
    if wi.z * wi_t.z <= 0.0 {
        return 0.0;
    }
    bsdf.pdf(f.to_local(wo), wi_t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::Diffuse;

    impl NormalMap {
        fn frame_at(&self, wo: Vec3) -> Tilt {
            self.tilt_at(Vec2::ZERO, wo, || unreachable!("a normal map needs no tangents"))
        }
    }

    fn map(c: Rgb, shadowing: bool) -> NormalMap {
        NormalMap { source: NormalSource::Map(Texture::Constant(c)), flip_invalid_normals: true, use_shadowing_function: shadowing }
    }

    /// Mitsuba 3.9.1's `normalmap` of the constant colour (0.7, 0.4, 0.85) around a diffuse
    /// BSDF of reflectance 0.8, in the shading frame (Python API, `scalar_rgb`): Mitsuba's
    /// `wi` (our `wo`), its `wo` (our `wi`), eval with and without the shadowing term (its
    /// eval includes the cosine) and pdf.
    #[test]
    fn a_constant_normal_map_matches_mitsuba() {
        // (wo, wi, eval with shadowing, eval without, pdf)
        type Case = ([f32; 3], [f32; 3], f32, f32, f32);
        let cases: [Case; 4] = [
            ([0.309_426_4, 0.206_284_25, 0.928_279_1], [-0.635_000_6, 0.127_000_12, 0.762_000_8], 0.077_161_96, 0.077_866_35, 0.097_332_93),
            ([0.309_426_4, 0.206_284_25, 0.928_279_1], [0.816_496_6, -0.408_248_3, 0.408_248_3], 0.200_686_83, 0.212_759_45, 0.265_949_3),
            (
                [-0.911_322_36, 0.130_188_91, 0.390_566_77],
                [0.226_455_4, 0.566_138_5, 0.792_593_9],
                0.175_710_01,
                0.177_026_57,
                0.221_283_21,
            ),
            ([0.309_426_4, 0.206_284_25, 0.928_279_1], [0.993_883_7, 0.0, 0.110_431_53], 0.089_156_43, 0.145_571_74, 0.181_964_65),
        ];
        for (wo, wi, with, without, pdf) in cases {
            let (wo, wi) = (Vec3::from(wo), Vec3::from(wi));
            for (shadowing, want) in [(true, with), (false, without)] {
                let tilt = map(Rgb::new(0.7, 0.4, 0.85), shadowing).frame_at(wo);
                let b = SurfaceBsdf { bsdf: Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.8) }), tilt: Some(tilt) };
                let f = b.eval(wo, wi).r * wi.z.abs();
                assert!((f - want).abs() <= 1e-5 * want, "{wo} {wi} shadowing {shadowing}: {f} against {want}");
                assert!((b.pdf(wo, wi) - pdf).abs() <= 1e-5 * pdf, "{wo} {wi}: pdf {} against {pdf}", b.pdf(wo, wi));
            }
        }
        let flat = map(Rgb::new(0.5, 0.5, 1.0), true).frame_at(Vec3::Z);
        assert!((flat.frame().n - Vec3::Z).length() < 1e-6 && flat.alpha2 == 0.0);
    }

    #[test]
    fn the_tilted_model_keeps_the_sample_contract() {
        let b = SurfaceBsdf {
            bsdf: Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.8) }),
            tilt: Some(map(Rgb::new(0.7, 0.4, 0.85), true).frame_at(Vec3::new(0.3, 0.2, 0.9).normalize())),
        };
        let wo = Vec3::new(0.3, 0.2, 0.9).normalize();
        let mut r = crate::sampling::Pcg32::new(3, 5);
        let mut n = 0;
        for _ in 0..2000 {
            let Some(s) = b.sample(wo, r.next_f32(), Vec2::new(r.next_f32(), r.next_f32())) else { continue };
            n += 1;
            let (f, p) = (b.eval(wo, s.wi), b.pdf(wo, s.wi));
            assert!((f - s.f).max_component().abs() < 1e-5 && (p - s.pdf).abs() < 1e-5 * p.max(1.0));
            let w = f * (s.wi.z.abs() / p);
            assert!((w - s.weight).max_component().abs() < 1e-4 * w.max_component().max(1.0));
        }
        assert!(n > 1500, "{n} samples of 2000");
    }
}
