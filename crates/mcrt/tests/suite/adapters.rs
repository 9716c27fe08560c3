//! Masks, `null` and blends as the scene applies them: a ray stops at a partly transparent
//! surface with the probability of its opacity (shadow rays alike), a `null` surface stops
//! nothing, a blend scatters by its second material with the probability of its weight, and
//! the materials that cannot be built are refused with their place.
//!
//! The frequencies are binomial counts over `N` rays, each through its own point (the
//! choices hash the point and the direction, so distinct rays are independent draws): the
//! statistic is `z = (k - N p) / sqrt(N p (1 - p))`, held to `|z| < 4`, which a correct
//! implementation fails with probability below 1e-4 and a probability off by 0.01 fails
//! (|z| ≈ 14 at N = 40,000).

use mcrt::bsdf::Bsdf;
use mcrt::math::{Ray, Vec3};
use mcrt::Scene;

const N: usize = 40_000;

fn build(body: &str) -> Result<Scene, String> {
    super::common::build_small(std::path::Path::new("."), body)
}

/// A unit square at z = 0 facing +z, with `material`, and one more square at z = -1 behind it.
fn card(material: &str) -> Scene {
    build(&format!(
        "[materials.card]\n{material}\n[materials.back]\ntype = \"diffuse\"\n\
         [[shapes]]\ntype = \"rectangle\"\nmaterial = \"card\"\n\
         [[shapes]]\ntype = \"rectangle\"\nmaterial = \"back\"\nto_world = [{{ translate = [0, 0, -1] }}]\n"
    ))
    .unwrap()
}

/// `N` rays from above the card towards it, each to its own point of its middle part: a
/// ray meets the card at `t = 1` and the back square at `t = 1.5`.
fn rays() -> impl Iterator<Item = Ray> {
    let mut r = mcrt::sampling::Pcg32::new(7, 11);
    (0..N).map(move |_| {
        let (x, y) = (1.2 * r.next_f32() - 0.6, 1.2 * r.next_f32() - 0.6);
        let o = Vec3::new(0.3 * x, 0.3 * y, 2.0);
        Ray::new(o, Vec3::new(x, y, 0.0) - o)
    })
}

fn z(k: usize, p: f64) -> f64 {
    (k as f64 - N as f64 * p) / (N as f64 * p * (1.0 - p)).sqrt()
}

#[test]
fn a_ray_stops_at_a_mask_with_the_probability_of_its_opacity() {
    let s = card("type = \"mask\"\nopacity = 0.3\nbsdf = { type = \"diffuse\" }");
    assert!(s.masked);
    let (mut card_hits, mut shadowed, mut back_hits) = (0, 0, 0);
    for ray in rays() {
        let si = s.intersect(&ray).expect("the back square is behind the card");
        if si.shape == 0 {
            card_hits += 1;
            assert!((ray.at(si.t).z).abs() < 1e-4, "t is measured along the ray");
        } else {
            back_hits += 1;
            assert!((ray.at(si.t).z + 1.0).abs() < 1e-4, "a ray through the card goes on unchanged to the back");
        }
        // a shadow ray to just above the back square
        if s.occluded(&Ray::segment(ray.o, ray.d, 1.4)) {
            shadowed += 1;
        }
    }
    assert_eq!(card_hits + back_hits, N);
    assert!(z(card_hits, 0.3).abs() < 4.0, "{card_hits} of {N} stopped: z = {}", z(card_hits, 0.3));
    assert!(z(shadowed, 0.3).abs() < 4.0, "{shadowed} of {N} shadow rays stopped: z = {}", z(shadowed, 0.3));
}

#[test]
fn a_checkerboard_opacity_of_zero_and_one_cuts_exact_holes_and_null_stops_nothing() {
    let s = card("type = \"mask\"\nopacity = { type = \"checkerboard\", color0 = 0, color1 = 1 }\nbsdf = { type = \"diffuse\" }");
    for ray in rays() {
        let si = s.intersect(&ray).unwrap();
        let p = ray.at(si.t);
        if si.shape == 0 {
            // Mitsuba's rectangle: u = (x + 1)/2, v = (y + 1)/2; as a scalar, a checkerboard
            // takes color1 (here 1, solid) where both or neither of u, v are above ½
            let hole = (p.x >= 0.0) != (p.y >= 0.0);
            assert!(!hole || p.x.abs() < 1e-4 || p.y.abs() < 1e-4, "stopped in a hole at {p}");
        } else {
            let at_card = ray.at(1.0);
            let solid = (at_card.x >= 0.0) == (at_card.y >= 0.0);
            assert!(!solid || at_card.x.abs() < 1e-3 || at_card.y.abs() < 1e-3, "passed a solid cell at {at_card}");
        }
    }
    let s = card("type = \"null\"");
    assert!(rays().all(|ray| s.intersect(&ray).is_some_and(|si| si.shape == 1)));
    assert!(rays().take(1000).all(|ray| !s.occluded(&Ray::segment(ray.o, ray.d, 1.4))));
}

#[test]
fn a_blend_scatters_by_its_second_material_with_the_probability_of_its_weight() {
    let s =
        card("type = \"blendbsdf\"\nweight = 0.35\nbsdf_0 = { type = \"diffuse\" }\nbsdf_1 = { type = \"conductor\", material = \"Au\" }");
    assert!(!s.masked);
    let mut second = 0;
    for ray in rays() {
        let mut si = s.intersect(&ray).unwrap();
        assert_eq!(si.shape, 0);
        match s.scattering(&mut si, -ray.d.normalize()).0.bsdf {
            Bsdf::Conductor(_) => second += 1,
            Bsdf::Diffuse(_) => {}
            b => panic!("{b:?}"),
        }
    }
    assert!(z(second, 0.35).abs() < 4.0, "{second} of {N} chose the conductor: z = {}", z(second, 0.35));
}

#[test]
fn adapters_that_cannot_be_built_are_refused_with_their_place() {
    let cases = [
        ("type = \"mask\"\nopacity = 1.5\nbsdf = { type = \"diffuse\" }", "opacity"),
        ("type = \"mask\"\nbsdf = { type = \"mask\", bsdf = { type = \"diffuse\" } }", "another mask"),
        ("type = \"blendbsdf\"\nbsdf_0 = { type = \"diffuse\" }\nbsdf_1 = { type = \"diffuse\" }", "weight"),
        ("type = \"blendbsdf\"\nweight = 0.5\nbsdf_0 = { type = \"null\" }\nbsdf_1 = { type = \"diffuse\" }", "cannot hold a mask"),
        ("type = \"twosided\"\nbsdf = { type = \"diffuse\" }\nback = { type = \"null\" }", "the back cannot be a mask"),
    ];
    for (material, want) in cases {
        let e =
            build(&format!("[materials.m]\n{material}\n[[shapes]]\ntype = \"rectangle\"\nmaterial = \"m\"\n")).err().unwrap_or_default();
        assert!(e.contains(want) && e.contains("t.toml"), "{material}: {e}");
    }
    let e = build("[materials.m]\ntype = \"null\"\n[[shapes]]\ntype = \"rectangle\"\nmaterial = \"m\"\nemitter = { radiance = 1 }\n")
        .err()
        .unwrap_or_default();
    assert!(e.contains("must be opaque"), "{e}");
}
