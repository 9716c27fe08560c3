//! Pooling independent renders of one scene into the image the film would have produced for
//! the union of their samples.
//!
//! A render's EXR file holds, per pixel and channel, the mean `m = S/n`, the variance of the
//! mean `v = s²/n` with the sample variance `s² = (Q − n·m²)/(n − 1)` (0 when `n < 2`), and
//! the count `n`, where `S = Σ L` and `Q = Σ L²` are the film's sums. This module keeps, per
//! pixel and channel, `n`, `m` and the sum of squared deviations from the mean
//! `D = Q − n·m² = (n − 1)·s² = (n − 1)·n·v`, which recovers `S = n·m` and `Q = D + n·m²`.
//!
//! Two sets of samples A and B pool exactly as
//! `n = n_A + n_B`, `m = m_A + (m_B − m_A)·n_B/n`, `D = D_A + D_B + (m_B − m_A)²·n_A·n_B/n`,
//! which is the same as adding the sums `S` and `Q` and re-deriving, without the cancellation
//! of `Q − n·m²` when the noise is small next to the mean. The result is written back as
//! `m`, `v = D/((n − 1)·n)` (0 when `n < 2`) and `n`.

use super::io::read_exr_channels;
use super::layers::{ExrLayer, ExtraChannels, RenderLayers};
use crate::error::Error;
use crate::film::to_f32;
use std::path::Path;

/// The largest count `f32` holds exactly (2²⁴); every whole number up to it is exact.
pub const MAX_EXACT_COUNT: f64 = 16_777_216.0;

/// Per-pixel moments of a set of samples: count, mean and sum of squared deviations.
#[derive(Clone, Debug, PartialEq)]
pub struct Moments {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel.
    pub count: Vec<f64>,
    /// Interleaved RGB means.
    pub mean: Vec<f64>,
    /// Interleaved RGB sums of squared deviations from the mean, `D = Σ (L − m)²`.
    pub dev2: Vec<f64>,
    /// The extra layers read (AOVs, say) that the inputs all have, as pixel means over the
    /// same samples as the colour; each pools as a mean weighted by the counts.
    pub layers: Vec<PooledLayer>,
}

/// One extra layer of a render: its name and its pixel means, interleaved by component in
/// the order of its [`ExrLayer`] channels.
#[derive(Clone, Debug, PartialEq)]
pub struct PooledLayer {
    pub name: &'static str,
    pub values: Vec<f64>,
}

impl Moments {
    /// No samples anywhere.
    pub fn empty(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Moments { width, height, count: vec![0.0; n], mean: vec![0.0; 3 * n], dev2: vec![0.0; 3 * n], layers: Vec::new() }
    }

    /// From the layers a render writes: interleaved mean and variance of the mean, and one
    /// count per pixel. Checks every value; the error names the layer (`R`, `variance.G`,
    /// `count`…), the pixel and the reason.
    pub fn from_layers(width: u32, height: u32, mean: &[f32], var: &[f32], count: &[f32]) -> Result<Self, String> {
        let pixels = width as usize * height as usize;
        assert!(mean.len() == 3 * pixels && var.len() == 3 * pixels && count.len() == pixels, "layer sizes");
        let mut m = Moments::empty(width, height);
        let at = |p: usize| format!("pixel ({},{})", p % width as usize, p / width as usize);
        for p in 0..pixels {
            let n = count[p] as f64;
            if !(n.is_finite() && n >= 0.0 && n.fract() == 0.0) {
                return Err(format!("channel `count`: {}: {} is not a whole number of samples", at(p), count[p]));
            }
            m.count[p] = n;
            for (c, name) in ["R", "G", "B"].iter().enumerate() {
                let (mu, v) = (mean[3 * p + c], var[3 * p + c]);
                if !mu.is_finite() {
                    return Err(format!("channel `{name}`: {}: {mu} is not a finite number", at(p)));
                }
                if !(v.is_finite() && v >= 0.0) {
                    return Err(format!("channel `variance.{name}`: {}: {v} is not a finite number ≥ 0", at(p)));
                }
                // a pixel without samples has no mean; the film reports 0 for it
                m.mean[3 * p + c] = if n > 0.0 { mu as f64 } else { 0.0 };
                m.dev2[3 * p + c] = if n >= 2.0 { (n - 1.0) * n * v as f64 } else { 0.0 };
            }
        }
        Ok(m)
    }

    /// Adds the samples described by `o` (same size).
    pub fn add(&mut self, o: &Moments) {
        assert_eq!((self.width, self.height), (o.width, o.height), "sizes");
        // AOVs first, while the counts are still those of `self`; a layer `o` lacks is dropped
        self.layers.retain(|a| o.layers.iter().any(|b| b.name == a.name));
        for a in &mut self.layers {
            let b = o.layers.iter().find(|b| b.name == a.name).expect("retained");
            let k = a.values.len() / self.count.len();
            for p in 0..self.count.len() {
                let (na, nb) = (self.count[p], o.count[p]);
                if nb == 0.0 {
                    continue;
                }
                for c in k * p..k * p + k {
                    a.values[c] += (b.values[c] - a.values[c]) * nb / (na + nb);
                }
            }
        }
        for p in 0..self.count.len() {
            let (na, nb) = (self.count[p], o.count[p]);
            let n = na + nb;
            if nb == 0.0 {
                continue;
            }
            for c in 3 * p..3 * p + 3 {
                let delta = o.mean[c] - self.mean[c];
                self.mean[c] += delta * nb / n;
                self.dev2[c] += o.dev2[c] + delta * delta * na * nb / n;
            }
            self.count[p] = n;
        }
    }

    /// Interleaved RGB means as `f32`.
    pub fn mean_rgb(&self) -> Vec<f32> {
        self.mean.iter().map(|&v| to_f32(v)).collect()
    }

    /// Interleaved RGB variance of the mean, `D/((n − 1)·n)`, as `f32` (0 below two samples;
    /// saturated at `f32::MAX`, like the film's).
    pub fn variance_rgb(&self) -> Vec<f32> {
        (0..self.mean.len())
            .map(|c| {
                let n = self.count[c / 3];
                if n < 2.0 {
                    0.0
                } else {
                    to_f32(self.dev2[c] / ((n - 1.0) * n))
                }
            })
            .collect()
    }

    /// Counts as `f32`.
    pub fn count_f32(&self) -> Vec<f32> {
        self.count.iter().map(|&n| n as f32).collect()
    }

    /// The largest count of any pixel.
    pub fn max_count(&self) -> f64 {
        self.count.iter().copied().fold(0.0, f64::max)
    }
}

/// Reads a render's EXR file (`R, G, B`, `variance.R/G/B`, `count`, and those of `layers`
/// it has) into moments.
pub fn read_render(path: &Path, layers: &[ExrLayer]) -> Result<Moments, Error> {
    let io = |reason: String| Error::Io { path: path.display().to_string(), reason };
    let need = "; merge needs the R, G, B, variance.R/G/B and count channels that `mcrt render` writes to EXR";
    let is_exr = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if !is_exr {
        return Err(io(format!("not an .exr file{need}")));
    }
    let ch = read_exr_channels(path)?;
    let with_hint = |e: Error| match e {
        Error::Io { path, reason } => Error::Io { path, reason: format!("{reason}{need}") },
        other => other,
    };
    let mean = ch.interleaved_rgb(path, "").map_err(with_hint)?;
    let var = ch.interleaved_rgb(path, "variance.").map_err(with_hint)?;
    let count = ch.require(path, "count").map_err(with_hint)?;
    let mut m = Moments::from_layers(ch.width, ch.height, &mean, &var, count).map_err(io)?;
    for &(name, channels) in layers {
        let found: Vec<&[f32]> = channels.iter().filter_map(|c| ch.get(c)).collect();
        if found.is_empty() {
            continue;
        }
        if found.len() < channels.len() {
            return Err(io(format!("layer `{name}`: has only some of the channels {}", channels.join(", "))));
        }
        let pixels = m.count.len();
        let mut values = Vec::with_capacity(pixels * channels.len());
        for p in 0..pixels {
            for (c, chan) in found.iter().enumerate() {
                let v = chan[p];
                if !v.is_finite() {
                    return Err(io(format!(
                        "channel `{}`: pixel ({},{}): {v} is not a finite number",
                        channels[c],
                        p % ch.width as usize,
                        p / ch.width as usize
                    )));
                }
                values.push(v as f64);
            }
        }
        m.layers.push(PooledLayer { name, values });
    }
    Ok(m)
}

/// Pools renders read from `paths` (at least one). Errors name the file: unreadable, missing
/// layers, bad values, or a size different from the first file's.
/// Extra layers of `layers` that some inputs have and others lack are left out, and their
/// names returned.
pub fn merge_files(paths: &[&Path], layers: &[ExrLayer]) -> Result<(Moments, Vec<&'static str>), Error> {
    let first = paths.first().expect("at least one input");
    let mut pooled = read_render(first, layers)?;
    let mut seen: Vec<&'static str> = pooled.layers.iter().map(|a| a.name).collect();
    for p in &paths[1..] {
        let m = read_render(p, layers)?;
        seen.extend(m.layers.iter().map(|a| a.name).filter(|n| !seen.contains(n)).collect::<Vec<_>>());
        if (m.width, m.height) != (pooled.width, pooled.height) {
            return Err(Error::Io {
                path: p.display().to_string(),
                reason: format!("size: {}x{}, but {} is {}x{}", m.width, m.height, first.display(), pooled.width, pooled.height),
            });
        }
        pooled.add(&m);
    }
    let max = pooled.max_count();
    if max > MAX_EXACT_COUNT {
        return Err(Error::Invalid(format!(
            "merge: count: the pooled count reaches {max} samples per pixel, more than f32 holds exactly ({MAX_EXACT_COUNT})"
        )));
    }
    let dropped = seen.into_iter().filter(|n| !pooled.layers.iter().any(|a| a.name == *n)).collect();
    Ok((pooled, dropped))
}

/// Writes pooled moments as a render's EXR layers (`R, G, B`, `variance.*`, `count`) with
/// `extra` beside them (the pooled layers as their maker writes them).
pub fn write_render(path: &Path, m: &Moments, extra: &ExtraChannels) -> Result<(), Error> {
    let r = RenderLayers { width: m.width, height: m.height, rgb: m.mean_rgb(), variance: m.variance_rgb(), count: m.count_f32() };
    let mut img = r.layers(0.0);
    extra.add_to(&mut img);
    super::io::write_image(path, &img)
}

#[cfg(test)]
mod tests {
    use super::super::layers::ImageLayers;
    use super::*;
    use crate::film::PixelSums;
    use crate::math::Rgb;

    /// A one-pixel film of the given samples (the same value in all three channels).
    fn film_of(samples: &[f32]) -> PixelSums {
        let mut p = PixelSums::default();
        for &s in samples {
            p.add(Rgb::splat(s));
        }
        p
    }

    /// The moments the EXR of a one-pixel film would carry.
    fn moments_of(p: &PixelSums) -> Moments {
        let mean = p.mean().map(|v| v as f32);
        let var = p.variance_of_mean().map(|v| v as f32);
        Moments::from_layers(1, 1, &mean, &var, &[p.count as f32]).unwrap()
    }

    #[test]
    fn pooling_by_hand() {
        // A = {1, 3}: n 2, mean 2, s² = ((1−2)² + (3−2)²)/1 = 2, variance of the mean 2/2 = 1
        // B = {6}:    n 1, mean 6, variance of the mean 0 (one sample)
        // A ∪ B = {1, 3, 6}: n 3, mean 10/3, s² = ((7/3)² + (1/3)² + (8/3)²)/2 = (49+1+64)/18
        //   = 114/18 = 19/3; variance of the mean (19/3)/3 = 19/9 = 2.111…
        let a = Moments::from_layers(1, 1, &[2.0; 3], &[1.0; 3], &[2.0]).unwrap();
        let b = Moments::from_layers(1, 1, &[6.0; 3], &[0.0; 3], &[1.0]).unwrap();
        let mut m = a.clone();
        m.add(&b);
        assert_eq!(m.count, [3.0]);
        for c in 0..3 {
            assert!((m.mean[c] - 10.0 / 3.0).abs() < 1e-12);
            assert!((m.variance_rgb()[c] as f64 - 19.0 / 9.0).abs() < 1e-6);
        }
        // the order of the inputs does not matter
        let mut r = b.clone();
        r.add(&a);
        assert!((r.mean[0] - m.mean[0]).abs() < 1e-12 && (r.dev2[0] - m.dev2[0]).abs() < 1e-12);
    }

    #[test]
    fn pooling_equals_the_film_of_the_union() {
        let xs = [0.5f32, 2.0, 0.25, 7.0, 1.0];
        let ys = [3.0f32, 0.0, 0.125];
        let (fa, fb) = (film_of(&xs), film_of(&ys));
        let mut union = fa;
        union.merge(&fb);
        let mut m = moments_of(&fa);
        m.add(&moments_of(&fb));
        assert_eq!(m.count[0], 8.0);
        let (want_mean, want_var) = (union.mean()[0], union.variance_of_mean()[0]);
        assert!((m.mean[0] - want_mean).abs() <= 1e-6 * want_mean, "{} vs {want_mean}", m.mean[0]);
        let got_var = m.variance_rgb()[0] as f64;
        assert!((got_var - want_var).abs() <= 1e-6 * want_var, "{got_var} vs {want_var}");
    }

    #[test]
    fn empty_pixels_and_single_samples() {
        // count 0 contributes nothing whatever its mean says; count 1 carries no variance
        let zero = Moments::from_layers(1, 1, &[9.0; 3], &[5.0; 3], &[0.0]).unwrap();
        let one = Moments::from_layers(1, 1, &[4.0; 3], &[5.0; 3], &[1.0]).unwrap();
        assert_eq!((zero.mean[0], zero.dev2[0], one.dev2[0]), (0.0, 0.0, 0.0));
        let mut m = zero.clone();
        m.add(&one);
        assert_eq!((m.count[0], m.mean[0], m.variance_rgb()[0]), (1.0, 4.0, 0.0));
        // {4} ∪ {4}: two equal samples, variance 0
        m.add(&one);
        assert_eq!((m.count[0], m.mean[0], m.variance_rgb()[0]), (2.0, 4.0, 0.0));
        // {4, 4} ∪ {0}: mean 8/3, s² = (2·(4/3)² + (8/3)²)/2 = (32/9 + 64/9)/2 = 16/3, /3 = 16/9
        m.add(&Moments::from_layers(1, 1, &[0.0; 3], &[0.0; 3], &[1.0]).unwrap());
        assert!((m.mean[0] - 8.0 / 3.0).abs() < 1e-12);
        assert!((m.variance_rgb()[0] as f64 - 16.0 / 9.0).abs() < 1e-6);
    }

    #[test]
    fn bad_values_are_named() {
        let e = Moments::from_layers(2, 1, &[0.0; 6], &[0.0; 6], &[1.0, 2.5]).unwrap_err();
        assert!(e.contains("channel `count`: pixel (1,0): 2.5 is not a whole number"), "{e}");
        let e = Moments::from_layers(1, 1, &[0.0; 3], &[0.0, -1.0, 0.0], &[1.0]).unwrap_err();
        assert!(e.contains("channel `variance.G`: pixel (0,0)"), "{e}");
        let e = Moments::from_layers(1, 1, &[0.0, 0.0, f32::INFINITY], &[0.0; 3], &[1.0]).unwrap_err();
        assert!(e.contains("channel `B`: pixel (0,0)"), "{e}");
    }

    const LAYERS: &[ExrLayer] = &[("albedo", &["albedo.R", "albedo.G", "albedo.B"]), ("depth", &["depth.Z"])];

    #[test]
    fn extra_layers_must_be_whole_and_finite() {
        let dir = tempfile::tempdir().unwrap();
        let write = |name: &str, mono: Vec<(&str, &[f32])>| {
            let p = dir.path().join(name);
            let img = ImageLayers { mono, ..ImageLayers::render(1, 1, &[0.5; 3], Some(&[0.0; 3]), Some(&[4.0])) };
            super::super::io::write_image(&p, &img).unwrap();
            p
        };
        let part = write("part.exr", vec![("count", &[4.0]), ("albedo.R", &[0.5]), ("albedo.G", &[0.5])]);
        let e = read_render(&part, LAYERS).unwrap_err().to_string();
        assert!(e.contains("part.exr") && e.contains("layer `albedo`: has only some of the channels"), "{e}");
        let nan = write("nan.exr", vec![("count", &[4.0]), ("depth.Z", &[f32::NAN])]);
        let e = read_render(&nan, LAYERS).unwrap_err().to_string();
        assert!(e.contains("channel `depth.Z`: pixel (0,0): NaN is not a finite number"), "{e}");
        let ok = write("ok.exr", vec![("count", &[4.0]), ("depth.Z", &[2.0])]);
        let m = read_render(&ok, LAYERS).unwrap();
        assert_eq!(m.layers, vec![PooledLayer { name: "depth", values: vec![2.0] }]);
    }
}
