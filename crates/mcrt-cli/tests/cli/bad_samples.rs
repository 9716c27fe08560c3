//! Bad samples (NaN, infinite or negative values) never reach the film: they are counted,
//! the first ones are named by pixel and sample index, the same for any thread count or pass
//! split, and `--debug-sample` recomputes any sample exactly as the render took it.

use crate::common;

use common::Dir;
use mcrt::bsdf::{Bsdf, Diffuse};
use mcrt::debug::debug_sample;
use mcrt::film::Film;
use mcrt::integrator::Integrator;
use mcrt::math::Rgb;
use mcrt::render::{render, render_with, BadSample, Budget, RenderControl, RenderSettings, RenderStats, Resume, Workers};
use mcrt::sampling::SamplerKind;
use mcrt::scene::load::Source;
use mcrt::Scene;

/// The Cornell box at `size × size`, with the light's radiance replaced by `radiance`.
fn cornell(size: u32, radiance: Option<&str>) -> String {
    let mut t = common::cornell_toml(size);
    if let Some(r) = radiance {
        let start = t.find("emitter = { radiance = ").expect("the light");
        let end = start + t[start..].find('}').unwrap() + 1;
        t.replace_range(start..end, &format!("emitter = {{ radiance = {r} }}"));
    }
    t
}

fn scene_of(text: &str) -> (Scene, Integrator) {
    let src = Source { name: "test.toml".into(), text: text.into(), dir: ".".into() };
    let scene = mcrt::scene::build::build_scene(&src).unwrap();
    let integrator = Integrator::from_spec(scene.integrator.as_ref().unwrap()).unwrap();
    (scene, integrator)
}

fn settings(spp: u32, threads: usize, sampler: SamplerKind) -> RenderSettings {
    RenderSettings { budget: Budget::Spp(spp), threads, seed: 5, sampler, adaptive: None }
}

/// A white wall whose reflectance is NaN: every path that reaches it gives a NaN sample,
/// the others are fine.
fn nan_wall_scene() -> (Scene, Integrator) {
    let (mut scene, integrator) = scene_of(&cornell(24, None));
    let wall = scene.shapes.iter().position(|s| s.name == "red-wall").expect("a red wall");
    let m = scene.shapes[wall].material as usize;
    scene.materials[m].bsdf = Bsdf::Diffuse(Diffuse { reflectance: Rgb::new(0.5, f32::NAN, 0.5) });
    (scene, integrator)
}

fn run(scene: &Scene, integrator: &Integrator, s: &RenderSettings, film: &mut Film, from: &Resume) -> RenderStats {
    let workers = Workers::new(s.threads).unwrap();
    render_with(&workers, scene, integrator, s, film, from, &RenderControl::default(), &mut |_, _| {}).unwrap()
}

#[test]
fn nan_samples_are_kept_off_the_film_and_named() {
    let (scene, integrator) = nan_wall_scene();
    let mut film = Film::new(scene.width, scene.height);
    let stats = run(&scene, &integrator, &settings(8, 2, SamplerKind::Independent), &mut film, &Resume::default());
    assert!(stats.bad_samples > 10, "the NaN wall must give bad samples: {}", stats.bad_samples);
    assert!(stats.bad_samples < stats.samples / 2, "only paths reaching the wall are bad");
    assert!(film.pixels.iter().all(|p| p.count == 8 && p.sum.iter().chain(&p.sum_sq).all(|v| v.is_finite())));
    assert!(film.mean_rgb().iter().all(|v| v.is_finite()) && film.variance_rgb().iter().all(|v| v.is_finite()));
    let key = |b: &BadSample| (b.index, b.y, b.x);
    assert_eq!(stats.first_bad.len(), 8);
    assert!(stats.first_bad.windows(2).all(|w| key(&w[0]) < key(&w[1])), "{:?}", stats.first_bad);
    // each one named really is bad when computed again, and `--debug-sample` says so
    for b in &stats.first_bad {
        let (text, l) = debug_sample(&scene, &integrator, &settings(8, 1, SamplerKind::Independent), b.x, b.y, b.index).unwrap();
        assert!(!l.is_valid_sample(), "{b:?}: {l:?}");
        assert!(text.contains("is a bad sample"), "{text}");
    }

    // the same count and list with one thread, and when the render is split and resumed
    let mut one = Film::new(scene.width, scene.height);
    let single = run(&scene, &integrator, &settings(8, 1, SamplerKind::Independent), &mut one, &Resume::default());
    assert_eq!((single.bad_samples, &single.first_bad), (stats.bad_samples, &stats.first_bad));
    let mut split = Film::new(scene.width, scene.height);
    let half = run(&scene, &integrator, &settings(3, 2, SamplerKind::Independent), &mut split, &Resume::default());
    let rest = run(&scene, &integrator, &settings(8, 1, SamplerKind::Independent), &mut split, &half.resume());
    assert_eq!((rest.bad_samples, &rest.first_bad), (stats.bad_samples, &stats.first_bad));
    assert_eq!(split, film);
}

#[test]
fn debug_sample_gives_the_value_the_render_took() {
    let (scene, integrator) = scene_of(&cornell(16, None));
    let s = settings(16, 1, SamplerKind::Independent);
    for (x, y, i) in [(0, 0, 0), (8, 8, 3), (15, 2, 15), (3, 12, 7), (8, 1, 0)] {
        // a film holding sample i alone: its sum is the sample's value
        let mut film = Film::new(scene.width, scene.height);
        render(&scene, &integrator, &RenderSettings { budget: Budget::Spp(i + 1), ..s.clone() }, &mut film, i, &RenderControl::default())
            .unwrap();
        let p = film.pixels[(y * scene.width + x) as usize];
        let (text, l) = debug_sample(&scene, &integrator, &s, x, y, i).unwrap();
        assert_eq!([l.r as f64, l.g as f64, l.b as f64], p.sum, "({x}, {y}) #{i}\n{text}");
        assert!(text.contains("camera ray") && text.contains("L = "), "{text}");
    }
    // the stratified sampler: its strata depend on the spp planned, which --debug-sample takes
    // from the same flags
    let st = settings(4, 1, SamplerKind::Stratified);
    let mut film = Film::new(scene.width, scene.height);
    render(&scene, &integrator, &st, &mut film, 0, &RenderControl::default()).unwrap();
    let (x, y) = (5, 9);
    let sum: Vec<f64> = (0..4)
        .map(|i| debug_sample(&scene, &integrator, &st, x, y, i).unwrap().1)
        .fold(vec![0.0; 3], |acc, l| vec![acc[0] + l.r as f64, acc[1] + l.g as f64, acc[2] + l.b as f64]);
    assert_eq!(sum, film.pixels[(y * scene.width + x) as usize].sum.to_vec());
}

#[test]
fn summary_names_bad_samples_and_debug_sample_shows_the_path() {
    let dir = Dir::new();
    // a light at the largest f32 radiance: a path that adds light twice overflows to inf
    dir.write("hot.toml", cornell(16, Some("3.4e38")));
    let out = dir.ok(&["render", "hot.toml", "--spp", "16", "-o", "hot.exr", "--threads", "2"]);
    let at = out.find(" bad samples (NaN/inf/negative, set to 0; first by sample index: ").unwrap_or_else(|| panic!("{out}"));
    let count: u64 = out[..at].rsplit(' ').next().unwrap().parse().unwrap();
    assert!(count > 0);
    let tail = &out[at + " bad samples (NaN/inf/negative, set to 0; first by sample index: ".len()..];
    let list: Vec<&str> = tail[..tail.find(';').unwrap()].split(' ').collect();
    // `(x,y) #i` pairs
    let first: Vec<(u32, u32, u32)> = list
        .chunks(2)
        .map(|c| {
            let (x, y) = c[0].trim_matches(|ch| ch == '(' || ch == ')').split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap(), c[1].trim_start_matches('#').parse().unwrap())
        })
        .collect();
    assert!(!first.is_empty() && first.len() <= 8, "{out}");
    // the colour stays finite (the variance layer, in f32, may not: squares of 3.4e38)
    let img = mcrt::image::read_exr_channels(&dir.file("hot.exr")).unwrap();
    for c in ["R", "G", "B"] {
        assert!(img.get(c).unwrap().iter().all(|x| x.is_finite()), "channel {c}");
    }
    // one thread names the same ones
    let out1 = dir.ok(&["render", "hot.toml", "--spp", "16", "-o", "hot1.exr", "--threads", "1"]);
    assert_eq!(
        out1[out1.find(" bad samples").unwrap()..out1.find(" -> ").unwrap()],
        out[out.find(" bad samples").unwrap()..out.find(" -> ").unwrap()]
    );

    let (x, y, i) = first[0];
    let spec = format!("{x},{y},{i}");
    let text = dir.ok(&["render", "hot.toml", "--spp", "16", "--debug-sample", &spec]);
    assert!(text.starts_with(&format!("sample {i} of pixel ({x}, {y}) of cornell, seed 0, independent sampler\n")), "{text}");
    for needle in [
        "camera ray",
        "vertex 1: shape",
        "emission of light 0",
        "  bsdf: Diffuse(",
        "bsdf sample: lobe Diffuse, direction",
        "pdf = ",
        "roulette q = ",
        "path ends: ",
    ] {
        assert!(text.contains(needle), "`{needle}` in\n{text}");
    }
    assert!(text.contains("light sample: "), "{text}");
    assert!(text.contains("MIS weight = "), "{text}");
    assert!(text.trim_end().ends_with("is a bad sample (NaN, infinite or negative): the film gets 0 instead"), "{text}");
    // no file is written
    let names = dir.names();
    assert_eq!(names.len(), 3, "{names:?}");

    // out of range
    for (bad, needle) in [
        ("16,0,0", "outside the 16x16 film"),
        ("0,0,16", "not below the 16 samples"),
        ("1,2", "expected X,Y,I"),
        ("a,b,c", "expected X,Y,I"),
    ] {
        let msg = dir.fails(&["render", "hot.toml", "--spp", "16", "--debug-sample", bad], &[needle]);
        assert!(msg.starts_with("--debug-sample: "), "{bad}: {msg}");
    }
}

#[test]
fn debug_sample_of_other_integrators_prints_the_value() {
    let dir = Dir::new();
    let text = dir.ok(&["render", "cornell", "--spp", "4", "-i", "direct", "--debug-sample", "128,128,2"]);
    assert!(text.contains("vertex by vertex only for the path integrator") && text.contains("(added to the film)"), "{text}");
}
