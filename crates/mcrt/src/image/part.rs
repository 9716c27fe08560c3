//! Parts of one render: the sample indices `0..spp` of every pixel cut into `P` disjoint
//! ranges, part `K` (from 0) holding `K·spp/P .. (K+1)·spp/P`. Each part is rendered on its
//! own (another process, another machine) and written to an EXR file that carries, besides
//! the image, what it is (the `mcrtPart` text attribute: part, sample range, the total spp
//! and the identity of the render: scene fingerprint, size, seed, sampler, integrator) and
//! the film's `f64` sums exactly (their bits in `u32` channels `film.sum.R.hi`, `.lo`, …).
//!
//! [`merge_parts`] checks that the parts belong to one render and that their ranges neither
//! overlap nor leave a gap, then adds their sums in sample order.
//!
//! # Exactness
//!
//! A single render adds the samples of a pixel one by one in index order,
//! `((L₀ + L₁) + L₂) + …`, in `f64`. The merge adds the parts' sums,
//! `(L₀ + … + L_{a−1}) + (L_a + … )`, in the same order of indices but grouped otherwise.
//! The samples are `f32` values (24-bit significands) added in `f64` (53 bits), so every
//! addition is exact, and the two groupings give the same bits, as long as the sum of a pixel
//! spans at most 53 bits: `spp · max / quantum ≤ 2⁵³`, where `quantum` is the ulp of the
//! smallest non-zero sample. For the colour sums of ordinary renders that holds (a sample
//! range of 2²⁰ between the brightest and the faintest non-zero sample, 512 spp). When it does
//! not, each sum differs from the single render's by a few ulps of `f64` (relative `2⁻⁵⁰`),
//! and the `f32` image value by at most one ulp of `f32`, where the exact mean lies that close
//! to a rounding boundary of `f32`. The squares (48-bit significands) exceed 53 bits sooner,
//! so the variance layer is the one that may differ in its last bit.

use super::io::{read_exr_channels, write_exr_with, ExrExtras, ExrTag};
use super::layers::ImageLayers;
use crate::error::Error;
use crate::film::Film;
use std::ops::Range;
use std::path::Path;

/// The EXR attribute that says what part of which render a file holds.
pub const PART_ATTRIBUTE: &str = "mcrtPart";
/// The sums stored exactly, by channel name prefix.
const SUMS: [&str; 2] = ["film.sum", "film.sum_sq"];
const RGB: [&str; 3] = ["R", "G", "B"];

/// What part of which render an EXR file holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PartInfo {
    /// `K`, from 0.
    pub index: u32,
    /// `P`.
    pub parts: u32,
    /// Samples per pixel of the whole render.
    pub spp: u32,
    /// The sample indices this file holds: those of the part, or fewer when its render was
    /// stopped (`start..` the last whole pass).
    pub samples: Range<u32>,
    /// Everything that decides the samples, as (key, value): parts merge only when these are
    /// all equal.
    pub identity: Vec<(String, String)>,
}

impl PartInfo {
    /// The sample indices of part `index` of `parts` of a render of `spp` samples per pixel.
    pub fn range(index: u32, parts: u32, spp: u32) -> Range<u32> {
        let at = |k: u32| (k as u64 * spp as u64 / parts.max(1) as u64) as u32;
        at(index)..at(index + 1)
    }

    /// `part K/P (samples A..B)`.
    pub fn label(&self) -> String {
        format!("part {}/{} (samples {}..{})", self.index, self.parts, self.samples.start, self.samples.end)
    }

    /// The whole range of the part, as planned.
    pub fn planned(&self) -> Range<u32> {
        Self::range(self.index, self.parts, self.spp)
    }

    /// The attribute's text: one `key=value` a line.
    pub fn to_text(&self) -> String {
        let mut t = format!("part={}/{}\nsamples={}..{}\nspp={}\n", self.index, self.parts, self.samples.start, self.samples.end, self.spp);
        for (k, v) in &self.identity {
            t += &format!("{k}={}\n", v.replace('\n', " "));
        }
        t
    }

    /// Reads [`PartInfo::to_text`]; the error says which line is wrong.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut part = None;
        let mut samples = None;
        let mut spp = None;
        let mut identity = Vec::new();
        for line in text.lines().filter(|l| !l.is_empty()) {
            let (k, v) = line.split_once('=').ok_or_else(|| format!("`{line}`: expected key=value"))?;
            let bad = || format!("`{line}`: not a {k} this mcrt writes");
            match k {
                "part" => {
                    let (a, b) = v.split_once('/').ok_or_else(bad)?;
                    part = Some((a.parse::<u32>().map_err(|_| bad())?, b.parse::<u32>().map_err(|_| bad())?));
                }
                "samples" => {
                    let (a, b) = v.split_once("..").ok_or_else(bad)?;
                    samples = Some(a.parse::<u32>().map_err(|_| bad())?..b.parse::<u32>().map_err(|_| bad())?);
                }
                "spp" => spp = Some(v.parse::<u32>().map_err(|_| bad())?),
                _ => identity.push((k.to_string(), v.to_string())),
            }
        }
        let ((index, parts), samples, spp) = match (part, samples, spp) {
            (Some(p), Some(s), Some(n)) => (p, s, n),
            _ => return Err("needs the lines part=K/P, samples=A..B and spp=N".into()),
        };
        let info = PartInfo { index, parts, spp, samples, identity };
        let planned = info.planned();
        if parts == 0 || index >= parts || info.samples.start != planned.start || !(planned.start..=planned.end).contains(&info.samples.end)
        {
            return Err(format!("{}: not a part of {spp} spp in {parts} parts", info.label()));
        }
        Ok(info)
    }
}

/// Writes a part's EXR file: the image `img` with `tags`, the part's description and the
/// film's sums bit for bit.
pub fn write_part(path: &Path, img: &ImageLayers, tags: &[(&str, ExrTag)], film: &Film, info: &PartInfo) -> Result<(), Error> {
    let mut raw = Vec::new();
    for (s, prefix) in SUMS.iter().enumerate() {
        for (c, chan) in RGB.iter().enumerate() {
            let bits: Vec<u64> = film.pixels.iter().map(|p| if s == 0 { p.sum[c] } else { p.sum_sq[c] }.to_bits()).collect();
            raw.push((format!("{prefix}.{chan}.hi"), bits.iter().map(|b| (b >> 32) as u32).collect()));
            raw.push((format!("{prefix}.{chan}.lo"), bits.iter().map(|b| *b as u32).collect()));
        }
    }
    write_exr_with(path, img, tags, &ExrExtras { raw, note: Some((PART_ATTRIBUTE, info.to_text())) })
}

/// Reads a part's EXR file: its description and its film (`None` for an EXR file that is
/// not a part). Errors name the file and what is wrong.
pub fn read_part(path: &Path) -> Result<Option<(PartInfo, Film)>, Error> {
    let io = |reason: String| Error::Io { path: path.display().to_string(), reason };
    let ch = read_exr_channels(path)?;
    let Some((_, text)) = ch.texts.iter().find(|(n, _)| n == PART_ATTRIBUTE) else { return Ok(None) };
    let info = PartInfo::parse(text).map_err(|e| io(format!("attribute `{PART_ATTRIBUTE}`: {e}")))?;
    let count = ch.require(path, "count")?;
    let mut film = Film::new(ch.width, ch.height);
    let raw = |name: String| -> Result<&[u32], Error> {
        ch.raw
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
            .ok_or_else(|| io(format!("channel `{name}`: missing (a part holds its sums exactly)")))
    };
    for (s, prefix) in SUMS.iter().enumerate() {
        for (c, chan) in RGB.iter().enumerate() {
            let (hi, lo) = (raw(format!("{prefix}.{chan}.hi"))?, raw(format!("{prefix}.{chan}.lo"))?);
            for (p, px) in film.pixels.iter_mut().enumerate() {
                let v = f64::from_bits(((hi[p] as u64) << 32) | lo[p] as u64);
                if !(v.is_finite() && v >= 0.0) {
                    return Err(io(format!(
                        "channel `{prefix}.{chan}`: pixel ({},{}): {v} is not a finite sum ≥ 0",
                        p % ch.width as usize,
                        p / ch.width as usize
                    )));
                }
                if s == 0 {
                    px.sum[c] = v;
                } else {
                    px.sum_sq[c] = v;
                }
            }
        }
    }
    let held = info.samples.len() as f32;
    for (p, px) in film.pixels.iter_mut().enumerate() {
        if count[p] != held {
            return Err(io(format!(
                "channel `count`: pixel ({},{}): {} samples, but the file says it holds {}",
                p % ch.width as usize,
                p / ch.width as usize,
                count[p],
                info.label()
            )));
        }
        px.count = info.samples.len() as u64;
        // parts are rendered with the box filter (weight 1 per sample), whose weight sums
        // follow from the count and the plain sums
        px.weight = px.count as f64;
        px.weight_sq = px.count as f64;
        px.sum_w2 = px.sum;
    }
    Ok(Some((info, film)))
}

/// A part read from its file: the file, its description and its film.
pub type PartFile<'a> = (&'a Path, PartInfo, Film);

/// The parts of a render pooled by [`merge_parts`].
#[derive(Debug)]
pub struct MergedParts {
    pub film: Film,
    /// Samples per pixel of the whole render.
    pub spp: u32,
    /// Samples per pixel in the film (`spp` unless merged with missing parts).
    pub held: u32,
    /// What is missing, in words (empty for a whole render).
    pub missing: Vec<String>,
}

/// Pools parts `(file, description, film)` of one render, in the order of their samples.
/// Refuses parts of different renders (naming the first difference), of different sizes,
/// two files of the same samples, and overlapping ranges; names the missing samples and
/// refuses them too unless `partial`.
pub fn merge_parts(parts: &[PartFile<'_>], partial: bool) -> Result<MergedParts, Error> {
    let (first, f0, film0) = parts.first().expect("at least one part");
    let fail = |msg: String| Err(Error::Invalid(format!("merge: {msg}")));
    for (path, info, film) in &parts[1..] {
        if (film.width, film.height) != (film0.width, film0.height) {
            return fail(format!(
                "{}: size: {}x{}, but {} is {}x{}",
                path.display(),
                film.width,
                film.height,
                first.display(),
                film0.width,
                film0.height
            ));
        }
        if info.spp != f0.spp {
            return fail(format!("{}: a render of {} spp, but {} is of {} spp", path.display(), info.spp, first.display(), f0.spp));
        }
        for (k, v) in &f0.identity {
            let theirs = info.identity.iter().find(|(k2, _)| k2 == k).map(|(_, v)| v.as_str());
            if theirs != Some(v.as_str()) {
                return fail(format!(
                    "{}: {k} differs: `{}` there, `{v}` in {}; parts of different renders do not merge",
                    path.display(),
                    theirs.unwrap_or("(none)"),
                    first.display()
                ));
            }
        }
        if let Some((k, v)) = info.identity.iter().find(|(k, _)| !f0.identity.iter().any(|(k0, _)| k0 == k)) {
            return fail(format!("{}: {k} differs: `{v}` there, none in {}", path.display(), first.display()));
        }
    }
    let mut order: Vec<usize> = (0..parts.len()).collect();
    order.sort_by_key(|&i| (parts[i].1.samples.start, parts[i].1.samples.end));
    for w in order.windows(2) {
        let ((pa, a, _), (pb, b, _)) = (&parts[w[0]], &parts[w[1]]);
        if a.samples == b.samples && a.index == b.index && a.parts == b.parts {
            return fail(format!("{} and {} are the same {}: give each part once", pa.display(), pb.display(), a.label()));
        }
        if b.samples.start < a.samples.end {
            return fail(format!(
                "{} ({}) and {} ({}) overlap: their samples {}..{} would count twice",
                pa.display(),
                a.label(),
                pb.display(),
                b.label(),
                b.samples.start,
                a.samples.end.min(b.samples.end)
            ));
        }
    }
    let missing = missing(parts, &order, f0.spp);
    if !missing.is_empty() && !partial {
        return fail(format!("missing {} (--partial merges what is there, for a preview)", missing.join(", ")));
    }
    let mut film = Film::new(film0.width, film0.height);
    for &i in &order {
        // the first part is added to zeros, which gives its sums as they are
        for (acc, p) in film.pixels.iter_mut().zip(&parts[i].2.pixels) {
            acc.merge(p);
        }
    }
    let held = order.iter().map(|&i| parts[i].1.samples.len() as u32).sum();
    Ok(MergedParts { film, spp: f0.spp, held, missing })
}

/// The sample ranges of `0..spp` that no part covers, in words: the parts that would hold
/// them where every part given is of the same split, else the ranges.
fn missing(parts: &[PartFile<'_>], order: &[usize], spp: u32) -> Vec<String> {
    let mut gaps = Vec::new();
    let mut at = 0;
    for &i in order {
        let s = &parts[i].1.samples;
        if s.start > at {
            gaps.push(at..s.start);
        }
        at = at.max(s.end);
    }
    if at < spp {
        gaps.push(at..spp);
    }
    let split = parts[0].1.parts;
    let same_split = parts.iter().all(|(_, p, _)| p.parts == split);
    let mut out = Vec::new();
    for g in gaps {
        if same_split {
            for k in 0..split {
                let r = PartInfo::range(k, split, spp);
                let lost = r.start.max(g.start)..r.end.min(g.end);
                if lost.is_empty() {
                    continue;
                }
                if lost == r {
                    out.push(format!("part {k}/{split} (samples {}..{})", r.start, r.end));
                } else {
                    out.push(format!("samples {}..{} of part {k}/{split} (stopped before its end)", lost.start, lost.end));
                }
            }
        } else {
            out.push(format!("samples {}..{}", g.start, g.end));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::PixelSums;
    use crate::math::Rgb;

    #[test]
    fn ranges_cover_the_samples_once() {
        for (spp, parts) in [(10u32, 3u32), (10, 4), (7, 7), (1, 1), (1000, 64)] {
            let mut at = 0;
            for k in 0..parts {
                let r = PartInfo::range(k, parts, spp);
                assert_eq!(r.start, at, "{spp} in {parts}");
                assert!(!r.is_empty());
                at = r.end;
            }
            assert_eq!(at, spp);
        }
        assert_eq!(PartInfo::range(1, 3, 10), 3..6);
    }

    #[test]
    fn the_text_reads_back_and_bad_lines_are_named() {
        let info = PartInfo { index: 2, parts: 4, spp: 10, samples: 5..7, identity: vec![("seed".into(), "3".into())] };
        assert_eq!(PartInfo::parse(&info.to_text()).unwrap(), info);
        let e = PartInfo::parse("part=2/4\nsamples=4..7\nspp=10\n").unwrap_err();
        assert!(e.contains("not a part of 10 spp in 4 parts"), "{e}");
        assert!(PartInfo::parse("part=x/4\nsamples=5..7\nspp=10").unwrap_err().contains("`part=x/4`"));
        assert!(PartInfo::parse("spp=10").unwrap_err().contains("needs the lines"));
    }

    /// Sums of `samples` added one by one, as the render loop does.
    fn sums(samples: &[f32]) -> PixelSums {
        let mut p = PixelSums::default();
        for &s in samples {
            p.add(Rgb::splat(s));
        }
        p
    }

    fn ulps(a: f32, b: f32) -> u32 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs() as u32
    }

    #[test]
    fn slices_add_up_to_the_sequential_sum_exactly_within_53_bits() {
        // 0.1·k + 1/3-ish values of moderate range: 16 samples between 2⁻⁸ and 2⁴ span
        // 4 + 12 + 24 = 40 bits, under 53, so every addition is exact in any grouping
        let xs: Vec<f32> = (0..16).map(|k| (k as f32 * 0.37 + 0.004).min(15.0)).collect();
        let whole = sums(&xs);
        for cut in [1, 5, 8, 15] {
            let mut m = sums(&xs[..cut]);
            m.merge(&sums(&xs[cut..]));
            assert_eq!(m.sum, whole.sum, "cut at {cut}");
            assert_eq!(m.mean(), whole.mean());
        }
    }

    #[test]
    fn beyond_53_bits_the_grouping_shows_in_f64_but_not_beyond_one_f32_ulp() {
        // 1 + 2⁻⁵⁴ + 2⁻⁵⁴ …: each small sample is lost (rounded away) when added to 1 + …
        // alone, but fifteen of them summed first make 15·2⁻⁵⁴, which survives, so the f64
        // sums differ (by 2⁻⁵⁰); the means still agree to within one ulp of f32: a
        // difference of 2⁻⁵⁰ relative is far below f32's 2⁻²⁴, so at most one rounding
        // boundary of f32 lies between them
        let mut xs = vec![1.0f32];
        xs.extend(std::iter::repeat_n(2f32.powi(-54), 15));
        let whole = sums(&xs);
        let mut m = sums(&xs[..1]);
        m.merge(&sums(&xs[1..]));
        assert_ne!(m.sum, whole.sum, "this case must really be inexact to test anything");
        let (a, b) = (m.mean()[0] as f32, whole.mean()[0] as f32);
        assert!(ulps(a, b) <= 1, "{a} vs {b}");
    }

    #[test]
    fn merge_checks_and_names() {
        let id = vec![("scene_hash".to_string(), "ab".to_string())];
        let part = |k: u32, p: u32, end: Option<u32>| {
            let r = PartInfo::range(k, p, 10);
            let samples = r.start..end.unwrap_or(r.end);
            let mut film = Film::new(1, 1);
            for s in samples.clone() {
                film.pixels[0].add(Rgb::splat(s as f32));
            }
            (PartInfo { index: k, parts: p, spp: 10, samples, identity: id.clone() }, film)
        };
        let files = [Path::new("a.exr"), Path::new("b.exr"), Path::new("c.exr"), Path::new("d.exr")];
        let run = |ps: Vec<(PartInfo, Film)>, partial: bool| {
            let v: Vec<(&Path, PartInfo, Film)> = ps.into_iter().enumerate().map(|(i, (p, f))| (files[i], p, f)).collect();
            merge_parts(&v, partial).map_err(|e| e.to_string())
        };
        let whole = run(vec![part(2, 3, None), part(0, 3, None), part(1, 3, None)], false).unwrap();
        assert_eq!((whole.held, whole.film.pixels[0].count, whole.film.pixels[0].sum[0]), (10, 10, 45.0));
        let e = run(vec![part(0, 3, None), part(0, 3, None)], false).unwrap_err();
        assert!(e.contains("a.exr and b.exr are the same part 0/3"), "{e}");
        let e = run(vec![part(0, 2, None), part(1, 4, None)], false).unwrap_err();
        assert!(e.contains("overlap") && e.contains("samples 2..5"), "{e}");
        let e = run(vec![part(0, 3, None), part(2, 3, None)], false).unwrap_err();
        assert!(e.contains("missing part 1/3 (samples 3..6)") && e.contains("--partial"), "{e}");
        let e = run(vec![part(0, 3, None), part(1, 3, Some(4)), part(2, 3, None)], false).unwrap_err();
        assert!(e.contains("samples 4..6 of part 1/3 (stopped before its end)"), "{e}");
        let some = run(vec![part(0, 3, None), part(2, 3, None)], true).unwrap();
        assert_eq!((some.held, some.film.pixels[0].count, some.missing.len()), (7, 7, 1));
        let mut other = part(1, 3, None);
        other.0.identity[0].1 = "cd".into();
        let e = run(vec![part(0, 3, None), other, part(2, 3, None)], false).unwrap_err();
        assert!(e.contains("b.exr: scene_hash differs: `cd` there, `ab` in a.exr"), "{e}");
    }
}
