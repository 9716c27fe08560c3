//! mcrt's BSDFs against Mitsuba 3's own, value by value: `eval` and `pdf` on 1,000 pairs of
//! directions per configuration, and for the delta models the sampled direction and weight,
//! from the tables in `tests/data/mitsuba/bsdf/` (written once by
//! `scripts/mitsuba/bsdf_tables.py` with Mitsuba's Python API; see its `index.toml`). Each
//! configuration is a Mitsuba `<bsdf>` element, loaded here through mcrt's XML reader, so the
//! test also holds the mapping of names, parameters and defaults to Mitsuba's.
//!
//! **Agreement** is `|mcrt - mitsuba| <= 1e-4 max(|mcrt|, |mitsuba|) + 1e-6 scale`, where the
//! scale is the configuration's largest value: both compute in `f32`, by different
//! arrangements of the same formulas, and a value below a millionth of the lobe's peak (a
//! Beckmann tail, say) keeps only its absolute accuracy. A wrong formula, parameter or
//! default misses by far more than either term. Documented differences, per model:
//! - Beckmann sampled by visible normals: mcrt's pdf is the exact density of its sampler
//!   (Smith's `G1` from `erf`), Mitsuba's takes Walter's rational fit of it (which is 1
//!   where `cot θ_o / α ≥ 1.6`), so the pdfs may differ by up to 0.32%; `eval`, which is the
//!   model itself, agrees to 1e-4 (it uses the fit, as Mitsuba does).
//!
//! Mitsuba's `mask` and `blendbsdf` are BSDFs; mcrt's are choices made at the surface (a
//! ray stops with the probability `opacity`, a blend scatters by one of its materials, see
//! `bsdf::material`). Their tables are held to the expected value of those choices at a
//! point: `opacity · Σ pⱼ fⱼ` for `eval` and `opacity · Σ pⱼ pdfⱼ` for `pdf`, which is the
//! density of the direction the surface scatters to (Mitsuba's value for both); `null` is
//! opacity 0, so both vanish.
//! - `principled` with a glossy clearcoat (`principled_plastic`, `α_c = 0.031`): near the
//!   peak of the GTR1 lobe its `1 + (α_c² - 1) cos² θ_h` cancels to about `α_c²`, so that one
//!   rounding of `cos² θ_h` in `f32` moves `D` by up to 7e-5 relative, in mcrt and Mitsuba
//!   alike. mcrt computes it in Mitsuba's order (one fused multiply-add) and agrees to 9e-5
//!   there, within the common tolerance; a cancellation-free form, closer to the exact value,
//!   would differ from Mitsuba's by up to 1.1e-4.
//!
//! For the models with densities, `sampled_densities_and_weights_match_mitsuba` also holds
//! `pdf` and `eval |cos θ_i| / pdf` to Mitsuba's `pdf` and weight at the directions Mitsuba's
//! own `sample` drew (the samples tables), which puts more of the checked pairs in the lobes'
//! peaks.

use mcrt::bsdf::{Bsdf, BsdfModel, Material};
use mcrt::math::{Vec2, Vec3};
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;
use std::path::{Path, PathBuf};

/// The configurations of the tables whose model mcrt has; every other name of the index
/// must be in [`NOT_YET`], so that a new table cannot be skipped silently.
const CHECKED: &[&str] = &[
    "diffuse",
    "blend_diffuse_conductor",
    "mask_diffuse",
    "null",
    "conductor_none",
    "conductor_au",
    "conductor_eta_k",
    "roughconductor_ggx_none",
    "roughconductor_ggx_cu",
    "roughconductor_beckmann_al",
    "roughconductor_default",
    "roughconductor_ggx_aniso",
    "roughconductor_beckmann_aniso",
    "roughconductor_ggx_novis",
    "roughconductor_beckmann_novis",
    "dielectric_default",
    "dielectric_water_named",
    "thindielectric_default",
    "thindielectric_diamond",
    "roughdielectric_ggx",
    "roughdielectric_beckmann",
    "roughdielectric_default",
    "roughdielectric_ggx_inv",
    "roughdielectric_ggx_aniso",
    "roughdielectric_ggx_novis",
    "plastic_default",
    "plastic_red",
    "plastic_nonlinear",
    "plastic_specular",
    "roughplastic_default",
    "roughplastic_ggx",
    "roughplastic_beckmann_nonlinear",
    "roughplastic_ggx_rough",
    "twosided_diffuse",
    "twosided_roughconductor",
    "principled_default",
    "principled_metal",
    "principled_plastic",
    "principled_sheen",
    "principled_aniso",
    "principled_glass",
    "principledthin_default",
    "principledthin_diffuse",
];

/// Tables of models mcrt does not have yet.
const NOT_YET: &[&str] = &[];

const REL: f32 = 1e-4;
const ABS: f32 = 1e-6;
/// The texture coordinates the tables were made at.
const UV: Vec2 = Vec2::new(0.3, 0.6);

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mitsuba/bsdf")
}

struct Config {
    name: String,
    xml: String,
}

fn configs() -> Vec<Config> {
    let text = std::fs::read_to_string(dir().join("index.toml")).unwrap();
    let index: toml::Table = text.parse().unwrap();
    index["config"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Config { name: c["name"].as_str().unwrap().to_string(), xml: c["xml"].as_str().unwrap().to_string() })
        .collect()
}

/// The rows of a table of `columns` little-endian `f32`.
fn rows(file: &str, columns: usize) -> Vec<Vec<f32>> {
    let bytes = std::fs::read(dir().join(file)).unwrap();
    let values: Vec<f32> = bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
    assert_eq!(values.len() % columns, 0, "{file}");
    values.chunks(columns).map(|r| r.to_vec()).collect()
}

/// The material of the `<bsdf>` element `xml`, through mcrt's XML reader.
fn load(xml: &str) -> Material {
    let text = format!("<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">{xml}</shape></scene>");
    let src = Source { name: "bsdf.xml".into(), text, dir: ".".into() };
    let scene = build_scene(&src).unwrap_or_else(|e| panic!("{xml}: {e}"));
    scene.materials[0].clone()
}

/// The expected `f |cos θ_i|` and pdf of the material for a viewer in the local direction
/// `wo` and light from `wi`, over its choices at the point (a blend's materials, the
/// opacity; a two-sided material seen from behind turns the surface over), and whether a
/// chosen model is Beckmann sampled by visible normals.
fn expected(m: &Material, wo: Vec3, wi: Vec3) -> ([f32; 3], f32, bool) {
    let opacity = m.opacity_at(UV);
    let (mut f, mut pdf, mut beckmann) = ([0.0f32; 3], 0.0f32, false);
    for (p, b, flip) in m.choices(UV, wo.z) {
        let turn = |w: Vec3| if flip { Vec3::new(w.x, w.y, -w.z) } else { w };
        let (wo, wi) = (turn(wo), turn(wi));
        let v = b.eval(wo, wi) * wi.z.abs();
        for (ch, x) in f.iter_mut().enumerate() {
            *x += opacity * p * v[ch];
        }
        pdf += opacity * p * b.pdf(wo, wi);
        beckmann |= beckmann_visible(&b);
    }
    (f, pdf, beckmann)
}

fn v3(r: &[f32]) -> Vec3 {
    Vec3::new(r[0], r[1], r[2])
}

fn close(a: f32, b: f32, scale: f32) -> bool {
    (a - b).abs() <= REL * a.abs().max(b.abs()) + ABS * scale
}

/// Whether the model is a Beckmann distribution sampled by visible normals (where mcrt's
/// pdf differs from Mitsuba's, see the module docs).
fn beckmann_visible(b: &Bsdf) -> bool {
    let m = match b {
        Bsdf::RoughConductor(c) => c.microfacet,
        Bsdf::RoughDielectric(c) => c.microfacet,
        Bsdf::RoughPlastic(c) => c.microfacet,
        _ => return false,
    };
    m.distribution == mcrt::bsdf::Distribution::Beckmann && m.sample_visible
}

#[test]
fn every_table_is_checked_or_listed() {
    let names: Vec<String> = configs().into_iter().map(|c| c.name).collect();
    for n in &names {
        assert!(CHECKED.contains(&n.as_str()) ^ NOT_YET.contains(&n.as_str()), "{n}: in neither (or both) lists");
    }
    for n in CHECKED.iter().chain(NOT_YET) {
        assert!(names.iter().any(|m| m == n), "{n}: no such table");
    }
}

#[test]
fn eval_and_pdf_match_mitsuba() {
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for c in configs().into_iter().filter(|c| CHECKED.contains(&c.name.as_str())) {
        let material = load(&c.xml);
        let table = rows(&format!("{}.bin", c.name), 11);
        let scale_f = table.iter().flat_map(|r| r[6..9].to_vec()).fold(0.0f32, f32::max);
        let scale_p = table.iter().map(|r| r[9]).fold(0.0f32, f32::max);
        let (mut worst_f, mut worst_p) = (0.0f32, 0.0f32);
        for r in &table {
            // Mitsuba's wi (towards the viewer) is mcrt's wo, its wo mcrt's wi
            let (wo, wi) = (v3(&r[0..3]), v3(&r[3..6]));
            let (f, p, beckmann) = expected(&material, wo, wi);
            for ch in 0..3 {
                let (a, b) = (f[ch], r[6 + ch]);
                worst_f = worst_f.max((a - b).abs() / (a.abs().max(b.abs()) + ABS / REL * scale_f).max(1e-30));
                if !close(a, b, scale_f) {
                    failures.push(format!("{}: eval channel {ch} at wo = {wo}, wi = {wi}: mcrt {a}, Mitsuba {b}", c.name));
                }
            }
            let q = r[9];
            let rel = if beckmann { 3.2e-3 } else { REL };
            worst_p = worst_p.max((p - q).abs() / (p.abs().max(q.abs()) + ABS / REL * scale_p).max(1e-30));
            if (p - q).abs() > rel * p.abs().max(q.abs()) + ABS * scale_p {
                failures.push(format!("{}: pdf at wo = {wo}, wi = {wi}: mcrt {p}, Mitsuba {q}", c.name));
            }
        }
        report.push(format!("{:32} worst relative difference: eval {worst_f:.2e}, pdf {worst_p:.2e}", c.name));
    }
    println!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{} values differ from Mitsuba's:\n{}", failures.len(), failures[..failures.len().min(40)].join("\n"));
}

/// The delta models (smooth conductors and dielectrics) sample the same direction with the
/// same weight as Mitsuba for the same random numbers (the lobe choice `sample1 < F` included).
#[test]
fn delta_samples_match_mitsuba() {
    let mut failures = Vec::new();
    for c in configs().into_iter().filter(|c| CHECKED.contains(&c.name.as_str())) {
        let bsdf = load(&c.xml).bsdf;
        if !bsdf.is_delta() {
            continue;
        }
        for r in rows(&format!("{}.samples.bin", c.name), 12) {
            let wo = v3(&r[0..3]);
            let s = bsdf.sample(wo, r[3], Vec2::new(r[4], r[5]));
            let (m_wi, m_weight) = (v3(&r[6..9]), r[10]);
            match s {
                None => {
                    if m_weight != 0.0 {
                        failures.push(format!("{}: no sample at wo = {wo}, Mitsuba's goes to {m_wi}", c.name));
                    }
                }
                Some(s) => {
                    if (s.wi - m_wi).length() > 1e-5 || !close(s.weight.r, m_weight, 1.0) {
                        failures.push(format!(
                            "{}: wo = {wo}: mcrt wi {} weight {}, Mitsuba wi {m_wi} weight {m_weight}",
                            c.name, s.wi, s.weight.r
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} samples differ from Mitsuba's:\n{}", failures.len(), failures[..failures.len().min(40)].join("\n"));
}

/// The models with densities: at each direction Mitsuba's `sample` drew (from its own random
/// numbers; mcrt's samplers map them differently), mcrt's `pdf` is Mitsuba's sampled `pdf`
/// and `eval |cos θ_i| / pdf` its sample weight. This holds the values in the lobes' peaks,
/// where the samples go, to the tolerances of [`eval_and_pdf_match_mitsuba`]. Left out: the
/// smooth `plastic`, whose samples include its coating's delta reflection, and Mitsuba's
/// `roughdielectric` sampled by all normals, whose weight omits the widened density (see
/// `bsdf/roughdielectric.rs`), so that it is not its own `eval / pdf`; and `mask` and
/// `null`, whose pass-through samples are no scattering in mcrt (the ray goes on).
#[test]
fn sampled_densities_and_weights_match_mitsuba() {
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for c in configs().into_iter().filter(|c| CHECKED.contains(&c.name.as_str())) {
        let material = load(&c.xml);
        if material.bsdf.is_delta()
            || matches!(material.bsdf, Bsdf::Plastic(_))
            || c.name == "roughdielectric_ggx_novis"
            || material.opacity.is_some()
        {
            continue;
        }
        let table: Vec<Vec<f32>> = rows(&format!("{}.samples.bin", c.name), 12).into_iter().filter(|r| r[10] != 0.0).collect();
        let scale_p = table.iter().map(|r| r[9]).fold(0.0f32, f32::max);
        let scale_w = table.iter().map(|r| r[10].abs()).fold(0.0f32, f32::max);
        let (mut worst_p, mut worst_w) = (0.0f32, 0.0f32);
        for r in &table {
            let (wo, wi) = (v3(&r[0..3]), v3(&r[6..9]));
            let (f, p, beckmann) = expected(&material, wo, wi);
            let q = r[9];
            let w = if p > 0.0 { f[0] / p } else { 0.0 };
            let rel = if beckmann { 3.2e-3 } else { REL };
            worst_p = worst_p.max((p - q).abs() / (p.abs().max(q.abs()) + ABS / REL * scale_p).max(1e-30));
            worst_w = worst_w.max((w - r[10]).abs() / (w.abs().max(r[10].abs()) + ABS / REL * scale_w).max(1e-30));
            if (p - q).abs() > rel * p.abs().max(q.abs()) + ABS * scale_p {
                failures.push(format!("{}: pdf at wo = {wo}, sampled wi = {wi}: mcrt {p}, Mitsuba {q}", c.name));
            }
            if (w - r[10]).abs() > rel * w.abs().max(r[10].abs()) + ABS * scale_w {
                failures.push(format!("{}: weight at wo = {wo}, sampled wi = {wi}: mcrt {w}, Mitsuba {}", c.name, r[10]));
            }
        }
        report.push(format!("{:32} {} samples, worst relative difference: pdf {worst_p:.2e}, weight {worst_w:.2e}", c.name, table.len()));
    }
    println!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{} samples differ from Mitsuba's:\n{}", failures.len(), failures[..failures.len().min(40)].join("\n"));
}
