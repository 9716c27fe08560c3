//! Error metrics of an image `I` against a reference `R`, over the RGB values of a rectangle
//! of pixels (the whole image unless cropped).
//!
//! With `K` = 3 × (number of pixels) values and the sums running over all of them:
//! - `MSE    = (1/K) Σ (I − R)²`, `RMSE = √MSE`
//! - `relMSE = (1/K) Σ (I − R)² / (R² + ε)` with `ε` = [`RELMSE_EPS`] = 0.01
//! - `MAE    = (1/K) Σ |I − R|`
//! - `SMAPE  = (1/K) Σ |I − R| / (|I| + |R|)`, a term being 0 where `I` = `R` = 0, so each
//!   term lies in [0, 1]
//! - `mean`, `ref_mean`: each channel's average over the pixels.
//!
//! Everything is accumulated in `f64`.

/// The constant added to `R²` in the denominator of relMSE, so that black reference pixels do
/// not divide by zero and nearly black ones do not dominate the average.
pub const RELMSE_EPS: f64 = 1e-2;

/// A rectangle of pixels: columns `x .. x + w`, rows `y .. y + h` (row 0 is the top one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Crop {
    pub x: u32,
    pub y: u32,
    pub w: u32,
    pub h: u32,
}

impl Crop {
    /// The whole `width × height` image.
    pub fn full(width: u32, height: u32) -> Self {
        Crop { x: 0, y: 0, w: width, h: height }
    }

    /// Parses `x,y,w,h` (four whole numbers, `w` and `h` at least 1). The error is the reason
    /// only; the caller adds the flag's name.
    pub fn parse(text: &str) -> Result<Self, String> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 4 {
            return Err(format!("expected x,y,w,h (four whole numbers), got `{text}`"));
        }
        let mut v = [0u32; 4];
        for (k, (p, name)) in parts.iter().zip(["x", "y", "w", "h"]).enumerate() {
            v[k] = p.parse().map_err(|_| format!("{name}: expected a whole number, got `{p}`"))?;
        }
        let c = Crop { x: v[0], y: v[1], w: v[2], h: v[3] };
        if c.w == 0 || c.h == 0 {
            return Err(format!("w and h must be at least 1, got {}x{}", c.w, c.h));
        }
        Ok(c)
    }

    /// Checks that the rectangle lies inside a `width × height` image.
    pub fn check(&self, width: u32, height: u32) -> Result<(), String> {
        let right = self.x as u64 + self.w as u64;
        let bottom = self.y as u64 + self.h as u64;
        if right > width as u64 {
            return Err(format!("x + w = {right} exceeds the image width {width}"));
        }
        if bottom > height as u64 {
            return Err(format!("y + h = {bottom} exceeds the image height {height}"));
        }
        Ok(())
    }

    /// Number of pixels in the rectangle.
    pub fn pixels(&self) -> usize {
        self.w as usize * self.h as usize
    }

    /// Indices (into a row-major image `width` pixels wide) of the pixels in the rectangle,
    /// row by row.
    pub fn indices(&self, width: u32) -> impl Iterator<Item = usize> + '_ {
        let w = width as usize;
        (self.y as usize..(self.y + self.h) as usize)
            .flat_map(move |y| (self.x as usize..(self.x + self.w) as usize).map(move |x| y * w + x))
    }
}

/// The metrics of one comparison; see the module documentation for the formulas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    pub mse: f64,
    pub rmse: f64,
    pub relmse: f64,
    pub mae: f64,
    pub smape: f64,
    /// Per-channel mean of the image over the compared pixels.
    pub mean: [f64; 3],
    /// Per-channel mean of the reference over the compared pixels.
    pub ref_mean: [f64; 3],
    /// Number of pixels compared.
    pub pixels: u64,
}

/// One SMAPE term, `|i − r| / (|i| + |r|)`, defined as 0 when both are 0.
pub fn smape_term(i: f64, r: f64) -> f64 {
    let den = i.abs() + r.abs();
    if den == 0.0 {
        0.0
    } else {
        (i - r).abs() / den
    }
}

/// One relMSE term, `(i − r)² / (r² + ε)`.
pub fn relmse_term(i: f64, r: f64) -> f64 {
    (i - r) * (i - r) / (r * r + RELMSE_EPS)
}

/// Compares `image` with `reference` (both interleaved RGB, `width` pixels wide, the same
/// size) over the pixels of `crop`, which must lie inside the image.
pub fn compare(image: &[f32], reference: &[f32], width: u32, crop: Crop) -> Metrics {
    assert_eq!(image.len(), reference.len(), "images of different sizes");
    let (mut se, mut rel, mut ae, mut sm) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut mean, mut ref_mean) = ([0.0f64; 3], [0.0f64; 3]);
    for p in crop.indices(width) {
        for c in 0..3 {
            let (i, r) = (image[3 * p + c] as f64, reference[3 * p + c] as f64);
            let d = i - r;
            se += d * d;
            rel += relmse_term(i, r);
            ae += d.abs();
            sm += smape_term(i, r);
            mean[c] += i;
            ref_mean[c] += r;
        }
    }
    let n = crop.pixels() as f64;
    let k = 3.0 * n;
    let mse = se / k;
    Metrics {
        mse,
        rmse: mse.sqrt(),
        relmse: rel / k,
        mae: ae / k,
        smape: sm / k,
        mean: mean.map(|v| v / n),
        ref_mean: ref_mean.map(|v| v / n),
        pixels: crop.pixels() as u64,
    }
}

/// The first non-finite value of an interleaved RGB image, as (x, y, channel name, value).
pub fn first_non_finite(rgb: &[f32], width: u32) -> Option<(u32, u32, &'static str, f32)> {
    let k = rgb.iter().position(|v| !v.is_finite())?;
    let p = (k / 3) as u32;
    Some((p % width, p / width, ["R", "G", "B"][k % 3], rgb[k]))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The 2x2 test pair, pixel index = 2·y + x:
    ///
    /// | pixel (x,y) | image I        | reference R     | I − R          |
    /// |-------------|----------------|-----------------|----------------|
    /// | p0 (0,0)    | (1, 1, 1)      | (1, 1, 1)       | (0, 0, 0)      |
    /// | p1 (1,0)    | (0.1, 0, 0)    | (0, 0, 0)       | (0.1, 0, 0)    |
    /// | p2 (0,1)    | (1, 3, 2)      | (2, 2, 2)       | (−1, 1, 0)     |
    /// | p3 (1,1)    | (1, 0, 0.5)    | (0.5, 0.5, 0.5) | (0.5, −0.5, 0) |
    pub(crate) fn pair() -> (Vec<f32>, Vec<f32>) {
        let image = vec![1.0, 1.0, 1.0, 0.1, 0.0, 0.0, 1.0, 3.0, 2.0, 1.0, 0.0, 0.5];
        let reference = vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 0.5, 0.5, 0.5];
        (image, reference)
    }

    /// Relative agreement to 1e-6 (the inputs are f32, 0.1 is not exact in binary).
    fn close(got: f64, want: f64) -> bool {
        (got - want).abs() <= 1e-6 * want.abs().max(1e-6)
    }

    fn whole() -> Metrics {
        let (i, r) = pair();
        compare(&i, &r, 2, Crop::full(2, 2))
    }

    #[test]
    fn mse_and_rmse_by_hand() {
        // squared errors: p1 0.01; p2 1, 1; p3 0.25, 0.25 (the other seven are 0)
        // sum 2.51 over K = 12 values: MSE = 2.51 / 12 = 0.2091666…, RMSE = √MSE = 0.4573474…
        let m = whole();
        assert!(close(m.mse, 2.51 / 12.0), "{}", m.mse);
        assert!(close(m.rmse, 0.457_347_424_9), "{}", m.rmse);
        assert_eq!(m.pixels, 4);
    }

    #[test]
    fn relmse_by_hand() {
        // (I − R)² / (R² + 0.01):
        //   p1 R: 0.01 / (0 + 0.01) = 1
        //   p2 R, G: 1 / (4 + 0.01) = 0.2493766… each
        //   p3 R, G: 0.25 / (0.25 + 0.01) = 0.9615385… each
        // sum = 1 + 2/4.01 + 2·0.25/0.26 = 3.4218300…; /12 = 0.2851525…
        let m = whole();
        let want = (1.0 + 2.0 / 4.01 + 2.0 * 0.25 / 0.26) / 12.0;
        assert!(close(want, 0.285_152_5), "hand value {want}");
        assert!(close(m.relmse, want), "{}", m.relmse);
    }

    #[test]
    fn mae_by_hand() {
        // |I − R|: p1 0.1; p2 1, 1; p3 0.5, 0.5; sum 3.1, /12 = 0.2583333…
        let m = whole();
        assert!(close(m.mae, 3.1 / 12.0), "{}", m.mae);
    }

    #[test]
    fn smape_by_hand() {
        // |I − R| / (|I| + |R|):
        //   p0: 0/2 three times = 0
        //   p1 R: 0.1 / 0.1 = 1; G and B: I = R = 0, defined as 0
        //   p2 R: 1/3; G: 1/5; B: 0/4 = 0
        //   p3 R: 0.5/1.5 = 1/3; G: 0.5/0.5 = 1; B: 0/1 = 0
        // sum = 1 + 1/3 + 1/5 + 1/3 + 1 = 43/15 = 2.8666…; /12 = 43/180 = 0.2388888…
        let m = whole();
        assert!(close(m.smape, 43.0 / 180.0), "{}", m.smape);
        assert_eq!(smape_term(0.0, 0.0), 0.0);
        assert_eq!(smape_term(-1.0, 1.0), 1.0);
    }

    #[test]
    fn channel_means_by_hand() {
        // image R: (1 + 0.1 + 1 + 1)/4 = 0.775; G: (1 + 0 + 3 + 0)/4 = 1; B: (1 + 0 + 2 + 0.5)/4 = 0.875
        // reference, every channel: (1 + 0 + 2 + 0.5)/4 = 0.875
        let m = whole();
        for (got, want) in m.mean.iter().zip([0.775, 1.0, 0.875]) {
            assert!(close(*got, want), "{:?}", m.mean);
        }
        for got in m.ref_mean {
            assert!(close(got, 0.875), "{:?}", m.ref_mean);
        }
    }

    #[test]
    fn crop_selects_the_right_pixels() {
        // crop x=1, y=0, w=1, h=2: pixels p1 (1,0) and p3 (1,1), K = 6 values
        //   MSE = (0.01 + 0.25 + 0.25)/6 = 0.085
        //   MAE = (0.1 + 0.5 + 0.5)/6 = 0.1833…
        //   mean R = (0.1 + 1)/2 = 0.55, ref_mean R = (0 + 0.5)/2 = 0.25
        let (i, r) = pair();
        let crop = Crop::parse("1,0,1,2").unwrap();
        assert_eq!(crop.indices(2).collect::<Vec<_>>(), [1, 3]);
        let m = compare(&i, &r, 2, crop);
        assert!(close(m.mse, 0.085), "{}", m.mse);
        assert!(close(m.mae, 1.1 / 6.0), "{}", m.mae);
        assert!(close(m.mean[0], 0.55) && close(m.ref_mean[0], 0.25), "{:?} {:?}", m.mean, m.ref_mean);
        assert_eq!(m.pixels, 2);
    }

    #[test]
    fn identical_images_give_zero_everywhere() {
        let (i, _) = pair();
        let m = compare(&i, &i, 2, Crop::full(2, 2));
        assert_eq!((m.mse, m.rmse, m.relmse, m.mae, m.smape), (0.0, 0.0, 0.0, 0.0, 0.0));
        assert_eq!(m.mean, m.ref_mean);
    }

    #[test]
    fn crop_parsing_and_bounds() {
        assert_eq!(Crop::parse(" 3, 4,5 ,6").unwrap(), Crop { x: 3, y: 4, w: 5, h: 6 });
        assert!(Crop::parse("1,2,3").unwrap_err().contains("x,y,w,h"));
        assert!(Crop::parse("1,2,3,-4").unwrap_err().contains("h: expected a whole number"));
        assert!(Crop::parse("1,2,0,4").unwrap_err().contains("at least 1"));
        let c = Crop::parse("10,0,7,4").unwrap();
        assert!(c.check(17, 4).is_ok());
        assert!(c.check(16, 4).unwrap_err().contains("x + w = 17 exceeds the image width 16"));
        assert!(c.check(17, 3).unwrap_err().contains("y + h = 4 exceeds the image height 3"));
        // no overflow near u32::MAX
        let c = Crop { x: u32::MAX, y: 0, w: 2, h: 1 };
        assert!(c.check(8, 8).is_err());
    }

    #[test]
    fn first_non_finite_locates_the_value() {
        let mut rgb = vec![0.0f32; 12];
        assert_eq!(first_non_finite(&rgb, 2), None);
        rgb[10] = f32::NAN; // pixel 3 = (1,1), channel G
        let (x, y, c, v) = first_non_finite(&rgb, 2).unwrap();
        assert_eq!((x, y, c), (1, 1, "G"));
        assert!(v.is_nan());
    }
}
