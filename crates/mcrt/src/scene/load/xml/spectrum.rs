//! Spectra written in a scene, as Mitsuba's RGB variants turn them into RGB.
//!
//! `wavelength:value` pairs are interpolated linearly (zero outside the given range) and
//! integrated against the CIE 1931 colour matching functions with Mitsuba's rule: 1,000
//! points evenly spread over 360..=830 nm, each weighing (830 − 360) / 1000 nm. A
//! reflectance (any property not of an emitter) is weighted by the D65 illuminant (scaled to
//! about 1 in the visible), so that a flat spectrum of 1 is white; an emitter's radiance is
//! not. Both are scaled by 1 / ∫ȳ. XYZ then becomes linear sRGB. Colours are
//! clamped to [0, 1], except emitters' and the unbounded `eta`, `k`, `int_ior`, `ext_ior`,
//! which are only kept non-negative.

/// CIE 1931 x̄, ȳ, z̄ and D65 (over 99), at each nm from 360 to 830.
const CIE: [[f64; 4]; 471] = include!("cie1931.in");
const CIE_MIN: f64 = 360.0;
const CIE_MAX: f64 = 830.0;
/// 1 / ∫ȳ(λ) dλ as Mitsuba takes it (1 / 106.7502).
const CIE_Y_NORMALIZATION: f64 = 0.009_367_658_735_689_113;

/// The tables at `w` nm (in range), interpolated linearly.
fn cie(w: f64) -> [f64; 4] {
    let x = (w - CIE_MIN).clamp(0.0, CIE_MAX - CIE_MIN);
    let i = (x.floor() as usize).min(CIE.len() - 2);
    let t = x - i as f64;
    let (a, b) = (CIE[i], CIE[i + 1]);
    [0, 1, 2, 3].map(|k| a[k] * (1.0 - t) + b[k] * t)
}

/// Linear sRGB of XYZ.
fn xyz_to_srgb([x, y, z]: [f64; 3]) -> [f64; 3] {
    [3.240479 * x - 1.537150 * y - 0.498535 * z, -0.969256 * x + 1.875991 * y + 0.041556 * z, 0.055648 * x - 0.204043 * y + 1.057311 * z]
}

/// The RGB of the spectrum given by `pairs` (wavelengths increasing): of an emitter's
/// radiance when `emitter`, else of a reflectance-like property, `bounded` to [0, 1].
pub fn pairs_to_rgb(pairs: &[(f64, f64)], emitter: bool, bounded: bool) -> [f64; 3] {
    const STEPS: usize = 1000;
    let mut xyz = [0.0; 3];
    let (first, last) = (pairs[0].0, pairs[pairs.len() - 1].0);
    for i in 0..STEPS {
        let w = CIE_MIN + (i as f64 / (STEPS - 1) as f64) * (CIE_MAX - CIE_MIN);
        if w < first || w > last {
            continue;
        }
        let k = pairs.partition_point(|p| p.0 <= w).clamp(1, pairs.len() - 1) - 1;
        let ((w0, v0), (w1, v1)) = (pairs[k], pairs[(k + 1).min(pairs.len() - 1)]);
        let v = if w1 > w0 { v0 + (v1 - v0) * (w - w0) / (w1 - w0) } else { v0 };
        let c = cie(w);
        let weight = if emitter { v } else { v * c[3] } * CIE_Y_NORMALIZATION;
        (0..3).for_each(|j| xyz[j] += c[j] * weight);
    }
    let rgb = xyz_to_srgb(xyz.map(|x| x * (CIE_MAX - CIE_MIN) / STEPS as f64));
    if bounded {
        rgb.map(|c| c.clamp(0.0, 1.0))
    } else {
        rgb.map(|c| c.max(0.0))
    }
}

/// A channel of an sRGB-encoded colour, decoded to linear.
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mitsuba 3.9.1 (`scalar_rgb`) loading the same spectra in a scene and printing the
    /// resulting colours (`mi.traverse`); its arithmetic is in f32, hence the 2e-5 bound.
    #[test]
    fn spectra_become_the_colours_mitsuba_gives_them() {
        type Case<'a> = (&'a [(f64, f64)], bool, [f64; 3]);
        let cases: [Case; 4] = [
            (&[(450.0, 0.2), (550.0, 0.8), (650.0, 0.3)], false, [0.417042, 0.726045, 0.113149]),
            (&[(360.0, 1.0), (830.0, 1.0)], false, [0.998985, 0.998874, 0.998802]),
            (&[(400.0, 0.5), (500.0, 0.5), (600.0, 0.5), (700.0, 0.5)], false, [0.497671, 0.499878, 0.497455]),
            (&[(450.0, 2.0), (550.0, 8.0), (650.0, 3.0)], true, [5.06507, 6.96452, 0.871863]),
        ];
        for (pairs, emitter, want) in cases {
            let got = pairs_to_rgb(pairs, emitter, !emitter);
            for c in 0..3 {
                assert!((got[c] - want[c]).abs() <= 2e-5 * want[c].max(1.0), "{pairs:?}: {got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn srgb_decoding_is_the_standard_curve() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-12);
        assert!((srgb_to_linear(0.5) - 0.214041).abs() < 1e-6);
    }
}
