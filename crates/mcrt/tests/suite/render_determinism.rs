//! Images depend on (scene, integrator, sampler, seed, spp) only: not on the number of
//! threads, not on how the samples were split between render calls, and not on whether the
//! scene came from a file or from the built-in copy of it. Films are compared bit for bit
//! (every sum, sum of squares and count of every pixel).
//!
//! The built-in Cornell box at 4 spp (256 x 256, path tracer with max_depth 8) keeps each
//! render well under a second in release mode.
//!
//! The EXR written from a film is the same bytes every time too (its tiles are compressed in
//! parallel, and the file must not depend on which finishes first).

use mcrt::film::{Film, PixelSums};
use mcrt::integrator::Integrator;
use mcrt::render::{render, Budget, RenderControl, RenderSettings, RenderStats};
use mcrt::sampling::SamplerKind;
use mcrt::scene::{load_scene, SceneSource};
use mcrt::Scene;
use std::path::PathBuf;

const SPP: u32 = 4;

fn cornell_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell.toml")
}

fn load(src: &SceneSource) -> (Scene, Integrator) {
    let scene = load_scene(src).unwrap_or_else(|e| panic!("loading {src:?}: {e}"));
    let integrator = Integrator::from_spec(scene.integrator.as_ref().expect("the Cornell box names its integrator")).unwrap();
    (scene, integrator)
}

/// How a render is run, besides the scene and the sample range.
#[derive(Clone, Copy)]
struct Job {
    threads: usize,
    seed: u64,
    sampler: SamplerKind,
}

/// Renders samples `start..end` of every pixel into `film`.
fn render_into(scene: &Scene, integrator: &Integrator, film: &mut Film, start: u32, end: u32, job: Job) -> RenderStats {
    let settings = RenderSettings { budget: Budget::Spp(end), threads: job.threads, seed: job.seed, sampler: job.sampler, adaptive: None };
    let stats = render(scene, integrator, &settings, film, start, &RenderControl::default()).unwrap();
    assert_eq!(stats.spp, end);
    assert!(!stats.cancelled);
    stats
}

fn render_new(scene: &Scene, integrator: &Integrator, job: Job) -> Film {
    let mut film = Film::new(scene.width, scene.height);
    render_into(scene, integrator, &mut film, 0, SPP, job);
    film
}

fn job(threads: usize, seed: u64, sampler: SamplerKind) -> Job {
    Job { threads, seed, sampler }
}

/// Every number a pixel holds, as bits.
fn pixel_bits(p: &PixelSums) -> Vec<u64> {
    p.sum.iter().chain(&p.sum_sq).map(|v| v.to_bits()).chain([p.count]).collect()
}

fn bits(f: &Film) -> Vec<u64> {
    f.pixels.iter().flat_map(pixel_bits).collect()
}

fn assert_identical(a: &Film, b: &Film, what: &str) {
    assert_eq!((a.width, a.height), (b.width, b.height), "{what}: sizes differ");
    let differ: Vec<usize> = (0..a.pixels.len()).filter(|&i| pixel_bits(&a.pixels[i]) != pixel_bits(&b.pixels[i])).collect();
    if let Some(&i) = differ.first() {
        let (x, y) = (i as u32 % a.width, i as u32 / a.width);
        panic!("{what}: {} pixels differ, first ({x}, {y}): {:?} vs {:?}", differ.len(), a.pixels[i], b.pixels[i]);
    }
}

/// The comparisons below would pass for a renderer that ignores its input (a black image);
/// these checks make sure the films carry an image and depend on the seed.
fn assert_nontrivial(f: &Film) {
    assert!(f.pixels.iter().all(|p| p.count == SPP as u64), "every pixel holds {SPP} samples");
    let m = f.channel_means();
    assert!(m.iter().all(|&c| c > 0.01), "the image is black: channel means {m:?}");
    let distinct = f.pixels.iter().filter(|p| p.sum != f.pixels[0].sum).count();
    assert!(distinct > f.pixels.len() / 2, "the image is nearly uniform");
}

#[test]
fn thread_count_does_not_change_the_image() {
    let (scene, integrator) = load(&SceneSource::Builtin("cornell"));
    let mut images = Vec::new();
    for sampler in [SamplerKind::Independent, SamplerKind::Stratified, SamplerKind::Sobol, SamplerKind::Pmj] {
        let one = render_new(&scene, &integrator, job(1, 3, sampler));
        assert_nontrivial(&one);
        let two = render_new(&scene, &integrator, job(2, 3, sampler));
        assert_identical(&one, &two, &format!("{}: 1 thread vs 2 threads", sampler.name()));
        let three = render_new(&scene, &integrator, job(3, 3, sampler));
        assert_identical(&one, &three, &format!("{}: 1 thread vs 3 threads", sampler.name()));
        let other_seed = render_new(&scene, &integrator, job(2, 4, sampler));
        assert_ne!(bits(&one), bits(&other_seed), "{}: the seed does not change the image", sampler.name());
        images.push(bits(&one));
    }
    for i in 0..images.len() {
        for j in 0..i {
            assert_ne!(images[i], images[j], "two samplers give the same image");
        }
    }
}

#[test]
fn resumed_render_equals_one_render() {
    let (scene, integrator) = load(&SceneSource::Builtin("cornell"));
    for sampler in [SamplerKind::Independent, SamplerKind::Sobol, SamplerKind::Pmj] {
        let whole = render_new(&scene, &integrator, job(2, 6, sampler));
        assert_nontrivial(&whole);
        let mut film = Film::new(scene.width, scene.height);
        render_into(&scene, &integrator, &mut film, 0, SPP / 2, job(2, 6, sampler));
        assert!(film.pixels.iter().all(|p| p.count == (SPP / 2) as u64));
        assert_ne!(bits(&film), bits(&whole), "half the samples already give the whole image");
        render_into(&scene, &integrator, &mut film, SPP / 2, SPP, job(1, 6, sampler));
        assert_identical(&whole, &film, &format!("{}: 4 spp at once vs 2 + 2 spp", sampler.name()));
    }
}

#[test]
fn builtin_and_file_give_the_same_image() {
    let (builtin, integrator) = load(&SceneSource::Builtin("cornell"));
    let (file, file_integrator) = load(&SceneSource::File(cornell_file()));
    assert_eq!((builtin.width, builtin.height), (file.width, file.height));
    let a = render_new(&builtin, &integrator, job(2, 7, SamplerKind::Independent));
    assert_nontrivial(&a);
    let b = render_new(&file, &file_integrator, job(2, 7, SamplerKind::Independent));
    assert_identical(&a, &b, "built-in vs scenes/cornell.toml");
}

#[test]
fn the_same_film_gives_the_same_exr_bytes() {
    use mcrt::image::{write_image, RenderLayers};
    let (scene, integrator) = load(&SceneSource::Builtin("cornell"));
    let film = render_new(&scene, &integrator, job(2, 3, SamplerKind::Independent));
    let layers = RenderLayers::from_film(&film);
    let dir = tempfile::tempdir().unwrap();
    // 16 tiles of 64x64 per channel, 7 channels: a parallel writer that kept completion order
    // would almost never give the same order five times
    let files: Vec<Vec<u8>> = (0..5)
        .map(|i| {
            let path = dir.path().join(format!("{i}.exr"));
            write_image(&path, &layers.layers(0.0)).unwrap();
            std::fs::read(&path).unwrap()
        })
        .collect();
    assert!(files[0].len() > 10_000);
    for (i, f) in files.iter().enumerate().skip(1) {
        assert!(f == &files[0], "write {i} differs from write 0 in bytes");
    }
}

/// With adaptive sampling a pixel's count depends on the level reached and on the pilot
/// alone, so the image still does not depend on the thread count (which changes how the
/// passes are timed and split); the counts do adapt, and a film cannot be continued.
#[test]
fn adaptive_images_do_not_depend_on_the_threads() {
    let (scene, integrator) = load(&SceneSource::Builtin("cornell"));
    let adaptive = |threads: usize| {
        let settings = RenderSettings { budget: Budget::Spp(8), threads, seed: 3, sampler: SamplerKind::Sobol, adaptive: Some(2) };
        let mut film = Film::new(scene.width, scene.height);
        let stats = render(&scene, &integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();
        assert_eq!(stats.spp, 8);
        film
    };
    let one = adaptive(1);
    let counts: Vec<u64> = one.pixels.iter().map(|p| p.count).collect();
    assert!(counts.iter().all(|&c| c >= 2), "every pixel keeps its pilot");
    assert!(counts.iter().any(|&c| c > 8) && counts.iter().any(|&c| c < 8), "the counts did not adapt");
    let mean = counts.iter().sum::<u64>() as f64 / counts.len() as f64;
    assert!((mean - 8.0).abs() < 0.5, "mean count {mean}, asked 8");
    assert_identical(&one, &adaptive(3), "adaptive: 1 thread vs 3 threads");
    let settings = RenderSettings { budget: Budget::Spp(8), threads: 2, seed: 3, sampler: SamplerKind::Sobol, adaptive: Some(2) };
    let mut film = one.clone();
    let err = render(&scene, &integrator, &settings, &mut film, 8, &RenderControl::default()).unwrap_err();
    assert!(err.to_string().contains("cannot continue a film"), "{err}");
}

/// The render loop takes the counts the allocation gives: the films after the pilot's two
/// halves, seen between passes, make the allocation again, and every pixel of the finished
/// film holds its count at the level reached (a loop that read another pixel's share or
/// another level would give other counts).
#[test]
fn adaptive_counts_are_the_allocation_of_the_pilot() {
    use mcrt::render::adaptive::{Allocation, FirstHalf};
    use mcrt::render::{render_with, Resume, Workers};
    let (scene, integrator) = load(&SceneSource::Builtin("cornell"));
    let pilot = 4;
    let settings = RenderSettings { budget: Budget::Spp(12), threads: 2, seed: 5, sampler: SamplerKind::Sobol, adaptive: Some(pilot) };
    let mut film = Film::new(scene.width, scene.height);
    let (mut half, mut whole) = (None, None);
    let mut seen = |f: &Film, s: &RenderStats| {
        if s.spp == pilot / 2 {
            half = Some(f.pixels.clone());
        } else if s.spp == pilot {
            whole = Some(f.pixels.clone());
        }
    };
    let workers = Workers::new(2).unwrap();
    let stats =
        render_with(&workers, &scene, &integrator, &settings, &mut film, &Resume::default(), &RenderControl::default(), &mut seen).unwrap();
    let (half, whole) = (half.expect("a pass ends at the pilot's half"), whole.expect("a pass ends at the pilot's end"));
    assert!(whole.iter().all(|p| p.count == pilot as u64), "the pilot is uniform");
    let alloc = Allocation::from_pilot(scene.width as usize, &FirstHalf::of(&half), &whole, pilot);
    let level = stats.spp - pilot;
    assert_eq!(level, 8);
    let want: Vec<u64> = (0..film.pixels.len()).map(|i| alloc.count(i, level) as u64).collect();
    let got: Vec<u64> = film.pixels.iter().map(|p| p.count).collect();
    assert_eq!(got, want, "the film's counts are not the allocation's");
    assert_eq!(stats.samples, got.iter().sum::<u64>(), "the samples counted are the samples taken");
    assert!(got.iter().any(|&c| c > 12) && got.iter().any(|&c| c < 12), "the counts did not adapt");
}
