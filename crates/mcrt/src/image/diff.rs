//! False-colour error maps of an image `I` against a reference `R`, one scalar per pixel:
//! - signed: `e = (1/3) Σ_c (I_c − R_c)`, drawn blue (negative) – white (zero) – red (positive);
//! - absolute: `a = (1/3) Σ_c |I_c − R_c|`, drawn with a dark-purple-to-yellow ramp.
//!
//! Both are divided by a robust maximum, [`robust_max`] (the 99th percentile of the
//! magnitudes), so that a few fireflies do not wash out the rest of the map; values beyond it
//! saturate. The maps are display colours, written to PNG as they are (no exposure, no
//! transfer function).

use super::metrics::Crop;

/// The percentile of `|value|` that a map is scaled by.
pub const ROBUST_PERCENTILE: f64 = 0.99;

/// An 8-bit RGB picture and the error value that its end colours stand for.
#[derive(Clone, Debug, PartialEq)]
pub struct FalseColour {
    pub width: u32,
    pub height: u32,
    pub rgb8: Vec<u8>,
    /// The error drawn with the end colour(s): full red / blue for the signed map (±scale),
    /// yellow for the absolute map.
    pub scale: f64,
}

/// The `p`-th quantile of `|v|` by the nearest-rank rule: sort the magnitudes ascending and
/// take the one at rank `⌈p·n⌉` (1-based). Used with `p` = 0.99; if that is 0 (errors only
/// in under 1 % of the pixels) the largest magnitude is used, and if every value is 0 the
/// scale is 1, so the map is uniformly the zero colour.
pub fn robust_max(values: &[f64], p: f64) -> f64 {
    let mut mags: Vec<f64> = values.iter().map(|v| v.abs()).collect();
    if mags.is_empty() {
        return 1.0;
    }
    mags.sort_by(f64::total_cmp);
    let rank = ((p * mags.len() as f64).ceil() as usize).clamp(1, mags.len());
    let q = mags[rank - 1];
    let max = mags[mags.len() - 1];
    if q > 0.0 {
        q
    } else if max > 0.0 {
        max
    } else {
        1.0
    }
}

fn to_u8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// Signed colour for `t` in [−1, 1] (clamped): −1 blue (0,0,255), 0 white, +1 red (255,0,0),
/// linear in between.
pub fn signed_colour(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(-1.0, 1.0) };
    if t >= 0.0 {
        [255, to_u8(1.0 - t), to_u8(1.0 - t)]
    } else {
        [to_u8(1.0 + t), to_u8(1.0 + t), 255]
    }
}

/// Control points of the absolute-error ramp, evenly spaced on [0, 1]: dark purple, blue,
/// teal, green, yellow. Lightness rises monotonically along the ramp, so the order of two
/// colours can be read without a legend.
pub const RAMP: [[u8; 3]; 5] = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];

/// The ramp colour for `t` in [0, 1] (clamped), piecewise linear between [`RAMP`]'s points.
pub fn ramp_colour(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let segments = (RAMP.len() - 1) as f64;
    let s = t * segments;
    let k = (s.floor() as usize).min(RAMP.len() - 2);
    let f = s - k as f64;
    let (a, b) = (RAMP[k], RAMP[k + 1]);
    std::array::from_fn(|c| (a[c] as f64 + f * (b[c] as f64 - a[c] as f64) + 0.5) as u8)
}

/// Per-pixel signed error (mean over channels of `I − R`) over `crop`, row by row.
pub fn signed_errors(image: &[f32], reference: &[f32], width: u32, crop: Crop) -> Vec<f64> {
    crop.indices(width).map(|p| (0..3).map(|c| image[3 * p + c] as f64 - reference[3 * p + c] as f64).sum::<f64>() / 3.0).collect()
}

/// Per-pixel absolute error (mean over channels of `|I − R|`) over `crop`, row by row.
pub fn abs_errors(image: &[f32], reference: &[f32], width: u32, crop: Crop) -> Vec<f64> {
    crop.indices(width).map(|p| (0..3).map(|c| (image[3 * p + c] as f64 - reference[3 * p + c] as f64).abs()).sum::<f64>() / 3.0).collect()
}

/// The signed map of the `crop` rectangle, scaled by the robust maximum of `|e|`.
pub fn signed_map(image: &[f32], reference: &[f32], width: u32, crop: Crop) -> FalseColour {
    let e = signed_errors(image, reference, width, crop);
    let scale = robust_max(&e, ROBUST_PERCENTILE);
    let rgb8 = e.iter().flat_map(|v| signed_colour(v / scale)).collect();
    FalseColour { width: crop.w, height: crop.h, rgb8, scale }
}

/// The absolute map of the `crop` rectangle, scaled by the robust maximum of `a`.
pub fn abs_map(image: &[f32], reference: &[f32], width: u32, crop: Crop) -> FalseColour {
    let a = abs_errors(image, reference, width, crop);
    let scale = robust_max(&a, ROBUST_PERCENTILE);
    let rgb8 = a.iter().flat_map(|v| ramp_colour(v / scale)).collect();
    FalseColour { width: crop.w, height: crop.h, rgb8, scale }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::metrics::tests::pair;

    #[test]
    fn nearest_rank_percentile() {
        // 1, 2, …, 100: rank ⌈0.99·100⌉ = 99, value 99
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(robust_max(&v, 0.99), 99.0);
        // 1, …, 200: rank 198; signs do not matter
        let v: Vec<f64> = (1..=200).map(|k| if k % 2 == 0 { k as f64 } else { -(k as f64) }).collect();
        assert_eq!(robust_max(&v, 0.99), 198.0);
        // four values: rank ⌈3.96⌉ = 4, the largest
        assert_eq!(robust_max(&[0.5, -3.0, 1.0, 2.0], 0.99), 3.0);
        // 200 values with one non-zero: the percentile is 0, so the largest is used
        let mut v = vec![0.0; 200];
        v[17] = -0.25;
        assert_eq!(robust_max(&v, 0.99), 0.25);
        // all zero (or none): 1
        assert_eq!(robust_max(&[0.0; 5], 0.99), 1.0);
        assert_eq!(robust_max(&[], 0.99), 1.0);
    }

    #[test]
    fn signed_colours() {
        assert_eq!(signed_colour(0.0), [255, 255, 255]);
        assert_eq!(signed_colour(1.0), [255, 0, 0]);
        assert_eq!(signed_colour(-1.0), [0, 0, 255]);
        // half way: 1 − 0.5 = 0.5 → 0.5·255 + 0.5 = 128
        assert_eq!(signed_colour(0.5), [255, 128, 128]);
        assert_eq!(signed_colour(-0.5), [128, 128, 255]);
        // saturates beyond the scale
        assert_eq!(signed_colour(7.0), [255, 0, 0]);
        assert_eq!(signed_colour(-7.0), [0, 0, 255]);
    }

    #[test]
    fn ramp_colours() {
        assert_eq!(ramp_colour(0.0), RAMP[0]);
        assert_eq!(ramp_colour(0.5), RAMP[2]);
        assert_eq!(ramp_colour(1.0), RAMP[4]);
        assert_eq!(ramp_colour(2.0), RAMP[4]);
        assert_eq!(ramp_colour(-1.0), RAMP[0]);
        // t = 0.125 is half way between points 0 and 1:
        // (68+59)/2 = 63.5 → 64, (1+82)/2 = 41.5 → 42, (84+139)/2 = 111.5 → 112
        assert_eq!(ramp_colour(0.125), [64, 42, 112]);
        // lightness (a plain sum of the channels) rises along the ramp
        let sums: Vec<u32> = (0..=20).map(|k| ramp_colour(k as f64 / 20.0).iter().map(|&v| v as u32).sum()).collect();
        assert!(sums.windows(2).all(|w| w[0] <= w[1]), "{sums:?}");
    }

    #[test]
    fn maps_of_the_test_pair() {
        // signed errors per pixel (mean over channels of I − R), from the table in metrics:
        //   p0 0, p1 0.1/3 = 0.0333…, p2 (−1 + 1 + 0)/3 = 0, p3 (0.5 − 0.5 + 0)/3 = 0
        // absolute errors: p0 0, p1 0.1/3, p2 2/3, p3 1/3
        let (i, r) = pair();
        let full = Crop::full(2, 2);
        let e = signed_errors(&i, &r, 2, full);
        assert!((e[1] - 0.1 / 3.0).abs() < 1e-8 && e[0] == 0.0 && e[2] == 0.0 && e[3] == 0.0, "{e:?}");
        let a = abs_errors(&i, &r, 2, full);
        assert!((a[2] - 2.0 / 3.0).abs() < 1e-8 && (a[3] - 1.0 / 3.0).abs() < 1e-8, "{a:?}");

        // signed: four values, so the scale is the largest |e| = 0.1/3; p1 is full red
        let s = signed_map(&i, &r, 2, full);
        assert!((s.scale - 0.1 / 3.0).abs() < 1e-8);
        assert_eq!((s.width, s.height), (2, 2));
        assert_eq!(s.rgb8, [255, 255, 255, 255, 0, 0, 255, 255, 255, 255, 255, 255]);

        // absolute: scale 2/3; p0 ramp(0), p2 ramp(1), p3 ramp(0.5), p1 ramp(0.05)
        let m = abs_map(&i, &r, 2, full);
        assert!((m.scale - 2.0 / 3.0).abs() < 1e-8);
        assert_eq!(&m.rgb8[0..3], RAMP[0]);
        assert_eq!(&m.rgb8[6..9], RAMP[4]);
        assert_eq!(&m.rgb8[9..12], RAMP[2]);
        assert_eq!(&m.rgb8[3..6], ramp_colour(0.05));

        // a crop makes a map of the crop's size: column x = 1 → p1, p3
        let c = signed_map(&i, &r, 2, Crop { x: 1, y: 0, w: 1, h: 2 });
        assert_eq!((c.width, c.height), (1, 2));
        assert_eq!(c.rgb8, [255, 0, 0, 255, 255, 255]);
    }
}
