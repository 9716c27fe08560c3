//! `mcrt render`: load a scene, render it, write the images, print one summary line.

use crate::progress;
use anyhow::Result;
use clap::Args;
use mcrt::film::Film;
use mcrt::image::{write_image, ImageFormat, ImageLayers};
use mcrt::integrator::{Integrator, IntegratorSpec};
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::sampling::SamplerKind;
use mcrt::scene::{load_scene, SceneSource};
use mcrt::Error;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A scene file (.toml) or the name of a built-in scene (see `mcrt scenes`).
    pub scene: String,
    /// Samples per pixel (default: the scene's `[sampler] spp`).
    #[arg(long, conflicts_with = "time")]
    pub spp: Option<u32>,
    /// Render for this many seconds instead (whole passes; the image has uniform spp).
    #[arg(long)]
    pub time: Option<f64>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Seed of the random number streams.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output image; the extension picks the format: .exr (linear f32), .png (sRGB), .pfm.
    /// Repeatable. Default: NAME.exr.
    #[arg(short = 'o', long = "output")]
    pub outputs: Vec<PathBuf>,
    /// Exposure in stops for PNG output.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// Integrator and options, `name:key=value,…` (overrides the scene's `[integrator]`
    /// when the names agree). `path` options: lighting=implicit|nee|mis,
    /// rr=off|reflectance|weight|throughput, rr_depth=K, max_depth=D (path segments including
    /// the camera ray: 1 = emitters only, 2 = direct light, -1 = unlimited),
    /// heuristic=average|balance|power|max, beta=B, light_selection=uniform|power.
    #[arg(short = 'i', long = "integrator")]
    pub integrator: Option<String>,
    /// Sampler: independent or stratified (stratified needs a square spp).
    #[arg(long)]
    pub sampler: Option<String>,
    /// No summary line.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

impl RenderArgs {
    /// What `mcrt` with no arguments does: the Cornell box to cornell.exr and cornell.png.
    pub fn default_scene() -> Self {
        RenderArgs {
            scene: "cornell".into(),
            spp: None,
            time: None,
            threads: 0,
            seed: 0,
            outputs: vec!["cornell.exr".into(), "cornell.png".into()],
            exposure: 0.0,
            integrator: None,
            sampler: None,
            quiet: false,
        }
    }
}

/// Fails early (before rendering) if an output cannot be written: unknown extension, missing
/// folder, or a folder we cannot create files in.
pub fn check_outputs(outputs: &[PathBuf]) -> Result<(), Error> {
    for o in outputs {
        ImageFormat::from_path(o)?;
        check_outputs_raw(o)?;
    }
    Ok(())
}

/// Fails if `o` cannot be created: missing folder, a folder in its place, no permission.
pub fn check_outputs_raw(o: &Path) -> Result<(), Error> {
    {
        let dir = o.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !dir.is_dir() {
            let why = if dir.exists() { "is not a folder" } else { "does not exist" };
            return Err(Error::Io { path: o.display().to_string(), reason: format!("output folder `{}` {why}", dir.display()) });
        }
        if o.is_dir() {
            return Err(Error::Io { path: o.display().to_string(), reason: "is a folder".into() });
        }
        let probe = dir.join(format!(".mcrt-write-test-{}", std::process::id()));
        match std::fs::File::create(&probe) {
            Ok(_) => {
                let _ = std::fs::remove_file(&probe);
            }
            Err(e) => return Err(Error::Io { path: o.display().to_string(), reason: format!("cannot write in `{}`: {e}", dir.display()) }),
        }
    }
    Ok(())
}

pub fn run(a: RenderArgs) -> Result<()> {
    let src = SceneSource::resolve(&a.scene)?;
    let mut outputs = a.outputs.clone();
    if outputs.is_empty() {
        let stem = match &src {
            SceneSource::File(p) => p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into()),
            SceneSource::Builtin(n) => n.to_string(),
        };
        outputs.push(PathBuf::from(format!("{stem}.exr")));
    }
    check_outputs(&outputs)?;
    let scene = load_scene(&src)?;
    let spec = match (&scene.integrator, &a.integrator) {
        (Some(s), Some(cli)) => s.overridden_by(&IntegratorSpec::parse_cli(cli)?),
        (None, Some(cli)) => IntegratorSpec::parse_cli(cli)?,
        (Some(s), None) => s.clone(),
        (None, None) => IntegratorSpec::parse_cli("path")?,
    };
    let integrator = Integrator::from_spec(&spec)?;
    let sampler = match a.sampler.as_deref() {
        None => scene.sampler,
        Some("independent") => SamplerKind::Independent,
        Some("stratified") => SamplerKind::Stratified,
        Some(other) => {
            return Err(Error::Invalid(format!("--sampler: unknown sampler `{other}`; allowed: {}", SamplerKind::NAMES.join(", "))).into())
        }
    };
    let budget = match (a.spp, a.time) {
        (_, Some(t)) => Budget::Time(t),
        (Some(n), None) => Budget::Spp(n),
        (None, None) => Budget::Spp(scene.spp),
    };
    let settings = RenderSettings { budget, threads: a.threads, seed: a.seed, sampler };
    mcrt::render::validate(&settings)?;

    let mut film = Film::new(scene.width, scene.height);
    let control = RenderControl::default();
    let done = AtomicBool::new(false);
    let pixels = film.pixels.len() as u64;
    let stats = std::thread::scope(|s| {
        s.spawn(|| progress::watch(&control, &done, budget, pixels, 0));
        let r = render(&scene, &integrator, &settings, &mut film, 0, &control);
        done.store(true, std::sync::atomic::Ordering::Relaxed);
        r
    })?;

    let rgb = film.mean_rgb();
    let var = film.variance_rgb();
    // samples per pixel, exact in f32 up to 2^24 = MAX_SPP; `mcrt merge` pools by it
    let count: Vec<f32> = film.pixels.iter().map(|p| p.count as f32).collect();
    for o in &outputs {
        let img = ImageLayers {
            width: film.width,
            height: film.height,
            rgb: &rgb,
            extra: vec![("variance", &var)],
            mono: vec![("count", &count)],
            exposure: a.exposure,
        };
        write_image(o, &img)?;
    }
    if !a.quiet {
        let names: Vec<String> = outputs.iter().map(|o| o.display().to_string()).collect();
        let mut line = format!(
            "{}: {} spp, {}x{}, {:.2} s, {:.2} Msamples/s, {:.2} Mrays/s, {:.1} rays/sample, integrator {}",
            scene.name,
            stats.spp,
            film.width,
            film.height,
            stats.seconds,
            stats.msamples_per_s(),
            stats.mrays_per_s(),
            stats.rays as f64 / stats.samples.max(1) as f64,
            spec.name
        );
        if stats.bad_samples > 0 {
            let first: Vec<String> = stats.first_bad.iter().map(|b| format!("({},{}) #{}", b.x, b.y, b.index)).collect();
            line += &format!(", {} bad samples (NaN/inf/negative, set to 0; first: {})", stats.bad_samples, first.join(" "));
        }
        println!("{line} -> {}", names.join(", "));
    }
    Ok(())
}
