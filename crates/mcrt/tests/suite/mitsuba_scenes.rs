//! Mitsuba XML scenes render as Mitsuba 3 renders them.
//!
//! Each `tests/data/mitsuba/NAME.xml` is loaded by mcrt's XML front end, unchanged, and
//! rendered with its own integrator and sampler at 1024 spp (seed fixed: enough samples
//! that the fireflies of caustic paths do not make single pixels heavy-tailed). `NAME.ref.exr` holds
//! Mitsuba 3's mean and per-sample variance of the same file
//! (`scripts/mitsuba/references.py`, 16384 spp). Mitsuba's own per-pixel test is applied to
//! every pixel channel, with the variance of both means: z = |mcrt − ref| / √(v_mcrt +
//! var_ref / spp_ref), where v_mcrt is the variance of mcrt's pixel mean estimated from its
//! film (the i.i.d. estimate, which for a stratified sampler overstates it: conservative).
//! z is standard normal for a correct renderer (each pixel mean averages many independent
//! samples), and is tested two-sided at the Šidák-corrected level α = 0.01 over all channels
//! of the image. Pixels whose variance estimates are (nearly) zero, below the rounding of
//! the f32 images (both renderers see a constant there), must agree to 1e-4 relative.
//! At least 99.75 % of the channels must pass: a renderer that differs in a convention, a
//! default or a factor fails whole regions, far beyond 0.25 %, while a correct one fails a
//! channel with probability below 0.01 / N.

use mcrt::film::Film;
use mcrt::image::read_exr_channels;
use mcrt::integrator::Integrator;
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::scene::{load_scene, SceneSource};
use std::path::{Path, PathBuf};

/// Samples per pixel of mcrt's renders (a square, for the stratified sampler).
const SPP: u32 = 1024;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mitsuba").join(name)
}

/// The fraction of pixel channels of `name` that pass, and the worst ones, for messages.
fn agreement(name: &str) -> (f64, String) {
    let scene = load_scene(&SceneSource::File(data(&format!("{name}.xml")))).unwrap_or_else(|e| panic!("{name}: {e}"));
    let integrator = Integrator::from_spec(scene.integrator.as_ref().unwrap()).unwrap();
    let settings = RenderSettings { budget: Budget::Spp(SPP), threads: 0, seed: 11, sampler: scene.sampler, adaptive: None };
    let mut film = Film::new(scene.width, scene.height);
    render(&scene, &integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();
    let ref_path = data(&format!("{name}.ref.exr"));
    let channels = read_exr_channels(&ref_path).unwrap();
    let reference = channels.interleaved_rgb(&ref_path, "").unwrap();
    let var = channels.interleaved_rgb(&ref_path, "var.").unwrap();
    let meta = std::fs::read_to_string(data(&format!("{name}.ref.json"))).unwrap();
    let ref_spp: f64 = meta.split("\"spp\":").nth(1).and_then(|s| s.split([',', '}']).next()).unwrap().trim().parse().unwrap();
    let mean = film.mean_rgb();
    let var_mean = film.variance_rgb();
    assert_eq!(mean.len(), reference.len(), "{name}: film size differs from the reference's");
    let n = mean.len();
    let z_max = testkit::z_sidak(0.01, n);
    let mut pass = 0usize;
    let mut worst: Vec<(f64, usize)> = Vec::new();
    for i in 0..n {
        let (m, r) = (mean[i] as f64, reference[i] as f64);
        let v = var_mean[i] as f64 + var[i] as f64 / ref_spp;
        let ok = if v > (1e-5 * r.abs().max(1e-3)).powi(2) {
            let z = (m - r).abs() / v.sqrt();
            worst.push((z, i));
            z < z_max
        } else {
            (m - r).abs() <= 1e-4 * r.abs().max(1e-3)
        };
        pass += ok as usize;
    }
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    let w = scene.width as usize;
    let shown: Vec<String> = worst
        .iter()
        .take(5)
        .map(|&(z, i)| format!("({}, {}) ch {}: mcrt {:.5} ref {:.5} z {z:.2}", (i / 3) % w, (i / 3) / w, i % 3, mean[i], reference[i]))
        .collect();
    (pass as f64 / n as f64, format!("z_max {z_max:.2}; worst {}", shown.join("; ")))
}

fn check(name: &str) {
    let (frac, why) = agreement(name);
    assert!(frac >= 0.9975, "{name}: {:.3} % of pixel channels pass; {why}", 100.0 * frac);
}

#[test]
fn cbox_matches_mitsuba() {
    check("cbox");
}

#[test]
fn a_0_6_file_with_spectra_matches_mitsuba() {
    check("legacy06");
}

#[test]
fn an_envmap_turned_by_to_world_matches_mitsuba() {
    check("envmap");
}

#[test]
fn the_direct_integrator_on_a_ggx_conductor_matches_mitsuba() {
    check("direct");
}

#[test]
fn named_iors_a_mirror_and_an_obj_mesh_match_mitsuba() {
    check("glass");
}

#[test]
fn a_binary_ply_a_serialized_shape_and_the_default_gaussian_filter_match_mitsuba() {
    check("meshes");
}

#[test]
fn a_thin_lens_a_tent_filter_and_a_crop_window_match_mitsuba() {
    check("thinlens");
}

#[test]
fn an_orthographic_camera_a_gaussian_stddev_and_multijitter_match_mitsuba() {
    check("ortho");
}

#[test]
fn bitmaps_checkerboards_and_the_texture_coordinates_of_every_shape_match_mitsuba() {
    check("textures");
}

#[test]
fn defaults_includes_refs_and_an_emitter_without_a_bsdf_match_mitsuba() {
    check("include");
}

#[test]
fn cylinders_placed_stretched_flipped_and_emitting_match_mitsuba() {
    check("cylinders");
}

#[test]
fn instances_of_a_shapegroup_match_mitsuba() {
    check("instances");
}

#[test]
fn area_lights_with_textured_radiance_on_every_kind_of_shape_match_mitsuba() {
    check("emitters");
}

#[test]
fn conductors_by_name_and_by_eta_k_beckmann_rough_glass_plastics_a_thin_pane_and_a_two_sided_card_match_mitsuba() {
    check("materials");
}

#[test]
fn a_spot_light_by_lookat_and_a_directional_sun_match_mitsuba() {
    check("lights");
}

#[test]
fn blends_masks_with_holes_a_half_transparent_card_and_a_null_sphere_match_mitsuba() {
    check("adapters");
}

#[test]
fn normal_maps_on_a_rectangle_a_sphere_a_uv_mesh_and_a_two_sided_card_match_mitsuba() {
    check("normalmap");
}

#[test]
fn bump_maps_on_a_rectangle_a_sphere_a_uv_mesh_and_a_disk_match_mitsuba() {
    check("bumpmap");
}

#[test]
fn principled_metal_clearcoat_glass_sheen_and_a_thin_sheet_match_mitsuba() {
    check("principled");
}

#[test]
fn projectors_by_fov_and_focal_length_and_a_textured_spot_match_mitsuba() {
    check("projectors");
}

#[test]
fn mesh_attributes_as_a_colour_a_blend_weight_and_a_face_grey_match_mitsuba() {
    check("attributes");
}

#[test]
fn principled_weights_read_from_a_texture_match_mitsuba() {
    check("principled_textures");
}
