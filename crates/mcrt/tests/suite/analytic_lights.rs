//! Estimators against closed forms: irradiance under a constant sky (`E = π L`), from a disk
//! light (`E = π L R² / (h² + R²)`), from a rectangle light (the view factor of a parallel
//! rectangle), and direct light from a sphere light on a Lambertian plane
//! (`L_o = ρ L r² / d²`).
//!
//! The camera looks straight down at the origin with a 0.01° field of view, so every pixel
//! sees the point below the light (the irradiance changes by a relative 1e-9 across it).
//! Each case is a z-test of the image mean against the closed form with the standard error
//! from the render's own per-pixel variance (thousands of independent samples: close to
//! normal), Šidák-corrected over the cases of the test at family-wise α = 1e-4. The seeds
//! are fixed, so the outcome never changes between runs.

use crate::common;
use common::*;
use std::f64::consts::PI;

/// A plane through the origin facing +y, seen from above, plus `extra` TOML (tables; a
/// top-level key such as `background` goes first), on an 8 × 8 film.
fn plane_scene(extra: &str, albedo: f64) -> mcrt::Scene {
    plane_scene_sized(extra, albedo, 8)
}

/// [`plane_scene`] on a `size` × `size` film.
pub fn plane_scene_sized(extra: &str, albedo: f64, size: u32) -> mcrt::Scene {
    plane_scene_of(&format!("type = \"diffuse\"\nreflectance = {albedo}"), extra, size)
}

/// [`plane_scene_sized`] with the plane's material given as the keys of its TOML table.
fn plane_scene_of(material: &str, extra: &str, size: u32) -> mcrt::Scene {
    let (top, tables) = if extra.starts_with('[') { ("", extra) } else { (extra, "") };
    scene(&format!(
        r#"
{top}
[camera]
origin = [0, 0.2, 0]
target = [0, 0, 0]
up = [0, 0, -1]
fov = 0.01
[film]
width = {size}
height = {size}
[materials.m]
{material}
[[shapes]]
type = "rectangle"
material = "m"
to_world = [{{ rotate = {{ axis = [1, 0, 0], angle = -90 }} }}, {{ scale = 100 }}]
{tables}
"#
    ))
}

fn check(cases: &[(&mcrt::Scene, &str, f64)], spp: u32) {
    let z = z_sidak(1e-4, cases.len());
    for (i, (s, spec, expected)) in cases.iter().enumerate() {
        let (m, se) = mean_and_se(&render_film(s, spec, spp, 17 + i as u64));
        assert_mean(spec, m, se, *expected, z);
    }
}

#[test]
fn constant_sky_irradiance_is_pi_l() {
    let l = 0.7;
    let s = plane_scene(&format!("background = {l}"), 0.5);
    check(
        &[
            (&s, "irradiance:strategy=uniform", PI * l),
            (&s, "irradiance:strategy=light", PI * l),
            (&s, "irradiance:strategy=cosine", PI * l),
        ],
        256,
    );
    // cosine sampling cancels cos θ / p exactly: every sample is π L, zero variance
    let film = render_film(&s, "irradiance:strategy=cosine", 16, 3);
    for p in &film.pixels {
        assert!((p.mean()[0] - PI * l).abs() < 1e-5 && p.variance_of_mean()[0] < 1e-10, "{:?}", p);
    }
}

/// A disk light of radiance `l` and radius `r` at height `h`, facing down.
pub fn disk_light(l: f64, r: f64, h: f64) -> String {
    format!(
        "[[shapes]]\ntype = \"disk\"\nto_world = [{{ translate = [0, {h}, 0] }}, {{ rotate = {{ axis = [1, 0, 0], angle = 90 }} }}, {{ scale = {r} }}]\nemitter = {{ radiance = {l} }}"
    )
}

#[test]
fn disk_light_irradiance() {
    let (l, r, h): (f64, f64, f64) = (2.0, 0.5, 1.0);
    let s = plane_scene(&disk_light(l, r, h), 0.5);
    let e = PI * l * r * r / (h * h + r * r);
    check(&[(&s, "irradiance:strategy=uniform", e), (&s, "irradiance:strategy=cosine", e), (&s, "irradiance:strategy=light", e)], 256);
}

#[test]
fn rectangle_light_irradiance() {
    let (l, a, b, h): (f64, f64, f64, f64) = (3.0, 0.4, 0.25, 0.8);
    let rect = format!(
        "[[shapes]]\ntype = \"rectangle\"\nto_world = [{{ translate = [0, {h}, 0] }}, {{ rotate = {{ axis = [1, 0, 0], angle = 90 }} }}, {{ scale = [{a}, {b}, 1] }}]\nemitter = {{ radiance = {l} }}"
    );
    let s = plane_scene(&rect, 0.5);
    // view factor of a parallel a x b rectangle with a corner above the point (X = a/h, Y = b/h):
    // F = (1/2π) [X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))]; four quadrants
    let (x, y) = (a / h, b / h);
    let f = (x / (1.0 + x * x).sqrt() * (y / (1.0 + x * x).sqrt()).atan() + y / (1.0 + y * y).sqrt() * (x / (1.0 + y * y).sqrt()).atan())
        / (2.0 * PI);
    let e = 4.0 * PI * l * f;
    check(&[(&s, "irradiance:strategy=uniform", e), (&s, "irradiance:strategy=cosine", e), (&s, "irradiance:strategy=light", e)], 256);
}

#[test]
fn sphere_light_on_a_lambertian_plane() {
    let (l, r, d, rho): (f64, f64, f64, f64) = (5.0, 0.1, 0.6, 0.8);
    let light = |sampling: &str| {
        format!(
            "[[shapes]]\ntype = \"sphere\"\ncenter = [0, {d}, 0]\nradius = {r}\nemitter = {{ radiance = {l}, sampling = \"{sampling}\" }}"
        )
    };
    let area = plane_scene(&light("area"), rho);
    let cone = plane_scene(&light("solid_angle"), rho);
    let lo = rho * l * r * r / (d * d);
    check(
        &[
            (&area, "direct:strategy=light", lo),
            (&cone, "direct:strategy=light", lo),
            (&area, "direct:strategy=bsdf", lo),
            (&area, "direct:strategy=mis,heuristic=balance", lo),
            (&cone, "direct:strategy=mis,heuristic=power", lo),
            (&cone, "direct:strategy=mis,mis=one,heuristic=balance", lo),
            (&area, "path:max_depth=2", lo),
        ],
        1024,
    );
}

/// Two sphere lights of different size and radiance above a Lambertian plane: one straight
/// above the point, one off to the side. A sphere wholly above the horizon gives
/// `E = π L (r/D)² cos θ` (D the distance to its centre, θ the angle of the centre from the
/// normal), so `L_o = ρ L (r/D)² cos θ` summed over both. Resampling the light samples
/// (`light_candidates`) must keep every estimator unbiased: alone, in both MIS models, with
/// several light samples and in the path tracer.
#[test]
fn resampled_light_samples_are_unbiased() {
    let rho = 0.8;
    let (l1, r1, d1) = (5.0, 0.1, 0.6);
    let (l2, r2, x2, h2) = (40.0, 0.03, 0.5, 0.4);
    let lights = format!(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, {d1}, 0]\nradius = {r1}\nemitter = {{ radiance = {l1} }}\n\
         [[shapes]]\ntype = \"sphere\"\ncenter = [{x2}, {h2}, 0]\nradius = {r2}\nemitter = {{ radiance = {l2}, sampling = \"solid_angle\" }}"
    );
    let s = plane_scene(&lights, rho);
    let dist2 = f64::hypot(x2, h2);
    let lo = rho * l1 * r1 * r1 / (d1 * d1) + rho * l2 * (r2 / dist2).powi(2) * (h2 / dist2);
    check(
        &[
            (&s, "direct:strategy=light,light_candidates=4", lo),
            (&s, "direct:strategy=light,light_candidates=2,light_samples=3", lo),
            (&s, "direct:strategy=mis,light_candidates=3,heuristic=power", lo),
            (&s, "direct:strategy=mis,mis=one,light_candidates=4", lo),
            (&s, "path:max_depth=2,light_candidates=4", lo),
            (&s, "path:max_depth=2,light_candidates=4,lighting=nee", lo),
            (&s, "direct:strategy=light,light_candidates=0", lo),
            (&s, "direct:strategy=mis,light_candidates=0,light_selection=power", lo),
            (&s, "path:max_depth=2,light_candidates=0", lo),
        ],
        1024,
    );
}

/// The same two lights over a rough conductor, where the target of the resampling (the
/// unshadowed contribution) differs from the light's own density by the glossy lobe: the
/// resampled light estimate, the plain one and BSDF sampling must agree (two-sample z-tests
/// on the image means, |z| below the Šidák bound for α = 1e-4 over the pairs), and
/// resampling must lower the variance of the light technique where one light dominates the
/// lobe: its standard error at most 0.7 of the plain one's. Why 0.7 cannot pass by chance nor
/// fail by it (this scene rendered by `mcrt render` at 1024 spp with seeds 1 to 60): the
/// ratio of the two standard-error estimates is 0.427 ± 0.003 with four candidates and
/// 0.525 ± 0.005 with one on each light (the spread of the 60 image means gives 0.44 and
/// 0.48, so the estimates are right); each estimate's own relative spread is 0.4–0.9%, so
/// without any variance reduction the ratio would be 1 ± 0.01, more than 30 of its standard
/// deviations above 0.7, and the measured ratios are more than 35 below it.
#[test]
fn resampling_agrees_with_plain_sampling_on_a_glossy_plane() {
    let lights = "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0.6, 0]\nradius = 0.1\nemitter = { radiance = 5 }\n\
         [[shapes]]\ntype = \"sphere\"\ncenter = [0.5, 0.4, 0]\nradius = 0.03\nemitter = { radiance = 40 }\n\
         [[shapes]]\ntype = \"sphere\"\ncenter = [-0.5, 0.4, 0.3]\nradius = 0.05\nemitter = { radiance = 20 }";
    let s = plane_scene_of("type = \"roughconductor\"\nalpha = 0.15", lights, 8);
    let run = |spec: &str, seed| mean_and_se(&render_film(&s, spec, 1024, seed));
    let plain = run("direct:strategy=light", 31);
    let resampled = run("direct:strategy=light,light_candidates=4", 32);
    let each = run("direct:strategy=light,light_candidates=0", 34);
    let bsdf = run("direct:strategy=bsdf", 33);
    let z = z_sidak(1e-4, 3);
    for (name, (m, se)) in [("resampled", resampled), ("one on each light", each), ("bsdf", bsdf)] {
        let zz = (m - plain.0) / (se * se + plain.1 * plain.1).sqrt();
        assert!(zz.abs() < z, "{name}: mean {m} (se {se}) vs plain light sampling {} (se {}), z = {zz:.2}", plain.0, plain.1);
    }
    assert!(resampled.1 < 0.7 * plain.1, "resampling did not lower the error: se {} vs {}", resampled.1, plain.1);
    assert!(each.1 < 0.7 * plain.1, "resampling every light did not lower the error: se {} vs {}", each.1, plain.1);
}
