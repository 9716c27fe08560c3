//! Burley's principled BSDF for a thin sheet (Disney 2015), in Mitsuba 3's form
//! (`principledthin`): leaves, paper, cloth. Both sides alike, no medium inside: light is
//! reflected (specularly or diffusely) or goes through (specularly without bending, or
//! diffusely).
//!
//! Seen from `ωo` turned to the upper side (the sheet is symmetric), `ωi` on the same side is
//! a reflection and across it a transmission; `ωi'` is `ωi` mirrored to the viewer's side,
//! `h` the half vector of `ωo` and `ωi'`, `η` the sheet's index (`eta`), `F` the dielectric
//! Fresnel factor at `ωo·h`, `d = diff_trans / 2` and `s = spec_trans`:
//!
//! ```text
//! reflection         s F_t D_r G_r / (4 cos θ_o |cos θ_i|),  F_t = lerp(F, schlick(c_tint R0(η), ωo·h), spec_tint)
//! transmission       s base (1 - F) D_t G_t / (4 cos θ_o |cos θ_i|)
//! diffuse            (1 - s)(1 - d) (base/π diffuse + sheen w(cos θ_d) lerp(1, c_tint, sheen_tint))
//! diffuse through    (1 - s) d base/π
//! ```
//!
//! with the diffuse factor of [`super::disney`], `D_r`, `G_r` the GGX of `roughness` and
//! `anisotropic`, and `D_t`, `G_t` the GGX of the roughness scaled by `0.65 η - 0.35` (Burley
//! 2015, figure 15). The sheet does not scale radiance by `η²` (it ends where it begins).
//!
//! **Sampling** picks a lobe with the probabilities `∝ s rate_sr/2`, `s rate_st/2`,
//! `(1 - s)(1 - d) rate_dr` and `(1 - s) d rate_dt`: the reflection about a visible GGX normal
//! of `D_r`, the same about one of `D_t` mirrored through the sheet, a cosine-weighted
//! direction, or one through the sheet. The pdf is the mixture, with the Jacobian
//! `1/(4 |ωi'·h|)` of the specular lobes, and `weight = f |cos θ_i| / pdf`.
//!
//! **Albedo.** An upper bound: `s max(1, c_tint R0)` and `s base` for the specular lobes,
//! and the diffuse and sheen bounds of [`super::disney`].
//!
//! `base_color` and `roughness` may be textures; the other parameters (`eta` included, which
//! Mitsuba lets be a texture) are constants.
//!
//! ```toml
//! [materials.leaf]
//! type = "principledthin"
//! base_color = [0.2, 0.5, 0.1]
//! roughness = 0.4
//! diff_trans = 0.8
//! ```

use super::disney::{self, diffuse, facing, fresnel, ggx, reflect_about, schlick, schlick_weight};
use super::microfacet::Microfacet;
use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp;
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipledThin {
    pub base_color: Rgb,
    pub roughness: f32,
    pub anisotropic: f32,
    pub spec_trans: f32,
    pub spec_tint: f32,
    pub sheen: f32,
    pub sheen_tint: f32,
    pub flatness: f32,
    /// `diff_trans / 2` (`diff_trans` is in [0, 2]).
    pub diff_trans: f32,
    /// The sheet's index of refraction.
    pub eta: f32,
    pub specular_reflectance_sampling_rate: f32,
    pub specular_transmittance_sampling_rate: f32,
    pub diffuse_reflectance_sampling_rate: f32,
    pub diffuse_transmittance_sampling_rate: f32,
}

impl Default for PrincipledThin {
    /// Mitsuba's defaults: grey (`base_color = 0.5`), `roughness = 0.5`, `eta = 1.5`, every
    /// other weight 0 and every sampling rate 1.
    fn default() -> PrincipledThin {
        PrincipledThin {
            base_color: Rgb::splat(0.5),
            roughness: 0.5,
            anisotropic: 0.0,
            spec_trans: 0.0,
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            diff_trans: 0.0,
            eta: 1.5,
            specular_reflectance_sampling_rate: 1.0,
            specular_transmittance_sampling_rate: 1.0,
            diffuse_reflectance_sampling_rate: 1.0,
            diffuse_transmittance_sampling_rate: 1.0,
        }
    }
}

impl PrincipledThin {
    /// The distributions of normals of the reflection and of the transmission.
    #[inline]
    fn distributions(&self) -> (Microfacet, Microfacet) {
        let scaled = (0.65 * self.eta - 0.35) * self.roughness;
        (ggx(self.roughness, self.anisotropic), ggx(scaled, self.anisotropic))
    }

    /// The probabilities of the specular reflection and transmission and of the diffuse
    /// reflection and transmission; `None` when they all vanish.
    #[inline]
    fn lobes(&self) -> Option<[f32; 4]> {
        let (s, d) = (self.spec_trans, self.diff_trans);
        let p = [
            s * self.specular_reflectance_sampling_rate * 0.5,
            s * self.specular_transmittance_sampling_rate * 0.5,
            self.diffuse_reflectance_sampling_rate * (1.0 - s) * (1.0 - d),
            self.diffuse_transmittance_sampling_rate * (1.0 - s) * d,
        ];
        let total = p[0] + p[1] + p[2] + p[3];
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        Some(p.map(|x| x / total))
    }

    /// `ωo` and `ωi` turned so that `ωo` is above the sheet, and the half vector of `ωo` and
    /// `ωi` mirrored to its side; `None` for a pair on the horizon.
    #[inline]
    fn frame(wo: Vec3, wi: Vec3) -> Option<(Vec3, Vec3, Vec3)> {
        if wo.z == 0.0 || wi.z == 0.0 || wo.z.is_nan() || wi.z.is_nan() {
            return None;
        }
        let (v, l) = if wo.z < 0.0 { (-wo, -wi) } else { (wo, wi) };
        let h = (v + Vec3::new(l.x, l.y, l.z.abs())).normalize();
        Some((v, l, h))
    }
}

impl BsdfModel for PrincipledThin {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some((v, l, h)) = Self::frame(wo, wi) else { return Rgb::BLACK };
        let reflect = l.z > 0.0;
        let (s, d) = (self.spec_trans, self.diff_trans);
        let cos = v.z * l.z.abs();
        let mut value = Rgb::BLACK;
        if s > 0.0 {
            let v_h = v.dot(h);
            let f = fresnel(v_h, self.eta).0;
            let (spec_r, spec_t) = self.distributions();
            if reflect && facing(h, v, l, v.z, true) {
                let mut ft = Rgb::splat(f);
                if self.spec_tint > 0.0 {
                    let r0 = disney::tint(self.base_color) * disney::r0(self.eta);
                    ft = ft * (1.0 - self.spec_tint) + schlick(r0, v_h, self.eta) * self.spec_tint;
                }
                value += ft * (s * spec_r.d(h) * spec_r.g(v, l, h) / (4.0 * cos));
            }
            if !reflect && facing(h, v, l, v.z, false) {
                value += self.base_color * (s * (1.0 - f) * spec_t.d(h) * spec_t.g(v, l, h) / (4.0 * cos));
            }
        }
        if reflect && s < 1.0 && d < 1.0 {
            let cos_d = h.dot(l);
            let k = diffuse(v.z, l.z, cos_d, self.roughness, self.flatness);
            value += self.base_color * ((1.0 - s) * FRAC_1_PI * (1.0 - d) * k);
            if self.sheen > 0.0 {
                let tint = disney::towards_tint(self.base_color, self.sheen_tint);
                value += tint * (self.sheen * (1.0 - s) * schlick_weight(cos_d.abs()) * (1.0 - d));
            }
        }
        if !reflect && s < 1.0 && d > 0.0 {
            value += self.base_color * ((1.0 - s) * d * FRAC_1_PI);
        }
        value
    }

    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 || wo.z.is_nan() {
            return None;
        }
        let v = if wo.z < 0.0 { -wo } else { wo };
        let [p_sr, p_st, p_dr, _] = self.lobes()?;
        let (spec_r, spec_t) = self.distributions();
        let (l, lobe) = if u_lobe < p_sr {
            let m = spec_r.sample(v, u);
            let l = reflect_about(v, m).normalize();
            if l.z <= 0.0 || !facing(m, v, l, v.z, true) {
                return None;
            }
            (l, Lobe::Glossy)
        } else if u_lobe < p_sr + p_st {
            let m = spec_t.sample(v, u);
            let r = reflect_about(v, m).normalize();
            let l = Vec3::new(r.x, r.y, -r.z);
            if l.z >= 0.0 || !facing(m, v, l, v.z, false) {
                return None;
            }
            (l, Lobe::Glossy)
        } else if u_lobe < p_sr + p_st + p_dr {
            (warp::square_to_cosine_hemisphere(u), Lobe::Diffuse)
        } else if self.diff_trans > 0.0 {
            (-warp::square_to_cosine_hemisphere(u), Lobe::Diffuse)
        } else {
            return None;
        };
        if l.z == 0.0 {
            return None;
        }
        let wi = if wo.z < 0.0 { -l } else { l };
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 || pdf.is_infinite() {
            return None;
        }
        let f = self.eval(wo, wi);
        Some(BsdfSample { wi, f, pdf, lobe, eta: 1.0, weight: f * (wi.z.abs() / pdf) })
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some((v, l, h)) = Self::frame(wo, wi) else { return 0.0 };
        let Some([p_sr, p_st, p_dr, p_dt]) = self.lobes() else { return 0.0 };
        let reflect = l.z > 0.0;
        let mut pdf = 0.0;
        if self.spec_trans > 0.0 {
            let jacobian = (1.0 / (4.0 * Vec3::new(l.x, l.y, l.z.abs()).dot(h))).abs();
            let (spec_r, spec_t) = self.distributions();
            if reflect && facing(h, v, l, v.z, true) {
                pdf += p_sr * spec_r.pdf(v, h) * jacobian;
            }
            if !reflect && facing(h, v, l, v.z, false) {
                pdf += p_st * spec_t.pdf(v, h) * jacobian;
            }
        }
        if reflect {
            pdf += p_dr * l.z * FRAC_1_PI;
        } else if self.diff_trans > 0.0 {
            pdf += p_dt * -l.z * FRAC_1_PI;
        }
        pdf
    }

    /// An upper bound (module docs).
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z == 0.0 || wo.z.is_nan() {
            return Rgb::BLACK;
        }
        let (s, d) = (self.spec_trans, self.diff_trans);
        let tinted = (disney::tint(self.base_color) * disney::r0(self.eta)).to_array().map(|x| x.max(1.0));
        let reflection = Rgb::splat(1.0 - self.spec_tint) + Rgb::from_array(tinted) * self.spec_tint;
        let spec = (reflection + self.base_color) * s;
        let diffuse = self.base_color * ((1.0 - s) * ((1.0 - d) * disney::diffuse_bound(wo.z.abs(), self.roughness, self.flatness) + d));
        let sheen = disney::towards_tint(self.base_color, self.sheen_tint) * ((1.0 - s) * (1.0 - d) * self.sheen * disney::SHEEN_BOUND);
        spec + diffuse + sheen
    }

    fn is_delta(&self) -> bool {
        false
    }
}
