//! Burley's principled BSDF (Disney 2012, with the 2015 transmission), two-sided, in Mitsuba 3's
//! form (`principled`): a diffuse base with retro-reflection, sheen and fake subsurface, a
//! GGX specular reflection tinted towards metal, a rough dielectric transmission, and a
//! clearcoat.
//!
//! With `brdf = (1 - metallic)(1 - spec_trans)` and `bsdf = (1 - metallic) spec_trans`, the
//! GGX distribution `D`, `G` of `roughness` and `anisotropic` ([`super::disney`]), `η` the
//! relative index (`eta`, or from `specular` as `2/(1 - sqrt(0.08 specular)) - 1`), `η'` the
//! index seen from `ωo` (`η` outside, `1/η` inside), the half vector `h` of the pair (of the
//! refraction, `ωo + η' ωi`, for a pair across) turned up, and `F` the dielectric Fresnel
//! factor at `ωo·h`, the terms are
//!
//! ```text
//! reflection    F_p D G / (4 |cos θ_o| |cos θ_i|)
//!   F_p = (1 - metallic)(1 - spec_tint) F + metallic schlick(base, ωo·h)
//!         + (1 - metallic) spec_tint schlick(c_tint R0(η), ωo·h)      (outside)
//!   F_p = bsdf F                                                      (inside)
//! transmission  sqrt(base) bsdf (1 - F) D G |ωo·h| |ωi·h| / (|cos θ_o| |cos θ_i| (ωo·h + η' ωi·h)²)
//! clearcoat     clearcoat/4 schlick(0.04, ωo·h) D_GTR1 G_0.25             (outside)
//! diffuse       brdf base/π diffuse + sheen (1 - metallic) w(cos θ_d) lerp(1, c_tint, sheen_tint)  (outside)
//! ```
//!
//! each only where its microfacet faces `ωo` and lies on the right side of `ωi`. The
//! transmission carries the radiance scale `1/η'²`, as [`super::RoughDielectric`]'s does. As
//! in Mitsuba the clearcoat term has no `1/(4 cos θ_o cos θ_i)`, and the sheen no `1/π`.
//!
//! **Sampling** draws a GGX normal `m` visible from `ωo` (turned up) and picks a lobe with the
//! probabilities (outside) `p_d ∝ brdf rate_d`, `p_c ∝ clearcoat/4 rate_c`,
//! `p_t ∝ rate_s bsdf (1 - F(ωo·m))`, `p_r ∝ rate_s (1 - bsdf (1 - F))`; from inside `p_r ∝ F`,
//! `p_t ∝ 1 - F` (with no transmission, nothing is sampled from inside, where the model is
//! black). The diffuse lobe is a cosine-weighted direction, the clearcoat a reflection about
//! a GTR1 normal, the others the reflection or refraction about `m`. The pdf is the mixture
//! at the pair's half vector (the lobes' densities with the Jacobians `1/(4 |ωi·h|)` and
//! `η'² |ωi·h| / (ωo·h + η' ωi·h)²`) and `weight = f |cos θ_i| / pdf`. Seen from inside without
//! transmission the pdf is still the (non-zero) reflection density, as Mitsuba's is, though
//! `eval` is 0 there and `sample` draws nothing.
//!
//! **Albedo.** An upper bound (no closed form): the Fresnel factors' bounds, `sqrt(base) bsdf`
//! for the transmission (without the radiance scale), `1.31 clearcoat`, the diffuse bound of
//! [`super::disney`] and `8π/42` per unit sheen.
//!
//! `base_color`, `roughness` and `metallic` may be textures; the other parameters are
//! constants.
//!
//! ```toml
//! [materials.car_paint]
//! type = "principled"
//! base_color = [0.7, 0.1, 0.1]
//! roughness = 0.3
//! clearcoat = 0.8
//! clearcoat_gloss = 0.9
//! ```

use super::disney::{self, diffuse, facing, fresnel, ggx, reflect_about, schlick, schlick_weight, Gtr1};
use super::{BsdfModel, BsdfSample, Lobe};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp;
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Principled {
    pub base_color: Rgb,
    pub roughness: f32,
    pub anisotropic: f32,
    pub metallic: f32,
    pub spec_trans: f32,
    pub spec_tint: f32,
    pub sheen: f32,
    pub sheen_tint: f32,
    pub flatness: f32,
    pub clearcoat: f32,
    pub clearcoat_gloss: f32,
    /// `η_int / η_ext`.
    pub eta: f32,
    pub diffuse_sampling_rate: f32,
    pub specular_sampling_rate: f32,
    pub clearcoat_sampling_rate: f32,
    /// Whether the transmission lobe exists (`spec_trans` given and not 0): it changes the
    /// lobe probabilities seen from inside.
    pub transmission: bool,
}

impl Default for Principled {
    /// Mitsuba's defaults: grey (`base_color = 0.5`), `roughness = 0.5`, `specular = 0.5`
    /// (`η = 1.5`), every other weight 0 and every sampling rate 1.
    fn default() -> Principled {
        Principled {
            base_color: Rgb::splat(0.5),
            roughness: 0.5,
            anisotropic: 0.0,
            metallic: 0.0,
            spec_trans: 0.0,
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            clearcoat: 0.0,
            clearcoat_gloss: 0.0,
            eta: Principled::eta_of(None, 0.5, false),
            diffuse_sampling_rate: 1.0,
            specular_sampling_rate: 1.0,
            clearcoat_sampling_rate: 1.0,
            transmission: false,
        }
    }
}

impl Principled {
    /// Mitsuba's `η` from `specular` (`specular = 0.5` gives 1.5), and the adjustment of either
    /// that keeps a transmitting model refractive.
    pub fn eta_of(eta: Option<f32>, specular: f32, transmission: bool) -> f32 {
        match eta {
            Some(e) if transmission && e == 1.0 => 1.001,
            Some(e) => e,
            None => {
                let s = if transmission && specular == 0.0 { 1e-3 } else { specular };
                2.0 / (1.0 - (0.08 * s).sqrt()) - 1.0
            }
        }
    }

    /// `(brdf, bsdf)`: the weights of the opaque and the transmitting parts.
    #[inline]
    fn weights(&self) -> (f32, f32) {
        let spec_trans = if self.transmission { self.spec_trans } else { 0.0 };
        ((1.0 - self.metallic) * (1.0 - spec_trans), (1.0 - self.metallic) * spec_trans)
    }

    /// The probabilities `[diffuse, clearcoat, transmission, reflection]` of the lobes for the
    /// Fresnel factor `f` at the microfacet; `None` when they all vanish.
    #[inline]
    fn lobes(&self, front: bool, f: f32) -> Option<[f32; 4]> {
        let (brdf, bsdf) = self.weights();
        let rate = self.specular_sampling_rate;
        let p = if front {
            let t = if self.transmission { rate * bsdf * (1.0 - f) } else { 0.0 };
            [brdf * self.diffuse_sampling_rate, 0.25 * self.clearcoat * self.clearcoat_sampling_rate, t, rate * (1.0 - bsdf * (1.0 - f))]
        } else {
            [0.0, 0.0, if self.transmission { 1.0 - f } else { 0.0 }, f]
        };
        let total = p[0] + p[1] + p[2] + p[3];
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        Some(p.map(|x| x / total))
    }

    /// The half vector of the pair (turned up), whether it is a reflection and `η'`; `None`
    /// for a pair on the horizon.
    #[inline]
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, bool, f32)> {
        if wo.z == 0.0 || wi.z == 0.0 || wo.z.is_nan() || wi.z.is_nan() {
            return None;
        }
        let reflect = wo.z * wi.z > 0.0;
        let eta = if wo.z > 0.0 { self.eta } else { 1.0 / self.eta };
        let h = (wo + wi * if reflect { 1.0 } else { eta }).normalize();
        Some((if h.z < 0.0 { -h } else { h }, reflect, eta))
    }

    /// `F_p` outside (module docs), for the dielectric factor `f` at `cos = ωo·h`.
    #[inline]
    fn specular_fresnel(&self, f: f32, cos: f32) -> Rgb {
        let m = self.metallic;
        let mut fp = Rgb::splat((1.0 - m) * (1.0 - self.spec_tint) * f);
        if m > 0.0 {
            fp += schlick(self.base_color, cos, self.eta) * m;
        }
        if self.spec_tint > 0.0 {
            fp += schlick(disney::tint(self.base_color) * disney::r0(self.eta), cos, self.eta) * ((1.0 - m) * self.spec_tint);
        }
        fp
    }
}

impl BsdfModel for Principled {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some((h, reflect, eta)) = self.half_vector(wo, wi) else { return Rgb::BLACK };
        let front = wo.z > 0.0;
        let distribution = ggx(self.roughness, self.anisotropic);
        let (wo_h, wi_h) = (wo.dot(h), wi.dot(h));
        let f = fresnel(wo_h, self.eta).0;
        let (brdf, bsdf) = self.weights();
        let cos = (wo.z * wi.z).abs();
        let mut value = Rgb::BLACK;
        if reflect && facing(h, wo, wi, wo.z, true) {
            if f > 0.0 {
                let fp = if front { self.specular_fresnel(f, wo_h) } else { Rgb::splat(bsdf * f) };
                value += fp * (distribution.d(h) * distribution.g(wo, wi, h) / (4.0 * cos));
            }
            if front && self.clearcoat > 0.0 {
                let cc = Gtr1::of_gloss(self.clearcoat_gloss);
                let f_cc = schlick(Rgb::splat(0.04), wo_h, self.eta).r;
                value += Rgb::splat(0.25 * self.clearcoat * f_cc * cc.d(h) * disney::clearcoat_g(wo, wi, h));
            }
        }
        if !reflect && self.transmission && bsdf > 0.0 && f < 1.0 && facing(h, wo, wi, wo.z, false) {
            let denom = wo_h + eta * wi_h;
            let t = (1.0 - f) * distribution.d(h) * distribution.g(wo, wi, h) * (wo_h * wi_h).abs() / (cos * denom * denom);
            value += Rgb::from_array(self.base_color.to_array().map(f32::sqrt)) * (bsdf * t);
        }
        if reflect && front && brdf > 0.0 {
            let cos_d = h.dot(wi);
            let k = diffuse(wo.z, wi.z, cos_d, self.roughness, self.flatness);
            value += self.base_color * (brdf * FRAC_1_PI * k);
            if self.sheen > 0.0 && 1.0 - self.metallic > 0.0 {
                let tint = disney::towards_tint(self.base_color, self.sheen_tint);
                value += tint * (self.sheen * (1.0 - self.metallic) * schlick_weight(cos_d.abs()));
            }
        }
        value
    }

    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 || wo.z.is_nan() {
            return None;
        }
        let front = wo.z > 0.0;
        if !(front || self.transmission && self.weights().1 > 0.0) {
            return None;
        }
        let up = if front { wo } else { -wo };
        let m = ggx(self.roughness, self.anisotropic).sample(up, u);
        let (f, cos_t, eta_it, eta_ti) = fresnel(wo.dot(m), self.eta);
        let [p_d, p_c, p_t, _] = self.lobes(front, f)?;
        // the direction, its lobe, the index crossed, and whether it must stay on wo's side
        let (wi, lobe, eta, stays) = if u_lobe < p_d {
            (warp::square_to_cosine_hemisphere(u), Lobe::Diffuse, 1.0, true)
        } else if u_lobe < p_d + p_c {
            let mc = Gtr1::of_gloss(self.clearcoat_gloss).sample(u);
            let wi = reflect_about(wo, mc).normalize();
            if !facing(mc, wo, wi, wo.z, true) {
                return None;
            }
            (wi, Lobe::Glossy, 1.0, true)
        } else if u_lobe < p_d + p_c + p_t {
            let wi = (m * (wo.dot(m) * eta_ti + cos_t) - wo * eta_ti).normalize();
            if !facing(m, wo, wi, wo.z, false) {
                return None;
            }
            (wi, Lobe::Glossy, eta_it, false)
        } else {
            let wi = reflect_about(wo, m).normalize();
            if !facing(m, wo, wi, wo.z, true) {
                return None;
            }
            (wi, Lobe::Glossy, 1.0, true)
        };
        let side = wi.z * wo.z;
        if side.is_nan() || side == 0.0 || (side > 0.0) != stays {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 || pdf.is_infinite() {
            return None;
        }
        let f = self.eval(wo, wi);
        Some(BsdfSample { wi, f, pdf, lobe, eta, weight: f * (wi.z.abs() / pdf) })
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some((h, reflect, eta)) = self.half_vector(wo, wi) else { return 0.0 };
        let front = wo.z > 0.0;
        let (wo_h, wi_h) = (wo.dot(h), wi.dot(h));
        let f = fresnel(wo_h, self.eta).0;
        let Some([p_d, p_c, p_t, p_r]) = self.lobes(front, f) else { return 0.0 };
        let jacobian = if reflect || !self.transmission {
            (1.0 / (4.0 * wi_h)).abs()
        } else {
            let denom = wo_h + eta * wi_h;
            (eta * eta * wi_h / (denom * denom)).abs()
        };
        let up = if front { wo } else { -wo };
        let distribution = ggx(self.roughness, self.anisotropic);
        let mut pdf = 0.0;
        if reflect {
            if facing(h, wo, wi, wo.z, true) {
                pdf += p_r * distribution.pdf(up, h) * jacobian;
                if p_c > 0.0 {
                    pdf += p_c * Gtr1::of_gloss(self.clearcoat_gloss).pdf(h) * jacobian;
                }
            }
            pdf += p_d * wi.z * FRAC_1_PI;
        } else if self.transmission && facing(h, wo, wi, wo.z, false) {
            pdf += p_t * distribution.pdf(up, h) * jacobian;
        }
        pdf
    }

    /// An upper bound (module docs).
    fn albedo(&self, wo: Vec3) -> Rgb {
        if wo.z == 0.0 || wo.z.is_nan() {
            return Rgb::BLACK;
        }
        let (brdf, bsdf) = self.weights();
        let trans = Rgb::from_array(self.base_color.to_array().map(f32::sqrt)) * bsdf;
        if wo.z < 0.0 {
            return trans + Rgb::splat(bsdf);
        }
        let m = self.metallic;
        let tinted = (disney::tint(self.base_color) * disney::r0(self.eta)).to_array().map(|x| x.max(1.0));
        let spec = Rgb::splat((1.0 - m) * (1.0 - self.spec_tint) + m) + Rgb::from_array(tinted) * ((1.0 - m) * self.spec_tint);
        let diffuse = self.base_color * (brdf * disney::diffuse_bound(wo.z, self.roughness, self.flatness));
        let sheen = disney::towards_tint(self.base_color, self.sheen_tint) * (self.sheen * (1.0 - m) * disney::SHEEN_BOUND);
        spec + trans + diffuse + sheen + Rgb::splat(self.clearcoat * disney::CLEARCOAT_BOUND)
    }

    fn is_delta(&self) -> bool {
        false
    }
}
