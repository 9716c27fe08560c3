//! Fresnel reflectance of smooth interfaces: dielectric (real index) and conductor (complex
//! index), and the complex indices of the metals that scene files name.
//!
//! **Conductor.** For light arriving from a medium of index 1 on a conductor of complex index
//! `η + i k`, with `cos θ_t = sqrt(1 - sin² θ_i / (η + ik)²)` (complex, principal root),
//!
//! ```text
//! r_s = (cos θ_i - n cos θ_t) / (cos θ_i + n cos θ_t),
//! r_p = (n cos θ_i - cos θ_t) / (n cos θ_i + cos θ_t),   n = η + i k,
//! F   = (|r_s|² + |r_p|²) / 2,
//! ```
//!
//! the dielectric formula with a complex index, evaluated per RGB channel. At normal
//! incidence `F = ((η - 1)² + k²) / ((η + 1)² + k²)`.

use crate::math::Rgb;

/// Unpolarised Fresnel reflectance of a smooth dielectric interface, for light arriving with
/// `cos_i = cos θ_i ≥ 0` on the side of index `η_i`, where `eta = η_t / η_i` is the relative
/// index of the other side. Returns `(F, cos θ_t)` with `cos θ_t ≥ 0`; under total internal
/// reflection `(1, 0)`.
#[inline]
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> (f32, f32) {
    let cos_i = cos_i.clamp(0.0, 1.0);
    if eta == 1.0 {
        return (0.0, cos_i);
    }
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, 0.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    (0.5 * (r_s * r_s + r_p * r_p), cos_t)
}

/// The fraction of diffuse (cosine-weighted) light that a smooth interface of relative index
/// `eta` reflects, `2 ∫ F(cos θ) cos θ sin θ dθ`: fits of the integral, Egan and Hilgeman's
/// (1973) for `eta < 1` and d'Eon and Irving's (2011) polynomial in `1/eta` otherwise, the
/// ones Mitsuba's plastics use.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    } else {
        let x = 1.0 / eta;
        [0.919317, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881].iter().rev().fold(0.0, |acc, &c| acc * x + c)
    }
}

/// The complex index of refraction `η + i k` of a conductor, per channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplexIor {
    pub eta: Rgb,
    pub k: Rgb,
}

impl ComplexIor {
    /// The reflectance at `cos θ_i` (clamped to `[0, 1]`) of each channel.
    #[inline]
    pub fn fresnel(&self, cos_i: f32) -> Rgb {
        let c = cos_i.clamp(0.0, 1.0);
        Rgb::new(
            fresnel_conductor(c, self.eta.r, self.k.r),
            fresnel_conductor(c, self.eta.g, self.k.g),
            fresnel_conductor(c, self.eta.b, self.k.b),
        )
    }

    /// `tint F(cos θ)` for a conductor of index `ior`, or `tint` without one (`F = 1`).
    #[inline]
    pub fn tinted(ior: &Option<ComplexIor>, tint: Rgb, cos_i: f32) -> Rgb {
        match ior {
            None => tint,
            Some(ior) => tint * ior.fresnel(cos_i),
        }
    }

    /// The named metal of [`CONDUCTORS`] (`None` for an unknown name).
    pub fn named(name: &str) -> Option<ComplexIor> {
        CONDUCTORS
            .iter()
            .find(|c| c.0 == name)
            .map(|&(_, eta, k)| ComplexIor { eta: Rgb::new(eta[0], eta[1], eta[2]), k: Rgb::new(k[0], k[1], k[2]) })
    }
}

/// The conductor Fresnel factor of one channel, `cos_i ∈ [0, 1]` (module docs).
#[inline]
pub fn fresnel_conductor(cos_i: f32, eta: f32, k: f32) -> f32 {
    let sin2_i = 1.0 - cos_i * cos_i;
    // n² = (η² - k²) + i 2ηk; cos² θ_t = 1 - sin² θ_i / n² = 1 - sin² θ_i conj(n²) / |n²|²
    let (n2_re, n2_im) = (eta * eta - k * k, 2.0 * eta * k);
    let n2_abs2 = n2_re * n2_re + n2_im * n2_im;
    if n2_abs2 == 0.0 {
        return 1.0;
    }
    let c2_re = 1.0 - sin2_i * n2_re / n2_abs2;
    let c2_im = sin2_i * n2_im / n2_abs2;
    let (ct_re, ct_im) = complex_sqrt(c2_re, c2_im);
    // n cos θ_t
    let (nc_re, nc_im) = (eta * ct_re - k * ct_im, eta * ct_im + k * ct_re);
    let r_s = ((cos_i - nc_re).powi(2) + nc_im * nc_im) / ((cos_i + nc_re).powi(2) + nc_im * nc_im);
    // n cos θ_i ∓ cos θ_t
    let (a_re, a_im) = (eta * cos_i, k * cos_i);
    let r_p = ((a_re - ct_re).powi(2) + (a_im - ct_im).powi(2)) / ((a_re + ct_re).powi(2) + (a_im + ct_im).powi(2));
    let f = 0.5 * (r_s + r_p);
    if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// The principal square root of `re + i im`.
#[inline]
fn complex_sqrt(re: f32, im: f32) -> (f32, f32) {
    let r = re.hypot(im);
    let a = (0.5 * (r + re)).max(0.0).sqrt();
    let b = (0.5 * (r - re)).max(0.0).sqrt();
    (a, b.copysign(im))
}

/// Metals by name with their complex index in RGB: Mitsuba 3's `material` names of
/// `conductor` and `roughconductor`, with the values its RGB variants use (its spectral
/// tables integrated against the sRGB primaries; negative channels clamped to 0). The
/// `_palik` names are the same data as the plain ones, except for copper.
pub const CONDUCTORS: &[(&str, [f32; 3], [f32; 3])] = &[
    ("Ag", [0.155276, 0.116728, 0.138388], [4.82835, 3.12222, 2.1469]),
    ("Al", [1.6575, 0.880405, 0.521244], [9.22381, 6.2695, 4.837]),
    ("AlAs", [3.6053, 3.23294, 2.21632], [0.000679437, 0.0, 0.00751271]),
    ("AlAs_palik", [3.6053, 3.23294, 2.21632], [0.000679437, 0.0, 0.00751271]),
    ("AlSb", [0.0, 4.13937, 4.66925], [0.0, 0.0940091, 1.30057]),
    ("AlSb_palik", [0.0, 4.13937, 4.66925], [0.0, 0.0940091, 1.30057]),
    ("Au", [0.143036, 0.375307, 1.44205], [3.983, 2.38556, 1.60336]),
    ("Be", [4.18501, 3.18503, 2.78406], [3.83547, 3.01012, 2.86899]),
    ("Be_palik", [4.18501, 3.18503, 2.78406], [3.83547, 3.01012, 2.86899]),
    ("Cr", [4.36967, 2.91651, 1.6549], [5.20655, 4.23131, 3.7547]),
    ("CsI", [2.1449, 1.70232, 1.66243], [0.0, 0.0, 0.0]),
    ("CsI_palik", [2.1449, 1.70232, 1.66243], [0.0, 0.0, 0.0]),
    ("Cu", [0.201005, 0.92375, 1.10222], [3.91326, 2.45305, 2.14209]),
    ("Cu2O", [3.55177, 2.94987, 2.75188], [0.114207, 0.193897, 0.606134]),
    ("Cu2O_palik", [3.55177, 2.94987, 2.75188], [0.114207, 0.193897, 0.606134]),
    ("CuO", [3.24754, 2.44781, 2.21022], [0.52109, 0.570031, 0.722179]),
    ("CuO_palik", [3.24754, 2.44781, 2.21022], [0.52109, 0.570031, 0.722179]),
    ("Cu_palik", [0.213229, 0.919715, 1.10241], [3.92187, 2.45733, 2.13658]),
    ("Hg", [2.39894, 1.44003, 0.90957], [6.32759, 4.37192, 3.42176]),
    ("HgTe", [4.77904, 3.2312, 2.6599], [1.63161, 1.58081, 1.72929]),
    ("HgTe_palik", [4.77904, 3.2312, 2.6599], [1.63161, 1.58081, 1.72929]),
    ("Hg_palik", [2.39894, 1.44003, 0.90957], [6.32759, 4.37192, 3.42176]),
    ("Ir", [3.0863, 2.08219, 1.61791], [5.59215, 4.06709, 3.26731]),
    ("Ir_palik", [3.0863, 2.08219, 1.61791], [5.59215, 4.06709, 3.26731]),
    ("K", [0.0640432, 0.0464098, 0.0381849], [2.1042, 1.34894, 0.913126]),
    ("K_palik", [0.0640432, 0.0464098, 0.0381849], [2.1042, 1.34894, 0.913126]),
    ("Li", [0.265791, 0.195618, 0.220949], [3.54015, 2.31112, 1.66861]),
    ("Li_palik", [0.265791, 0.195618, 0.220949], [3.54015, 2.31112, 1.66861]),
    ("MgO", [2.08958, 1.65072, 1.59488], [4.3327e-12, 0.0, 2.49865e-11]),
    ("MgO_palik", [2.08958, 1.65072, 1.59488], [4.3327e-12, 0.0, 2.49865e-11]),
    ("Mo", [4.48397, 3.52513, 2.77631], [4.11144, 3.42083, 3.15061]),
    ("Mo_palik", [4.48397, 3.52513, 2.77631], [4.11144, 3.42083, 3.15061]),
    ("Na_palik", [0.0602694, 0.0561409, 0.0619884], [3.17927, 2.11249, 1.57904]),
    ("Nb", [3.42007, 2.79009, 2.39563], [3.44139, 2.73767, 2.57975]),
    ("Nb_palik", [3.42007, 2.79009, 2.39563], [3.44139, 2.73767, 2.57975]),
    ("Ni_palik", [2.3673, 1.66337, 1.46708], [4.49881, 3.05015, 2.34544]),
    ("Rh", [2.58579, 1.86022, 1.55426], [6.78226, 4.70299, 3.97607]),
    ("Rh_palik", [2.58579, 1.86022, 1.55426], [6.78226, 4.70299, 3.97607]),
    ("Se", [4.05831, 2.84294, 2.82085], [0.75405, 0.638444, 0.521808]),
    ("Se-e", [5.72285, 4.16574, 4.08134], [0.871136, 1.10516, 1.56532]),
    ("Se-e_palik", [5.72285, 4.16574, 4.08134], [0.871136, 1.10516, 1.56532]),
    ("Se_palik", [4.05831, 2.84294, 2.82085], [0.75405, 0.638444, 0.521808]),
    ("SiC", [3.17234, 2.52597, 2.47937], [7.53766e-7, 0.0, 1.01925e-5]),
    ("SiC_palik", [3.17234, 2.52597, 2.47937], [7.53766e-7, 0.0, 1.01925e-5]),
    ("SnTe", [4.52425, 1.98164, 1.28159], [0.0, 0.0, 0.0]),
    ("SnTe_palik", [4.52425, 1.98164, 1.28159], [0.0, 0.0, 0.0]),
    ("Ta", [2.06272, 2.39294, 2.62793], [2.40836, 1.74149, 1.94703]),
    ("Ta_palik", [2.06272, 2.39294, 2.62793], [2.40836, 1.74149, 1.94703]),
    ("Te", [7.39023, 4.4821, 2.63711], [3.25602, 3.52706, 3.29205]),
    ("Te-e", [7.50891, 4.29643, 2.36999], [5.58393, 4.94721, 3.99759]),
    ("Te-e_palik", [7.50891, 4.29643, 2.36999], [5.58393, 4.94721, 3.99759]),
    ("Te_palik", [7.39023, 4.4821, 2.63711], [3.25602, 3.52706, 3.29205]),
    ("ThF4", [1.83071, 1.44223, 1.38765], [0.0, 0.0, 0.0]),
    ("ThF4_palik", [1.83071, 1.44223, 1.38765], [0.0, 0.0, 0.0]),
    ("TiC", [3.70053, 2.83742, 2.58229], [3.26564, 2.35159, 2.17279]),
    ("TiC_palik", [3.70053, 2.83742, 2.58229], [3.26564, 2.35159, 2.17279]),
    ("TiN", [1.64845, 1.15052, 1.37982], [3.36833, 1.9435, 1.10207]),
    ("TiN_palik", [1.64845, 1.15052, 1.37982], [3.36833, 1.9435, 1.10207]),
    ("TiO2", [3.45661, 2.80174, 2.90517], [0.000105265, 0.0, 0.000652887]),
    ("TiO2-e", [3.10656, 2.51317, 2.58244], [2.97516e-5, 0.0, 0.000182698]),
    ("TiO2-e_palik", [3.10656, 2.51317, 2.58244], [2.97516e-5, 0.0, 0.000182698]),
    ("TiO2_palik", [3.45661, 2.80174, 2.90517], [0.000105265, 0.0, 0.000652887]),
    ("VC", [3.65757, 2.75274, 2.53267], [3.0683, 2.19869, 1.96319]),
    ("VC_palik", [3.65757, 2.75274, 2.53267], [3.0683, 2.19869, 1.96319]),
    ("VN", [2.8656, 2.11919, 1.94009], [3.03224, 2.05612, 1.61631]),
    ("VN_palik", [2.8656, 2.11919, 1.94009], [3.03224, 2.05612, 1.61631]),
    ("V_palik", [4.27758, 3.51295, 2.76107], [3.4913, 2.88945, 3.11152]),
    ("W", [4.37082, 3.30025, 2.99841], [3.50064, 2.60487, 2.27323]),
    ("a-C", [2.94405, 2.22714, 1.96816], [0.887465, 0.799299, 0.81529]),
    ("d-C", [2.70872, 2.31883, 2.2289], [0.0, 0.0, 0.0]),
    ("d-C_palik", [2.70872, 2.31883, 2.2289], [0.0, 0.0, 0.0]),
];

/// The named indices of refraction of dielectrics (Mitsuba's names and values).
pub const DIELECTRICS: &[(&str, f64)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The index of the named dielectric of [`DIELECTRICS`].
pub fn dielectric_ior(name: &str) -> Option<f64> {
    DIELECTRICS.iter().find(|d| d.0 == name).map(|d| d.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dielectric_limits() {
        let (f, c) = fresnel_dielectric(1.0, 1.5);
        assert!((f - 0.04).abs() < 1e-6 && (c - 1.0).abs() < 1e-6, "{f} {c}");
        // from inside at normal incidence: the same reflectance
        assert!((fresnel_dielectric(1.0, 1.0 / 1.5).0 - 0.04).abs() < 1e-6);
        // total internal reflection beyond the critical angle (sin θ_c = 1/1.5)
        assert_eq!(fresnel_dielectric(0.5, 1.0 / 1.5), (1.0, 0.0));
        // grazing incidence reflects everything
        assert!((fresnel_dielectric(0.0, 1.5).0 - 1.0).abs() < 1e-6);
        assert_eq!(fresnel_dielectric(0.3, 1.0), (0.0, 0.3));
    }

    #[test]
    fn brewster_angle_has_no_p_reflection() {
        // at tan θ_B = η, r_p = 0 and F = r_s² / 2
        let eta = 1.5f32;
        let cos_b = 1.0 / (1.0 + eta * eta).sqrt();
        let (f, cos_t) = fresnel_dielectric(cos_b, eta);
        let r_s = (cos_b - eta * cos_t) / (cos_b + eta * cos_t);
        assert!((f - 0.5 * r_s * r_s).abs() < 1e-6, "{f}");
    }

    /// The real-arithmetic form of the conductor Fresnel factor (`a² + b²` from
    /// `|n² - sin² θ|`), in `f64`: an independent derivation to hold the complex one against.
    fn conductor_reference(cos_i: f64, eta: f64, k: f64) -> f64 {
        let (c2, s2) = (cos_i * cos_i, 1.0 - cos_i * cos_i);
        let t0 = eta * eta - k * k - s2;
        let a2b2 = (t0 * t0 + 4.0 * eta * eta * k * k).sqrt();
        let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
        let rs = (a2b2 - 2.0 * a * cos_i + c2) / (a2b2 + 2.0 * a * cos_i + c2);
        let t1 = c2 * a2b2 + s2 * s2;
        let rp = rs * (t1 - 2.0 * a * cos_i * s2) / (t1 + 2.0 * a * cos_i * s2);
        0.5 * (rs + rp)
    }

    #[test]
    fn conductor_matches_the_real_form_and_its_limits() {
        for &(name, eta, k) in CONDUCTORS {
            // (AlSb's red channel is η = k = 0, a degenerate index: F = 1 by convention)
            for c in (0..3).filter(|&c| eta[c] > 0.0 || k[c] > 0.0) {
                // normal incidence: ((η - 1)² + k²) / ((η + 1)² + k²)
                let (e, kk) = (eta[c] as f64, k[c] as f64);
                let f0 = ((e - 1.0).powi(2) + kk * kk) / ((e + 1.0).powi(2) + kk * kk);
                assert!((fresnel_conductor(1.0, eta[c], k[c]) as f64 - f0).abs() < 1e-5, "{name}");
                for i in 0..=20 {
                    let cos_i = i as f64 / 20.0;
                    let want = conductor_reference(cos_i, e, kk);
                    let got = fresnel_conductor(cos_i as f32, eta[c], k[c]) as f64;
                    assert!((got - want).abs() < 2e-5, "{name} channel {c} cos {cos_i}: {got} against {want}");
                }
            }
        }
        // a purely imaginary index (Mitsuba's `none`, η = 0, k = 1) reflects everything
        for i in 0..=10 {
            assert!((fresnel_conductor(i as f32 / 10.0, 0.0, 1.0) - 1.0).abs() < 1e-6);
        }
        // k = 0 is a dielectric
        for i in 1..=10 {
            let c = i as f32 / 10.0;
            assert!((fresnel_conductor(c, 1.5, 0.0) - fresnel_dielectric(c, 1.5).0).abs() < 1e-6);
        }
    }

    /// The fits against the integral `2 ∫ F cos θ sin θ dθ` by the midpoint rule.
    #[test]
    fn diffuse_reflectance_fits_the_integral() {
        for eta in [1.2f32, 1.49, 2.0, 1.0 / 1.2, 1.0 / 1.49, 1.0 / 2.0] {
            let n = 100_000;
            let sum: f64 = (0..n)
                .map(|i| {
                    let t = (i as f64 + 0.5) / n as f64 * std::f64::consts::FRAC_PI_2;
                    2.0 * fresnel_dielectric(t.cos() as f32, eta).0 as f64 * t.cos() * t.sin() * std::f64::consts::FRAC_PI_2 / n as f64
                })
                .sum();
            let fit = fresnel_diffuse_reflectance(eta) as f64;
            assert!((fit - sum).abs() < 0.01 * sum.max(0.05), "η = {eta}: fit {fit}, integral {sum}");
        }
        // Mitsuba's values
        assert!((fresnel_diffuse_reflectance(1.49) - 0.0903).abs() < 1e-6);
        assert!((fresnel_diffuse_reflectance(1.0 / 1.49) - 0.590733).abs() < 1e-6);
    }

    #[test]
    fn names_are_unique_and_found() {
        for (i, c) in CONDUCTORS.iter().enumerate() {
            assert!(CONDUCTORS[..i].iter().all(|d| d.0 != c.0), "{}", c.0);
            assert!(ComplexIor::named(c.0).is_some());
        }
        assert_eq!(ComplexIor::named("gold"), None);
        assert_eq!(dielectric_ior("water"), Some(1.333));
        assert_eq!(dielectric_ior("glass"), None);
    }
}
