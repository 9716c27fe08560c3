//! The pieces that [`super::Principled`] and [`super::PrincipledThin`] share: Burley's
//! (2012, 2015) Schlick terms, diffuse with retro-reflection and fake subsurface, sheen, the
//! roughness mapping and the clearcoat's GTR1 distribution, in Mitsuba 3's arrangement.
//!
//! ```text
//! w(c)            = clamp(1 - c, 0, 1)⁵                       (Schlick weight)
//! schlick(R0, c)  = R0 + (1 - R0) w(|c|), or w(cos θ_t) towards the optically thinner side
//! R0(η)           = ((η - 1)/(η + 1))²
//! c_tint          = base / lum(base)  (1 where the luminance is 0)
//! α_u, α_v        = max(0.001, r²/a), max(0.001, r² a),  a = sqrt(1 - 0.9 anisotropic)
//! ```
//!
//! With `F_v = w(cos θ_o)` and `F_l = w(cos θ_i)` (viewer and light), `cos θ_d` the cosine
//! between the half vector and `ωi`, and `R_r = 2 roughness cos² θ_d`, the diffuse factor is
//!
//! ```text
//! f_diff  = (1 - F_v/2)(1 - F_l/2)
//! f_retro = R_r (F_v + F_l + F_v F_l (R_r - 1))
//! f_ss    = 1.25 (F_ss (1/(cos θ_o + cos θ_i) - 1/2) + 1/2),
//!           F_ss = lerp(1, R_r/2, F_v) lerp(1, R_r/2, F_l)
//! diffuse = lerp(f_diff + f_retro, f_ss, flatness)
//! ```
//!
//! and the models multiply it by `base/π`. GTR1 (clearcoat, `α_c = lerp(0.1, 0.001, gloss)`):
//! `D(m) = (α_c² - 1) / (π ln α_c² (1 + (α_c² - 1) cos² θ_m))`, sampled by
//! `cos² θ = (1 - α_c^(2(1 - u_y))) / (1 - α_c²)` at the azimuth `2π u_x`.

use super::fresnel::fresnel_dielectric;
use super::microfacet::{Distribution, Microfacet};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::sin_cos_2pi;
use std::f32::consts::PI;

#[inline]
pub fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + t * (b - a)
}

/// Schlick's weight `clamp(1 - c, 0, 1)⁵`.
#[inline]
pub fn schlick_weight(c: f32) -> f32 {
    let m = (1.0 - c).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// Schlick's approximation `R0 + (1 - R0) w` of the reflectance at a microfacet seen with the
/// signed cosine `cos` (negative from inside) for the relative index `eta`; towards the
/// optically thinner side `w` takes the cosine of the transmitted direction.
#[inline]
pub fn schlick(r0: Rgb, cos: f32, eta: f32) -> Rgb {
    let (eta_it, eta_ti) = if cos >= 0.0 { (eta, 1.0 / eta) } else { (1.0 / eta, eta) };
    let w = if eta_it > 1.0 {
        schlick_weight(cos.abs())
    } else {
        let cos_t2 = 1.0 - (1.0 - cos * cos) * (eta_ti * eta_ti);
        schlick_weight(cos_t2.max(0.0).sqrt())
    };
    r0 * (1.0 - w) + Rgb::splat(w)
}

/// The reflectance at normal incidence of the relative index `eta`.
#[inline]
pub fn r0(eta: f32) -> f32 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// The base colour over its luminance (white where that is 0).
#[inline]
pub fn tint(base: Rgb) -> Rgb {
    let lum = base.luminance();
    if lum > 0.0 {
        base / lum
    } else {
        Rgb::WHITE
    }
}

/// `lerp(1, tint, t)` per channel.
#[inline]
pub fn towards_tint(base: Rgb, t: f32) -> Rgb {
    Rgb::splat(1.0 - t) + tint(base) * t
}

/// The GGX distribution (sampled by visible normals) of a roughness and an anisotropy.
#[inline]
pub fn ggx(roughness: f32, anisotropic: f32) -> Microfacet {
    let r2 = roughness * roughness;
    let (alpha_u, alpha_v) = if anisotropic == 0.0 {
        (r2, r2)
    } else {
        let aspect = (1.0 - 0.9 * anisotropic).sqrt();
        (r2 / aspect, r2 * aspect)
    };
    Microfacet { distribution: Distribution::Ggx, alpha_u: alpha_u.max(0.001), alpha_v: alpha_v.max(0.001), sample_visible: true }
}

/// The dielectric Fresnel factor at a microfacet seen with the signed cosine `cos` (negative
/// from inside) for `eta = η_int/η_ext`: `(F, cos θ_t, η_t/η_i, η_i/η_t)`, with `cos θ_t` of
/// the opposite sign to `cos`.
#[inline]
pub fn fresnel(cos: f32, eta: f32) -> (f32, f32, f32, f32) {
    if cos >= 0.0 {
        let (f, t) = fresnel_dielectric(cos, eta);
        (f, -t, eta, 1.0 / eta)
    } else {
        let (f, t) = fresnel_dielectric(-cos, 1.0 / eta);
        (f, t, 1.0 / eta, eta)
    }
}

/// Whether the microfacet `m` (turned to the viewer's side of the surface, `side` the sign of
/// `cos θ_o`) faces the viewer and is on the same side of `ωi` (a reflection) or on the other
/// (a transmission).
#[inline]
pub fn facing(m: Vec3, wo: Vec3, wi: Vec3, side: f32, reflection: bool) -> bool {
    let m = if side.is_sign_negative() { -m } else { m };
    let (a, b) = (wo.dot(m), wi.dot(m));
    a > 0.0 && if reflection { b > 0.0 } else { b < 0.0 }
}

/// The mirror reflection of `w` about the unit normal `m`.
#[inline]
pub fn reflect_about(w: Vec3, m: Vec3) -> Vec3 {
    m * (2.0 * w.dot(m)) - w
}

/// The diffuse factor (module docs) for the viewer and light cosines `cv`, `cl` (both
/// positive) and `cos θ_d`.
#[inline]
pub fn diffuse(cv: f32, cl: f32, cos_d: f32, roughness: f32, flatness: f32) -> f32 {
    let (fv, fl) = (schlick_weight(cv), schlick_weight(cl));
    let f_diff = (1.0 - 0.5 * fv) * (1.0 - 0.5 * fl);
    let rr = 2.0 * roughness * cos_d * cos_d;
    let f_retro = rr * (fl + fv + fl * fv * (rr - 1.0));
    if flatness == 0.0 {
        return f_diff + f_retro;
    }
    let fss90 = 0.5 * rr;
    let fss = lerp(1.0, fss90, fl) * lerp(1.0, fss90, fv);
    let f_ss = 1.25 * (fss * (1.0 / (cl + cv) - 0.5) + 0.5);
    lerp(f_diff + f_retro, f_ss, flatness)
}

/// An upper bound of `∫ diffuse cos θ_i / π dω_i` for the viewer cosine `cv`: the factor is
/// largest at `cos θ_d = 1`, where it is linear in `F_l`, whose cosine-weighted mean is 1/21;
/// the fake subsurface is below `1.25 / (cos θ_o + cos θ_i)`.
pub fn diffuse_bound(cv: f32, roughness: f32, flatness: f32) -> f32 {
    let fv = schlick_weight(cv);
    let r = 2.0 * roughness;
    let base = (1.0 - 0.5 * fv) * (1.0 - 1.0 / 42.0) + r * (fv + (1.0 + fv * (r - 1.0)) / 21.0);
    if flatness == 0.0 {
        return base;
    }
    let cv = cv.max(1e-6);
    let ss = 2.5 * (1.0 - cv * (1.0 + 1.0 / cv).ln());
    lerp(base, ss, flatness)
}

/// The bound of `∫ w(cos θ_d) cos θ_i dω_i` over the sphere, `8π/42`, a bound of the sheen's
/// albedo per unit `sheen` and tint.
pub const SHEEN_BOUND: f32 = 8.0 * PI / 42.0;

/// Burley's GTR1 distribution of the clearcoat (module docs).
#[derive(Clone, Copy, Debug)]
pub struct Gtr1 {
    alpha2: f32,
    norm: f32,
}

impl Gtr1 {
    /// The clearcoat's distribution for `clearcoat_gloss`.
    #[inline]
    pub fn of_gloss(gloss: f32) -> Gtr1 {
        let alpha = lerp(0.1, 0.001, gloss);
        let alpha2 = alpha * alpha;
        Gtr1 { alpha2, norm: (alpha2 - 1.0) / (PI * alpha2.ln()) }
    }

    #[inline]
    pub fn d(&self, m: Vec3) -> f32 {
        // 1 + (α² - 1) cos² θ, fused as Mitsuba computes it: near the peak the sum cancels to
        // about α², so that the rounding of cos² θ moves D by up to 1e-4 (relative, in f32) and
        // only the same arithmetic agrees with Mitsuba's values there
        let d = self.norm / (self.alpha2 - 1.0).mul_add(m.z * m.z, 1.0);
        if d * m.z > 1e-20 {
            d
        } else {
            0.0
        }
    }

    /// The density `D(m) cos θ_m` of [`sample`](Self::sample).
    #[inline]
    pub fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 {
            0.0
        } else {
            m.z * self.d(m)
        }
    }

    #[inline]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let (s, c) = sin_cos_2pi(u.x);
        let cos2 = (self.alpha2.powf(1.0 - u.y) - 1.0) / (self.alpha2 - 1.0);
        let sin_t = (1.0 - cos2).max(0.0).sqrt();
        Vec3::new(c * sin_t, s * sin_t, cos2.max(0.0).sqrt())
    }
}

/// The clearcoat's masking: Smith's GGX `G1` of `α = 0.25` for both directions (0 where one
/// sees the back of `m`).
#[inline]
pub fn clearcoat_g(wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
    let g1 = |v: Vec3| {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let c2 = v.z * v.z;
        let tan2 = (1.0 - c2) / c2;
        2.0 / (1.0 + (1.0 + 0.0625 * tan2).sqrt())
    };
    g1(wo) * g1(wi)
}

/// Bound of `∫ D_GTR1(h) dω_h` over the hemisphere for `α_c ≤ 0.1` (1.30 at `α_c = 0.1`,
/// 1.10 at 0.001): the clearcoat's albedo per unit `clearcoat`, since its term
/// `F D G |cos θ_i| / 4` turns into `F D G |cos θ_i| |ωo·h|` per unit solid angle of `h`.
pub const CLEARCOAT_BOUND: f32 = 1.31;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gtr1_is_normalised_and_within_its_bound() {
        for gloss in [0.0f32, 0.5, 1.0] {
            let d = Gtr1::of_gloss(gloss);
            let (n, mut cos_int, mut int) = (200_000, 0.0f64, 0.0f64);
            for i in 0..n {
                // cos θ = 1 - t², dense near the peak
                let t = (i as f64 + 0.5) / n as f64;
                let c = 1.0 - t * t;
                let dc = 2.0 * t / n as f64;
                let m = Vec3::new((1.0 - c * c).sqrt() as f32, 0.0, c as f32);
                let v = d.d(m) as f64 * 2.0 * std::f64::consts::PI * dc;
                cos_int += v * c;
                int += v;
            }
            assert!((cos_int - 1.0).abs() < 2e-3, "gloss {gloss}: ∫ D cos = {cos_int}");
            assert!(int <= CLEARCOAT_BOUND as f64, "gloss {gloss}: ∫ D = {int}");
        }
    }

    #[test]
    fn schlick_is_r0_at_normal_incidence_and_one_at_grazing() {
        let r = Rgb::new(0.1, 0.5, 0.9);
        for eta in [1.5f32, 0.7] {
            let s = schlick(r, 1.0, eta);
            assert!((s.r - 0.1).abs() < 1e-6 && (s.b - 0.9).abs() < 1e-6, "{s:?}");
            assert!((schlick(r, 1e-6, 1.5).g - 1.0).abs() < 1e-4);
        }
    }
}
