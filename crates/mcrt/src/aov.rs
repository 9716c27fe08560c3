//! Arbitrary output values (AOVs): images of what the camera rays hit, and the split of the
//! direct-MIS estimator by technique, rendered beside the colour.
//!
//! # Definitions
//! Every AOV is defined per camera sample and, like the colour, a pixel's value is the plain
//! mean of its samples (box filter). Sample `s` of pixel `(x, y)` is the one the colour pass
//! took: it starts from the sampler stream `(seed, x, y, s)` and its camera ray comes from
//! [`render::camera_sample`], for `s` in `0..spp`, `spp` being what the colour render reached.
//! With `x` the first point the camera ray hits:
//!
//! | kind | value of one sample | on a miss |
//! |---|---|---|
//! | `albedo` | [`Bsdf::reflectance`](crate::bsdf::Bsdf::reflectance) of the material at `x` (emitters: their material's) | 0 |
//! | `normal` | the world-space shading normal at `x`, components in `[-1, 1]`; it is on the surface's front side, not turned towards the camera | 0 |
//! | `depth` | the distance from the camera to `x` along the unit ray direction | 0 |
//! | `mis` | the direct-MIS sample split into `(light, bsdf)` by [`DirectIntegrator::li_split`] | as the colour |
//!
//! Near an edge a pixel mixes its samples, so a mean normal is shorter than 1 and a mean
//! depth lies between the two surfaces (or between a surface and the 0 of a miss).
//!
//! `mis` needs the `direct` integrator with `strategy = "mis"` (either MIS model). Its light
//! part holds the contributions of the light samples and its BSDF part those of the BSDF
//! samples, each with its MIS weight; the emission the camera ray sees directly is counted in
//! the BSDF part (it is found by tracing a ray, with weight 1), so `light + bsdf` is the
//! colour sample. A sample the colour pass counts as bad (NaN, infinite or negative) is 0 in
//! both parts, as it is 0 in the colour. From the pixel means the **light share** is
//! `Y(light) / Y(light + bsdf)`, `Y` the luminance, and 0 where `Y(light + bsdf) = 0`.
//!
//! # Cost
//! The AOVs are a second pass after the colour render: one closest-hit ray per sample for
//! `albedo`, `normal` and `depth` together, and one more run of the direct estimator per
//! sample for `mis` (about the time of the colour render again). The pass runs in the colour
//! render's per-pixel loop and its images do not depend on the number of threads. It is
//! skipped when the colour render was cancelled, and a cancel during the pass drops it (the
//! flag is checked before every pixel).

use crate::error::{Error, Setting, Text};
use crate::film::to_f32;
use crate::image::merge::Moments;
use crate::image::{ExrLayer, ExtraChannels};
use crate::integrator::{DirectIntegrator, DirectStrategy, Integrator, TraceStats};
use crate::math::Rgb;
use crate::names::{name_table, Named};
use crate::render::{self, Pass, RenderControl, RenderSettings, SampleAt, Samples, Workers};
use crate::sampling::Sampler;
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// One kind of AOV.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AovKind {
    Albedo,
    Normal,
    Depth,
    Mis,
}

name_table!(AovKind { Albedo => "albedo", Normal => "normal", Depth => "depth", Mis => "mis" });

impl AovKind {
    pub const ALL: [AovKind; 4] = [AovKind::Albedo, AovKind::Normal, AovKind::Depth, AovKind::Mis];
}

/// Which AOVs to render.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AovSet {
    pub albedo: bool,
    pub normal: bool,
    pub depth: bool,
    pub mis: bool,
}

impl AovSet {
    /// Parses values of the `aov` setting, each a comma-separated list of kinds (a kind named twice counts
    /// once).
    pub fn parse<S: AsRef<str>>(values: &[S]) -> Result<Self, Error> {
        let mut set = AovSet::default();
        for v in values {
            for item in v.as_ref().split(',').map(str::trim) {
                match AovKind::from_name(item) {
                    Some(k) => set.insert(k),
                    None if item.is_empty() => {
                        return Err(Error::setting(
                            Setting::Aov,
                            format!(
                                "expected a comma-separated list of kinds, got `{}`; allowed: {}",
                                v.as_ref().escape_debug(),
                                AovKind::allowed()
                            ),
                        ))
                    }
                    None => {
                        return Err(Error::setting(
                            Setting::Aov,
                            format!("unknown kind `{}`; allowed: {}", item.escape_debug(), AovKind::allowed()),
                        ))
                    }
                }
            }
        }
        Ok(set)
    }

    pub fn insert(&mut self, k: AovKind) {
        *self.flag(k) = true;
    }

    fn flag(&mut self, k: AovKind) -> &mut bool {
        match k {
            AovKind::Albedo => &mut self.albedo,
            AovKind::Normal => &mut self.normal,
            AovKind::Depth => &mut self.depth,
            AovKind::Mis => &mut self.mis,
        }
    }

    pub fn contains(&self, k: AovKind) -> bool {
        match k {
            AovKind::Albedo => self.albedo,
            AovKind::Normal => self.normal,
            AovKind::Depth => self.depth,
            AovKind::Mis => self.mis,
        }
    }

    /// The kinds in the set, in [`AovKind::ALL`] order.
    pub fn kinds(&self) -> Vec<AovKind> {
        AovKind::ALL.into_iter().filter(|k| self.contains(*k)).collect()
    }

    pub fn is_empty(&self) -> bool {
        !(self.geometric() || self.mis)
    }

    /// True when a sample needs the closest hit of its camera ray.
    fn geometric(&self) -> bool {
        self.albedo || self.normal || self.depth
    }

    /// Checks that the integrator can give the AOVs asked for (`mis` needs `direct` with
    /// `strategy = "mis"`); run it before rendering.
    pub fn check(&self, integrator: &Integrator) -> Result<(), Error> {
        self.mis_integrator(integrator).map(|_| ())
    }

    fn mis_integrator<'a>(&self, integrator: &'a Integrator) -> Result<Option<&'a DirectIntegrator>, Error> {
        if !self.mis {
            return Ok(None);
        }
        match integrator {
            Integrator::Direct(d) if d.opt.strategy == DirectStrategy::Mis => Ok(Some(d)),
            other => {
                let what = match other {
                    Integrator::Direct(d) => format!("direct with strategy={}", d.opt.strategy.name()),
                    Integrator::Irradiance(_) => "irradiance".into(),
                    Integrator::Distribution(_) => "distribution".into(),
                    Integrator::Path(_) => "path".into(),
                };
                let reason = Text::new("mis: needs ")
                    .setting(Setting::Integrator, "direct:strategy=mis")
                    .then(format!(" (the integrator is {what})"));
                Err(Error::setting(Setting::Aov, reason))
            }
        }
    }

    /// Memory the AOV pass and its images take for a `width × height` film, in bytes: the
    /// `f64` sums per pixel, the `f32` means and the copies the image writers make.
    pub fn memory_bytes(&self, width: u32, height: u32) -> u64 {
        let values = 3 * self.albedo as u64 + 3 * self.normal as u64 + self.depth as u64 + 6 * self.mis as u64;
        let share = self.mis as u64;
        width as u64 * height as u64 * (8 * values + 2 * 4 * (values + share))
    }
}

/// The sums of one pixel's AOV samples.
#[derive(Clone, Copy, Debug, Default)]
struct AovSums {
    albedo: [f64; 3],
    normal: [f64; 3],
    depth: f64,
    light: [f64; 3],
    bsdf: [f64; 3],
}

fn add3(acc: &mut [f64; 3], v: [f32; 3]) {
    for c in 0..3 {
        acc[c] += v[c] as f64;
    }
}

fn all_finite(v: [f32; 3]) -> bool {
    v.iter().all(|c| c.is_finite())
}

/// The AOV images of a render: pixel means, row-major from the top-left pixel, `None` for
/// kinds not rendered. Every value is finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Aovs {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel the means are over.
    pub spp: u32,
    /// Interleaved RGB.
    pub albedo: Option<Vec<f32>>,
    /// Interleaved XYZ.
    pub normal: Option<Vec<f32>>,
    pub depth: Option<Vec<f32>>,
    /// Interleaved RGB: the light-sampling part of the direct-MIS colour.
    pub mis_light: Option<Vec<f32>>,
    /// Interleaved RGB: the BSDF-sampling part (with the emission seen directly).
    pub mis_bsdf: Option<Vec<f32>>,
}

/// `v` as `f32`, or 0 when that is not finite.
fn finite(v: f64) -> f32 {
    let f = v as f32;
    if f.is_finite() {
        f
    } else {
        0.0
    }
}

fn luminance(rgb: &[f32]) -> f32 {
    Rgb::new(rgb[0], rgb[1], rgb[2]).luminance()
}

/// An 8-bit channel from a display value in `[0, 1]` (clamped; NaN gives 0).
fn byte(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

impl Aovs {
    /// The AOVs among the layers pooled from renders' EXR files (read by [`EXR_LAYERS`]), as
    /// the images a render writes (`None` without any), so that they are written, and the
    /// light share derived, as a render does.
    pub fn from_pooled(m: &Moments) -> Option<Aovs> {
        if m.layers.is_empty() {
            return None;
        }
        let layer = |name: &str| m.layers.iter().find(|a| a.name == name).map(|a| a.values.iter().map(|&v| to_f32(v)).collect());
        let (mis_light, mis_bsdf) = match (layer("mis_light"), layer("mis_bsdf")) {
            (Some(l), Some(b)) => (Some(l), Some(b)),
            _ => (None, None),
        };
        Some(Aovs {
            width: m.width,
            height: m.height,
            spp: m.max_count() as u32,
            albedo: layer("albedo"),
            normal: layer("normal"),
            depth: layer("depth"),
            mis_light,
            mis_bsdf,
        })
    }

    /// The light share `Y(light) / Y(light + bsdf)` per pixel (0 where the sum's luminance
    /// is 0); `None` without `mis`.
    pub fn mis_share(&self) -> Option<Vec<f32>> {
        let (l, b) = (self.mis_light.as_ref()?, self.mis_bsdf.as_ref()?);
        Some(
            l.chunks_exact(3)
                .zip(b.chunks_exact(3))
                .map(|(l, b)| {
                    let yl = luminance(l);
                    let y = yl + luminance(b);
                    if y > 0.0 && y.is_finite() {
                        (yl / y).clamp(0.0, 1.0)
                    } else {
                        0.0
                    }
                })
                .collect(),
        )
    }

    /// The channels of the AOVs for an EXR file: `(layer, interleaved RGB)` written as
    /// `LAYER.R, .G, .B` (`albedo`, `mis_light`, `mis_bsdf`), and single channels by their
    /// full name (`normal.X`, `normal.Y`, `normal.Z`, `depth.Z`, `mis_share.Y`).
    pub fn exr_channels(&self) -> ExtraChannels {
        let mut rgb = Vec::new();
        let mut mono = Vec::new();
        if let Some(a) = &self.albedo {
            rgb.push(("albedo", a.clone()));
        }
        if let Some(n) = &self.normal {
            for (c, name) in ["normal.X", "normal.Y", "normal.Z"].into_iter().enumerate() {
                mono.push((name, n.iter().skip(c).step_by(3).copied().collect()));
            }
        }
        if let Some(d) = &self.depth {
            mono.push(("depth.Z", d.clone()));
        }
        if let (Some(l), Some(b), Some(s)) = (&self.mis_light, &self.mis_bsdf, self.mis_share()) {
            rgb.push(("mis_light", l.clone()));
            rgb.push(("mis_bsdf", b.clone()));
            mono.push(("mis_share.Y", s));
        }
        ExtraChannels { rgb, mono }
    }

    /// The 8-bit RGB picture of an AOV for a PNG file (display values, no transfer function),
    /// `None` when it was not rendered:
    /// - `albedo`: the reflectance, clamped to `[0, 1]` (linear; see [`Aovs::albedo`] for the
    ///   values to sRGB-encode);
    /// - `normal`: `n · 0.5 + 0.5` per component;
    /// - `depth`: grey, `depth / max depth` over the image (black everywhere if nothing is hit);
    /// - `mis`: false colour, red = the light share `s`, green = `1 − s`, the BSDF share, blue
    ///   0; black where the pixel has no radiance.
    pub fn png_rgb8(&self, kind: AovKind) -> Option<Vec<u8>> {
        match kind {
            AovKind::Albedo => Some(self.albedo.as_ref()?.iter().map(|&v| byte(v)).collect()),
            AovKind::Normal => Some(self.normal.as_ref()?.iter().map(|&v| byte(v * 0.5 + 0.5)).collect()),
            AovKind::Depth => {
                let d = self.depth.as_ref()?;
                let max = d.iter().copied().fold(0f32, f32::max);
                let scale = if max > 0.0 { 1.0 / max } else { 0.0 };
                Some(d.iter().flat_map(|&v| [byte(v * scale); 3]).collect())
            }
            AovKind::Mis => {
                let (l, b) = (self.mis_light.as_ref()?, self.mis_bsdf.as_ref()?);
                let share = self.mis_share()?;
                Some(
                    l.chunks_exact(3)
                        .zip(b.chunks_exact(3))
                        .zip(share)
                        .flat_map(|((l, b), s)| if luminance(l) + luminance(b) > 0.0 { [byte(s), byte(1.0 - s), 0] } else { [0, 0, 0] })
                        .collect(),
                )
            }
        }
    }
}

/// The AOV layers of an EXR file as [`Aovs::exr_channels`] names them: (layer, its
/// channels in component order). `mis` is two layers; the light share `mis_share.Y` is not
/// among them, being derived from the two (readers such as `mcrt merge` compute it again).
pub const EXR_LAYERS: [ExrLayer; 5] = [
    ("albedo", &["albedo.R", "albedo.G", "albedo.B"]),
    ("normal", &["normal.X", "normal.Y", "normal.Z"]),
    ("depth", &["depth.Z"]),
    ("mis_light", &["mis_light.R", "mis_light.G", "mis_light.B"]),
    ("mis_bsdf", &["mis_bsdf.R", "mis_bsdf.G", "mis_bsdf.B"]),
];

/// Where the PNG of AOV `kind` goes for the PNG output `output`: `X.png` → `X.KIND.png`.
pub fn png_path(output: &Path, kind: AovKind) -> PathBuf {
    output.with_extension(format!("{}.png", kind.name()))
}

/// The AOV pass: sums a pixel's AOV samples.
struct AovPass<'a> {
    scene: &'a Scene,
    geometric: bool,
    mis: Option<&'a DirectIntegrator>,
}

impl Pass for AovPass<'_> {
    type Pixel = AovSums;
    type Band = TraceStats;

    fn start_band(&self, _: std::ops::Range<u32>) -> TraceStats {
        TraceStats::default()
    }

    fn start_pixel(&self, _: usize) -> AovSums {
        AovSums::default()
    }

    fn sample(&self, ts: &mut TraceStats, smp: &mut Sampler, px: &mut AovSums, at: SampleAt) {
        let (scene, ray) = (self.scene, at.ray);
        if self.geometric {
            if let Some(si) = scene.intersect(&ray) {
                let albedo = scene.bsdf(&si).reflectance().to_array();
                let n = si.frame.n.to_array();
                let depth = si.t * ray.d.length();
                if all_finite(albedo) && all_finite(n) && depth.is_finite() {
                    add3(&mut px.albedo, albedo);
                    add3(&mut px.normal, n);
                    px.depth += depth as f64;
                }
            }
        }
        if let Some(d) = self.mis {
            let (l, b) = d.li_split(scene, ray, smp, ts);
            // the colour pass sets a bad sample to 0: so do both parts
            if l.is_valid_sample() && b.is_valid_sample() && (l + b).is_valid_sample() {
                add3(&mut px.light, l.to_array());
                add3(&mut px.bsdf, b.to_array());
            }
        }
    }

    fn end_band(&self, _: TraceStats, _: usize) {}
}

/// Renders the AOVs in `set` over samples `0..spp` of every pixel on `workers`, with the
/// sampler streams and camera rays of the colour render of `settings`. `Ok(None)` when
/// `control.cancel` is set during the pass.
pub fn render_aovs(
    workers: &Workers,
    scene: &Scene,
    integrator: &Integrator,
    settings: &RenderSettings,
    set: AovSet,
    spp: u32,
    control: &RenderControl,
) -> Result<Option<Aovs>, Error> {
    let mis = set.mis_integrator(integrator)?;
    let (w, h) = (scene.width as usize, scene.height as usize);
    let sampler = render::sampler_for(settings);
    let mut sums = vec![AovSums::default(); w * h];
    let pass = AovPass { scene, geometric: set.geometric(), mis };
    let samples = Samples { sampler: &sampler, width: w, range: 0..spp, alloc: None };
    if !render::run_pass(workers, scene, samples, &control.cancel, &pass, &mut sums) {
        return Ok(None);
    }
    let n = spp.max(1) as f64;
    let mean3 = |f: fn(&AovSums) -> [f64; 3]| -> Vec<f32> { sums.iter().flat_map(|p| f(p).map(|v| finite(v / n))).collect() };
    Ok(Some(Aovs {
        width: scene.width,
        height: scene.height,
        spp,
        albedo: set.albedo.then(|| mean3(|p| p.albedo)),
        normal: set.normal.then(|| mean3(|p| p.normal)),
        depth: set.depth.then(|| sums.iter().map(|p| finite(p.depth / n)).collect()),
        mis_light: set.mis.then(|| mean3(|p| p.light)),
        mis_bsdf: set.mis.then(|| mean3(|p| p.bsdf)),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_lists_and_repeats() {
        let s = AovSet::parse(&["albedo, depth", "depth", "mis"]).unwrap();
        assert_eq!(s.kinds(), [AovKind::Albedo, AovKind::Depth, AovKind::Mis]);
        assert!(AovSet::parse::<&str>(&[]).unwrap().is_empty());
        let e = AovSet::parse(&["albedo,foo"]).unwrap_err().to_string();
        assert!(e.contains("aov: unknown kind `foo`; allowed: albedo, normal, depth, mis"), "{e}");
        let e = AovSet::parse(&["albedo,"]).unwrap_err().to_string();
        assert!(e.contains("aov: expected a comma-separated list"), "{e}");
    }

    #[test]
    fn share_and_pictures_of_known_values() {
        // pixel 0: light only; pixel 1: three quarters from light samples; pixel 2: no radiance
        let a = Aovs {
            width: 3,
            height: 1,
            spp: 1,
            albedo: None,
            normal: Some(vec![0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            depth: Some(vec![2.0, 4.0, 0.0]),
            mis_light: Some(vec![1.0, 1.0, 1.0, 0.75, 0.75, 0.75, 0.0, 0.0, 0.0]),
            mis_bsdf: Some(vec![0.0, 0.0, 0.0, 0.25, 0.25, 0.25, 0.0, 0.0, 0.0]),
        };
        let s = a.mis_share().unwrap();
        assert_eq!(s[0], 1.0);
        assert!((s[1] - 0.75).abs() < 1e-6);
        assert_eq!(s[2], 0.0);
        assert_eq!(a.png_rgb8(AovKind::Mis).unwrap(), [255, 0, 0, 191, 64, 0, 0, 0, 0]);
        assert_eq!(a.png_rgb8(AovKind::Depth).unwrap(), [128, 128, 128, 255, 255, 255, 0, 0, 0]);
        assert_eq!(a.png_rgb8(AovKind::Normal).unwrap(), [128, 128, 255, 0, 128, 128, 128, 128, 128]);
        assert_eq!(a.png_rgb8(AovKind::Albedo), None);
        let ch = a.exr_channels();
        let names: Vec<&str> = ch.rgb.iter().chain(&ch.mono).map(|(n, _)| *n).collect();
        assert_eq!(names, ["mis_light", "mis_bsdf", "normal.X", "normal.Y", "normal.Z", "depth.Z", "mis_share.Y"]);
        assert_eq!(ch.mono[0].1, [0.0, -1.0, 0.0]);
        assert_eq!(png_path(Path::new("out/a.png"), AovKind::Mis), Path::new("out/a.mis.png"));
    }

    #[test]
    fn exr_channels_are_the_listed_layers_and_the_share() {
        let v3 = Some(vec![0.5; 3]);
        let a = Aovs {
            width: 1,
            height: 1,
            spp: 1,
            albedo: v3.clone(),
            normal: v3.clone(),
            depth: Some(vec![1.0]),
            mis_light: v3.clone(),
            mis_bsdf: v3,
        };
        let ch = a.exr_channels();
        let mut written: Vec<String> = ch.mono.iter().map(|(n, _)| n.to_string()).collect();
        for (layer, _) in &ch.rgb {
            written.extend(["R", "G", "B"].map(|c| format!("{layer}.{c}")));
        }
        let mut listed: Vec<String> = EXR_LAYERS.iter().flat_map(|(_, c)| c.iter().map(|c| c.to_string())).collect();
        listed.push("mis_share.Y".into());
        written.sort();
        listed.sort();
        assert_eq!(written, listed);
    }
}
