//! Rendering helpers shared by the estimator tests.
#![allow(dead_code)]

use mcrt::film::Film;
use mcrt::integrator::{Integrator, IntegratorSpec};
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::sampling::SamplerKind;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;
use mcrt::Scene;

pub fn scene(toml: &str) -> Scene {
    let src = Source { name: "test.toml".into(), text: toml.to_string(), dir: std::env::temp_dir() };
    build_scene(&src).unwrap_or_else(|e| panic!("{e}"))
}

/// A spec from the shorthand `name:key=value,…` (the CLI's `-i` form), built as the scene
/// table `type = "name"`, `key = value` would be: values that read as TOML values are taken
/// as such, others as strings.
pub fn spec(text: &str) -> IntegratorSpec {
    let (name, rest) = text.split_once(':').unwrap_or((text, ""));
    let mut table = toml::Table::new();
    table.insert("type".into(), toml::Value::String(name.into()));
    for kv in rest.split(',').filter(|kv| !kv.is_empty()) {
        let (k, v) = kv.split_once('=').unwrap_or_else(|| panic!("{text}: {kv} is not key=value"));
        let value = v.parse::<toml::Value>().unwrap_or_else(|_| toml::Value::String(v.into()));
        table.insert(k.into(), value);
    }
    IntegratorSpec::from_table(table, format!("test {text}"), Vec::new()).unwrap()
}

/// Renders `scene` with the integrator `spec` (the `-i` syntax) and returns the film.
pub fn render_film(scene: &Scene, spec: &str, spp: u32, seed: u64) -> Film {
    render_film_with(scene, spec, spp, seed, SamplerKind::Independent)
}

/// [`render_film`] with the sampler `sampler`.
pub fn render_film_with(scene: &Scene, spec: &str, spp: u32, seed: u64, sampler: SamplerKind) -> Film {
    render_film_as(scene, spec, &RenderSettings { budget: Budget::Spp(spp), threads: 0, seed, sampler, adaptive: None })
}

/// Renders `scene` with the integrator `spec` and `settings` and returns the film.
pub fn render_film_as(scene: &Scene, spec: &str, settings: &RenderSettings) -> Film {
    let spec = self::spec(spec);
    let integrator = Integrator::from_spec(&spec).unwrap_or_else(|e| panic!("{e}"));
    let mut film = Film::new(scene.width, scene.height);
    render(scene, &integrator, settings, &mut film, 0, &RenderControl::default()).unwrap();
    film
}

/// Image mean of channel 0 and its standard error (pixels are independent, so the variance
/// of the image mean is the sum of the pixels' variances of the mean over N²).
pub fn mean_and_se(film: &Film) -> (f64, f64) {
    let n = film.pixels.len() as f64;
    let m: f64 = film.pixels.iter().map(|p| p.mean()[0]).sum::<f64>() / n;
    let v: f64 = film.pixels.iter().map(|p| p.variance_of_mean()[0]).sum::<f64>() / (n * n);
    (m, v.sqrt())
}

/// Asserts `|mean - expected| <= z_max · se` (or an absolute `tiny` tolerance for estimators
/// with zero variance), with a message naming the case.
pub fn assert_mean(case: &str, mean: f64, se: f64, expected: f64, z_max: f64) {
    let tiny = 1e-5 * expected.abs().max(1e-3);
    let ok = (mean - expected).abs() <= z_max * se + tiny;
    assert!(ok, "{case}: mean {mean} vs expected {expected}, se {se}, z = {:.2}", (mean - expected) / se.max(1e-300));
}

/// Means of channel `c` over `blocks` x `blocks` equal blocks of the film (row by row), each
/// with its standard error from the pixels' variances of the mean (pixels are independent).
pub fn block_means(film: &Film, blocks: usize, c: usize) -> Vec<(f64, f64)> {
    let (w, h) = (film.width as usize, film.height as usize);
    let (bw, bh) = (w / blocks, h / blocks);
    let mut out = Vec::new();
    for by in 0..blocks {
        for bx in 0..blocks {
            let (mut m, mut v) = (0.0, 0.0);
            for y in by * bh..(by + 1) * bh {
                for x in bx * bw..(bx + 1) * bw {
                    let p = &film.pixels[y * w + x];
                    m += p.mean()[c];
                    v += p.variance_of_mean()[c];
                }
            }
            let n = (bw * bh) as f64;
            out.push((m / n, v.sqrt() / n));
        }
    }
    out
}

#[allow(unused_imports)]
pub use testkit::z_sidak;

/// The camera and film of the small scenes the builder's tests write: 8 x 8 pixels, looking
/// down -z from (0, 0, 5).
pub const SMALL_CAMERA: &str = r#"
[camera]
origin = [0, 0, 5]
target = [0, 0, 0]
up = [0, 1, 0]
[film]
width = 8
height = 8
"#;

/// [`SMALL_CAMERA`] and then `body`, built as the file `t.toml` in `dir` (where its files are
/// found); an error as its one line.
pub fn build_small(dir: &std::path::Path, body: &str) -> Result<Scene, String> {
    let text = format!("{SMALL_CAMERA}{body}\n");
    build_scene(&Source { name: "t.toml".into(), text, dir: dir.to_path_buf() }).map_err(|e| e.to_string())
}
