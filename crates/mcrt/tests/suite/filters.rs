//! Reconstruction filters: the box filter keeps each sample in its own pixel with weight 1;
//! a wide filter normalises (a constant scene stays that constant), splats the same film for any
//! number of threads, and a crop window is a window of the whole film.

use mcrt::film::{Film, PixelSums};
use mcrt::integrator::Integrator;
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::scene::{load_scene_with, LoadOptions, SceneSource};
use mcrt::Scene;

use super::common::scene;

fn render_with(scene: &Scene, spp: u32, threads: usize, seed: u64) -> Film {
    let spec = scene.integrator.clone().expect("the scene names its integrator");
    let integrator = Integrator::from_spec(&spec).unwrap_or_else(|e| panic!("{e}"));
    let settings = RenderSettings { budget: Budget::Spp(spp), threads, seed, sampler: scene.sampler, adaptive: None };
    let mut film = Film::new(scene.width, scene.height);
    render(scene, &integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();
    film
}

/// With the box filter a pixel holds exactly its own samples, each with weight 1: its weight
/// sums are its sample count and its sum of weighted squares is its plain sum of squares, on
/// built-in scenes of every kind (64 × 48, 8 spp, 2 threads).
#[test]
fn the_box_filter_keeps_every_sample_in_its_own_pixel_with_weight_one() {
    for name in ["cornell", "cornell-spheres", "veach-mis", "cornell-glossy"] {
        let opt = LoadOptions { film_size: Some((64, 48)), ..Default::default() };
        let scene = load_scene_with(&SceneSource::resolve(name).unwrap(), &opt).unwrap();
        assert!(scene.filter.is_box());
        let film = render_with(&scene, 8, 2, 0);
        for (i, p) in film.pixels.iter().enumerate() {
            assert_eq!(p.count, 8, "{name}: pixel {i}");
            assert_eq!((p.weight, p.weight_sq), (8.0, 8.0), "{name}: pixel {i}");
            for c in 0..3 {
                assert_eq!(p.sum_w2[c], p.sum[c], "{name}: pixel {i}");
            }
        }
        assert!(film.pixels.iter().any(|p| p.sum[0] > 0.0), "{name}: black image");
    }
}

/// Under a constant sky every sample is `c`, so a weighted mean `Σ w c / Σ w` is `c` up to
/// rounding, whatever the weights: a film that forgot to divide by its weights, or divided
/// by the count, would be off by the weights' sum (about 1.0 for tent, 1.57 for gaussian,
/// and less at the border).
#[test]
fn a_constant_scene_stays_that_constant_under_every_filter() {
    for filter in ["\"box\"", "\"tent\"", "\"gaussian\"", "{ type = \"gaussian\", stddev = 1.5 }", "{ type = \"tent\", radius = 2.5 }"] {
        let text = format!(
            "background = 0.7\n[camera]\norigin = [0, 0, 0]\ntarget = [0, 0, -1]\nup = [0, 1, 0]\nfov = 60\n\
             [film]\nwidth = 13\nheight = 11\nfilter = {filter}\n[sampler]\nspp = 3\n[integrator]\ntype = \"path\"\n"
        );
        let s = scene(&text);
        let film = render_with(&s, 3, 2, 5);
        for (i, p) in film.pixels.iter().enumerate() {
            for (c, m) in p.mean().iter().enumerate() {
                assert!((m - 0.7).abs() < 1e-6, "{filter}: pixel {i} channel {c}: {m}");
            }
            assert_eq!(p.count, 3, "{filter}: each pixel counts its own samples");
            assert!(p.variance_of_mean().iter().all(|v| *v < 1e-12), "{filter}: {:?}", p.variance_of_mean());
        }
    }
}

fn bits(p: &PixelSums) -> Vec<u64> {
    let f = [p.weight, p.weight_sq, p.alpha];
    p.sum.iter().chain(&p.sum_sq).chain(&p.sum_w2).chain(&f).map(|v| v.to_bits()).chain([p.count]).collect()
}

fn small_cornell(film: &str) -> Scene {
    let text = mcrt::scene::builtin::find("cornell").unwrap().toml.replace("filter = \"box\"", film);
    assert_ne!(text, mcrt::scene::builtin::find("cornell").unwrap().toml);
    let src = mcrt::scene::load::Source { name: "t.toml".into(), text, dir: std::env::temp_dir() };
    let desc = src.parse().unwrap();
    mcrt::scene::build::build(desc, &src, &LoadOptions { film_size: Some((23, 19)), ..Default::default() }).unwrap()
}

#[test]
fn splatted_films_do_not_depend_on_the_threads() {
    for filter in ["filter = \"gaussian\"", "filter = \"tent\"\npixel_format = \"rgba\""] {
        let s = small_cornell(filter);
        let one = render_with(&s, 3, 1, 7);
        for threads in [2, 3] {
            let other = render_with(&s, 3, threads, 7);
            assert!(one.pixels.iter().zip(&other.pixels).all(|(a, b)| bits(a) == bits(b)), "{filter}: {threads} threads");
        }
        // the splat reached beyond each sample's own pixel: weights differ from counts
        assert!(one.pixels.iter().all(|p| p.count == 3 && p.weight != 3.0 && p.weight > 0.0));
    }
}

/// A crop window renders the pixels of the full film at its place, bit for bit (box filter:
/// the sample streams are keyed by the pixel's place in the full film).
#[test]
fn a_crop_window_is_a_window_of_the_full_film() {
    let full_text = "[camera]\norigin = [0, 0, 3.9]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 39.3\n\
        [film]\nwidth = 30\nheight = 20\nCROP\n[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\n\
        emitter = { radiance = 2 }\n[integrator]\ntype = \"path\"\n";
    let full = scene(&full_text.replace("CROP", ""));
    let crop = scene(&full_text.replace("CROP", "crop_offset_x = 7\ncrop_offset_y = 4\ncrop_width = 11\ncrop_height = 9"));
    assert_eq!((crop.width, crop.height, crop.crop_offset, crop.full_size), (11, 9, (7, 4), (30, 20)));
    let (a, b) = (render_with(&full, 2, 2, 1), render_with(&crop, 2, 2, 1));
    for y in 0..9 {
        for x in 0..11 {
            assert_eq!(bits(&b.pixels[y * 11 + x]), bits(&a.pixels[(y + 4) * 30 + x + 7]), "({x}, {y})");
        }
    }
}

/// Alpha is the share of the filter weight whose camera rays hit a surface: 1 inside a
/// sphere's silhouette, 0 far from it, and with a gaussian filter strictly between at its
/// edge.
#[test]
fn alpha_is_the_weight_share_of_rays_that_hit() {
    let text = "[camera]\norigin = [0, 0, 4]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n\
        [film]\nwidth = 32\nheight = 32\npixel_format = \"rgba\"\nfilter = \"gaussian\"\n\
        [[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 0.6\n[integrator]\ntype = \"path\"\n";
    let s = scene(text);
    assert!(s.alpha);
    let film = render_with(&s, 4, 2, 3);
    let alpha = film.alpha_f32();
    assert_eq!(alpha[16 * 32 + 16], 1.0);
    assert_eq!(alpha[0], 0.0);
    let between = alpha.iter().filter(|a| **a > 0.0 && **a < 1.0).count();
    assert!(between >= 8, "{between} pixels of partial alpha");
}

/// The variance layer under a gaussian filter is calibrated: over 30 renders of other seeds,
/// the spread of each pixel's value (its empirical variance across seeds) matches the
/// variance the film estimates for it. Statistic: the ratio of the two pooled over 437
/// pixels and one channel. Each pixel's empirical variance has a relative spread of about
/// √(2/29) = 0.26 (more with the heavy tails of light transport); neighbouring pixels share
/// samples, but even pooled as only ~40 independent pixels the ratio's spread is about 0.05,
/// so the band [0.75, 1.33] is more than 5 of them wide (the ratio is 0.92 with these
/// seeds). An estimate that took the count of samples for their effective number would be off
/// by `W²/Σw² / n`, which is 3.5 here. Seeds are fixed.
#[test]
fn the_variance_of_a_gaussian_pixel_is_calibrated() {
    let s = small_cornell("filter = \"gaussian\"");
    let spec = super::common::spec("direct");
    let integrator = Integrator::from_spec(&spec).unwrap();
    let seeds = 30u64;
    let films: Vec<Film> = (0..seeds)
        .map(|seed| {
            let settings = RenderSettings { budget: Budget::Spp(4), threads: 2, seed: 100 + seed, sampler: s.sampler, adaptive: None };
            let mut film = Film::new(s.width, s.height);
            render(&s, &integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();
            film
        })
        .collect();
    let (mut empirical, mut estimated) = (0.0, 0.0);
    for p in 0..films[0].pixels.len() {
        let m: Vec<f64> = films.iter().map(|f| f.pixels[p].mean()[1]).collect();
        let mean = m.iter().sum::<f64>() / seeds as f64;
        empirical += m.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (seeds - 1) as f64;
        estimated += films.iter().map(|f| f.pixels[p].variance_of_mean()[1]).sum::<f64>() / seeds as f64;
    }
    let ratio = empirical / estimated;
    assert!((0.75..=1.33).contains(&ratio), "empirical / estimated variance = {ratio} ({empirical} / {estimated})");
}
