//! `mcrt render`: load a scene, render it, write the images, print one summary line.
//!
//! With `--checkpoint FILE` the render's state is saved every `--checkpoint-every` seconds,
//! when a signal stops it and at the end; `--resume FILE` goes on from such a file. SIGINT
//! and SIGTERM stop a render within a second: the last whole pass is kept, saved and written
//! as images, and the exit code is 130 (SIGINT) or 143 (SIGTERM). `--debug-sample X,Y,I`
//! prints the path of one sample instead of rendering. docs/robustness.md tells more.
//!
//! `--aov albedo,normal,depth,mis` adds images beside the colour (`mcrt::aov` defines them):
//! layers of every EXR output, and `X.KIND.png` next to every PNG output `X.png`. They are
//! rendered in a second pass after the colour, skipped when a signal stopped the colour
//! render; a signal during that pass drops them (the colour is still written).

use crate::args::{self, parse_sampler, resolve_spec};
use crate::progress::{self, stop};
use anyhow::Result;
use clap::Args;
use mcrt::aov::{self, AovKind, AovSet, Aovs};
use mcrt::checkpoint::{self, RenderIdentity};
use mcrt::film::Film;
use mcrt::image::part::PartInfo;
use mcrt::image::{write_image, write_image_tagged, write_png_rgb8, ExrTag, ImageFormat, ImageLayers, RenderLayers};
use mcrt::integrator::Integrator;
use mcrt::memory::{available_memory, human_bytes};
use mcrt::names::Named;
use mcrt::render::{film_memory_bytes, render_with, Budget, RenderControl, RenderSettings, RenderStats, Resume, Workers};
use mcrt::sampling::SamplerKind;
use mcrt::scene::{load_scene_with, LoadOptions, SceneSource};
use mcrt::Error;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A scene file (.toml, or Mitsuba .xml) or the name of a built-in scene (see `mcrt scenes`).
    pub scene: String,
    /// Samples per pixel (default: the scene's `[sampler] spp`).
    #[arg(long, conflicts_with = "time")]
    pub spp: Option<u32>,
    /// Render for this many seconds instead (whole passes; the image has uniform spp).
    #[arg(long)]
    pub time: Option<f64>,
    #[arg(long, value_name = "WxH", value_parser = args::parse_size, allow_hyphen_values = true, help = args::SIZE_HELP)]
    pub size: Option<(u32, u32)>,
    #[command(flatten)]
    pub xml: args::XmlArgs,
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
    #[arg(short = 'i', long = "integrator", help = args::integrator_help())]
    pub integrator: Option<String>,
    #[arg(long, help = args::sampler_help("(stratified needs a square spp)"))]
    pub sampler: Option<String>,
    /// No summary line.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Save the render's state to FILE every --checkpoint-every seconds, when SIGINT or
    /// SIGTERM stops it, and at the end; go on later with --resume FILE.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Seconds between checkpoints [default: 60].
    #[arg(long, value_name = "SECONDS")]
    pub checkpoint_every: Option<f64>,
    /// Go on with the render saved in FILE: same scene, seed, sampler and integrator; --spp is
    /// the total to reach, --time the time to add. Saves to FILE again unless --checkpoint
    /// names another file. The result is bit-identical to a render that never stopped.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Compute sample I of pixel (X, Y) as the render would, print its path (vertices, light
    /// and BSDF samples, weights, contributions) and the value, and render nothing.
    #[arg(long, value_name = "X,Y,I", conflicts_with_all = ["checkpoint", "resume", "checkpoint_every", "aov"])]
    pub debug_sample: Option<String>,
    /// Memory the film and images may take, in bytes with an optional K, M, G or T suffix
    /// (powers of 1024) [default: the memory available].
    #[arg(long, value_name = "BYTES")]
    pub max_memory: Option<String>,
    /// Also render arbitrary output values, a comma list (repeatable) of: albedo (the
    /// material's reflectance at the first hit), normal (its world-space shading normal),
    /// depth (distance to the first hit; these three are 0 where the camera ray escapes), mis
    /// (the direct-MIS colour split into its light- and BSDF-sampling parts, which add up to
    /// the colour; needs -i direct:strategy=mis). EXR outputs get the layers albedo.R/G/B,
    /// normal.X/Y/Z, depth.Z, mis_light.R/G/B, mis_bsdf.R/G/B and mis_share.Y (the light share
    /// of the luminance); each PNG output X.png gets X.albedo.png, X.normal.png (n/2 + 1/2),
    /// X.depth.png (depth / max depth) and X.mis.png (red = light share, green = BSDF share,
    /// black = no radiance). The AOVs are a second pass over the same samples after the
    /// colour, skipped if a signal stops the render (docs/study-tools.md).
    #[arg(long = "aov", value_name = "LIST")]
    pub aov: Vec<String>,
    /// Render only part K (from 0) of P: the samples K·N/P .. (K+1)·N/P of every pixel, of
    /// the N of --spp. The EXR output records the part; `mcrt merge` of all P parts gives the
    /// image of the whole render (docs/cluster.md). Needs a sample count (not --time).
    #[arg(long, value_name = "K/P", value_parser = crate::part::parse_part)]
    pub part: Option<(u32, u32)>,
    #[arg(long, value_name = "PILOT", num_args = 0..=1, default_missing_value = "32", help = args::ADAPTIVE_HELP)]
    pub adaptive: Option<u32>,
}

impl RenderArgs {
    /// What `mcrt` with no arguments does: the Cornell box to cornell.exr and cornell.png.
    pub fn default_scene() -> Self {
        RenderArgs {
            scene: "cornell".into(),
            spp: None,
            time: None,
            size: None,
            xml: args::XmlArgs::default(),
            threads: 0,
            seed: 0,
            outputs: vec!["cornell.exr".into(), "cornell.png".into()],
            exposure: 0.0,
            integrator: None,
            sampler: None,
            quiet: false,
            checkpoint: None,
            checkpoint_every: None,
            resume: None,
            debug_sample: None,
            max_memory: None,
            aov: Vec::new(),
            part: None,
            adaptive: None,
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

/// `--debug-sample X,Y,I`.
fn parse_debug_sample(s: &str) -> Result<(u32, u32, u32), Error> {
    let parts: Vec<Option<u32>> = s.split(',').map(|p| p.trim().parse().ok()).collect();
    match parts[..] {
        [Some(x), Some(y), Some(i)] => Ok((x, y, i)),
        _ => Err(Error::Invalid(format!(
            "--debug-sample: expected X,Y,I (pixel column, pixel row, sample index; whole numbers from 0), got `{s}`"
        ))),
    }
}

/// `--max-memory BYTES`: a whole or decimal number with an optional K, M, G or T (powers of
/// 1024), optionally followed by `B` or `iB`.
fn parse_bytes(s: &str) -> Result<u64, Error> {
    let bad =
        || Error::Invalid(format!("--max-memory: expected a size in bytes such as 512M or 8G (K, M, G, T = powers of 1024), got `{s}`"));
    let t = s.trim();
    let t = t.strip_suffix("iB").or_else(|| t.strip_suffix('B')).unwrap_or(t);
    let (num, scale) = match t.chars().last().map(|c| c.to_ascii_uppercase()) {
        Some('K') => (&t[..t.len() - 1], 1u64 << 10),
        Some('M') => (&t[..t.len() - 1], 1 << 20),
        Some('G') => (&t[..t.len() - 1], 1 << 30),
        Some('T') => (&t[..t.len() - 1], 1 << 40),
        _ => (t, 1),
    };
    let v: f64 = num.trim().parse().map_err(|_| bad())?;
    if !(v.is_finite() && v >= 1.0) {
        return Err(bad());
    }
    Ok((v * scale as f64).min(u64::MAX as f64) as u64)
}

/// 1-based line of the `[film]` table in the scene's text (1 when it has none), for the
/// message of a film that does not fit in memory.
fn film_line(src: &SceneSource) -> (String, usize) {
    match src.source() {
        Ok(s) => {
            let line = s.text.lines().position(|l| l.split('#').next().unwrap_or("").trim() == "[film]").map_or(1, |i| i + 1);
            (s.name, line)
        }
        Err(_) => (format!("{src:?}"), 1),
    }
}

/// Refuses a film whose memory (see [`film_memory_bytes`], with what the AOVs and adaptive
/// sampling add) exceeds `--max-memory` or the memory available.
fn check_memory(src: &SceneSource, width: u32, height: u32, aovs: AovSet, adaptive: bool, max_memory: Option<u64>) -> Result<(), Error> {
    let bytes = |w: u32, h: u32| {
        let extra = if adaptive { mcrt::render::adaptive::memory_bytes(w, h) } else { 0 };
        film_memory_bytes(w, h) + aovs.memory_bytes(w, h) + extra
    };
    let (need, per_pixel) = (bytes(width, height), bytes(1, 1));
    match max_memory {
        Some(limit) if need > limit => Err(Error::Invalid(format!(
            "--max-memory: a {width}x{height} film needs about {} ({per_pixel} bytes per pixel), more than the {} allowed",
            human_bytes(need),
            human_bytes(limit)
        ))),
        Some(_) => Ok(()),
        None => match available_memory() {
            Some(avail) if need > avail => {
                let (file, line) = film_line(src);
                Err(Error::scene(
                    &file,
                    line,
                    "film",
                    format!(
                        "{width}x{height} pixels need about {} of memory ({per_pixel} bytes per pixel), more than the {} available \
                         (--max-memory sets the limit)",
                        human_bytes(need),
                        human_bytes(avail)
                    ),
                ))
            }
            _ => Ok(()),
        },
    }
}

/// The samples of part `part` of the render `budget` asks for, after checking what a part
/// needs: a sample count, a progressive sampler (not stratified), no AOVs, an EXR output.
fn part_plan(
    part: (u32, u32),
    budget: Budget,
    sampler: SamplerKind,
    filter: &mcrt::film::Filter,
    a: &RenderArgs,
    outputs: &[PathBuf],
) -> Result<std::ops::Range<u32>, Error> {
    let (k, p) = part;
    // a part file holds the film's plain sums; a wide filter's weights are not in it
    if !filter.is_box() {
        let name = if matches!(filter, mcrt::film::Filter::Tent { .. }) { "tent" } else { "gaussian" };
        return Err(Error::Invalid(format!(
            "--part: {k}/{p}: parts are merged from plain per-pixel sums, which a {name} filter does not keep; \
             render parts with the box filter"
        )));
    }
    let Budget::Spp(n) = budget else {
        return Err(Error::Invalid(format!(
            "--part: {k}/{p}: a part is a slice of a planned number of samples, and --time plans none; give --spp N \
             (for equal time, give each part its own --time and --seed and pool them with mcrt merge)"
        )));
    };
    if sampler == SamplerKind::Stratified {
        return Err(Error::Invalid(format!(
            "--part: {k}/{p}: the stratified sampler's strata span all the samples of a pixel; use --sampler sobol, pmj or independent"
        )));
    }
    if !a.aov.is_empty() {
        return Err(Error::Invalid(format!("--part: {k}/{p}: AOVs are not rendered by parts; render them in a render of their own")));
    }
    if !outputs.iter().any(|o| ImageFormat::from_path(o).ok() == Some(ImageFormat::Exr)) {
        return Err(Error::Invalid(format!("--part: {k}/{p}: needs an .exr output (-o PART.exr): only EXR holds what mcrt merge needs")));
    }
    mcrt::render::validate(&RenderSettings { budget, threads: a.threads, seed: a.seed, sampler, adaptive: None })?;
    crate::part::range(part, n)
}

/// What the end of a render writes, and how it went.
struct Written {
    outputs: Vec<String>,
    checkpoint: Option<String>,
    first_error: Option<Error>,
}

// what one image file needs is written out: the film, its alpha, the AOVs, exposure, spp
// and the part it is
#[allow(clippy::too_many_arguments)]
fn write_images(
    outputs: &[PathBuf],
    film: &Film,
    alpha: bool,
    aovs: Option<&Aovs>,
    exposure: f32,
    spp: u32,
    part: Option<&PartInfo>,
    done: &mut Written,
) {
    let layers = RenderLayers::from_film(film);
    let alpha = alpha.then(|| film.alpha_f32());
    let aov_channels = aovs.map(Aovs::exr_channels).unwrap_or_default();
    // one attribute only: the EXR writer orders several by a hash map, which would make the
    // bytes of the file differ from run to run
    let tags = [("spp", ExrTag::Int(spp as i32))];
    let mut record = |path: &Path, r: Result<(), Error>| match r {
        Ok(()) => done.outputs.push(path.display().to_string()),
        Err(e) => {
            done.first_error.get_or_insert(e);
        }
    };
    for o in outputs {
        let mut img = layers.layers(exposure);
        let format = ImageFormat::from_path(o).ok();
        if format == Some(ImageFormat::Exr) {
            if let Some(a) = &alpha {
                img.mono.push(("A", a));
            }
            aov_channels.add_to(&mut img);
        }
        match part.filter(|_| format == Some(ImageFormat::Exr)) {
            Some(info) => record(o, mcrt::image::part::write_part(o, &img, &tags, film, info)),
            None => record(o, write_image_tagged(o, &img, &tags)),
        }
        if let (Some(a), Some(ImageFormat::Png)) = (aovs, format) {
            write_aov_pngs(o, a, &mut record);
        }
    }
}

/// `X.KIND.png` for every AOV rendered, beside the PNG output `X.png`.
fn write_aov_pngs(png: &Path, a: &Aovs, record: &mut impl FnMut(&Path, Result<(), Error>)) {
    for kind in AovKind::ALL {
        let path = aov::png_path(png, kind);
        let r = match (kind, &a.albedo) {
            // a colour: sRGB-encoded like the colour image (without exposure)
            (AovKind::Albedo, Some(albedo)) => write_image(
                &path,
                &ImageLayers { width: a.width, height: a.height, rgb: albedo, extra: vec![], mono: vec![], exposure: 0.0 },
            ),
            _ => match a.png_rgb8(kind) {
                Some(bytes) => write_png_rgb8(&path, a.width, a.height, bytes),
                None => continue,
            },
        };
        record(&path, r);
    }
}

pub fn run(a: RenderArgs) -> Result<()> {
    let debug = a.debug_sample.as_deref().map(parse_debug_sample).transpose()?;
    let max_memory = a.max_memory.as_deref().map(parse_bytes).transpose()?;
    if let Some(t) = a.checkpoint_every {
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::Invalid(format!("--checkpoint-every: must be a positive number of seconds, got {t}")).into());
        }
        if a.checkpoint.is_none() && a.resume.is_none() {
            return Err(Error::Invalid("--checkpoint-every: needs --checkpoint FILE (or --resume FILE)".into()).into());
        }
    }
    let every = a.checkpoint_every.unwrap_or(60.0);
    let src = SceneSource::resolve(&a.scene)?;
    let mut outputs = a.outputs.clone();
    if outputs.is_empty() {
        let stem = match &src {
            SceneSource::File(p) => p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into()),
            SceneSource::Builtin(n) => n.to_string(),
        };
        outputs.push(PathBuf::from(format!("{stem}.exr")));
    }
    // where the state is saved: --checkpoint, else the file resumed from
    let ckpt = a.checkpoint.clone().or_else(|| a.resume.clone());
    if debug.is_none() {
        if let Some(r) = &a.resume {
            match std::fs::metadata(r) {
                Ok(m) if m.is_file() => {}
                Ok(_) => return Err(Error::Invalid(format!("--resume: {}: not a file", r.display())).into()),
                Err(e) => return Err(Error::Invalid(format!("--resume: {}: {e}", r.display())).into()),
            }
        }
        check_outputs(&outputs)?;
        if let Some(c) = &ckpt {
            check_outputs_raw(c).map_err(|e| Error::Invalid(format!("--checkpoint: {e}")))?;
            if outputs.iter().any(|o| o == c) {
                return Err(Error::Invalid(format!("--checkpoint: {}: the same file as an output image", c.display())).into());
            }
            // a new render must not replace the saved state of another one
            if a.resume.as_ref() != Some(c) && c.exists() {
                return Err(Error::Invalid(format!(
                    "--checkpoint: {0}: already exists; go on with it with --resume {0}, or remove it first",
                    c.display()
                ))
                .into());
            }
        }
        // from here on a first SIGINT / SIGTERM stops the render cleanly
        stop::install();
    }
    // meshes are held against --max-memory before they are parsed, the film after the scene
    let scene = load_scene_with(&src, &LoadOptions { max_memory, film_size: a.size, xml: a.xml.options() })?;
    args::print_warnings(&scene);
    let spec = resolve_spec(&scene, a.integrator.as_deref())?;
    let integrator = Integrator::from_spec(&spec)?;
    let sampler = parse_sampler(scene.sampler, a.sampler.as_deref())?;
    let budget = match (a.spp, a.time) {
        (_, Some(t)) => Budget::Time(t),
        (Some(n), None) => Budget::Spp(n),
        (None, None) => Budget::Spp(scene.spp),
    };
    let budget_asked = budget;
    // adaptive sampling, from the flag or the scene's `[sampler] adaptive`
    let adaptive = a.adaptive.or(scene.adaptive);
    if adaptive.is_some() {
        for (given, flag) in [(a.checkpoint.is_some(), "--checkpoint"), (a.resume.is_some(), "--resume"), (a.part.is_some(), "--part")] {
            if given {
                return Err(Error::Invalid(format!(
                    "{flag}: adaptive sampling (--adaptive, or the scene's `[sampler] adaptive`) makes a film that cannot be continued or split into parts"
                ))
                .into());
            }
        }
    }
    // a part renders samples range.start..range.end: a film holding `range.start` samples
    // (none, in fact) taken on to `range.end`
    let part_range = match a.part {
        Some(p) => Some(part_plan(p, budget, sampler, &scene.filter, &a, &outputs)?),
        None => None,
    };
    let budget = match &part_range {
        Some(r) => Budget::Spp(r.end),
        None => budget,
    };
    let settings = RenderSettings { budget, threads: a.threads, seed: a.seed, sampler, adaptive };
    mcrt::render::validate(&settings)?;
    let aov_set = AovSet::parse(&a.aov)?;
    aov_set.check(&integrator)?;

    if let Some((x, y, i)) = debug {
        let (text, _) = mcrt::debug::debug_sample(&scene, &integrator, &settings, x, y, i)?;
        print!("{text}");
        return Ok(());
    }
    check_memory(&src, scene.width, scene.height, aov_set, settings.adaptive.is_some(), max_memory)?;

    let identity = match ckpt.is_some() || part_range.is_some() {
        true => Some(RenderIdentity::new(&scene, checkpoint::scene_fingerprint(&src, &scene)?, &spec, &integrator, &settings)),
        false => None,
    };
    let (mut film, from) = match (&a.resume, &identity) {
        (Some(r), Some(id)) => {
            let shown = r.display();
            let info = checkpoint::verify(r).map_err(|e| Error::Invalid(format!("--resume: {e}")))?;
            if let Some(diff) = info.identity.difference(id) {
                let diff = diff.render(&|s| args::flag(s).to_string());
                return Err(Error::Invalid(format!("--resume: {shown}: {diff}")).into());
            }
            if let Budget::Spp(n) = budget {
                if n < info.state.spp {
                    let flag = if a.spp.is_some() { "--spp" } else { "--spp (the scene's sampler.spp)" };
                    return Err(Error::Invalid(format!(
                        "{flag}: the checkpoint {shown} already holds {} samples per pixel, more than the {n} asked for",
                        info.state.spp
                    ))
                    .into());
                }
            }
            if let Some(range) = &part_range {
                crate::part::check_resumed(r, range, &info.state)?;
            }
            let first = part_range.as_ref().map_or(0, |r| r.start);
            let film = checkpoint::read_film_from(r, &info, first).map_err(|e| match &part_range {
                // a film of other samples (another part's, a whole render's) is not damaged
                Some(range) if checkpoint::read_film(r, &info).is_ok() => Error::Invalid(format!(
                    "--resume: {shown}: holds samples 0..{} of every pixel, not {}..{} of this part: the checkpoint of another part or render",
                    info.state.spp, range.start, info.state.spp
                )),
                _ => Error::Invalid(format!("--resume: {e}")),
            })?;
            (film, info.state)
        }
        _ => (Film::new(scene.width, scene.height), Resume { spp: part_range.as_ref().map_or(0, |r| r.start), ..Default::default() }),
    };
    // temporary files of an earlier run that was killed while it wrote them
    let aov_pngs: Vec<PathBuf> = outputs
        .iter()
        .filter(|o| ImageFormat::from_path(o).ok() == Some(ImageFormat::Png))
        .flat_map(|o| aov_set.kinds().into_iter().map(|k| aov::png_path(o, k)))
        .collect();
    for p in outputs.iter().chain(&aov_pngs).chain(&ckpt) {
        checkpoint::remove_stale_temps(p);
    }

    // the worker threads of the colour render and the AOV pass
    let workers = Workers::new(settings.threads)?;
    // 'static, so that the signal handler can never see it freed
    let control: &'static RenderControl = Box::leak(Box::default());
    stop::cancels(&control.cancel);
    let done = AtomicBool::new(false);
    let pixels = film.pixels.len() as u64;
    let mut last_save = Instant::now();
    let mut save = |film: &Film, stats: &RenderStats| {
        let (Some(path), Some(id)) = (&ckpt, &identity) else { return };
        if last_save.elapsed().as_secs_f64() < every {
            return;
        }
        if let Err(e) = checkpoint::write(path, id, &stats.resume(), film) {
            eprintln!("warning: {e} (the render goes on; the last checkpoint written is kept)");
        }
        last_save = Instant::now();
    };
    let stats = std::thread::scope(|s| {
        s.spawn(|| progress::watch(control, &done, budget, pixels, from.spp));
        let r = render_with(&workers, &scene, &integrator, &settings, &mut film, &from, control, &mut save);
        done.store(true, Ordering::Relaxed);
        r
    })?;

    // the checkpoint first: it is what lets a render go on
    let mut written = Written { outputs: Vec::new(), checkpoint: None, first_error: None };
    if let (Some(path), Some(id)) = (&ckpt, &identity) {
        match checkpoint::write(path, id, &stats.resume(), &film) {
            Ok(_) => written.checkpoint = Some(path.display().to_string()),
            Err(e) => written.first_error = Some(e),
        }
    }
    // the AOVs only for a render that ran to its end: a stopped one should exit promptly
    let mut aov_dropped = false;
    let t_aov = Instant::now();
    let aovs = if aov_set.is_empty() || stats.cancelled || stats.spp == 0 {
        None
    } else {
        let r = aov::render_aovs(&workers, &scene, &integrator, &settings, aov_set, stats.spp, control)?;
        aov_dropped = r.is_none();
        r
    };
    let aov_seconds = t_aov.elapsed().as_secs_f64();
    let part_info = match (a.part, &part_range, &identity) {
        (Some((index, parts)), Some(r), Some(id)) => Some(PartInfo {
            index,
            parts,
            spp: match budget_asked {
                Budget::Spp(n) => n,
                Budget::Time(_) => unreachable!("refused by part_plan"),
            },
            samples: r.start..stats.spp,
            identity: crate::part::identity_fields(id),
        }),
        _ => None,
    };
    let held = stats.spp - part_range.as_ref().map_or(0, |r| r.start);
    if held > 0 {
        write_images(&outputs, &film, scene.alpha, aovs.as_ref(), a.exposure, stats.spp, part_info.as_ref(), &mut written);
    }
    let signal = stop::received().filter(|_| stats.cancelled || aov_dropped);
    if !a.quiet {
        let mut line = format!("{}: {} spp", scene.name, stats.spp);
        if let Some(p) = &part_info {
            line = format!("{}: {}", scene.name, p.label());
        }
        if let Some(sig) = signal.filter(|_| stats.cancelled) {
            let asked = match budget {
                Budget::Spp(n) => format!("{n} spp"),
                Budget::Time(t) => format!("{t} s"),
            };
            line += &format!(" (stopped by {} before the {asked} asked for)", stop::name(sig));
        }
        line += &format!(
            ", {}x{}, {:.2} s, {:.2} Msamples/s, {:.2} Mrays/s, {:.1} rays/sample, integrator {}",
            film.width,
            film.height,
            stats.seconds,
            stats.msamples_per_s(),
            stats.mrays_per_s(),
            stats.rays as f64 / stats.samples.max(1) as f64,
            spec.name
        );
        if a.resume.is_some() && from.spp > 0 {
            line += &format!(", resumed at {} spp", from.spp);
        }
        if let Some(pilot) = settings.adaptive {
            let (lo, hi) = film.pixels.iter().fold((u64::MAX, 0), |(lo, hi), p| (lo.min(p.count), hi.max(p.count)));
            line += &format!(", adaptive after a {pilot}-spp pilot ({lo} to {hi} spp in a pixel)");
        }
        if !aov_set.is_empty() {
            let names: Vec<&str> = aov_set.kinds().iter().map(|k| k.name()).collect();
            match (&aovs, signal) {
                (Some(_), _) => line += &format!(", AOVs {} in {aov_seconds:.2} s more", names.join(",")),
                (None, Some(sig)) => line += &format!(", AOVs skipped (stopped by {})", stop::name(sig)),
                (None, None) => line += ", AOVs skipped (no whole pass)",
            }
        }
        if stats.bad_samples > 0 {
            let first: Vec<String> = stats.first_bad.iter().map(|b| format!("({},{}) #{}", b.x, b.y, b.index)).collect();
            line += &format!(
                ", {} bad samples (NaN/inf/negative, set to 0; first by sample index: {}; see --debug-sample X,Y,I)",
                stats.bad_samples,
                first.join(" ")
            );
        }
        let mut to = written.outputs.clone();
        if held == 0 {
            to.push("no image (no whole pass)".into());
        }
        if let Some(c) = &written.checkpoint {
            to.push(format!("checkpoint {c}"));
        }
        if to.is_empty() {
            to.push("nothing written".into());
        }
        println!("{line} -> {}", to.join(", "));
    }
    if let Some(e) = written.first_error {
        return Err(e.into());
    }
    if let Some(sig) = signal {
        let _ = std::io::stdout().flush();
        std::process::exit(stop::exit_code(sig));
    }
    Ok(())
}
