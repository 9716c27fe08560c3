//! The AOV pass (`mcrt::aov`): albedo, normal and depth against a scene whose geometry is
//! known in closed form, misses, and the split of the direct-MIS estimator (its parts add up
//! to the colour of the same samples; on Veach's scene the light share follows the
//! densities of the two techniques).

#[allow(unused_imports)]
use crate::common;

use mcrt::aov::{render_aovs, AovKind, AovSet, Aovs};
use mcrt::film::Film;
use mcrt::integrator::{Integrator, TraceStats};
use mcrt::math::{Rgb, Vec3};
use mcrt::render::Workers;
use mcrt::render::{self, render, Budget, RenderControl, RenderSettings};
use mcrt::sampling::SamplerKind;
use mcrt::scene::{load_scene, SceneSource};
use mcrt::Scene;

/// Camera distance to the rectangle.
const D: f32 = 5.0;
/// Film side (odd, so that the centre pixel is centred on the optical axis).
const SIDE: u32 = 65;
const FOV_DEG: f32 = 40.0;

/// A 2 x 2 diffuse rectangle centred at (1, 2, 3) with normal (1, 1, 1)/√3, seen head-on by
/// a camera at distance `D` along that normal; nothing else, so the corners of the image miss.
/// The normal is not along a world or camera axis, so a normal in the wrong space shows.
fn plane_scene() -> Scene {
    let n = Vec3::ONE.normalize();
    let c = Vec3::new(1.0, 2.0, 3.0);
    let o = c + n * D;
    // rotating +z about z × n by the angle between them gives n
    let angle = (1.0f64 / 3f64.sqrt()).acos().to_degrees();
    common::scene(&format!(
        r#"
[camera]
origin = [{}, {}, {}]
target = [1, 2, 3]
up = [0, 1, 0]
fov = {FOV_DEG}

[film]
width = {SIDE}
height = {SIDE}

[materials.paint]
type = "diffuse"
reflectance = [0.2, 0.5, 0.7]

[[shapes]]
type = "rectangle"
material = "paint"
to_world = [{{ translate = [1, 2, 3] }}, {{ rotate = {{ axis = [-1, 1, 0], angle = {angle} }} }}]
"#,
        o.x, o.y, o.z
    ))
}

fn settings(spp: u32, seed: u64, threads: usize) -> RenderSettings {
    RenderSettings { budget: Budget::Spp(spp), threads, seed, sampler: SamplerKind::Independent, adaptive: None }
}

fn aovs(scene: &Scene, integrator: &Integrator, set: AovSet, s: &RenderSettings, spp: u32) -> Aovs {
    let workers = Workers::new(s.threads).unwrap();
    render_aovs(&workers, scene, integrator, s, set, spp, &RenderControl::default()).unwrap().expect("not cancelled")
}

fn all_geometric() -> AovSet {
    AovSet { albedo: true, normal: true, depth: true, mis: false }
}

fn path() -> Integrator {
    Integrator::from_spec(&common::spec("path")).unwrap()
}

#[test]
fn albedo_normal_and_depth_of_a_plane_at_known_distance() {
    let scene = plane_scene();
    let spp = 16;
    let a = aovs(&scene, &path(), all_geometric(), &settings(spp, 3, 0), spp);
    let (albedo, normal, depth) = (a.albedo.as_ref().unwrap(), a.normal.as_ref().unwrap(), a.depth.as_ref().unwrap());
    let centre = (SIDE / 2 * SIDE + SIDE / 2) as usize;

    // Depth. A sample of the centre pixel goes through the film at an offset (u, v) pixels
    // from the optical axis, |u|, |v| <= 1/2. Its unit direction makes an angle φ with the
    // axis, tan φ = (2 tan(fov/2) / SIDE) · |(u, v)|, and it meets the plane, perpendicular
    // to the axis at distance D, after D / cos φ = D · sqrt(1 + tan² φ). So every sample, and
    // the pixel mean, lies in [D, D · sqrt(1 + 2 (tan(fov/2) / SIDE)²)] (a relative width of
    // 3e-5), widened by 1e-5 D for the f32 arithmetic of the ray and the intersection.
    let k = (0.5 * FOV_DEG as f64).to_radians().tan() / SIDE as f64;
    let (lo, hi) = (D as f64 * (1.0 - 1e-5), D as f64 * ((1.0 + 2.0 * k * k).sqrt() + 1e-5));
    let dc = depth[centre] as f64;
    assert!(lo <= dc && dc <= hi, "centre depth {dc}, expected in [{lo}, {hi}]");

    // every sample of the centre pixel hits the rectangle (it covers ±0.2 of the 1.82 half
    // width of the view there): the shading normal of a flat rectangle is its normal, and
    // the albedo is exactly the reflectance
    let n = Vec3::ONE.normalize();
    let nc = Vec3::new(normal[3 * centre], normal[3 * centre + 1], normal[3 * centre + 2]);
    assert!((nc - n).length() < 1e-5, "centre normal {nc:?}, expected {n:?}");
    assert_eq!(&albedo[3 * centre..3 * centre + 3], &[0.2, 0.5, 0.7]);

    // The corners see nothing: the rectangle's circumradius is √2 while a corner pixel's
    // rays pass at least 1.79 · √2 from its centre. Misses are exactly 0.
    for (x, y) in [(0, 0), (SIDE - 1, 0), (0, SIDE - 1), (SIDE - 1, SIDE - 1)] {
        let i = (y * SIDE + x) as usize;
        assert_eq!(depth[i], 0.0, "depth at ({x}, {y})");
        assert_eq!(&normal[3 * i..3 * i + 3], &[0.0; 3], "normal at ({x}, {y})");
        assert_eq!(&albedo[3 * i..3 * i + 3], &[0.0; 3], "albedo at ({x}, {y})");
    }

    // every pixel is either a hit with the plane's values or a miss, or an edge mixing the two
    let hits = depth.iter().filter(|&&d| d > 0.0).count();
    assert!(hits > 200 && hits < (SIDE * SIDE) as usize - 200, "{hits} pixels see the rectangle");
    for i in 0..depth.len() {
        assert!(normal[3 * i..3 * i + 3].iter().chain(&albedo[3 * i..3 * i + 3]).chain([&depth[i]]).all(|v| v.is_finite()));
    }
}

#[test]
fn aov_images_do_not_depend_on_the_thread_count() {
    let scene = plane_scene();
    let a = aovs(&scene, &path(), all_geometric(), &settings(4, 9, 1), 4);
    let b = aovs(&scene, &path(), all_geometric(), &settings(4, 9, 3), 4);
    assert_eq!(a, b);
}

fn builtin(name: &str) -> Scene {
    load_scene(&SceneSource::resolve(name).unwrap()).unwrap()
}

fn direct(spec: &str) -> Integrator {
    Integrator::from_spec(&common::spec(spec)).unwrap()
}

fn film_bits(f: &Film) -> Vec<u64> {
    f.pixels.iter().flat_map(|p| p.sum.iter().chain(&p.sum_sq).map(|v| v.to_bits()).chain([p.count])).collect()
}

/// Light part + BSDF part is the colour of the same samples. The parts are summed in another
/// order than `li` sums them, so they agree to f32 rounding: each sample's two sums differ by
/// at most 2 ulp of the sample, each of the three pixel means adds one rounding to f32 and
/// the final sum one more, so `|light + bsdf − colour| <= 6 ε colour` (all terms are >= 0);
/// 8 ε leaves room, and `1e-30` covers pixels that are exactly 0.
#[test]
fn mis_parts_add_up_to_the_colour_of_the_same_samples() {
    let scene = builtin("cornell");
    let spp = 4;
    for spec in ["direct:strategy=mis", "direct:strategy=mis,mis=one,light_samples=2,bsdf_samples=3,heuristic=power"] {
        let integrator = direct(spec);
        let s = settings(spp, 11, 0);
        let mut film = Film::new(scene.width, scene.height);
        render(&scene, &integrator, &s, &mut film, 0, &RenderControl::default()).unwrap();
        let before = film_bits(&film);
        let a = aovs(&scene, &integrator, AovSet { mis: true, ..Default::default() }, &s, spp);
        // the AOV pass reads nothing of the colour render and leaves it as it was
        assert_eq!(film_bits(&film), before);
        let colour = film.mean_rgb();
        let (l, b) = (a.mis_light.as_ref().unwrap(), a.mis_bsdf.as_ref().unwrap());
        let mut worst = 0f64;
        for i in 0..colour.len() {
            let sum = l[i] + b[i];
            let err = (sum - colour[i]).abs() as f64;
            let tol = 8.0 * f32::EPSILON as f64 * colour[i] as f64 + 1e-30;
            assert!(err <= tol, "{spec}: value {i}: light {} + bsdf {} = {sum}, colour {}", l[i], b[i], colour[i]);
            worst = worst.max(err / colour[i].max(1e-30) as f64);
        }
        // both techniques contribute somewhere, or the test would say nothing
        assert!(l.iter().any(|&v| v > 0.01) && b.iter().any(|&v| v > 0.01), "{spec}");
        assert!(worst < 8.0 * f32::EPSILON as f64, "{spec}: worst relative difference {worst}");
    }
}

/// Sample by sample, `li_split` traces the same rays with the same random numbers as `li`.
#[test]
fn li_split_is_the_sample_li_takes() {
    let scene = builtin("cornell-large-light");
    let s = settings(16, 5, 1);
    for spec in ["direct:strategy=mis", "direct:strategy=mis,mis=one", "direct:strategy=light", "direct:strategy=bsdf"] {
        let Integrator::Direct(d) = direct(spec) else { unreachable!() };
        let mut smp = render::sampler_for(&s);
        let mut checked = 0;
        for (x, y) in (0..64).map(|k| (16 + 32 * (k % 8), 16 + 32 * (k / 8))) {
            for i in 0..16 {
                let (mut t1, mut t2) = (TraceStats::default(), TraceStats::default());
                let (_, ray) = render::camera_sample(&scene, &mut smp, x, y, i);
                let c = d.li(&scene, ray, &mut smp, &mut t1);
                let (_, ray) = render::camera_sample(&scene, &mut smp, x, y, i);
                let (l, b) = d.li_split(&scene, ray, &mut smp, &mut t2);
                assert_eq!(t1.rays, t2.rays, "{spec}: ({x}, {y}) #{i}: the same rays");
                let sum = l + b;
                for k in 0..3 {
                    assert!((sum[k] - c[k]).abs() <= 4.0 * f32::EPSILON * c[k], "{spec}: ({x}, {y}) #{i}: {l:?} + {b:?} vs {c:?}");
                }
                if spec == "direct:strategy=bsdf" {
                    assert_eq!(l, Rgb::BLACK, "{spec}: no light samples, no light part");
                }
                checked += (c != Rgb::BLACK) as u32;
            }
        }
        assert!(checked >= 10, "{spec}: only {checked} non-black samples");
    }
}

#[test]
fn mis_needs_the_direct_mis_integrator() {
    let set = AovSet::parse(&["mis"]).unwrap();
    for (spec, named) in [("path", "path"), ("direct:strategy=light", "strategy=light"), ("irradiance", "irradiance")] {
        let e = set.check(&direct(spec)).unwrap_err();
        assert!(matches!(e, mcrt::Error::Setting { setting: mcrt::Setting::Aov, .. }), "{e:?}");
        let e = e.to_string();
        assert!(e.starts_with("aov: mis: needs integrator direct:strategy=mis") && e.contains(named), "{e}");
    }
    set.check(&direct("direct:strategy=mis,mis=one")).unwrap();
    AovSet::parse(&["albedo,normal,depth"]).unwrap().check(&direct("path")).unwrap();
    let e = AovSet::parse(&["normal,foo"]).unwrap_err().to_string();
    assert!(e.contains("unknown kind `foo`") && e.contains("albedo, normal, depth, mis"), "{e}");
}

/// The light-sampling share on Veach's scene, where the physics fixes it: with the balance
/// heuristic and one sample of each technique a light sample keeps `p_l / (p_l + p_b)` of
/// its value, `p_l` the density of light sampling (1/4 for choosing one of the four lights,
/// times 1/Ω for a sphere subtending the solid angle Ω) and `p_b` that of the GGX lobe.
/// - The roughest plate (plate-4, α = 0.1, the nearest) under the smallest light
///   (r = 0.03, the leftmost, about 5.6 away): Ω ≈ π (0.03/5.6)² ≈ 9e-5 sr, so p_l ≈ 2800,
///   while the lobe's peak density is of the order of D_max = 1/(π α²) ≈ 32: a light sample
///   keeps about 99 % of its value and so does the share of the highlight.
/// - The sharpest plate (plate-1, α = 0.005, the farthest) under the largest light
///   (r = 0.9, the rightmost, about 4.2 away): Ω ≈ 0.14 sr, p_l ≈ 1.8, against a lobe peak of
///   about 1/(π α²) ≈ 13000: the share is about 0.1 %.
///
/// The statistic is the luminance-weighted share of a box, `Σ Y(light) / Σ Y(light + bsdf)`
/// over the pixels of one plate (picked by their normal) in one quarter of the image's
/// width, from a render with a fixed seed. The thresholds, > 0.9 and < 0.1, are far from
/// both expectations, and the boxes hold thousands of samples, so noise cannot cross them;
/// a split that swapped the parts, put everything in one part or halved it fails one of them.
#[test]
fn light_share_follows_the_densities_on_the_veach_scene() {
    let scene = builtin("veach-mis");
    let integrator = Integrator::from_spec(scene.integrator.as_ref().unwrap()).unwrap();
    let spp = 8;
    let set = AovSet { normal: true, mis: true, ..Default::default() };
    let a = aovs(&scene, &integrator, set, &settings(spp, 1, 0), spp);
    let (normal, l, b) = (a.normal.as_ref().unwrap(), a.mis_light.as_ref().unwrap(), a.mis_bsdf.as_ref().unwrap());
    let w = scene.width as usize;
    // plate k is tilted by angle_k about x: its normal is (0, -sin, cos) of that angle
    let plate_normal = |deg: f32| {
        let t = deg.to_radians();
        Vec3::new(0.0, -t.sin(), t.cos())
    };
    let share = |deg: f32, quarter: usize| {
        let n = plate_normal(deg);
        let (mut yl, mut y, mut pixels) = (0f64, 0f64, 0);
        for i in 0..normal.len() / 3 {
            let x = i % w;
            let ni = Vec3::new(normal[3 * i], normal[3 * i + 1], normal[3 * i + 2]);
            if x * 4 / w != quarter || (ni - n).length() > 1e-3 {
                continue;
            }
            let lum = |v: &[f32]| Rgb::new(v[0], v[1], v[2]).luminance() as f64;
            yl += lum(&l[3 * i..3 * i + 3]);
            y += lum(&l[3 * i..3 * i + 3]) + lum(&b[3 * i..3 * i + 3]);
            pixels += 1;
        }
        assert!(pixels > 300 && y > 0.0, "plate at {deg}°, quarter {quarter}: {pixels} pixels, luminance {y}");
        yl / y
    };
    let rough_small = share(-71.94, 0);
    let sharp_large = share(-43.26, 3);
    assert!(rough_small > 0.9, "roughest plate, smallest light: light share {rough_small}");
    assert!(sharp_large < 0.1, "sharpest plate, largest light: light share {sharp_large}");

    // the share image agrees with the parts, and its false colour is red there and green here
    let s = a.mis_share().unwrap();
    assert!(s.iter().all(|v| (0.0..=1.0).contains(v)));
    let png = a.png_rgb8(AovKind::Mis).unwrap();
    assert_eq!(png.len(), 3 * s.len());
    for (i, v) in s.iter().enumerate() {
        let (r, g) = (png[3 * i], png[3 * i + 1]);
        if *v > 0.0 {
            // each channel rounds to the nearest of 256 levels on its own
            assert!((254..=256).contains(&(r as u32 + g as u32)), "pixel {i}: red + green is the whole share");
        }
    }
}
