//! The built-in scenes and the files in `scenes/`: each built-in is the text of its file and
//! renders bit for bit like it, every scene loads and renders to a valid image, and the
//! scenes show what docs/estimators.md ("Which estimator where") says they show.
//!
//! Renders are small (64 pixels wide, or 1 to 8 samples per pixel at the scene's own size),
//! so the whole file takes a few seconds in release mode, and ten more for the 1024 samples
//! per pixel with which distribution and path tracing are compared at five depths.

use crate::common;

use mcrt::film::Film;
use mcrt::integrator::{Integrator, IntegratorSpec};
use mcrt::render::{render, Budget, RenderControl, RenderSettings, RenderStats};
use mcrt::sampling::SamplerKind;
use mcrt::scene::build::build_scene;
use mcrt::scene::builtin::BUILTINS;
use mcrt::scene::load::Source;
use mcrt::scene::{load_scene, SceneSource};
use mcrt::Scene;
use std::path::{Path, PathBuf};

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// The file a built-in is compiled from: `scenes/NAME.toml`.
fn file_of(name: &str) -> PathBuf {
    scenes_dir().join(format!("{name}.toml"))
}

/// Every `*.toml` in `scenes/`, sorted.
fn scene_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .expect("read scenes/")
        .map(|e| e.expect("entry of scenes/").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// The scene's own integrator, or the default (`path`) when it names none.
fn own_integrator(scene: &Scene) -> Integrator {
    let spec = scene.integrator.clone().unwrap_or_else(|| IntegratorSpec {
        name: "path".into(),
        options: Default::default(),
        origin: "default".into(),
        option_origins: Vec::new(),
    });
    Integrator::from_spec(&spec).unwrap_or_else(|e| panic!("{}: {e}", scene.name))
}

fn integrator(spec: &str) -> Integrator {
    Integrator::from_spec(&common::spec(spec)).unwrap_or_else(|e| panic!("{spec}: {e}"))
}

fn render_film(scene: &Scene, integrator: &Integrator, spp: u32, seed: u64) -> (Film, RenderStats) {
    let settings = RenderSettings { budget: Budget::Spp(spp), threads: 0, seed, sampler: SamplerKind::Independent, adaptive: None };
    let mut film = Film::new(scene.width, scene.height);
    let stats = render(scene, integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();
    assert_eq!(stats.spp, spp);
    (film, stats)
}

/// `text` with its film made `width` pixels wide (the height keeps the aspect ratio), built
/// as if it were the file `name` in `dir` (so that relative mesh paths resolve).
fn shrunk(name: &str, text: &str, dir: &Path, width: u32) -> Scene {
    let mut t: toml::Table = text.parse().unwrap_or_else(|e| panic!("{name}: {e}"));
    let (w, h) = match t.get("film").and_then(|f| f.as_table()) {
        Some(f) => (f["width"].as_integer().unwrap(), f["height"].as_integer().unwrap()),
        None => (256, 256),
    };
    let height = (h * width as i64 / w).max(1);
    let mut film = toml::Table::new();
    film.insert("width".into(), toml::Value::Integer(width as i64));
    film.insert("height".into(), toml::Value::Integer(height));
    t.insert("film".into(), toml::Value::Table(film));
    let src = Source { name: name.to_string(), text: toml::to_string(&t).unwrap(), dir: dir.to_path_buf() };
    build_scene(&src).unwrap_or_else(|e| panic!("{e}"))
}

/// Every pixel finite and non-negative, no sample rejected as NaN or infinite, and some light.
fn assert_valid_image(what: &str, film: &Film, stats: &RenderStats) {
    assert_eq!(stats.bad_samples, 0, "{what}: {} samples were NaN, infinite or negative", stats.bad_samples);
    for (i, p) in film.pixels.iter().enumerate() {
        let m = p.mean();
        assert!(m.iter().all(|c| c.is_finite() && *c >= 0.0), "{what}: pixel {i} is {m:?}");
    }
    let means = film.channel_means();
    assert!(means.iter().sum::<f64>() > 1e-3, "{what}: the image is black, channel means {means:?}");
}

fn assert_same_bits(a: &Film, b: &Film, what: &str) {
    assert_eq!((a.width, a.height), (b.width, b.height), "{what}: sizes differ");
    for (i, (p, q)) in a.pixels.iter().zip(&b.pixels).enumerate() {
        let bits = |p: &mcrt::film::PixelSums| p.sum.iter().chain(&p.sum_sq).map(|v| v.to_bits()).collect::<Vec<_>>();
        assert!(bits(p) == bits(q) && p.count == q.count, "{what}: pixel {i} differs: {p:?} vs {q:?}");
    }
}

#[test]
fn every_builtin_is_the_text_of_its_file() {
    for b in BUILTINS {
        let path = file_of(b.name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("built-in {}: {}: {e}", b.name, path.display()));
        assert!(text == b.toml, "built-in {} is not the text of {}", b.name, path.display());
        assert!(!b.summary.is_empty() && !b.summary.contains('\n'), "built-in {}: the summary must be one line", b.name);
    }
    let mut names: Vec<&str> = BUILTINS.iter().map(|b| b.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), BUILTINS.len(), "two built-ins have the same name");
}

#[test]
fn every_builtin_renders_bit_identically_to_its_file() {
    for b in BUILTINS {
        let builtin = load_scene(&SceneSource::Builtin(b.name)).unwrap_or_else(|e| panic!("{e}"));
        let file = load_scene(&SceneSource::File(file_of(b.name))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(builtin.name, b.name, "the scene's `name` is its built-in name");
        assert_eq!(builtin.source_hash, file.source_hash);
        let (a, sa) = render_film(&builtin, &own_integrator(&builtin), 1, 11);
        assert_valid_image(b.name, &a, &sa);
        let (f, _) = render_film(&file, &own_integrator(&file), 1, 11);
        assert_same_bits(&a, &f, &format!("built-in {} vs its file", b.name));
    }
}

#[test]
fn every_builtin_and_scene_file_renders_a_valid_image() {
    let mut checked = 0;
    for b in BUILTINS {
        let scene = shrunk(&format!("builtin:{}", b.name), b.toml, Path::new("."), 64);
        let (film, stats) = render_film(&scene, &own_integrator(&scene), 4, 1);
        assert_valid_image(&format!("built-in {}", b.name), &film, &stats);
        checked += 1;
    }
    for path in scene_files() {
        let source = Source::from_file(&path).unwrap();
        let scene = shrunk(&source.name, &source.text, &source.dir, 64);
        let (film, stats) = render_film(&scene, &own_integrator(&scene), 4, 1);
        assert_valid_image(&path.display().to_string(), &film, &stats);
        checked += 1;
    }
    assert!(checked >= 2 * BUILTINS.len(), "only {checked} scenes were found");
}

/// Sum over the pixels of `rect` (x0, y0, x1, y1; ends excluded) of the variance of the
/// pixel mean, all channels.
fn variance_in(film: &Film, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> f64 {
    let mut v = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            v += film.pixels[(y * film.width + x) as usize].variance_of_mean().iter().sum::<f64>();
        }
    }
    v
}

fn mean_in(film: &Film, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> f64 {
    let mut m = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            m += film.pixels[(y * film.width + x) as usize].mean().iter().sum::<f64>();
        }
    }
    m / ((x1 - x0) * (y1 - y0) * 3) as f64
}

#[test]
fn a_point_light_is_found_by_light_sampling_only() {
    let scene = shrunk("builtin:cornell-point", mcrt::scene::builtin::find("cornell-point").unwrap().toml, Path::new("."), 32);
    for spec in ["path:lighting=implicit", "direct:strategy=bsdf"] {
        let (film, stats) = render_film(&scene, &integrator(spec), 4, 2);
        assert_eq!(stats.bad_samples, 0);
        assert!(film.pixels.iter().all(|p| p.sum == [0.0; 3]), "{spec}: cornell-point is not black");
    }
    for spec in ["path:lighting=nee", "path:lighting=mis"] {
        let (film, stats) = render_film(&scene, &integrator(spec), 4, 2);
        assert_valid_image(spec, &film, &stats);
    }
}

/// On veach-mis (384 x 256), at the same number of samples: light sampling is far noisier than
/// MIS in the reflection of the largest light in the sharpest plate, BSDF sampling far noisier
/// in the reflection of the smallest light in the roughest plate, and each is about as good as
/// MIS where the other one fails. The rectangles are those reflections in the scene's image.
#[test]
fn veach_mis_each_technique_fails_where_the_other_is_good() {
    let scene = load_scene(&SceneSource::Builtin("veach-mis")).unwrap();
    assert_eq!((scene.width, scene.height), (384, 256));
    let large_in_sharp = (275, 112, 325, 132);
    let small_in_rough = (65, 196, 100, 216);
    let spp = 8;
    let (light, _) = render_film(&scene, &integrator("direct:strategy=light"), spp, 3);
    let (bsdf, _) = render_film(&scene, &integrator("direct:strategy=bsdf"), spp, 3);
    let (mis, _) = render_film(&scene, &integrator("direct:strategy=mis"), spp, 3);
    for (rect, what) in [(large_in_sharp, "largest light in the sharpest plate"), (small_in_rough, "smallest light in the roughest plate")]
    {
        assert!(mean_in(&mis, rect) > 0.1, "{what}: the rectangle misses the highlight (mean {})", mean_in(&mis, rect));
    }
    let v = |f: &Film, r| variance_in(f, r);
    let (l1, b1, m1) = (v(&light, large_in_sharp), v(&bsdf, large_in_sharp), v(&mis, large_in_sharp));
    let (l4, b4, m4) = (v(&light, small_in_rough), v(&bsdf, small_in_rough), v(&mis, small_in_rough));
    assert!(l1 > 10.0 * m1, "largest light in the sharpest plate: light {l1:.3e} vs mis {m1:.3e}");
    assert!(b1 < 2.0 * m1, "largest light in the sharpest plate: bsdf {b1:.3e} vs mis {m1:.3e}");
    assert!(b4 > 10.0 * m4, "smallest light in the roughest plate: bsdf {b4:.3e} vs mis {m4:.3e}");
    assert!(l4 < 2.0 * m4, "smallest light in the roughest plate: light {l4:.3e} vs mis {m4:.3e}");
}

/// Under a constant sky seen through an opening, BSDF sampling (implicit lighting) is less
/// noisy than light sampling of the background (next-event estimation), image-wide.
#[test]
fn cornell_background_favours_bsdf_sampling() {
    let scene = shrunk("builtin:cornell-background", mcrt::scene::builtin::find("cornell-background").unwrap().toml, Path::new("."), 64);
    let all = (0, 0, scene.width, scene.height);
    let (implicit, _) = render_film(&scene, &integrator("path:lighting=implicit"), 8, 4);
    let (nee, _) = render_film(&scene, &integrator("path:lighting=nee"), 8, 4);
    let (vi, vn) = (variance_in(&implicit, all), variance_in(&nee, all));
    assert!(vn > 1.5 * vi, "nee {vn:.3e} vs implicit {vi:.3e}");
}

/// On cornell-glossy (256 x 256), in the glossy reflection of the light along the top of the
/// back wall, next-event estimation is much noisier than BSDF sampling (implicit) and MIS.
#[test]
fn cornell_glossy_light_sampling_is_noisy_in_the_reflection() {
    let scene = load_scene(&SceneSource::Builtin("cornell-glossy")).unwrap();
    assert_eq!((scene.width, scene.height), (256, 256));
    let reflection = (70, 60, 180, 80);
    let var = |lighting: &str| {
        let (film, _) = render_film(&scene, &integrator(&format!("path:lighting={lighting}")), 8, 5);
        (variance_in(&film, reflection), mean_in(&film, reflection))
    };
    let ((vi, _), (vn, _), (vm, mean)) = (var("implicit"), var("nee"), var("mis"));
    assert!(mean > 0.2, "the rectangle misses the reflection (mean {mean})");
    assert!(vn > 3.0 * vm && vn > 2.0 * vi, "nee {vn:.3e} vs implicit {vi:.3e} and mis {vm:.3e}");
}

/// A light 1/10 as wide and deep as cornell's: BSDF sampling (implicit) almost never hits it,
/// next-event estimation always aims at it. (The top of the image is left out: the pixels that
/// the light itself covers in part are as noisy for both.)
#[test]
fn cornell_small_light_defeats_implicit_lighting() {
    let scene = shrunk("builtin:cornell-small-light", mcrt::scene::builtin::find("cornell-small-light").unwrap().toml, Path::new("."), 64);
    let all = (0, scene.height / 4, scene.width, scene.height);
    let (implicit, _) = render_film(&scene, &integrator("path:lighting=implicit"), 8, 6);
    let (nee, _) = render_film(&scene, &integrator("path:lighting=nee"), 8, 6);
    let (vi, vn) = (variance_in(&implicit, all), variance_in(&nee, all));
    assert!(vi > 100.0 * vn, "implicit {vi:.3e} vs nee {vn:.3e}");
}

/// Per-channel mean of the image and its standard error (pixels are independent, so the
/// variance of the image mean is the sum of the pixels' variances of the mean over N²).
fn image_mean(film: &Film, c: usize) -> (f64, f64) {
    let n = film.pixels.len() as f64;
    let m = film.pixels.iter().map(|p| p.mean()[c]).sum::<f64>() / n;
    let v = film.pixels.iter().map(|p| p.variance_of_mean()[c]).sum::<f64>() / (n * n);
    (m, v.sqrt())
}

/// Distribution ray tracing and path tracing estimate the same series of light transport
/// truncated after `max_depth` segments, also where light arrives through a mirror or glass.
/// A delta BSDF gets no light sample, so emission reached through it has to be traced by
/// both, at the last allowed vertex too (at max_depth = 2 the light seen in the mirror).
///
/// The statistic: for each max_depth from 1 to 5 and each channel, the difference Δ of the
/// two image means, `z = Δ / √(se_d² + se_p²)` with each standard error from the per-pixel
/// sample variances. Each image mean averages 64 x 64 pixels × 1024 independent samples of its
/// estimator (the two renders have different seeds), so z is close to a standard normal when
/// the means agree; the bound is Šidák-corrected over the 15 tests at family-wise α = 1e-5
/// (|z| < 4.97), so a fixed seed that passes is not luck at the edge of the bound. Missing the
/// emission behind a delta bounce at the last vertex is a deficit of about 13 σ at
/// max_depth = 2 and 8 to 11 σ at max_depth = 3 and 4: no seed lets that pass.
#[test]
fn distribution_and_path_agree_through_mirror_and_glass_at_every_depth() {
    let scene = shrunk("builtin:cornell-spheres", mcrt::scene::builtin::find("cornell-spheres").unwrap().toml, Path::new("."), 64);
    const SPP: u32 = 1024;
    let depths = 1..=5;
    let z_max = testkit::z_sidak(1e-5, 3 * depths.clone().count());
    for d in depths {
        let (dist, sd) =
            render_film(&scene, &integrator(&format!("distribution:branching=1,max_depth={d},min_contribution=0")), SPP, 40 + d);
        let (path, sp) = render_film(&scene, &integrator(&format!("path:max_depth={d},rr=off")), SPP, 50 + d);
        assert_eq!((sd.bad_samples, sp.bad_samples), (0, 0), "max_depth={d}: bad samples");
        for c in 0..3 {
            let ((a, sa), (b, sb)) = (image_mean(&dist, c), image_mean(&path, c));
            let z = (a - b) / (sa * sa + sb * sb).sqrt();
            eprintln!("max_depth={d}, channel {c}: distribution {a:.6} ± {sa:.2e}, path {b:.6} ± {sb:.2e}, z = {z:.2}");
            assert!(z.abs() < z_max, "max_depth={d}, channel {c}: distribution {a} vs path {b}, z = {z:.2} (limit {z_max:.2})");
        }
    }
}
