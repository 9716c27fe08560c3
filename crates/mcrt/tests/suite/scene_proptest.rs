//! Property tests of the scene format, on TOML text generated at random.
//!
//! - Valid scenes (camera, film, sampler, integrator, materials of every kind, shapes of every
//!   type under random transforms, emitters, point lights, a background) must build, and the
//!   built scene must match the description: shape, primitive, material and light counts,
//!   the material and light of each shape, finite bounds.
//! - One invalid change to a valid scene (a value set to NaN, infinity, a negative or
//!   out-of-range number or a value of the wrong type, an unknown name or an unknown key)
//!   must give an error, never a panic, whose message is one line, names the file, the line
//!   of the change and the field.
//!
//! Each property runs 192 cases from a fixed seed, so a run is reproducible and takes a few
//! seconds.

use mcrt::image::{write_image, ImageLayers};
use mcrt::integrator::Integrator;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;
use mcrt::Scene;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::path::Path;
use std::sync::OnceLock;

/// A folder holding the files generated scenes refer to: `ico.obj` (20 triangles) and
/// `sky.exr` (a 4x2 lat-long map).
fn assets() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temp dir");
        let ico = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/meshes/icosahedron.obj");
        std::fs::copy(ico, dir.path().join("ico.obj")).expect("copy the icosahedron");
        let rgb: Vec<f32> = (0..24).map(|i| 0.05 * i as f32).collect();
        let img = ImageLayers { width: 4, height: 2, rgb: &rgb, extra: vec![], mono: vec![], exposure: 0.0 };
        write_image(&dir.path().join("sky.exr"), &img).expect("write sky.exr");
        dir
    })
    .path()
}

const SHAPE_TYPES: [&str; 6] = ["rectangle", "disk", "cube", "sphere", "obj", "mesh"];
/// Primitives each shape type adds (a cube is six parallelograms, the OBJ shape is the
/// icosahedron, the inline mesh a tetrahedron).
const SHAPE_PRIMS: [usize; 6] = [1, 1, 6, 1, 20, 4];

#[derive(Clone, Debug)]
enum Step {
    Translate([f32; 3]),
    Rotate([f32; 3], f32),
    /// Factors with magnitudes in [0.2, 3]; a sphere uses the first one, made positive.
    Scale([f32; 3]),
}

#[derive(Clone, Debug)]
struct ShapePlan {
    kind: usize,
    /// Steps, or (when `matrix` is set) a diagonal matrix with a translation.
    steps: Vec<Step>,
    matrix: bool,
    material: Option<usize>,
    /// Radiance, and solid-angle sampling (used on spheres only).
    emitter: Option<(f32, bool)>,
    flip: bool,
    center: [f32; 3],
    radius: f32,
}

#[derive(Clone, Debug)]
struct Plan {
    origin: [f32; 3],
    dir: [f32; 3],
    dist: f32,
    fov: f32,
    fov_axis: usize,
    width: u32,
    height: u32,
    stratified: bool,
    spp_root: u32,
    max_depth: Option<i32>,
    /// Material kinds (0..5) and four numbers in [0, 1) to derive their parameters from.
    materials: Vec<(usize, [f32; 4])>,
    shapes: Vec<ShapePlan>,
    lights: Vec<([f32; 3], f32)>,
    /// 0: none, 1: a grey, 2: RGB, 3: the envmap, 4: black (`0`).
    background: (usize, [f32; 3]),
}

fn v3(lo: f32, hi: f32) -> impl Strategy<Value = [f32; 3]> {
    [lo..hi, lo..hi, lo..hi]
}

fn step() -> impl Strategy<Value = Step> {
    let factor = (0.2f32..3.0, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m });
    prop_oneof![
        v3(-5.0, 5.0).prop_map(Step::Translate),
        (v3(-1.0, 1.0), -360.0f32..360.0).prop_map(|(a, g)| Step::Rotate(a, g)),
        [factor.clone(), factor.clone(), factor].prop_map(Step::Scale),
    ]
}

fn shape(n_materials: usize) -> impl Strategy<Value = ShapePlan> {
    (
        0..SHAPE_TYPES.len(),
        prop::collection::vec(step(), 0..4),
        any::<bool>(),
        prop::option::of(0..n_materials.max(1)),
        prop::option::of((0.0f32..20.0, any::<bool>())),
        any::<bool>(),
        v3(-3.0, 3.0),
        0.01f32..4.0,
    )
        .prop_map(move |(kind, steps, matrix, material, emitter, flip, center, radius)| ShapePlan {
            kind,
            steps,
            matrix,
            material: material.filter(|_| n_materials > 0),
            emitter,
            flip,
            center,
            radius,
        })
}

fn plan() -> impl Strategy<Value = Plan> {
    let camera = (v3(-5.0, 5.0), v3(-1.0, 1.0), 0.5f32..10.0, 5.0f32..150.0, 0..3usize, 1..48u32, 1..48u32);
    let rest = (
        any::<bool>(),
        1..6u32,
        prop::option::of(prop_oneof![Just(-1), 1..16i32]),
        prop::collection::vec((0..5usize, [0.0f32..1.0, 0.0f32..1.0, 0.0f32..1.0, 0.0f32..1.0]), 0..6),
        prop::collection::vec((v3(-5.0, 5.0), 0.0f32..50.0), 0..3),
        (0..5usize, v3(0.0, 2.0)),
    );
    (camera, rest).prop_flat_map(|(cam, (stratified, spp_root, max_depth, materials, lights, background))| {
        let n = materials.len();
        prop::collection::vec(shape(n), 0..8).prop_map(move |shapes| Plan {
            origin: cam.0,
            dir: cam.1,
            dist: cam.2,
            fov: cam.3,
            fov_axis: cam.4,
            width: cam.5,
            height: cam.6,
            stratified,
            spp_root,
            max_depth,
            materials: materials.clone(),
            shapes,
            lights: lights.clone(),
            background,
        })
    })
}

/// A TOML value: a number written so that it reads back as the same `f32`.
fn num(x: f32) -> String {
    format!("{x:?}")
}

fn arr(a: [f32; 3]) -> String {
    format!("[{}, {}, {}]", num(a[0]), num(a[1]), num(a[2]))
}

/// One table of the generated file: its header (`None` for the top level), the prefix the
/// builder names its fields with, and its `key = value` lines.
#[derive(Clone, Debug)]
struct Table {
    header: Option<String>,
    prefix: String,
    entries: Vec<(String, String)>,
}

impl Table {
    fn new(header: Option<&str>, prefix: &str) -> Self {
        Table { header: header.map(str::to_string), prefix: prefix.to_string(), entries: Vec::new() }
    }

    fn set(&mut self, key: &str, value: String) {
        self.entries.push((key.to_string(), value));
    }

    /// The builder's name of field `key` of this table.
    fn field(&self, key: &str) -> String {
        if self.prefix.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.prefix)
        }
    }
}

fn render(tables: &[Table]) -> String {
    let mut out = String::new();
    for t in tables {
        if let Some(h) = &t.header {
            out += &format!("\n{h}\n");
        }
        for (k, v) in &t.entries {
            out += &format!("{k} = {v}\n");
        }
    }
    out
}

fn to_world(s: &ShapePlan) -> Option<String> {
    let sphere = SHAPE_TYPES[s.kind] == "sphere";
    if s.steps.is_empty() {
        return None;
    }
    if s.matrix {
        // a diagonal scale and a translation, taken from the first scale and translate steps
        let mut d = [1.0f32; 3];
        let mut t = [0.0f32; 3];
        for st in &s.steps {
            match st {
                Step::Scale(f) => d = if sphere { [f[0].abs(); 3] } else { *f },
                Step::Translate(v) => t = *v,
                Step::Rotate(..) => {}
            }
        }
        let row = |i: usize| {
            let mut r = [0.0f32; 4];
            r[i] = d[i];
            r[3] = t[i];
            format!("[{}, {}, {}, {}]", num(r[0]), num(r[1]), num(r[2]), num(r[3]))
        };
        return Some(format!("[{}, {}, {}, [0, 0, 0, 1]]", row(0), row(1), row(2)));
    }
    let steps: Vec<String> = s
        .steps
        .iter()
        .map(|st| match st {
            Step::Translate(v) => format!("{{ translate = {} }}", arr(*v)),
            Step::Rotate(a, g) => {
                let a = if a.iter().map(|x| x * x).sum::<f32>() < 0.01 { [0.0, 1.0, 0.0] } else { *a };
                format!("{{ rotate = {{ axis = {}, angle = {} }} }}", arr(a), num(*g))
            }
            Step::Scale(f) if sphere => format!("{{ scale = {} }}", num(f[0].abs())),
            Step::Scale(f) => format!("{{ scale = {} }}", arr(*f)),
        })
        .collect();
    Some(format!("[{}]", steps.join(", ")))
}

fn tables(p: &Plan) -> Vec<Table> {
    let mut out = Vec::new();
    let mut top = Table::new(None, "");
    top.set("name", "\"generated\"".into());
    match p.background.0 {
        1 => top.set("background", num(p.background.1[0])),
        2 => top.set("background", arr(p.background.1)),
        3 => top.set("background", "{ type = \"envmap\", file = \"sky.exr\", scale = 0.5 }".into()),
        4 => top.set("background", "0".into()),
        _ => {}
    }
    out.push(top);

    let mut cam = Table::new(Some("[camera]"), "camera");
    let len = p.dir.iter().map(|x| x * x).sum::<f32>().sqrt();
    let dir = if len < 0.2 { [0.0, 0.0, -1.0] } else { p.dir.map(|x| x / len) };
    let target = [0, 1, 2].map(|i| p.origin[i] + p.dist * dir[i]);
    let up = if dir[1].abs() > 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    cam.set("origin", arr(p.origin));
    cam.set("target", arr(target));
    cam.set("up", arr(up));
    cam.set("fov", num(p.fov));
    cam.set("fov_axis", format!("\"{}\"", ["x", "y", "smaller"][p.fov_axis]));
    out.push(cam);

    let mut film = Table::new(Some("[film]"), "film");
    film.set("width", p.width.to_string());
    film.set("height", p.height.to_string());
    out.push(film);

    let mut sampler = Table::new(Some("[sampler]"), "sampler");
    if p.stratified {
        sampler.set("type", "\"stratified\"".into());
        sampler.set("spp", (p.spp_root * p.spp_root).to_string());
    } else {
        sampler.set("type", "\"independent\"".into());
        sampler.set("spp", (p.spp_root * 3).to_string());
    }
    out.push(sampler);

    if let Some(d) = p.max_depth {
        // the builder names the options of [integrator] by the option alone
        let mut t = Table::new(Some("[integrator]"), "");
        t.set("type", "\"path\"".into());
        t.set("max_depth", d.to_string());
        out.push(t);
    }

    for (i, (kind, u)) in p.materials.iter().enumerate() {
        let name = format!("materials.m{i}");
        let mut t = Table::new(Some(&format!("[{name}]")), &name);
        match kind {
            0 => {
                t.set("type", "\"diffuse\"".into());
                t.set("reflectance", arr([u[0], u[1], u[2]]));
            }
            1 => {
                t.set("type", "\"phong\"".into());
                t.set("kd", num(0.5 * u[0]));
                t.set("ks", arr([0.5 * u[1], 0.5 * u[2], 0.5 * u[3]]));
                t.set("exponent", num(1.0 + 200.0 * u[3]));
            }
            2 => {
                t.set("type", "\"mirror\"".into());
                t.set("reflectance", num(u[0]));
            }
            3 => {
                t.set("type", "\"dielectric\"".into());
                t.set("int_ior", num(1.0 + 1.5 * u[0]));
                t.set("ext_ior", num(1.0 + 0.5 * u[1]));
                t.set("specular_reflectance", num(u[2]));
                t.set("specular_transmittance", arr([u[3], u[2], u[1]]));
            }
            _ => {
                t.set("type", "\"roughconductor\"".into());
                t.set("alpha", num(0.001 + 0.999 * u[0]));
                t.set("specular_reflectance", arr([u[1], u[2], u[3]]));
            }
        }
        out.push(t);
    }

    for (i, s) in p.shapes.iter().enumerate() {
        let kind = SHAPE_TYPES[s.kind];
        let mut t = Table::new(Some("[[shapes]]"), &format!("shapes[{i}]"));
        t.set("type", format!("\"{kind}\""));
        if let Some(m) = s.material {
            t.set("material", format!("\"m{m}\""));
        }
        if let Some(tw) = to_world(s) {
            t.set("to_world", tw);
        }
        match kind {
            "sphere" => {
                t.set("center", arr(s.center));
                t.set("radius", num(s.radius));
            }
            "obj" => t.set("file", "\"ico.obj\"".into()),
            "mesh" => {
                let r = s.radius.max(0.1);
                t.set("vertices", format!("[[0, 0, 0], [{r}, 0, 0], [0, {r}, 0], [0, 0, {r}]]"));
                t.set("indices", "[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]".into());
                if s.flip {
                    t.set("normals", "[[-1, -1, -1], [1, 0, 0], [0, 1, 0], [0, 0, 1]]".into());
                }
            }
            _ => {}
        }
        if s.flip {
            t.set("flip_normals", "true".into());
        }
        if let Some((radiance, solid)) = s.emitter {
            let sampling = if solid && kind == "sphere" { ", sampling = \"solid_angle\"" } else { "" };
            t.set("emitter", format!("{{ type = \"area\", radiance = {}{sampling} }}", num(radiance)));
        }
        out.push(t);
    }

    for (i, (pos, intensity)) in p.lights.iter().enumerate() {
        let mut t = Table::new(Some("[[lights]]"), &format!("lights[{i}]"));
        t.set("type", "\"point\"".into());
        t.set("position", arr(*pos));
        t.set("intensity", num(*intensity));
        out.push(t);
    }
    out
}

/// Builds the scene and the integrator it names (the `[integrator]` table is checked when
/// the integrator is built, as the command line does right after loading).
fn build(text: &str) -> Result<Scene, mcrt::Error> {
    let scene = build_scene(&Source { name: "scene.toml".into(), text: text.to_string(), dir: assets().to_path_buf() })?;
    if let Some(spec) = &scene.integrator {
        Integrator::from_spec(spec)?;
    }
    Ok(scene)
}

/// What the built scene must look like, given the plan it came from.
fn check_scene(p: &Plan, s: &Scene, text: &str) -> Result<(), TestCaseError> {
    prop_assert_eq!((s.width, s.height), (p.width, p.height), "{}", text);
    let spp = if p.stratified { p.spp_root * p.spp_root } else { p.spp_root * 3 };
    prop_assert_eq!(s.spp, spp);
    prop_assert_eq!(s.shapes.len(), p.shapes.len());
    let prims: usize = p.shapes.iter().map(|sh| SHAPE_PRIMS[sh.kind]).sum();
    prop_assert_eq!(s.accel.stats().primitives, prims);
    // the named materials and the default grey one
    prop_assert_eq!(s.materials.len(), p.materials.len() + 1);
    let emitters = p.shapes.iter().filter(|sh| sh.emitter.is_some()).count();
    let bg = match p.background.0 {
        1 => p.background.1[0] > 0.0,
        2 => p.background.1.iter().any(|&x| x > 0.0),
        3 => true,
        _ => false,
    };
    prop_assert_eq!(s.lights.len(), emitters + p.lights.len() + bg as usize, "{}", text);
    prop_assert_eq!(s.background.is_some(), bg);
    for (i, (sh, info)) in p.shapes.iter().zip(&s.shapes).enumerate() {
        prop_assert_eq!(info.material as usize, sh.material.unwrap_or(p.materials.len()), "shape {}", i);
        prop_assert_eq!(info.light.is_some(), sh.emitter.is_some(), "shape {}", i);
        if let Some(l) = info.light {
            prop_assert!((l as usize) < emitters);
        }
    }
    if prims > 0 {
        let (lo, hi) = (s.bounds.min, s.bounds.max);
        prop_assert!(lo.is_finite() && hi.is_finite() && lo.cmple(hi).all(), "bounds {:?}..{:?}", lo, hi);
        prop_assert!(s.radius().is_finite() && s.radius() >= 0.0);
    }
    Ok(())
}

/// One invalid change: in table `table`, set `key` (existing or new) to `value`; the error
/// must name `field`.
#[derive(Clone, Debug)]
struct Mutation {
    table: usize,
    key: String,
    value: String,
    field: String,
}

/// Every invalid change this test knows for the tables of a valid scene.
fn mutations(tables: &[Table]) -> Vec<Mutation> {
    let mut out = Vec::new();
    for (ti, t) in tables.iter().enumerate() {
        let integrator = t.header.as_deref() == Some("[integrator]");
        let mut add = |key: &str, values: &[&str], field: String| {
            for v in values {
                out.push(Mutation { table: ti, key: key.to_string(), value: v.to_string(), field: field.clone() });
            }
        };
        for (k, v) in &t.entries {
            let f = t.field(k);
            match k.as_str() {
                "fov" => add(k, &["nan", "0", "180", "-10", "inf", "\"wide\""], f),
                "width" | "height" => add(k, &["0", "-1", "16385", "8.5", "\"big\""], f),
                "origin" | "target" => add(k, &["[nan, 0, 0]", "\"here\"", "[0, 0]"], f),
                "up" => add(k, &["[0, 0, 0]", "[0, 1]"], f),
                "fov_axis" => add(k, &["\"z\"", "1"], f),
                "spp" => add(k, &["0", "-4", "16777217", "\"many\""], f),
                "reflectance" | "kd" | "ks" | "specular_reflectance" | "specular_transmittance" => {
                    add(k, &["1.5", "-0.1", "nan", "\"red\"", "[0.5, 0.5]"], f)
                }
                "exponent" | "int_ior" | "ext_ior" => add(k, &["0", "-1.5", "nan", "inf", "true"], f),
                "alpha" => add(k, &["0", "1.5", "nan"], f),
                "radius" => add(k, &["0", "-1", "nan", "inf", "\"big\""], f),
                "center" => add(k, &["[nan, 0, 0]", "[0, inf, 0]"], f),
                "position" => add(k, &["[inf, 0, 0]", "[nan, 1, 2]"], f),
                "intensity" => add(k, &["-1", "nan", "[1, -2, 3]"], f),
                "to_world" => add(
                    k,
                    &[
                        "[{ scale = 0 }]",
                        "[{ translate = [nan, 0, 0] }]",
                        "[{ rotate = { axis = [0, 0, 0], angle = 3 } }]",
                        "[{ shear = 2 }]",
                        "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]]",
                        "5",
                    ],
                    f,
                ),
                "emitter" => {
                    add(k, &["{ radiance = -1 }", "{ radiance = nan }"], format!("{f}.radiance"));
                    add(k, &["{ radiance = 1, sampling = \"cosine\" }"], format!("{f}.sampling"));
                }
                "material" => add(k, &["\"nosuch\""], f),
                "vertices" => add(k, &["[[nan, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]"], format!("{f}[0]")),
                "indices" => add(k, &["[[0, 1, 99], [0, 1, 2]]", "[[0, -1, 2]]"], format!("{f}[0]")),
                "file" if v.contains(".obj") => add(k, &["\"missing.obj\""], f),
                "background" => add(k, &["-1", "nan", "[1, -1, 0]", "\"sky\""], f),
                "max_depth" => add(k, &["0", "-2"], f),
                "type" if !integrator && t.header.is_some() => add(k, &["\"torus\""], f),
                _ => {}
            }
        }
        // an unknown key in every table but [integrator] (whose options are checked apart)
        if !integrator {
            add("bogus_key", &["1"], t.field("bogus_key"));
        }
        if t.header.is_none() {
            add("background", &["-2"], "background".into());
        }
    }
    out
}

/// `tables` with one change applied; also returns the 1-based line of the changed key.
fn apply(tables: &[Table], m: &Mutation) -> (String, usize) {
    let mut t = tables.to_vec();
    let entries = &mut t[m.table].entries;
    match entries.iter_mut().find(|(k, _)| *k == m.key) {
        Some(e) => e.1 = m.value.clone(),
        None => entries.push((m.key.clone(), m.value.clone())),
    }
    let text = render(&t);
    let line_start = format!("{} = {}", m.key, m.value);
    // the changed line: the first line of the changed table that starts with it
    let mut line = 0;
    let mut in_table = m.table == 0;
    let mut seen = 0;
    for (i, l) in text.lines().enumerate() {
        if l.starts_with('[') {
            seen += 1;
            in_table = seen == m.table;
        }
        if in_table && l == line_start {
            line = i + 1;
            break;
        }
    }
    (text, line)
}

fn config() -> Config {
    Config { cases: 192, rng_seed: RngSeed::Fixed(0x5ce4e), failure_persistence: None, ..Config::default() }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn valid_scenes_build(p in plan()) {
        let text = render(&tables(&p));
        match build(&text) {
            Ok(scene) => check_scene(&p, &scene, &text)?,
            Err(e) => prop_assert!(false, "a valid scene failed: {e}\n{text}"),
        }
    }

    #[test]
    fn invalid_scenes_fail_with_one_line_naming_the_field(p in plan(), pick in any::<prop::sample::Index>()) {
        let t = tables(&p);
        let all = mutations(&t);
        let m = &all[pick.index(all.len())];
        let (text, line) = apply(&t, m);
        let msg = match build(&text) {
            Ok(_) => return Err(TestCaseError::fail(format!("accepted {m:?}\n{text}"))),
            Err(e) => e.to_string(),
        };
        prop_assert!(!msg.contains('\n') && !msg.contains('\r'), "not one line: {msg:?}");
        prop_assert!(msg.starts_with(&format!("scene.toml:{line}: ")), "file and line {line} of {m:?}: {msg}\n{text}");
        prop_assert!(msg.contains(&m.field), "field `{}` of {m:?}: {msg}\n{text}", m.field);
    }
}
