//! The scattering models `phong`, `roughconductor`, `mirror`, the dielectrics, the plastics and
//! the principled models of `mcrt::bsdf`,
//! against the contract of its module docs and against their own formulas, and the checks
//! the scene loader makes of their parameters.
//!
//! **Statistics, and why a wrong model cannot pass by accident.** All seeds are fixed, so each
//! test always passes or always fails; the levels say how often a correct model would fail
//! over random seeds.
//! - *Chi-square* of `sample` against `pdf` (phong, roughconductor): `10^6` samples per case,
//!   binned twice over the whole sphere, once on a 25 x 51 grid in `(cos θ, φ)` of the shading
//!   frame and once in a frame around the mirror direction, on a 21 x 41 grid over a cap that
//!   holds most of the glossy lobe plus one cell for the rest of the sphere (the peak of a narrow
//!   lobe then spans many cells). Expected counts are the pdf integrated over each cell by
//!   adaptive quadrature (`testkit::quad`), rejected samples fall in a cell of probability
//!   `1 - ∫ pdf`, cells expected below 5 are pooled, and the p-value is the regularized upper
//!   incomplete gamma function `Q(dof/2, χ²/2)`. Each test is held to the Šidák level
//!   `1 - (1 - α)^(1/N_CHI2)` with `α = 0.01` for the family of all of them. A direction where
//!   the pdf is 0 fails outright. A density wrong by a relative `ε` over a region of
//!   probability `m` raises the statistic by about `n m ε²` (its non-centrality): 2500 for
//!   `ε = 5%` everywhere and 250 over a tenth of the sphere, against a standard deviation
//!   `sqrt(2 dof) ≈ 40` of the statistic and a level of about 3.7 of them. Checked: scaling
//!   `α` by 1.03 in `RoughConductor::pdf` alone, or phong's glossy density by 1.05, fails
//!   nearly every one of these tests.
//! - *z-tests* (an albedo estimated from samples against its quadrature value, the frequency of
//!   reflection against the Fresnel factor): `|z| < 5`, which a correct model exceeds with
//!   probability `5.7e-7` per test; the standard errors are estimated from the same samples.
//! - *Energy*: the mean sample weight, an estimate of `∫ f |cos θ_i| dω_i`, must not exceed 1
//!   (nor the model's `albedo`, documented as exact or an upper bound) by more than 4 standard
//!   errors: probability `3.2e-5` per case for a model right at the bound.
//! - *Identities* (sample against `eval`/`pdf`, reciprocity, Snell's law, the ideal weights)
//!   hold per sample up to `f32` rounding (relative `1e-5`, a few dozen ulps), and a wrong
//!   formula is off by far more.

use mcrt::bsdf::{
    fresnel_dielectric, reflect, Bsdf, BsdfModel, BsdfSample, CoatingTable, ComplexIor, Conductor, Dielectric, Diffuse, Distribution, Lobe,
    Microfacet, Phong, Plastic, Principled, PrincipledThin, RoughConductor, RoughDielectric, RoughPlastic, ThinDielectric,
};
use mcrt::math::{Frame, Rgb, Vec2, Vec3};
use mcrt::sampling::{warp, Pcg32};
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use testkit::{direction, integrate_2d, Chi2Result, MeanVar, Quadrature, SphereGrid};

/// Family-wise significance of the chi-square tests, and their number: (10 phong + 8
/// microfacet + 4 plastic configurations) x 4 directions `wo` x 2 grids, 5 rough
/// dielectrics x 6 directions (4 outside, 2 inside) x 2 grids, and 5 principled
/// configurations x 4 directions outside, plus 2 inside for the 2 that transmit, x 2 grids.
const ALPHA: f64 = 0.01;
const N_CHI2: usize = (10 + 8 + 4) * 4 * 2 + 5 * 6 * 2 + (5 * 4 + 2 * 2) * 2;
const CHI2_SAMPLES: u64 = 1_000_000;
/// Two-sided z-test threshold: `P(|Z| > 5) = 5.7e-7`.
const Z_MAX: f64 = 5.0;
/// One-sided energy bound: `P(Z > 4) = 3.2e-5`.
const Z_ENERGY: f64 = 4.0;
/// Relative agreement of quantities computed two ways in `f32`.
const REL: f32 = 1e-5;

// ---------------------------------------------------------------------------------------
// cases

fn dir(theta_deg: f32, phi_deg: f32) -> Vec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    Vec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

/// Directions above the surface: normal incidence, 30 and 60 degrees, and grazing
/// (`cos θ = 0.1`), at assorted azimuths.
fn wos() -> [Vec3; 4] {
    [Vec3::Z, dir(30.0, 20.0), dir(60.0, 135.0), dir(0.1f32.acos().to_degrees(), 250.0)]
}

/// Exponents 1, 10, 100, each with a mostly diffuse, a mostly glossy and a purely glossy mix,
/// and one purely diffuse configuration.
fn phong_cases() -> Vec<(String, Phong)> {
    let mixes = [(Rgb::new(0.6, 0.3, 0.1), Rgb::splat(0.3)), (Rgb::splat(0.1), Rgb::new(0.8, 0.7, 0.6)), (Rgb::BLACK, Rgb::splat(0.9))];
    let mut v = Vec::new();
    for n in [1.0, 10.0, 100.0] {
        for (kd, ks) in mixes {
            v.push((format!("phong n = {n}, kd = {:?}, ks = {:?}", kd.to_array(), ks.to_array()), Phong { kd, ks, exponent: n }));
        }
    }
    v.push(("phong kd only".into(), Phong { kd: Rgb::new(0.7, 0.5, 0.3), ks: Rgb::BLACK, exponent: 10.0 }));
    v
}

fn rough(distribution: Distribution, alpha_u: f32, alpha_v: f32, sample_visible: bool, metal: Option<&str>) -> RoughConductor {
    RoughConductor {
        microfacet: Microfacet { distribution, alpha_u, alpha_v, sample_visible },
        ior: metal.map(|m| ComplexIor::named(m).unwrap()),
        specular_reflectance: Rgb::new(1.0, 0.8, 0.6),
    }
}

/// Isotropic GGX at three roughnesses (`F = 1`), and anisotropic GGX, isotropic and
/// anisotropic Beckmann, both sampled by visible normals and by all normals, with metals'
/// Fresnel factors.
fn microfacet_cases() -> Vec<(String, RoughConductor)> {
    use Distribution::{Beckmann, Ggx};
    let mut v: Vec<(String, RoughConductor)> = [0.05, 0.2, 0.7]
        .into_iter()
        .map(|alpha| (format!("roughconductor ggx alpha = {alpha}"), rough(Ggx, alpha, alpha, true, None)))
        .collect();
    v.push(("roughconductor ggx alpha = (0.05, 0.4), Au".into(), rough(Ggx, 0.05, 0.4, true, Some("Au"))));
    v.push(("roughconductor beckmann alpha = 0.2, Cu".into(), rough(Beckmann, 0.2, 0.2, true, Some("Cu"))));
    v.push(("roughconductor beckmann alpha = (0.4, 0.1), Al".into(), rough(Beckmann, 0.4, 0.1, true, Some("Al"))));
    v.push(("roughconductor ggx alpha = 0.3, all normals".into(), rough(Ggx, 0.3, 0.3, false, None)));
    v.push(("roughconductor beckmann alpha = (0.3, 0.15), all normals, Cr".into(), rough(Beckmann, 0.3, 0.15, false, Some("Cr"))));
    v
}

/// The isotropic GGX cases (F = 1, visible normals), whose pdf and weights have closed forms.
fn ggx_cases() -> Vec<(String, RoughConductor)> {
    microfacet_cases().into_iter().take(3).collect()
}

/// The non-delta models under test, with the cosine of the cap (around the mirror direction)
/// that the second chi-square grid covers: about 95% of the phong lobe (`P(cos α < c) =
/// c^(n+1)`), about 90% of the GGX normals (`P(tan² θ_h < 9 α²) = 0.9`, and `ωi` turns by
/// `2 θ_h`).
fn glossy_cases() -> Vec<(String, Bsdf, f64)> {
    let mut v: Vec<(String, Bsdf, f64)> =
        phong_cases().into_iter().map(|(n, p)| (n, Bsdf::Phong(p), 0.05f64.powf(1.0 / (p.exponent as f64 + 1.0)))).collect();
    for (n, g) in microfacet_cases() {
        let alpha = g.microfacet.alpha_u.max(g.microfacet.alpha_v) as f64;
        let cap = (2.0 * (3.0 * alpha).atan()).min(PI - 0.1).cos();
        v.push((n, Bsdf::RoughConductor(g), cap));
    }
    // the plastics' diffuse (and glossy) parts; their specular samples are counted as
    // rejected by the chi-square tests, which then expect `1 - ∫ pdf` of them
    for (n, b) in plastic_cases() {
        v.push((n, b, 0.0));
    }
    v
}

/// Smooth plastics (a delta lobe over a diffuse one) and rough ones (a glossy lobe over it).
fn plastic_cases() -> Vec<(String, Bsdf)> {
    let rough = |distribution, alpha: f32, eta: f32, d: Rgb, nonlinear| {
        Bsdf::RoughPlastic(RoughPlastic {
            microfacet: Microfacet::isotropic(distribution, alpha),
            diffuse_reflectance: d,
            specular_reflectance: Rgb::WHITE,
            eta,
            nonlinear,
            specular_sampling_weight: 1.0 / (1.0 + d.mean()),
            table: CoatingTable::of(distribution, alpha, eta),
        })
    };
    vec![
        ("plastic default".into(), Bsdf::Plastic(Plastic::new(Rgb::splat(0.5), Rgb::WHITE, 1.49, false))),
        ("plastic red, nonlinear, eta 1.8".into(), Bsdf::Plastic(Plastic::new(Rgb::new(0.8, 0.1, 0.1), Rgb::splat(0.6), 1.8, true))),
        ("roughplastic ggx alpha = 0.2".into(), rough(Distribution::Ggx, 0.2, 1.49, Rgb::new(0.1, 0.3, 0.7), false)),
        ("roughplastic beckmann alpha = 0.4, nonlinear".into(), rough(Distribution::Beckmann, 0.4, 1.6, Rgb::splat(0.6), true)),
    ]
}

// ---------------------------------------------------------------------------------------
// helpers

fn to_f64(w: Vec3) -> [f64; 3] {
    [w.x as f64, w.y as f64, w.z as f64]
}

fn to_vec3(d: [f64; 3]) -> Vec3 {
    Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32)
}

fn rel_close(a: f32, b: f32, rel: f32) -> bool {
    a == b || (a - b).abs() <= rel * a.abs().max(b.abs())
}

fn rgb_close(a: Rgb, b: Rgb, rel: f32) -> bool {
    (0..3).all(|c| rel_close(a[c], b[c], rel))
}

fn draw(bsdf: &impl BsdfModel, wo: Vec3, rng: &mut Pcg32) -> Option<BsdfSample> {
    let u_lobe = rng.next_f32();
    bsdf.sample(wo, u_lobe, Vec2::new(rng.next_f32(), rng.next_f32()))
}

/// `f(i, item)` for every item, on all cores (results in order).
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(usize, &T) -> R + Sync) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    let threads = std::thread::available_parallelism().map_or(4, |n| n.get()).clamp(1, items.len().max(1));
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= items.len() {
                    break;
                }
                let r = f(i, &items[i]);
                out.lock().unwrap()[i] = Some(r);
            });
        }
    });
    out.into_inner().unwrap().into_iter().map(|r| r.expect("every item mapped")).collect()
}

/// Quadrature settings for the integrals of this file: a relative `1e-5` per piece, well above
/// the `f32` noise of the integrands (the default `1e-6` costs ten times as much here); the
/// normalisation integrals of [`ggx_normalisation`] come out within `2e-6` of 1 with it.
const QUAD: Quadrature = Quadrature { tol: 1e-11, rel: 1e-5, min_depth: 1, max_depth: 20, probe: 1e-3 };

/// `∫ g dω` over the band `z0 ≤ cos θ ≤ z1` of the sphere, by adaptive quadrature over a
/// grid of 32 x 64 cells in `(cos θ, φ)` (fine enough that each cell sees the peak of the
/// narrowest lobe tested). A jump of `g` must lie on an edge of the band.
fn band_integral(g: &dyn Fn([f64; 3]) -> f64, z0: f64, z1: f64) -> f64 {
    let (n_cos, n_phi) = (32, 64);
    let q = QUAD;
    let h = |z: f64, phi: f64| g(direction(z, phi));
    let mut sum = 0.0;
    for i in 0..n_cos {
        for j in 0..n_phi {
            let (za, zb) = (z0 + (z1 - z0) * i as f64 / n_cos as f64, z0 + (z1 - z0) * (i + 1) as f64 / n_cos as f64);
            let (p0, p1) = (2.0 * PI * j as f64 / n_phi as f64, 2.0 * PI * (j + 1) as f64 / n_phi as f64);
            sum += integrate_2d(&h, za, zb, p0, p1, &q);
        }
    }
    sum
}

/// `∫ g dω` over the upper hemisphere.
fn hemisphere_integral(g: &dyn Fn([f64; 3]) -> f64) -> f64 {
    band_integral(g, 0.0, 1.0)
}

/// The directional albedo `∫ f cos θ_i dω_i` per channel, by quadrature.
fn albedo_by_quadrature(bsdf: &impl BsdfModel, wo: Vec3) -> [f64; 3] {
    [0, 1, 2].map(|c| hemisphere_integral(&|w| bsdf.eval(wo, to_vec3(w))[c] as f64 * w[2]))
}

/// Mean sample weight per channel over `n` samples (a rejected sample counts 0); with
/// `undo_radiance_scale`, refracted weights are multiplied by `η²`.
fn mean_weight(bsdf: &impl BsdfModel, wo: Vec3, n: usize, seed: u64, undo_radiance_scale: bool) -> [MeanVar; 3] {
    let mut rng = Pcg32::new(seed, 3);
    let mut m = [MeanVar::new(); 3];
    for _ in 0..n {
        let w = match draw(bsdf, wo, &mut rng) {
            Some(s) if undo_radiance_scale => s.weight * (s.eta * s.eta),
            Some(s) => s.weight,
            None => Rgb::BLACK,
        };
        for (c, mc) in m.iter_mut().enumerate() {
            mc.add(w[c] as f64);
        }
    }
    m
}

// ---------------------------------------------------------------------------------------
// phong and roughconductor: sampling against pdf

#[test]
fn chi2_sample_matches_pdf() {
    let mut jobs = Vec::new();
    for (name, bsdf, cap) in glossy_cases() {
        for wo in wos() {
            jobs.push((name.clone(), bsdf, cap, wo));
        }
    }
    assert_eq!(
        2 * jobs.len() + 2 * rough_dielectric_jobs().len() + 2 * principled_jobs().len(),
        N_CHI2,
        "N_CHI2 must count every chi-square test of this file"
    );
    let results: Vec<[Chi2Result; 2]> = par_map(&jobs, |k, (name, bsdf, cap, wo)| {
        let wo = *wo;
        let seed = 1000 + k as u64;
        let mut rng = Pcg32::new(seed, 0);
        let local = SphereGrid { quad: QUAD, ..SphereGrid::sphere().with_resolution(25, 51) }.chi2(
            &format!("{name}, wo = {wo}, shading frame"),
            CHI2_SAMPLES,
            || draw(bsdf, wo, &mut rng).filter(|s| !s.is_delta()).map(|s| to_f64(s.wi)),
            |wi| bsdf.pdf(wo, to_vec3(wi)) as f64,
        );
        let frame = Frame::from_normal(reflect(wo));
        let mut rng = Pcg32::new(seed, 1);
        let lobe = SphereGrid { quad: QUAD, ..SphereGrid::cap(*cap).with_resolution(21, 41) }.chi2(
            &format!("{name}, wo = {wo}, cap cos >= {cap:.4} around the mirror direction"),
            CHI2_SAMPLES,
            || draw(bsdf, wo, &mut rng).filter(|s| !s.is_delta()).map(|s| to_f64(frame.to_local(s.wi))),
            |w| bsdf.pdf(wo, frame.to_world(to_vec3(w)).normalize()) as f64,
        );
        [local, lobe]
    });
    let failed: Vec<String> = results.iter().flatten().filter(|r| !r.passes(ALPHA, N_CHI2)).map(|r| r.to_string()).collect();
    assert!(failed.is_empty(), "{} of {N_CHI2} chi-square tests failed:\n{}", failed.len(), failed.join("\n"));
}

/// Each sample's `f`, `pdf` and `weight` against `eval`, `pdf` and `f cos θ_i / pdf`.
#[test]
fn sample_agrees_with_eval_and_pdf() {
    let mut rng = Pcg32::new(7, 2);
    for (name, bsdf, _) in glossy_cases() {
        assert!(!bsdf.is_delta(), "{name}");
        for wo in wos() {
            let mut accepted = 0;
            for _ in 0..20_000 {
                let Some(s) = draw(&bsdf, wo, &mut rng) else { continue };
                accepted += 1;
                let ctx = || format!("{name}, wo = {wo}, wi = {}", s.wi);
                if let (true, Bsdf::Plastic(p)) = (s.is_delta(), bsdf) {
                    // the coating's mirror reflection: weight R_s F / P(specular)
                    let f = fresnel_dielectric(wo.z, p.eta).0;
                    assert!(s.wi == reflect(wo) && rgb_close(s.weight * s.pdf, p.specular_reflectance * f, REL), "{}: {s:?}", ctx());
                    continue;
                }
                assert!((s.wi.length() - 1.0).abs() < 1e-5, "{}: wi is not a unit vector", ctx());
                assert!(s.wi.z > 0.0, "{}: a reflection below the surface", ctx());
                assert!(matches!(s.lobe, Lobe::Diffuse | Lobe::Glossy) && !s.is_delta() && s.eta == 1.0, "{}: {s:?}", ctx());
                assert!(s.pdf > 0.0 && s.pdf.is_finite(), "{}: pdf {}", ctx(), s.pdf);
                let f = bsdf.eval(wo, s.wi);
                assert!(rgb_close(s.f, f, REL), "{}: f = {:?}, eval = {f:?}", ctx(), s.f);
                let p = bsdf.pdf(wo, s.wi);
                assert!(rel_close(s.pdf, p, REL), "{}: pdf = {}, pdf() = {p}", ctx(), s.pdf);
                let w = s.f * (s.wi.z / s.pdf);
                assert!(rgb_close(s.weight, w, REL), "{}: weight = {:?}, f cos / pdf = {w:?}", ctx(), s.weight);
            }
            // phong loses glossy samples below the surface, but none at normal incidence
            assert!(accepted > 0, "{name}, wo = {wo}: every sample rejected");
            if wo == Vec3::Z && matches!(bsdf, Bsdf::Phong(_)) {
                assert_eq!(accepted, 20_000, "{name}: samples rejected at normal incidence");
            }
        }
    }
}

/// One-sided models: nothing below the surface, from either direction.
#[test]
fn one_sided() {
    let mut rng = Pcg32::new(11, 2);
    let below = [-Vec3::Z, Vec3::new(0.6, 0.0, -0.8), Vec3::new(0.0, 1.0, 0.0)];
    let mut models: Vec<(String, Bsdf)> = glossy_cases().into_iter().map(|(n, b, _)| (n, b)).collect();
    models.push(("mirror".into(), Bsdf::Conductor(Conductor::mirror(Rgb::WHITE))));
    for (name, bsdf) in models {
        for wo in below {
            assert!(bsdf.albedo(wo).is_black(), "{name}: albedo below the surface, wo = {wo}");
            for _ in 0..200 {
                assert!(draw(&bsdf, wo, &mut rng).is_none(), "{name}: a sample for wo = {wo} below the surface");
                let wi = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                assert!(bsdf.eval(wo, wi).is_black() && bsdf.pdf(wo, wi) == 0.0, "{name}: wo = {wo}, wi = {wi}");
                assert!(bsdf.eval(wi, wo).is_black() && bsdf.pdf(wi, wo) == 0.0, "{name}: wo = {wi}, wi = {wo}");
            }
        }
    }
}

#[test]
fn reciprocity() {
    let mut rng = Pcg32::new(12, 2);
    for (name, bsdf, _) in glossy_cases() {
        for _ in 0..20_000 {
            let wo = warp::square_to_uniform_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = warp::square_to_uniform_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let (a, b) = (bsdf.eval(wo, wi), bsdf.eval(wi, wo));
            // (3e-5: the Fresnel factors at the half vector, F(wo·m) and F(wi·m), round apart
            // at grazing angles)
            assert!(rgb_close(a, b, 3e-5), "{name}: f(wo = {wo}, wi = {wi}) = {a:?} but f(wi, wo) = {b:?}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// energy

/// The mean weight, an estimate of `∫ f |cos θ_i| dω_i`, is at most 1 and at most the
/// model's `albedo` (exact or an upper bound); where `albedo` is exact (mirror, dielectric) it
/// also matches it. For the dielectric the radiance scale `1/η²` of refraction, which moves
/// radiance between media without absorbing energy, is undone first.
#[test]
fn energy_is_conserved() {
    let mut models: Vec<(String, Bsdf, bool)> = glossy_cases().into_iter().map(|(n, b, _)| (n, b, false)).collect();
    for n in [1.0, 100.0] {
        models.push((
            format!("phong kd + ks = 1, n = {n}"),
            Bsdf::Phong(Phong { kd: Rgb::splat(0.5), ks: Rgb::splat(0.5), exponent: n }),
            false,
        ));
    }
    for alpha in [0.05, 0.7] {
        models.push((
            format!("white roughconductor alpha = {alpha}"),
            Bsdf::RoughConductor(RoughConductor { specular_reflectance: Rgb::WHITE, ..rough(Distribution::Ggx, alpha, alpha, true, None) }),
            false,
        ));
    }
    models.push(("mirror".into(), Bsdf::Conductor(Conductor::mirror(Rgb::new(1.0, 0.9, 0.5))), true));
    let glass =
        |int_ior, ext_ior, r, t| Bsdf::Dielectric(Dielectric { int_ior, ext_ior, specular_reflectance: r, specular_transmittance: t });
    models.push(("glass".into(), glass(1.5, 1.0, Rgb::WHITE, Rgb::WHITE), true));
    models.push(("tinted glass in water".into(), glass(1.5, 1.33, Rgb::new(0.9, 1.0, 0.3), Rgb::new(1.0, 0.5, 0.7)), true));
    for (name, eta) in [("thin glass", 1.5), ("thin diamond", 2.419)] {
        let sheet = ThinDielectric {
            int_ior: eta,
            ext_ior: 1.0,
            specular_reflectance: Rgb::new(0.9, 1.0, 0.5),
            specular_transmittance: Rgb::WHITE,
        };
        models.push((name.into(), Bsdf::ThinDielectric(sheet), true));
    }
    let mut jobs = Vec::new();
    for (name, bsdf, exact) in models {
        let two_sided = matches!(bsdf, Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_));
        for wo in wos() {
            jobs.push((name.clone(), bsdf, exact, wo));
            if two_sided {
                jobs.push((name.clone(), bsdf, exact, -wo));
            }
        }
    }
    par_map(&jobs, |k, (name, bsdf, exact, wo)| {
        let m = mean_weight(bsdf, *wo, 200_000, 500 + k as u64, true);
        let albedo = bsdf.albedo(*wo);
        for (c, mc) in m.iter().enumerate() {
            let (mean, se) = (mc.mean(), mc.std_error());
            let ctx = format!("{name}, wo = {wo}, channel {c}: mean weight {mean:.6} ± {se:.2e}, albedo {}", albedo[c]);
            assert!(mean <= 1.0 + Z_ENERGY * se + 1e-6, "{ctx}: more energy out than in");
            assert!(mean <= albedo[c] as f64 + Z_ENERGY * se + 1e-6, "{ctx}: above the albedo");
            if *exact {
                assert!((mean - albedo[c] as f64).abs() <= Z_MAX * se + 1e-5, "{ctx}: the albedo is not exact");
            }
        }
    });
}

/// `ρ(wo)` estimated from the sample weights (with rejected samples as 0) against the
/// integral `∫ f cos θ_i dω_i` by quadrature (z-test); this checks the sampler's weights as a
/// whole, including the losses below the horizon. `albedo` is an upper bound, exact at normal
/// incidence for phong.
#[test]
fn albedo_matches_quadrature() {
    let mut jobs = Vec::new();
    for (name, bsdf, _) in glossy_cases() {
        for wo in wos() {
            jobs.push((name.clone(), bsdf, wo));
        }
    }
    jobs.push(("phong kd + ks = 1".into(), Bsdf::Phong(Phong { kd: Rgb::splat(0.4), ks: Rgb::splat(0.6), exponent: 5.0 }), wos()[2]));
    par_map(&jobs, |k, (name, bsdf, wo)| {
        let mut quad = albedo_by_quadrature(bsdf, *wo);
        // a smooth plastic's mirror reflection, R_s F, is not in eval
        if let Bsdf::Plastic(p) = bsdf {
            let f = fresnel_dielectric(wo.z, p.eta).0;
            for (c, q) in quad.iter_mut().enumerate() {
                *q += (p.specular_reflectance[c] * f) as f64;
            }
        }
        let m = mean_weight(bsdf, *wo, 1_000_000, 700 + k as u64, false);
        let albedo = bsdf.albedo(*wo);
        for c in 0..3 {
            let t = m[c].z_test(quad[c]);
            let ctx = format!("{name}, wo = {wo}, channel {c}");
            // the quadrature's own error (about 1e-6) matters only when the weights have no
            // variance, as with ideal sampling
            assert!((t.mean - t.expected).abs() < Z_MAX * t.se + 2e-6, "{ctx}: {t}");
            assert!(albedo[c] as f64 >= quad[c] - 1e-5, "{ctx}: albedo {} below ρ = {}", albedo[c], quad[c]);
            // the smooth plastic's albedo is a bound within 1% of the exact value
            if matches!(bsdf, Bsdf::Plastic(_)) {
                assert!(albedo[c] as f64 <= 1.01 * quad[c] + 1e-5, "{ctx}: albedo {} more than 1% above ρ = {}", albedo[c], quad[c]);
            }
            if matches!(bsdf, Bsdf::Phong(_)) && *wo == Vec3::Z {
                assert!((albedo[c] as f64 - quad[c]).abs() < 1e-4, "{ctx}: albedo {} != ρ = {} at normal incidence", albedo[c], quad[c]);
            }
        }
    });
}

/// With `ks = 0`, phong samples are cosine-distributed, proportional to `f cos θ_i`: none is
/// lost, and every weight is `kd`, exactly. Includes `u` on the edges of the square, which the
/// concentric map sends to the horizon.
#[test]
fn phong_diffuse_sampling_is_ideal() {
    let mut rng = Pcg32::new(13, 2);
    for kd in [Rgb::new(0.7, 0.5, 0.3), Rgb::splat(1.0), Rgb::new(0.0, 0.2, 0.9)] {
        for exponent in [1.0, 30.0] {
            let p = Phong { kd, ks: Rgb::BLACK, exponent };
            for wo in wos() {
                for _ in 0..20_000 {
                    let s = draw(&p, wo, &mut rng).unwrap_or_else(|| panic!("no sample for wo = {wo}"));
                    assert_eq!(s.weight, kd, "kd = {kd:?}, wo = {wo}, wi = {}", s.wi);
                    assert_eq!(s.lobe, Lobe::Diffuse);
                }
                for u in [Vec2::ZERO, Vec2::new(0.0, 0.3), Vec2::new(0.7, 0.0)] {
                    let s = p.sample(wo, 0.5, u).unwrap_or_else(|| panic!("no sample for wo = {wo}, u = {u}"));
                    assert!(s.wi.z > 0.0 && s.weight == kd, "wo = {wo}, u = {u}: {s:?}");
                }
                assert_eq!(p.albedo(wo), kd);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// roughconductor: the microfacet distribution

/// `∫ D cos θ_h dω_h = 1`, `∫ D_wo dω_h = 1`, and `∫ pdf dω_i = 1 - P(rejection)`, with
/// `P(rejection)` the same density `p_m(h) / (4 wo·h)` (`h = (wo + wi)/|wo + wi|`)
/// integrated over the directions `wi` below the surface (it vanishes below
/// `cos θ_i = -cos θ_o`, where `h` leaves the upper hemisphere: that jump and the horizon are
/// edges of the bands integrated over). At normal incidence with isotropic GGX
/// `P(rejection) = α² / (1 + α²)`.
#[test]
fn microfacet_normalisation() {
    let mut jobs = Vec::new();
    for (name, g) in microfacet_cases() {
        for wo in wos() {
            jobs.push((name.clone(), g, wo));
        }
    }
    par_map(&jobs, |_, (name, g, wo)| {
        let wo = *wo;
        let ctx = format!("{name}, wo = {wo}");
        let m = g.microfacet;
        let d = hemisphere_integral(&|h| m.d(to_vec3(h)) as f64 * h[2]);
        assert!((d - 1.0).abs() < 2e-5, "{ctx}: ∫ D cos = {d}");
        let v = hemisphere_integral(&|h| m.pdf(wo, to_vec3(h)) as f64);
        assert!((v - 1.0).abs() < 2e-5, "{ctx}: ∫ p_m = {v}");
        let p = hemisphere_integral(&|wi| g.pdf(wo, to_vec3(wi)) as f64);
        let unclamped = |wi: [f64; 3]| {
            let h = (wo + to_vec3(wi)).normalize_or_zero();
            let wo_h = wo.dot(h);
            if wo_h <= 0.0 {
                0.0
            } else {
                (m.pdf(wo, h) / (4.0 * wo_h)) as f64
            }
        };
        let lost = band_integral(&unclamped, -wo.z as f64, 0.0);
        // sampling all normals also draws some that face away from wo, which are rejected:
        // p_m integrated over the hemisphere around wo (none are lost for visible normals); in
        // a frame around wo, where that hemisphere's edge is a band edge and p_m = D cos θ_m
        // falls continuously to 0 at the shading horizon
        let facing = if m.sample_visible {
            1.0
        } else {
            let around = Frame::from_normal(wo);
            hemisphere_integral(&|w| m.pdf(wo, around.to_world(to_vec3(w)).normalize()) as f64)
        };
        // (for all normals the density of wi has an integrable singularity at wi = -wo, where
        // wo·h -> 0, which the quadrature resolves only to about 1e-3 at grazing wo)
        let tol = if m.sample_visible { 2e-5 } else { 1e-3 };
        assert!((p + lost - facing).abs() < tol, "{ctx}: ∫ pdf = {p}, P(rejection) = {lost}, P(m faces wo) = {facing}");
        if wo == Vec3::Z && m.distribution == Distribution::Ggx && m.alpha_u == m.alpha_v && m.sample_visible {
            let a2 = (m.alpha_u as f64).powi(2);
            assert!((lost - a2 / (1.0 + a2)).abs() < 1e-4, "{ctx}: P(rejection) = {lost}, expected α²/(1 + α²) = {}", a2 / (1.0 + a2));
        }
    });
}

/// The weight of a VNDF sample is `R G1(wi)`: the masking of the outgoing direction only.
#[test]
fn ggx_weight_is_masking() {
    let mut rng = Pcg32::new(14, 2);
    for (name, g) in ggx_cases() {
        for wo in wos() {
            for _ in 0..5000 {
                let Some(s) = draw(&g, wo, &mut rng) else { continue };
                let h = (wo + s.wi).normalize();
                let want = g.specular_reflectance * g.microfacet.g1(s.wi, h);
                assert!(rgb_close(s.weight, want, REL), "{name}, wo = {wo}: weight {:?} != R G1(wi) = {want:?}", s.weight);
                assert_eq!(s.lobe, Lobe::Glossy);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// roughdielectric: reflection and refraction through microfacets

/// GGX and Beckmann, isotropic and anisotropic, by visible normals and by all normals (with
/// the widened roughness), into glass and into water.
fn rough_dielectric_cases() -> Vec<(String, RoughDielectric)> {
    use Distribution::{Beckmann, Ggx};
    let case = |distribution, alpha_u, alpha_v, sample_visible, int_ior| RoughDielectric {
        microfacet: Microfacet { distribution, alpha_u, alpha_v, sample_visible },
        int_ior,
        ext_ior: 1.0,
        specular_reflectance: Rgb::new(1.0, 0.9, 0.8),
        specular_transmittance: Rgb::new(0.7, 0.8, 1.0),
    };
    vec![
        ("roughdielectric ggx alpha = 0.2, glass".into(), case(Ggx, 0.2, 0.2, true, 1.5)),
        ("roughdielectric beckmann alpha = 0.3, water".into(), case(Beckmann, 0.3, 0.3, true, 1.33)),
        ("roughdielectric ggx alpha = (0.1, 0.4), glass".into(), case(Ggx, 0.1, 0.4, true, 1.5)),
        ("roughdielectric ggx alpha = 0.3, all normals".into(), case(Ggx, 0.3, 0.3, false, 1.5)),
        ("roughdielectric beckmann alpha = 0.25, all normals".into(), case(Beckmann, 0.25, 0.25, false, 1.5)),
    ]
}

/// Every case from the directions of [`wos`] outside and two of them from inside.
fn rough_dielectric_jobs() -> Vec<(String, RoughDielectric, Vec3)> {
    let mut jobs = Vec::new();
    for (name, b) in rough_dielectric_cases() {
        let w = wos();
        for wo in w.into_iter().chain([-w[1], -w[2]]) {
            jobs.push((name.clone(), b, wo));
        }
    }
    jobs
}

/// The direction of the smooth interface's refraction of `wo` (its mirror direction under
/// total internal reflection): the centre of the transmitted lobe.
fn refracted(b: &RoughDielectric, wo: Vec3) -> Vec3 {
    let eta = if wo.z > 0.0 { b.int_ior / b.ext_ior } else { b.ext_ior / b.int_ior };
    let (f, cos_t) = fresnel_dielectric(wo.z.abs(), eta);
    if f >= 1.0 {
        return reflect(wo);
    }
    Vec3::new(-wo.x / eta, -wo.y / eta, -cos_t.copysign(wo.z)).normalize()
}

/// Chi-square of `sample` against `pdf` over the whole sphere (both lobes), and over a cap
/// around the refracted direction holding most of the transmitted lobe.
#[test]
fn rough_dielectric_chi2() {
    let jobs = rough_dielectric_jobs();
    let results: Vec<[Chi2Result; 2]> = par_map(&jobs, |k, (name, b, wo)| {
        let (b, wo) = (Bsdf::RoughDielectric(*b), *wo);
        let seed = 5000 + k as u64;
        let mut rng = Pcg32::new(seed, 0);
        let sphere = SphereGrid { quad: QUAD, ..SphereGrid::sphere().with_resolution(25, 51) }.chi2(
            &format!("{name}, wo = {wo}, shading frame"),
            CHI2_SAMPLES,
            || draw(&b, wo, &mut rng).map(|s| to_f64(s.wi)),
            |wi| b.pdf(wo, to_vec3(wi)) as f64,
        );
        let Bsdf::RoughDielectric(rd) = b else { unreachable!() };
        let frame = Frame::from_normal(refracted(&rd, wo));
        let mut rng = Pcg32::new(seed, 1);
        let cap = SphereGrid { quad: QUAD, ..SphereGrid::cap(0.7).with_resolution(21, 41) }.chi2(
            &format!("{name}, wo = {wo}, cap around the refracted direction"),
            CHI2_SAMPLES,
            || draw(&b, wo, &mut rng).map(|s| to_f64(frame.to_local(s.wi))),
            |w| b.pdf(wo, frame.to_world(to_vec3(w)).normalize()) as f64,
        );
        [sphere, cap]
    });
    let failed: Vec<String> = results.iter().flatten().filter(|r| !r.passes(ALPHA, N_CHI2)).map(|r| r.to_string()).collect();
    assert!(failed.is_empty(), "{} of {} chi-square tests failed:\n{}", failed.len(), 2 * jobs.len(), failed.join("\n"));
}

/// Each sample against `eval`, `pdf`, `f |cos θ_i| / pdf`, its side (a reflection stays, a
/// refraction crosses), its `eta`, and Snell's law through the half vector; the pdf
/// integrates to at most 1 over the sphere; and the mean weight with the radiance scale
/// undone stays within `max(R, T)` (the documented albedo bound).
#[test]
fn rough_dielectric_samples_are_consistent() {
    let mut rng = Pcg32::new(21, 2);
    for (name, b, wo) in rough_dielectric_jobs() {
        let bsdf = Bsdf::RoughDielectric(b);
        let (mut reflected, mut refracted) = (0, 0);
        for _ in 0..20_000 {
            let Some(s) = draw(&bsdf, wo, &mut rng) else { continue };
            let ctx = || format!("{name}, wo = {wo}, wi = {}", s.wi);
            assert!((s.wi.length() - 1.0).abs() < 1e-5 && s.lobe == Lobe::Glossy, "{}: {s:?}", ctx());
            assert!(rgb_close(s.f, bsdf.eval(wo, s.wi), REL), "{}: f = {:?}, eval = {:?}", ctx(), s.f, bsdf.eval(wo, s.wi));
            assert!(rel_close(s.pdf, bsdf.pdf(wo, s.wi), REL), "{}: pdf {} against {}", ctx(), s.pdf, bsdf.pdf(wo, s.wi));
            assert!(rgb_close(s.weight, s.f * (s.wi.z.abs() / s.pdf), REL), "{}: weight {:?}", ctx(), s.weight);
            if s.wi.z * wo.z > 0.0 {
                reflected += 1;
                assert_eq!(s.eta, 1.0, "{}", ctx());
            } else {
                refracted += 1;
                let eta = if wo.z > 0.0 { b.int_ior / b.ext_ior } else { b.ext_ior / b.int_ior };
                assert!(rel_close(s.eta, eta, 1e-6), "{}: eta {} against {eta}", ctx(), s.eta);
                // Snell through the generalised half vector m ∝ wo + η wi: the tangential
                // parts of wo and η wi about m cancel, i.e. |wo × m| = η |wi × m|
                let m = (wo + s.wi * eta).normalize();
                let (a, c) = (wo.cross(m).length(), eta * s.wi.cross(m).length());
                assert!((a - c).abs() < 1e-4, "{}: Snell's law {a} against {c}", ctx());
            }
        }
        assert!(reflected > 0 && (refracted > 0 || wo.z < 0.0), "{name}, wo = {wo}: {reflected} reflected, {refracted} refracted");
        let total = band_integral(&|wi| bsdf.pdf(wo, to_vec3(wi)) as f64, -1.0, 1.0);
        assert!(total <= 1.0 + 1e-3, "{name}, wo = {wo}: ∫ pdf = {total}");
        weight_within_albedo(&name, &bsdf, wo, 700);
    }
}

/// Reciprocity of the rough dielectric with the radiance scale undone: `f(ωo, ωi) / η_o² =
/// f(ωi, ωo) / η_i²` (Veach's generalised reciprocity of a refracting BSDF, radiance mode),
/// i.e. equality for reflection and `f(ωo, ωi) = f(ωi, ωo) (η_o / η_i)²` across.
#[test]
fn rough_dielectric_reciprocity() {
    let mut rng = Pcg32::new(22, 2);
    for (name, b) in rough_dielectric_cases() {
        let bsdf = Bsdf::RoughDielectric(b);
        for _ in 0..20_000 {
            let wo = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let ior = |w: Vec3| if w.z > 0.0 { b.ext_ior } else { b.int_ior };
            let (a, c) = (bsdf.eval(wo, wi) / (ior(wo) * ior(wo)), bsdf.eval(wi, wo) / (ior(wi) * ior(wi)));
            // (1e-3 relative and 1e-5 absolute, against peaks of 1 to 10: the half vector of a
            // refraction cancels in f32 near grazing and critical angles)
            let ok = (0..3).all(|k| (a[k] - c[k]).abs() <= 1e-3 * a[k].abs().max(c[k].abs()) + 1e-5);
            assert!(ok, "{name}: wo = {wo}, wi = {wi}: {a:?} against {c:?}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// principled and principledthin: many lobes, both sides

/// The principled model's defaults, a tinted anisotropic metal with a clearcoat, a rough
/// satin with sheen and fake subsurface, a tinted rough glass, and two thin sheets.
fn principled_cases() -> Vec<(String, Bsdf)> {
    let p = Principled::default;
    let glass = Principled {
        base_color: Rgb::new(0.9, 0.8, 0.6),
        roughness: 0.3,
        spec_trans: 0.8,
        transmission: true,
        metallic: 0.1,
        eta: Principled::eta_of(Some(1.45), 0.5, true),
        ..p()
    };
    vec![
        ("principled default".into(), Bsdf::Principled(p())),
        (
            "principled metal 0.7, spec_tint 0.5, anisotropic 0.5, clearcoat 0.6".into(),
            Bsdf::Principled(Principled {
                base_color: Rgb::new(0.9, 0.6, 0.3),
                roughness: 0.35,
                metallic: 0.7,
                spec_tint: 0.5,
                anisotropic: 0.5,
                clearcoat: 0.6,
                clearcoat_gloss: 0.5,
                ..p()
            }),
        ),
        (
            "principled satin: sheen 0.8, sheen_tint 0.5, flatness 0.6, roughness 0.8".into(),
            Bsdf::Principled(Principled {
                base_color: Rgb::new(0.7, 0.2, 0.2),
                roughness: 0.8,
                sheen: 0.8,
                sheen_tint: 0.5,
                flatness: 0.6,
                ..p()
            }),
        ),
        ("principled glass: spec_trans 0.8, eta 1.45, roughness 0.3".into(), Bsdf::Principled(glass)),
        (
            "principledthin: spec_trans 0.6, diff_trans 0.6, eta 1.4, spec_tint 0.3, sheen 0.4".into(),
            Bsdf::PrincipledThin(PrincipledThin {
                base_color: Rgb::new(0.3, 0.7, 0.2),
                roughness: 0.4,
                spec_trans: 0.6,
                diff_trans: 0.3,
                eta: 1.4,
                spec_tint: 0.3,
                sheen: 0.4,
                flatness: 0.3,
                ..PrincipledThin::default()
            }),
        ),
    ]
}

/// Whether a principled case samples from inside (the opaque one is black there).
fn transmits(b: &Bsdf) -> bool {
    match b {
        Bsdf::Principled(p) => p.transmission,
        _ => true,
    }
}

/// Every case from the directions of [`wos`] outside, and from two of them inside for those
/// that transmit.
fn principled_jobs() -> Vec<(String, Bsdf, Vec3)> {
    let mut jobs = Vec::new();
    for (name, b) in principled_cases() {
        let w = wos();
        let inside: &[Vec3] = if transmits(&b) { &[-w[1], -w[2]] } else { &[] };
        for wo in w.iter().chain(inside) {
            jobs.push((name.clone(), b, *wo));
        }
    }
    jobs
}

/// Chi-square of `sample` against `pdf` over the whole sphere (all lobes), and over a cap
/// around the mirror direction that holds most of the specular reflection.
#[test]
fn principled_chi2() {
    let jobs = principled_jobs();
    let results: Vec<[Chi2Result; 2]> = par_map(&jobs, |k, (name, b, wo)| {
        let (b, wo) = (*b, *wo);
        let seed = 9000 + k as u64;
        let mut rng = Pcg32::new(seed, 0);
        let sphere = SphereGrid { quad: QUAD, ..SphereGrid::sphere().with_resolution(25, 51) }.chi2(
            &format!("{name}, wo = {wo}, shading frame"),
            CHI2_SAMPLES,
            || draw(&b, wo, &mut rng).map(|s| to_f64(s.wi)),
            |wi| b.pdf(wo, to_vec3(wi)) as f64,
        );
        let frame = Frame::from_normal(reflect(wo));
        let mut rng = Pcg32::new(seed, 1);
        let cap = SphereGrid { quad: QUAD, ..SphereGrid::cap(0.6).with_resolution(21, 41) }.chi2(
            &format!("{name}, wo = {wo}, cap around the mirror direction"),
            CHI2_SAMPLES,
            || draw(&b, wo, &mut rng).map(|s| to_f64(frame.to_local(s.wi))),
            |w| b.pdf(wo, frame.to_world(to_vec3(w)).normalize()) as f64,
        );
        [sphere, cap]
    });
    let failed: Vec<String> = results.iter().flatten().filter(|r| !r.passes(ALPHA, N_CHI2)).map(|r| r.to_string()).collect();
    assert!(failed.is_empty(), "{} of {} chi-square tests failed:\n{}", failed.len(), 2 * jobs.len(), failed.join("\n"));
}

/// Each sample against `eval`, `pdf` and `f |cos θ_i| / pdf`, its lobe and `eta` (the index
/// crossed by a refraction, 1 otherwise and for the thin sheet); the pdf integrates to at
/// most 1 over the sphere; and the mean weight, with the radiance scale of refraction undone,
/// stays within `albedo` (an upper bound).
#[test]
fn principled_samples_are_consistent() {
    let mut rng = Pcg32::new(23, 2);
    for (name, bsdf, wo) in principled_jobs() {
        let (mut same_side, mut across) = (0, 0);
        for _ in 0..20_000 {
            let Some(s) = draw(&bsdf, wo, &mut rng) else { continue };
            let ctx = || format!("{name}, wo = {wo}, wi = {}", s.wi);
            assert!((s.wi.length() - 1.0).abs() < 1e-5 && !s.is_delta(), "{}: {s:?}", ctx());
            assert!(rgb_close(s.f, bsdf.eval(wo, s.wi), REL), "{}: f = {:?}, eval = {:?}", ctx(), s.f, bsdf.eval(wo, s.wi));
            assert!(rel_close(s.pdf, bsdf.pdf(wo, s.wi), REL), "{}: pdf {} against {}", ctx(), s.pdf, bsdf.pdf(wo, s.wi));
            assert!(rgb_close(s.weight, s.f * (s.wi.z.abs() / s.pdf), REL), "{}: weight {:?}", ctx(), s.weight);
            let refracts = matches!(bsdf, Bsdf::Principled(_)) && s.wi.z * wo.z < 0.0;
            let eta = match bsdf {
                Bsdf::Principled(p) if refracts && wo.z > 0.0 => p.eta,
                Bsdf::Principled(p) if refracts => 1.0 / p.eta,
                _ => 1.0,
            };
            assert!(rel_close(s.eta, eta, 1e-6), "{}: eta {} against {eta}", ctx(), s.eta);
            if s.wi.z * wo.z > 0.0 {
                same_side += 1;
            } else {
                across += 1;
                assert!(s.lobe != Lobe::Diffuse || matches!(bsdf, Bsdf::PrincipledThin(_)), "{}: a diffuse transmission", ctx());
            }
        }
        assert!(same_side > 0 && (across > 0 || !transmits(&bsdf)), "{name}, wo = {wo}: {same_side} reflected, {across} transmitted");
        let total = band_integral(&|wi| bsdf.pdf(wo, to_vec3(wi)) as f64, -1.0, 0.0)
            + band_integral(&|wi| bsdf.pdf(wo, to_vec3(wi)) as f64, 0.0, 1.0);
        assert!(total <= 1.0 + 1e-3, "{name}, wo = {wo}: ∫ pdf = {total}");
        weight_within_albedo(&name, &bsdf, wo, 800);
    }
}

/// The principled models are reciprocal, with the radiance scale of refraction undone as for
/// the rough dielectric; the thin sheet only in reflection: Mitsuba's specular transmission
/// through it asks `ωi·h < 0` of the unmirrored `ωi` at the half vector of the mirrored pair,
/// a condition that does not hold both ways (mcrt keeps it, to agree with Mitsuba).
#[test]
fn principled_reciprocity() {
    let mut rng = Pcg32::new(24, 2);
    for (name, bsdf) in principled_cases() {
        for _ in 0..20_000 {
            let wo = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let (a, c) = match bsdf {
                Bsdf::Principled(p) => {
                    let ior = |w: Vec3| if w.z > 0.0 { 1.0 } else { p.eta };
                    (bsdf.eval(wo, wi) / (ior(wo) * ior(wo)), bsdf.eval(wi, wo) / (ior(wi) * ior(wi)))
                }
                _ if wo.z * wi.z < 0.0 => continue,
                _ => (bsdf.eval(wo, wi), bsdf.eval(wi, wo)),
            };
            let ok = (0..3).all(|k| (a[k] - c[k]).abs() <= 1e-3 * a[k].abs().max(c[k].abs()) + 1e-5);
            assert!(ok, "{name}: wo = {wo}, wi = {wi}: {a:?} against {c:?}");
        }
    }
}

/// Seen from inside, the opaque principled model is black and samples nothing; a thin sheet
/// looks the same from both sides.
#[test]
fn principled_sides() {
    let mut rng = Pcg32::new(25, 2);
    for (name, bsdf) in principled_cases() {
        for _ in 0..2000 {
            let wo = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = warp::square_to_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            match bsdf {
                Bsdf::PrincipledThin(_) => {
                    let (a, c) = (bsdf.eval(wo, wi), bsdf.eval(-wo, -wi));
                    assert!(rgb_close(a, c, REL), "{name}: wo = {wo}, wi = {wi}: {a:?} against {c:?}");
                    assert!(rel_close(bsdf.pdf(wo, wi), bsdf.pdf(-wo, -wi), REL), "{name}: wo = {wo}, wi = {wi}");
                }
                _ if !transmits(&bsdf) && wo.z < 0.0 => {
                    assert!(bsdf.eval(wo, wi).is_black(), "{name}: wo = {wo}, wi = {wi}");
                    assert!(draw(&bsdf, wo, &mut rng).is_none(), "{name}: a sample from inside, wo = {wo}");
                }
                _ => {}
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// mirror

#[test]
fn mirror_reflects() {
    let r = Rgb::new(0.9, 0.6, 0.3);
    let m = Bsdf::Conductor(Conductor::mirror(r));
    assert!(m.is_delta());
    let mut rng = Pcg32::new(15, 2);
    for _ in 0..10_000 {
        let wo = warp::square_to_uniform_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
        if wo.z <= 0.0 {
            continue;
        }
        let s = draw(&m, wo, &mut rng).unwrap_or_else(|| panic!("no sample for wo = {wo}"));
        assert_eq!(s.wi, Vec3::new(-wo.x, -wo.y, wo.z));
        assert_eq!((s.weight, s.pdf, s.lobe, s.eta), (r, 1.0, Lobe::Specular, 1.0));
        assert!(rgb_close(s.f * (s.wi.z / s.pdf), r, REL), "f = {:?}", s.f);
        assert!(m.eval(wo, s.wi).is_black() && m.pdf(wo, s.wi) == 0.0);
        assert_eq!(m.albedo(wo), r);
    }
}

// ---------------------------------------------------------------------------------------
// dielectric

/// Fresnel reflectance from the angle form of the Fresnel equations, in `f64`:
/// `r_s = -sin(θ_i - θ_t) / sin(θ_i + θ_t)`, `r_p = tan(θ_i - θ_t) / tan(θ_i + θ_t)`.
fn fresnel_reference(cos_i: f64, eta: f64) -> f64 {
    let ti = cos_i.clamp(0.0, 1.0).acos();
    let st = ti.sin() / eta;
    if st >= 1.0 {
        return 1.0;
    }
    if ti == 0.0 {
        return ((eta - 1.0) / (eta + 1.0)).powi(2);
    }
    let tt = st.asin();
    let rs = (ti - tt).sin() / (ti + tt).sin();
    let rp = (ti - tt).tan() / (ti + tt).tan();
    0.5 * (rs * rs + rp * rp)
}

fn glass() -> Dielectric {
    Dielectric {
        int_ior: 1.5,
        ext_ior: 1.0,
        specular_reflectance: Rgb::new(0.9, 0.8, 1.0),
        specular_transmittance: Rgb::new(1.0, 0.5, 0.7),
    }
}

#[test]
fn fresnel_matches_the_angle_form() {
    for eta in [1.5f32, 1.0 / 1.5, 1.33, 1.5 / 1.33, 2.4] {
        for k in 0..=2000 {
            let c = k as f32 / 2000.0;
            let (f, cos_t) = fresnel_dielectric(c, eta);
            let want = fresnel_reference(c as f64, eta as f64);
            // near the critical angle, cos θ_t = sqrt(1 - sin² θ_t) amplifies the f32 rounding
            // of sin² θ_t by 1 / (2 cos θ_t), and F changes at a rate of a few per unit cos θ_t
            let sin2_t = (1.0 - (c as f64).powi(2)) / (eta as f64).powi(2);
            let cos_t_ref = (1.0 - sin2_t).max(0.0).sqrt();
            let tol = 2e-6 + 1e-6 / cos_t_ref.max(1e-3);
            assert!((f as f64 - want).abs() < tol, "eta = {eta}, cos θ_i = {c}: F = {f}, reference {want}");
            if sin2_t < 1.0 {
                assert!((cos_t as f64 - cos_t_ref).abs() < 1e-6 / cos_t_ref.max(1e-3), "eta = {eta}, cos θ_i = {c}: cos θ_t = {cos_t}");
            } else {
                assert_eq!((f, cos_t), (1.0, 0.0), "eta = {eta}, cos θ_i = {c}: total internal reflection");
            }
        }
    }
}

/// For random `wo` on both sides, binned by side and by `|cos θ_o|` in tenths, the number of
/// reflections is a sum of Bernoulli trials with probabilities `F(wo)`: its z-score against
/// `Σ F` with variance `Σ F (1 - F)` is below 5 (where `F = 1` for all, as under total
/// internal reflection, every sample must reflect). Every sample is checked on the way:
/// reflections against the mirror direction, refractions against Snell's law.
#[test]
fn dielectric_chooses_by_fresnel_and_refracts_by_snell() {
    for g in [
        glass(),
        Dielectric { int_ior: 1.33, ext_ior: 1.0, specular_reflectance: Rgb::WHITE, specular_transmittance: Rgb::WHITE },
        Dielectric { int_ior: 1.5, ext_ior: 1.33, specular_reflectance: Rgb::WHITE, specular_transmittance: Rgb::WHITE },
    ] {
        let mut rng = Pcg32::new(16, g.int_ior.to_bits() as u64 ^ g.ext_ior.to_bits() as u64);
        for side in [1.0f32, -1.0] {
            let eta = if side > 0.0 { g.int_ior / g.ext_ior } else { g.ext_ior / g.int_ior };
            for bin in 0..10 {
                let (mut k, mut sum_p, mut var) = (0u64, 0.0f64, 0.0f64);
                let n = 100_000;
                for _ in 0..n {
                    let c = (bin as f32 + rng.next_f32()) / 10.0;
                    let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
                    let s = (1.0 - c * c).max(0.0).sqrt();
                    let wo = Vec3::new(s * phi.cos(), s * phi.sin(), side * c);
                    if wo.z == 0.0 {
                        continue;
                    }
                    let p = fresnel_reference(c as f64, eta as f64);
                    sum_p += p;
                    var += p * (1.0 - p);
                    let smp = draw(&g, wo, &mut rng).unwrap_or_else(|| panic!("no sample for wo = {wo}"));
                    let ctx = || format!("{g:?}, wo = {wo}, sample {smp:?}");
                    assert_eq!(smp.lobe, Lobe::Specular, "{}", ctx());
                    assert!(
                        (smp.f * (smp.wi.z.abs() / smp.pdf) - smp.weight).max_component().abs() <= 1e-4 * smp.weight.max_component(),
                        "{}",
                        ctx()
                    );
                    if smp.wi.z * wo.z > 0.0 {
                        k += 1;
                        assert_eq!(smp.wi, reflect(wo), "{}", ctx());
                        assert_eq!((smp.eta, smp.weight), (1.0, g.specular_reflectance), "{}", ctx());
                        assert!((smp.pdf as f64 - p).abs() < 1e-3, "{}: pdf != F = {p}", ctx());
                    } else {
                        assert!((smp.wi.length() - 1.0).abs() < 1e-5, "{}: not a unit vector", ctx());
                        assert!(smp.wi.z * wo.z < 0.0, "{}: a refraction on the same side", ctx());
                        let (sin_o, sin_t) = (wo.truncate().length(), smp.wi.truncate().length());
                        assert!(
                            (sin_t - sin_o / eta).abs() <= 1e-5 * sin_o.max(1e-3),
                            "{}: Snell: sin θ_t = {sin_t}, sin θ_o / η = {}",
                            ctx(),
                            sin_o / eta
                        );
                        // in the plane of incidence, on the far side of the normal
                        assert!(
                            smp.wi.truncate().dot(wo.truncate()) <= 0.0 && smp.wi.truncate().perp_dot(wo.truncate()).abs() < 1e-5,
                            "{}",
                            ctx()
                        );
                        assert_eq!(smp.eta, eta, "{}", ctx());
                        assert!(rgb_close(smp.weight, g.specular_transmittance / (eta * eta), REL), "{}: weight != T / η²", ctx());
                        assert!((smp.pdf as f64 - (1.0 - p)).abs() < 1e-3, "{}: pdf != 1 - F = {}", ctx(), 1.0 - p);
                    }
                    assert!(g.eval(wo, smp.wi).is_black() && g.pdf(wo, smp.wi) == 0.0, "{}", ctx());
                }
                let ctx = format!(
                    "{g:?}, side {side}, |cos θ_o| in [{}, {}): {k} reflections, expected {sum_p:.1}",
                    bin as f32 / 10.0,
                    (bin + 1) as f32 / 10.0
                );
                if var == 0.0 {
                    assert_eq!(k as f64, sum_p, "{ctx}");
                } else {
                    let z = (k as f64 - sum_p) / var.sqrt();
                    assert!(z.abs() < Z_MAX, "{ctx}: z = {z:.2}");
                }
            }
        }
    }
}

/// At normal incidence, from either side, reflection has probability `((η - 1)/(η + 1))²` and
/// refraction goes straight through.
#[test]
fn dielectric_at_normal_incidence() {
    let g = glass();
    let f0 = (0.5f64 / 2.5).powi(2);
    let mut rng = Pcg32::new(17, 2);
    for wo in [Vec3::Z, -Vec3::Z] {
        assert!((g.fresnel(wo) as f64 - f0).abs() < 1e-6, "F({wo}) = {}", g.fresnel(wo));
        let n = 1_000_000u64;
        let mut k = 0u64;
        for _ in 0..n {
            let s = draw(&g, wo, &mut rng).expect("a sample");
            if s.wi == wo {
                k += 1;
            } else {
                assert_eq!(s.wi, -wo);
            }
        }
        let z = (k as f64 - n as f64 * f0) / (n as f64 * f0 * (1.0 - f0)).sqrt();
        assert!(z.abs() < Z_MAX, "wo = {wo}: {k} reflections of {n}, expected {}: z = {z:.2}", n as f64 * f0);
    }
}

/// Beyond the critical angle (`sin θ > 1/1.5` inside glass) every sample reflects, whatever
/// `u_lobe`.
#[test]
fn dielectric_total_internal_reflection() {
    let g = glass();
    let crit = (1.0f32 / 1.5).asin().to_degrees();
    for k in 1..=50 {
        let theta = crit + (90.0 - crit) * k as f32 / 51.0;
        let wo = -dir(theta, 37.0 * k as f32);
        assert_eq!(g.fresnel(wo), 1.0, "θ = {theta}");
        for u_lobe in [0.0, 0.5, 0.999, 1.0 - f32::EPSILON / 2.0] {
            let s = g.sample(wo, u_lobe, Vec2::splat(0.5)).expect("a sample");
            assert_eq!((s.wi, s.eta, s.pdf), (reflect(wo), 1.0, 1.0), "θ = {theta}, u_lobe = {u_lobe}");
            assert_eq!(s.weight, g.specular_reflectance);
        }
        assert_eq!(g.albedo(wo), g.specular_reflectance);
    }
}

// ---------------------------------------------------------------------------------------
// the scene loader

fn load(materials: &str) -> Result<Vec<Bsdf>, String> {
    let text = format!("[camera]\norigin = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n\n[materials.m]\n{materials}\n");
    let src = Source { name: "t.toml".into(), text, dir: ".".into() };
    build_scene(&src).map(|s| s.materials.into_iter().map(|m| m.bsdf).collect()).map_err(|e| e.to_string())
}

#[test]
fn scene_materials_and_defaults() {
    let first = |m: &str| load(m).unwrap_or_else(|e| panic!("{m}: {e}"))[0];
    assert_eq!(first("type = \"diffuse\""), Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.5) }));
    assert_eq!(first("type = \"phong\""), Bsdf::Phong(Phong { kd: Rgb::splat(0.5), ks: Rgb::splat(0.2), exponent: 30.0 }));
    // an index of refraction by the name of its dielectric
    let Bsdf::Dielectric(d) = first("type = \"dielectric\"\nint_ior = \"water\"\next_ior = \"air\"") else { panic!("a dielectric") };
    assert_eq!((d.int_ior, d.ext_ior), (1.333, 1.000277));
    let Bsdf::Plastic(p) = first("type = \"plastic\"\nint_ior = \"polypropylene\"") else { panic!("a plastic") };
    assert_eq!(p.eta, 1.49);
    assert_eq!(
        first("type = \"phong\"\nkd = [0.7, 0.2, 0.1]\nks = 0.3\nexponent = 8"),
        Bsdf::Phong(Phong { kd: Rgb::new(0.7, 0.2, 0.1), ks: Rgb::splat(0.3), exponent: 8.0 })
    );
    assert_eq!(first("type = \"mirror\""), Bsdf::Conductor(Conductor::mirror(Rgb::WHITE)));
    assert_eq!(first("type = \"principled\""), Bsdf::Principled(Principled::default()));
    assert_eq!(first("type = \"principledthin\""), Bsdf::PrincipledThin(PrincipledThin::default()));
    // a transmitting principled model keeps η away from 1, as Mitsuba does
    let Bsdf::Principled(p) = first("type = \"principled\"\nspec_trans = 0.5\neta = 1") else { panic!("a principled material") };
    assert_eq!((p.eta, p.transmission), (1.001, true));
    let Bsdf::Principled(p) = first("type = \"principled\"\nspecular = 1") else { panic!("a principled material") };
    assert!((p.eta - (2.0 / (1.0 - 0.08f32.sqrt()) - 1.0)).abs() < 1e-6 && !p.transmission);
    let Bsdf::PrincipledThin(p) = first("type = \"principledthin\"\ndiff_trans = 1.5") else { panic!("a thin principled material") };
    assert_eq!(p.diff_trans, 0.75);
    assert_eq!(
        first("type = \"dielectric\""),
        Bsdf::Dielectric(Dielectric { int_ior: 1.5, ext_ior: 1.0, specular_reflectance: Rgb::WHITE, specular_transmittance: Rgb::WHITE })
    );
    assert_eq!(
        first("type = \"roughconductor\""),
        Bsdf::RoughConductor(RoughConductor {
            microfacet: Microfacet::isotropic(Distribution::Ggx, 0.1),
            ior: None,
            specular_reflectance: Rgb::WHITE
        })
    );
    assert_eq!(
        first("type = \"roughconductor\"\nalpha = 1\nspecular_reflectance = [0.9, 0.6, 0.5]"),
        Bsdf::RoughConductor(RoughConductor {
            microfacet: Microfacet::isotropic(Distribution::Ggx, 1.0),
            ior: None,
            specular_reflectance: Rgb::new(0.9, 0.6, 0.5)
        })
    );
}

#[test]
fn scene_material_errors() {
    let cases = [
        ("type = \"phong\"\nkd = 0.6\nks = 0.5", "t.toml:10: materials.m.ks: kd + ks must be at most 1 in every channel"),
        ("type = \"phong\"\nkd = [0.9, 0.1, 0.1]", "t.toml:9: materials.m.kd: kd + ks must be at most 1 in every channel"),
        ("type = \"phong\"\nexponent = 0", "materials.m.exponent: must be a positive finite number, got 0"),
        ("type = \"phong\"\nexponent = nan", "materials.m.exponent: must be a positive finite number, got NaN"),
        ("type = \"phong\"\nks = -0.1", "materials.m.ks: must be finite and non-negative"),
        ("type = \"roughconductor\"\nalpha = 0", "materials.m.alpha: must be in [0.0001, 1], got 0"),
        ("type = \"dielectric\"\nint_ior = \"glass\"", "materials.m.int_ior: unknown material `glass`; known: vacuum, helium"),
        ("type = \"thindielectric\"\next_ior = -1", "materials.m.ext_ior: must be a positive finite number, got -1"),
        ("type = \"roughconductor\"\nalpha = 1.5", "materials.m.alpha: must be in [0.0001, 1], got 1.5"),
        ("type = \"roughconductor\"\nspecular_reflectance = 1.2", "materials.m.specular_reflectance: must be at most 1"),
        ("type = \"dielectric\"\nint_ior = -1", "materials.m.int_ior: must be a positive finite number, got -1"),
        ("type = \"dielectric\"\next_ior = inf", "materials.m.ext_ior: must be a positive finite number, got inf"),
        ("type = \"dielectric\"\nspecular_transmittance = [1, 2, 1]", "materials.m.specular_transmittance: must be at most 1"),
        ("type = \"mirror\"\nreflectance = 1.01", "materials.m.reflectance: must be at most 1"),
        ("type = \"diffuse\"\nalpha = 0.1", "t.toml:9: materials.m.alpha: not a parameter of `diffuse`; allowed: reflectance"),
        ("type = \"mirror\"\nkd = 0.1", "materials.m.kd: not a parameter of `mirror`; allowed: reflectance"),
        (
            "type = \"dielectric\"\nreflectance = 0.5",
            "not a parameter of `dielectric`; allowed: int_ior, ext_ior, specular_reflectance, specular_transmittance",
        ),
        (
            "type = \"glass\"",
            "materials.m.type: unknown material `glass`; allowed: diffuse, phong, mirror, conductor, dielectric, thindielectric, roughconductor, roughdielectric, plastic, roughplastic, principled, principledthin, twosided",
        ),
        ("type = \"phong\"\nshininess = 3", "unknown field `shininess`"),
        ("type = \"principled\"\neta = 1.5\nspecular = 0.3", "materials.m.specular: give `eta` or `specular`, not both"),
        ("type = \"principled\"\nmetallic = 1.2", "materials.m.metallic: must be in [0, 1], got 1.2"),
        ("type = \"principled\"\nmain_specular_sampling_rate = -1", "materials.m.main_specular_sampling_rate: must be finite and non-negative"),
        ("type = \"principledthin\"\ndiff_trans = 2.5", "materials.m.diff_trans: must be in [0, 2], got 2.5"),
        ("type = \"principledthin\"\nclearcoat = 0.5", "materials.m.clearcoat: not a parameter of `principledthin`"),
    ];
    for (m, want) in cases {
        match load(m) {
            Ok(_) => panic!("accepted:\n{m}"),
            Err(e) => assert!(e.contains(want), "{m}:\n  got  {e}\n  want {want}"),
        }
    }
}

/// The mean sample weight from `wo` (100,000 samples, stream `seed`) stays within the
/// model's albedo bound, per channel, up to `Z_ENERGY` standard errors.
fn weight_within_albedo(name: &str, bsdf: &Bsdf, wo: Vec3, seed: u64) {
    let m = mean_weight(bsdf, wo, 100_000, seed, true);
    let albedo = bsdf.albedo(wo);
    for (c, mc) in m.iter().enumerate() {
        assert!(
            mc.mean() <= albedo[c] as f64 + Z_ENERGY * mc.std_error() + 1e-6,
            "{name}, wo = {wo}: mean weight {} above the albedo {}",
            mc.mean(),
            albedo[c]
        );
    }
}
