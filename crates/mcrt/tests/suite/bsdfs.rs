//! The BSDF contract of `mcrt::bsdf` (see its module docs), checked for every model through
//! the [`Bsdf`] enum and the [`BsdfModel`] trait:
//! - `sample` draws `wi` with the density `pdf` (chi-square, `10^6` samples per `wo`, odd
//!   `(cos θ, φ)` grid over the whole sphere, so that a sample below the horizon, where the
//!   density is zero, fails the test);
//! - a sample's `f`, `pdf` and `weight` agree with `eval`, `pdf` and `f |cos θ_i| / pdf`;
//! - `albedo(wo)` is `∫ f |cos θ_i| dω_i` (z-test of an estimate from uniform directions);
//! - the Lambertian model samples ideally: every sample's weight is the albedo;
//! - reflection is one-sided: black when `wo` or `wi` is below the surface;
//! - sampling never fails for `wo` above the surface (the pdf integrates to 1, so a failure
//!   is probability the pdf does not account for).

use mcrt::bsdf::{Bsdf, BsdfModel, Diffuse, Lobe};
use mcrt::math::{Rgb, Vec2, Vec3};
use mcrt::sampling::{warp, Pcg32};
use testkit::{MeanVar, SphereGrid};

/// Family-wise significance of the chi-square tests and their number (models x `wo`).
const ALPHA: f64 = 0.01;
const N_CHI2: usize = 3;
/// `|z|` above which a z-test fails: `P(|Z| > 5) = 5.7e-7` per test for a correct albedo.
const Z_MAX: f64 = 5.0;

fn models() -> Vec<(&'static str, Bsdf)> {
    vec![
        ("diffuse", Bsdf::Diffuse(Diffuse { reflectance: Rgb::new(0.8, 0.5, 0.2) })),
        ("white diffuse", Bsdf::Diffuse(Diffuse { reflectance: Rgb::WHITE })),
    ]
}

/// Directions above the surface: normal, 45 degrees, and grazing at 85 degrees, at assorted
/// azimuths.
fn wos() -> Vec<Vec3> {
    let dir = |theta_deg: f32, phi_deg: f32| {
        let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
        Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
    };
    vec![Vec3::Z, dir(45.0, 30.0), dir(85.0, 200.0)]
}

fn to_f64(w: Vec3) -> [f64; 3] {
    [w.x as f64, w.y as f64, w.z as f64]
}

fn to_vec3(d: [f64; 3]) -> Vec3 {
    Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32)
}

fn rel_close(a: f32, b: f32, rel: f32) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) || a == b
}

fn rgb_close(a: Rgb, b: Rgb, rel: f32) -> bool {
    (0..3).all(|c| rel_close(a[c], b[c], rel))
}

#[test]
fn sample_matches_pdf() {
    // one model per lobe shape: the reflectance does not change the directions
    let (name, bsdf) = &models()[0];
    for (k, wo) in wos().into_iter().enumerate() {
        let mut rng = Pcg32::new(100 + k as u64, 0);
        let res = SphereGrid::sphere().chi2(
            &format!("{name}, wo = {wo}"),
            1_000_000,
            || bsdf.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32())).map(|s| to_f64(s.wi)),
            |wi| bsdf.pdf(wo, to_vec3(wi)) as f64,
        );
        res.assert_passes(ALPHA, N_CHI2);
    }
}

/// `f`, `pdf` and `weight` of each sample against `eval` and `pdf`, to `f32` rounding
/// (a relative `1e-5` is a few dozen ulps).
#[test]
fn sample_agrees_with_eval_and_pdf() {
    let mut rng = Pcg32::new(7, 1);
    for (name, bsdf) in models() {
        assert!(!bsdf.is_delta(), "{name}");
        for wo in wos() {
            for _ in 0..20_000 {
                let (ul, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
                // failures are the subject of `sampling_never_fails_above_the_surface`
                let Some(s) = bsdf.sample(wo, ul, u) else { continue };
                let ctx = format!("{name}, wo = {wo}, wi = {}", s.wi);
                assert!((s.wi.length() - 1.0).abs() < 1e-5, "{ctx}: wi is not a unit vector");
                assert!(s.wi.z > 0.0, "{ctx}: a reflection below the surface");
                assert_eq!(s.lobe, Lobe::Diffuse, "{ctx}");
                assert!(!s.is_delta() && s.eta == 1.0, "{ctx}");
                assert!(s.pdf > 0.0 && s.pdf.is_finite(), "{ctx}: pdf {}", s.pdf);
                assert!(rgb_close(s.f, bsdf.eval(wo, s.wi), 1e-5), "{ctx}: f = {:?}, eval = {:?}", s.f, bsdf.eval(wo, s.wi));
                assert!(rel_close(s.pdf, bsdf.pdf(wo, s.wi), 1e-5), "{ctx}: pdf = {}, pdf() = {}", s.pdf, bsdf.pdf(wo, s.wi));
                let w = s.f * (s.wi.z.abs() / s.pdf);
                assert!(rgb_close(s.weight, w, 1e-5), "{ctx}: weight = {:?}, f cos / pdf = {w:?}", s.weight);
            }
        }
    }
}

/// Cosine sampling of a Lambertian BRDF is ideal: `f cos θ / p = ρ` for every sample, so the
/// throughput update has zero variance and equals the albedo up to rounding.
#[test]
fn diffuse_sampling_is_ideal() {
    let mut rng = Pcg32::new(8, 1);
    for (name, bsdf) in models() {
        for wo in wos() {
            let albedo = bsdf.albedo(wo);
            for _ in 0..20_000 {
                let Some(s) = bsdf.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32())) else { continue };
                assert!(rgb_close(s.weight, albedo, 1e-6), "{name}, wo = {wo}: weight {:?} != albedo {albedo:?}", s.weight);
                let w = s.f * (s.wi.z / s.pdf);
                assert!(rgb_close(w, albedo, 1e-5), "{name}, wo = {wo}: f cos / pdf = {w:?} != albedo {albedo:?}");
            }
        }
    }
}

/// `albedo(wo)` against the Monte Carlo estimate of `∫ f |cos θ_i| dω_i` with `wi` uniform on
/// the sphere (`4π f |cos θ_i|`, variance estimated from the samples), per channel.
#[test]
fn albedo_is_the_integral_of_f_cos() {
    let mut rng = Pcg32::new(9, 1);
    for (name, bsdf) in models() {
        for wo in wos() {
            let mut est = [MeanVar::new(), MeanVar::new(), MeanVar::new()];
            for _ in 0..200_000 {
                let wi = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let v = bsdf.eval(wo, wi) * (wi.z.abs() / warp::uniform_sphere_pdf());
                for (c, e) in est.iter_mut().enumerate() {
                    e.add(v[c] as f64);
                }
            }
            let albedo = bsdf.albedo(wo);
            for (c, e) in est.iter().enumerate() {
                let t = e.z_test(albedo[c] as f64);
                assert!(t.z().abs() < Z_MAX, "{name}, wo = {wo}, channel {c}: {t}");
            }
        }
    }
}

#[test]
fn one_sided() {
    let mut rng = Pcg32::new(10, 1);
    let below = [-Vec3::Z, Vec3::new(0.6, 0.0, -0.8), Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.999_999_9, -0.000_447_2)];
    for (name, bsdf) in models() {
        for wo in below {
            assert!(bsdf.albedo(wo).is_black(), "{name}: albedo below the surface, wo = {wo}");
            for _ in 0..1000 {
                let u = Vec2::new(rng.next_f32(), rng.next_f32());
                assert!(bsdf.sample(wo, rng.next_f32(), u).is_none(), "{name}: a sample for wo = {wo} below the surface");
                let wi = warp::square_to_uniform_sphere(u);
                assert!(bsdf.eval(wo, wi).is_black(), "{name}: f(wo = {wo}, wi = {wi}) is not black");
                assert_eq!(bsdf.pdf(wo, wi), 0.0, "{name}: pdf(wo = {wo}, wi = {wi})");
            }
        }
        for wo in wos() {
            for wi in below {
                assert!(bsdf.eval(wo, wi).is_black(), "{name}: f(wo = {wo}, wi = {wi}) with wi below the surface");
                assert_eq!(bsdf.pdf(wo, wi), 0.0, "{name}: pdf(wo = {wo}, wi = {wi}) with wi below the surface");
            }
        }
    }
}

/// The edges of the unit square, where warps meet the boundary of their domain: `u.x = 0` or
/// `u.y = 0` (reached with probability `2^-24` each by a sampler's `f32` numbers), and the
/// largest value below 1.
#[test]
fn sampling_never_fails_above_the_surface() {
    let edge = 1.0 - f32::EPSILON / 2.0;
    let mut failures = Vec::new();
    for (name, bsdf) in models() {
        for wo in wos() {
            for k in 0..=1024 {
                let t = (k as f32 / 1024.0).min(edge);
                for u in [Vec2::new(0.0, t), Vec2::new(t, 0.0), Vec2::new(edge, t), Vec2::new(t, edge)] {
                    if bsdf.sample(wo, 0.5, u).is_none() {
                        failures.push(format!("{name}, wo = {wo}, u = {u}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} failed samples, first: {:?}", failures.len(), &failures[..failures.len().min(5)]);
}
