//! Cameras against hand-computed geometry and Mitsuba 3.9's rays: thin-lens focus and blur,
//! the orthographic extent, mirroring, Mitsuba's defaults, and a thin lens of aperture 0
//! rendering the perspective image bit for bit.

use mcrt::camera::Camera;
use mcrt::film::Film;
use mcrt::integrator::Integrator;
use mcrt::math::{Ray, Vec2, Vec3};
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::sampling::warp::square_to_uniform_disk_concentric;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;

use super::common::scene;

fn camera(text: &str, w: u32, h: u32) -> Camera {
    let text = format!("[camera]\n{text}\n[film]\nwidth = {w}\nheight = {h}\n");
    scene(&text).camera
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).length() <= tol
}

const LOOK: &str = "origin = [0, 0, 3.9]\ntarget = [0, 0, 0]\nup = [0, 1, 0]";

#[test]
fn a_thin_lens_of_aperture_0_renders_the_perspective_image_bit_for_bit() {
    let base = mcrt::scene::builtin::find("cornell").unwrap().toml;
    let thin = base.replace("[camera]\n", "[camera]\ntype = \"thinlens\"\naperture_radius = 0\nfocus_distance = 2\n");
    assert_ne!(thin, base);
    let film = |text: &str| {
        let s = build_scene(&Source {
            name: "t.toml".into(),
            text: text.replace("width = 256", "width = 24").replace("height = 256", "height = 20"),
            dir: ".".into(),
        })
        .unwrap();
        let integrator = Integrator::from_spec(s.integrator.as_ref().unwrap()).unwrap();
        let settings = RenderSettings { budget: Budget::Spp(4), threads: 2, seed: 9, sampler: s.sampler, adaptive: None };
        let mut f = Film::new(s.width, s.height);
        render(&s, &integrator, &settings, &mut f, 0, &RenderControl::default()).unwrap();
        (matches!(s.camera, Camera::ThinLens(_)), f)
    };
    let ((is_thin, a), (_, b)) = (film(&thin), film(base));
    assert!(is_thin);
    assert_eq!(a, b);
}

/// The ray through film position `film` and lens sample `lens`, and where it crosses the
/// plane `z = z0` (the camera looks down −z from z = 3.9).
fn at_depth(c: &Camera, film: Vec2, lens: Vec2, z0: f32) -> Vec3 {
    let r: Ray = c.generate_ray(film, lens);
    let t = (z0 - r.o.z) / r.d.z;
    r.o + r.d * t
}

/// Every lens point sees the same point of the focus plane through a given film position
/// (exact geometry: the tolerance is rounding, 1e-4 of a distance of 2.5), and a plane
/// elsewhere is blurred.
#[test]
fn a_plane_at_the_focus_distance_is_sharp() {
    let c = camera(&format!("type = \"thinlens\"\n{LOOK}\nfov = 40\naperture_radius = 0.2\nfocus_distance = 2.5"), 64, 48);
    assert!(c.has_lens());
    let lenses: Vec<Vec2> = (0..64).map(|i| Vec2::new(((i * 37) % 64) as f32 / 64.0 + 0.005, (i as f32 + 0.5) / 64.0)).collect();
    for film in [Vec2::new(32.0, 24.0), Vec2::new(3.5, 40.25), Vec2::new(60.0, 1.0)] {
        let pinhole = at_depth(&c, film, Vec2::splat(0.5), 3.9 - 2.5);
        let mut spread = 0f32;
        for &l in &lenses {
            let p = at_depth(&c, film, l, 3.9 - 2.5);
            assert!(close(p, pinhole, 1e-4), "film {film:?} lens {l:?}: {p:?} vs {pinhole:?}");
            spread = spread.max((at_depth(&c, film, l, 3.9 - 1.0) - at_depth(&c, film, Vec2::splat(0.5), 3.9 - 1.0)).length());
        }
        // at depth 1 the rays of a film point spread over r·|1 − z/f| = 0.2 · 0.6 = 0.12
        assert!(spread > 0.1 && spread <= 0.12 + 1e-4, "{spread}");
    }
}

/// The thin-lens circle of confusion: a point at depth `z` on the axis is seen through the
/// lens point `q` (in the image's right/up directions, `|q| ≤ r`) at the image-plane offset
/// `q (1/f − 1/z)` (tangent units, depth 1), that is at film pixel
/// `x = W/2 (1 + a/tan_x)`, `y = H/2 (1 − b/tan_y)`. Each such ray must pass through the
/// point; on the rim the offsets have length `r |1/f − 1/z|`, the blur radius.
#[test]
fn out_of_focus_blur_follows_the_thin_lens_formula() {
    let (w, h, r, f) = (64u32, 48u32, 0.15f32, 2.0f32);
    let c = camera(&format!("type = \"thinlens\"\n{LOOK}\nfov = 50\nfov_axis = \"x\"\naperture_radius = {r}\nfocus_distance = {f}"), w, h);
    let tan_x = (25f32).to_radians().tan();
    let tan_y = tan_x * h as f32 / w as f32;
    for z in [1.0f32, 3.0, 3.5] {
        let point = Vec3::new(0.0, 0.0, 3.9 - z);
        for lens in [Vec2::new(1.0, 0.5), Vec2::new(0.5, 0.0), Vec2::new(0.9, 0.8), Vec2::new(0.2, 0.35)] {
            let disk = square_to_uniform_disk_concentric(lens) * r;
            // the aperture point in the image's right and up directions (camera x is −right)
            let q = Vec2::new(-disk.x, disk.y);
            let off = q * (1.0 / f - 1.0 / z);
            let film = Vec2::new(w as f32 / 2.0 * (1.0 + off.x / tan_x), h as f32 / 2.0 * (1.0 - off.y / tan_y));
            let p = at_depth(&c, film, lens, point.z);
            assert!(close(p, point, 2e-5 * z), "z {z} lens {lens:?}: {p:?}");
            if (q.length() - r).abs() < 1e-6 {
                assert!((off.length() - r * (1.0 / f - 1.0 / z).abs()).abs() < 1e-6);
            }
        }
    }
}

/// Mitsuba: the film spans camera x in [−1, 1] and y in [−1/a, 1/a], scaled by to_world.
#[test]
fn orthographic_rays_span_the_to_world_extent() {
    // no rotation: the camera looks along +z and the image's right is world −x
    let c = camera("type = \"orthographic\"\nto_world = [{ translate = [1, 2, 3] }, { scale = [2, 3, 1] }]\nnear_clip = 0.5", 200, 100);
    let o = |x: f32, y: f32| c.generate_ray(Vec2::new(x, y), Vec2::ZERO);
    assert!(close(o(0.0, 0.0).o, Vec3::new(1.0 + 2.0, 2.0 + 1.5, 3.5), 1e-5), "{:?}", o(0.0, 0.0).o);
    assert!(close(o(200.0, 100.0).o, Vec3::new(1.0 - 2.0, 2.0 - 1.5, 3.5), 1e-5));
    assert!(close(o(100.0, 50.0).o, Vec3::new(1.0, 2.0, 3.5), 1e-5));
    assert!((0..8).all(|i| o(i as f32 * 25.0, 7.0).d == Vec3::Z));
    // Mitsuba 3.9, look_at from z = 3.9: the top-left corner at (−1, 0.5, 3.89), the far
    // end 9999.99 further
    let l = camera(&format!("type = \"orthographic\"\n{LOOK}"), 200, 100);
    let r = l.generate_ray(Vec2::ZERO, Vec2::ZERO);
    assert!(close(r.o, Vec3::new(-1.0, 0.5, 3.89), 1e-5) && close(r.d, -Vec3::Z, 1e-6), "{r:?}");
    assert!((r.t_max - r.t_min - 9999.99).abs() < 1e-2);
}

#[test]
fn mitsuba_defaults_and_mirroring() {
    // no fov: Mitsuba's 50 mm lens; its ray through the right edge's middle on a 200 × 100
    // film is [0.360906, 0, −0.932602]
    let c = camera(LOOK, 200, 100);
    let r = c.generate_ray(Vec2::new(200.0, 50.0), Vec2::ZERO);
    assert!(close(r.d, Vec3::new(0.360906, 0.0, -0.932602), 2e-6), "{:?}", r.d);
    // near_clip 0.01 and far_clip 10000 along the viewing direction
    let centre = c.generate_ray(Vec2::new(100.0, 50.0), Vec2::ZERO);
    assert!((centre.t_min - 0.01).abs() < 1e-7 && (centre.t_max - 1e4).abs() < 1e-2);
    // a scale of −1 on camera x mirrors the image: Mitsuba's ray at the right edge is
    // [−0.5, 0, −0.866025] for fov 60 on x
    let look = "to_world = [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 3.9], [0, 0, 0, 1]]";
    let plain = camera(&format!("{look}\nfov = 60"), 200, 100);
    let mirrored = camera("to_world = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 3.9], [0, 0, 0, 1]]\nfov = 60", 200, 100);
    let edge = mirrored.generate_ray(Vec2::new(200.0, 50.0), Vec2::ZERO);
    assert!(close(edge.d, Vec3::new(-0.5, 0.0, -0.866025), 1e-6), "{:?}", edge.d);
    for (x, y) in [(10.0, 20.0), (150.5, 99.0)] {
        let (a, b) = (mirrored.generate_ray(Vec2::new(x, y), Vec2::ZERO), plain.generate_ray(Vec2::new(200.0 - x, y), Vec2::ZERO));
        assert!(close(a.d, b.d, 1e-6) && a.o == b.o);
    }
    // the plain matrix is Mitsuba's look_at from (0, 0, 3.9) to the origin
    let l = camera(&format!("{LOOK}\nfov = 60"), 200, 100);
    assert!(close(l.generate_ray(Vec2::new(13.0, 77.0), Vec2::ZERO).d, plain.generate_ray(Vec2::new(13.0, 77.0), Vec2::ZERO).d, 1e-6));
}

#[test]
fn bad_cameras_are_refused_at_their_field() {
    let err = |cam: &str| {
        let text = format!("[camera]\n{cam}\n[film]\nwidth = 8\nheight = 8\n");
        match build_scene(&Source { name: "c.toml".into(), text, dir: ".".into() }) {
            Ok(_) => panic!("accepted: {cam}"),
            Err(e) => e.to_string(),
        }
    };
    let e = err("to_world = [{ scale = 2 }]");
    assert!(e.starts_with("c.toml:2: camera.to_world: ") && e.contains("must not scale"), "{e}");
    let e = err(&format!("{LOOK}\nfov = 40\nfocal_length = 35"));
    assert!(e.starts_with("c.toml:6: camera.focal_length: give fov or focal_length"), "{e}");
    let e = err(&format!("{LOOK}\nto_world = [{{ translate = [0, 0, 1] }}]"));
    assert!(e.starts_with("c.toml:2: camera.origin: give either to_world"), "{e}");
    let e = err("type = \"thinlens\"\nfov = 30");
    assert!(e.contains("camera.aperture_radius: missing field `aperture_radius`"), "{e}");
    let e = err("fov_axis = \"diag\"");
    assert!(e.contains("camera.fov_axis: unknown axis `diag`; allowed: x, y, diagonal, smaller, larger"), "{e}");
}
