//! Bad input through the `mcrt` binary: every case must fail with exit code 2 and exactly one
//! line on stderr, `error: FILE:LINE: field: reason` for scene files (or `error: --flag: …`
//! for flags), leave no output or temporary file behind, and never panic.

use crate::common;

use common::Dir;
use std::path::{Path, PathBuf};

/// A tiny valid scene: 8x8 film, 1 spp, a diffuse sphere under a rectangular light.
/// `BASE` ends with a newline, so appended text starts on line `BASE_LINES + 1`.
const BASE: &str = r#"[camera]
origin = [0, 0, 4]
target = [0, 0, 0]
up = [0, 1, 0]
fov = 40

[film]
width = 8
height = 8

[sampler]
spp = 1

[materials.white]
type = "diffuse"
reflectance = 0.8
"#;

const LIGHT: &str = r#"
[[shapes]]
type = "rectangle"
to_world = [{ translate = [0, 3, 0] }, { rotate = { axis = [1, 0, 0], angle = 90 } }]
emitter = { radiance = 5 }
"#;

/// Scene-file refusals, on top of [`Dir::fails`].
trait SceneFails {
    fn scene_fails(&self, text: &str, line: usize, field: &str, needles: &[&str]) -> String;
}

impl SceneFails for Dir {
    /// Writes `text` as `s.toml` and renders it, expecting a clean failure whose message
    /// starts with `s.toml:LINE: FIELD: ` and contains `needles`.
    fn scene_fails(&self, text: &str, line: usize, field: &str, needles: &[&str]) -> String {
        self.write("s.toml", text);
        let msg = self.fails(&["render", "s.toml", "-o", "out.exr"], needles);
        let prefix = format!("s.toml:{line}: {field}: ");
        assert!(msg.starts_with(&prefix), "expected the message to start with `{prefix}`, got `{msg}`\nscene:\n{text}");
        msg
    }
}

/// 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("`{needle}` not in the scene")) + 1
}

/// The base scene with `from` replaced by `to` (which must occur).
fn base_with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "`{from}` not in BASE");
    BASE.replacen(from, to, 1)
}

/// A scene file: base, then `extra`.
fn with(extra: &str) -> String {
    format!("{BASE}{extra}")
}

// ---------------------------------------------------------------- the scene argument

#[test]
fn nonexistent_scene_file() {
    let d = Dir::new();
    d.fails(&["render", "missing.toml", "-o", "out.exr"], &["missing.toml", "No such file"]);
    // and without -o: no default output either
    d.fails(&["render", "missing.toml"], &["missing.toml"]);
}

#[test]
fn unknown_builtin_name() {
    let d = Dir::new();
    d.fails(&["render", "cornel", "-o", "out.exr"], &["cornel", "built-in", "cornell"]);
}

// ---------------------------------------------------------------- TOML structure

#[test]
fn malformed_toml() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"sphere\" radius = 1\n");
    let msg = d.scene_fails(&text, line_of(&text, "radius = 1"), "type", &[]);
    assert!(msg.len() > "s.toml:18: type: ".len(), "a reason: {msg}");
}

#[test]
fn unknown_top_level_field() {
    let d = Dir::new();
    let text = format!("exposure = 2\n{BASE}");
    d.scene_fails(&text, 1, "exposure", &["unknown field `exposure`", "camera", "shapes"]);
}

#[test]
fn unknown_camera_field() {
    let d = Dir::new();
    let text = base_with("fov = 40\n", "fov = 40\nzoom = 2\n");
    d.scene_fails(&text, line_of(&text, "zoom"), "camera.zoom", &["unknown field `zoom`", "fov_axis"]);
}

#[test]
fn unknown_shape_field() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"sphere\"\n\n[[shapes]]  # the second\ntype = \"sphere\"\nraduis = 2\n");
    d.scene_fails(&text, line_of(&text, "raduis"), "shapes[1].raduis", &["unknown field `raduis`", "radius"]);
}

#[test]
fn missing_required_field() {
    let d = Dir::new();
    // (the camera's fov is not required: Mitsuba's 50 mm lens stands in for it)
    let text = base_with("origin = [0, 0, 4]\n", "");
    d.scene_fails(&text, 1, "camera.origin", &["missing field `origin`", "to_world"]);
}

#[test]
fn unknown_shape_type() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"torus\"\n");
    d.scene_fails(&text, line_of(&text, "torus"), "shapes[0].type", &["`torus`", "rectangle", "disk", "cube", "sphere", "obj", "mesh"]);
}

#[test]
fn parameter_of_another_shape_type() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"cube\"\nradius = 2\n");
    d.scene_fails(&text, line_of(&text, "radius = 2"), "shapes[0].radius", &["cube"]);
}

#[test]
fn unknown_material_type() {
    let d = Dir::new();
    let text = with("\n[materials.cloth]\ntype = \"velvet\"\n");
    d.scene_fails(
        &text,
        line_of(&text, "velvet"),
        "materials.cloth.type",
        &["`velvet`", "allowed: diffuse, phong, mirror, conductor, dielectric, thindielectric, roughconductor, roughdielectric, plastic, roughplastic, principled, principledthin, twosided"],
    );
}

#[test]
fn unknown_material_reference() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"red\"\n");
    d.scene_fails(&text, line_of(&text, "\"red\""), "shapes[0].material", &["`red`", "white"]);
}

#[test]
fn unknown_emitter_and_light_types() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"sphere\"\nemitter = { type = \"spot\", radiance = 1 }\n");
    d.scene_fails(&text, line_of(&text, "spot"), "shapes[0].emitter.type", &["`spot`", "area"]);
    let text = with("\n[[lights]]\ntype = \"laser\"\n");
    d.scene_fails(&text, line_of(&text, "laser"), "lights[0].type", &["`laser`", "point, spot, projector, directional"]);
}

// ---------------------------------------------------------------- values

#[test]
fn wrong_value_type() {
    let d = Dir::new();
    let text = base_with("fov = 40", "fov = \"wide\"");
    d.scene_fails(&text, line_of(&text, "wide"), "camera.fov", &["\"wide\""]);
    let text = base_with("reflectance = 0.8", "reflectance = \"red\"");
    d.scene_fails(&text, line_of(&text, "\"red\""), "materials.white.reflectance", &["RGB"]);
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = \"identity\"\n");
    d.scene_fails(&text, line_of(&text, "identity"), "shapes[0].to_world", &["matrix", "steps"]);
}

#[test]
fn negative_sphere_radius() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"sphere\"\nradius = -1\n");
    d.scene_fails(&text, line_of(&text, "radius"), "shapes[0].radius", &["positive", "-1"]);
}

#[test]
fn nan_and_inf() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"sphere\"\nradius = nan\n");
    d.scene_fails(&text, line_of(&text, "nan"), "shapes[0].radius", &["NaN"]);
    let text = with("\n[[shapes]]\ntype = \"sphere\"\ncenter = [0, inf, 0]\n");
    d.scene_fails(&text, line_of(&text, "inf"), "shapes[0].center", &["finite"]);
    let text = base_with("fov = 40", "fov = nan");
    d.scene_fails(&text, line_of(&text, "nan"), "camera.fov", &["NaN"]);
    let text = base_with("origin = [0, 0, 4]", "origin = [0, 0, -inf]");
    d.scene_fails(&text, line_of(&text, "inf"), "camera.origin", &["finite"]);
    let text = base_with("reflectance = 0.8", "reflectance = [0.5, nan, 0.5]");
    d.scene_fails(&text, line_of(&text, "nan"), "materials.white.reflectance", &["finite"]);
    let text = with("\n[[shapes]]\ntype = \"sphere\"\nemitter = { radiance = [1, +inf, 1] }\n");
    d.scene_fails(&text, line_of(&text, "inf"), "shapes[0].emitter.radiance", &["finite"]);
    let text = format!("background = inf\n{BASE}");
    d.scene_fails(&text, 1, "background", &["finite"]);
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [{ translate = [0, nan, 0] }]\n");
    d.scene_fails(&text, line_of(&text, "nan"), "shapes[0].to_world[0]", &["finite"]);
    let text = with("\n[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nintensity = -inf\n");
    d.scene_fails(&text, line_of(&text, "inf"), "lights[0].intensity", &["finite"]);
}

#[test]
fn fov_out_of_range() {
    let d = Dir::new();
    for fov in ["0", "180", "-10", "200"] {
        let text = base_with("fov = 40", &format!("fov = {fov}"));
        d.scene_fails(&text, line_of(&text, "fov ="), "camera.fov", &["(0, 180)", fov]);
    }
}

#[test]
fn resolution_out_of_range() {
    let d = Dir::new();
    let text = base_with("width = 8", "width = 0");
    d.scene_fails(&text, line_of(&text, "width"), "film.width", &["1..=16384", "got 0"]);
    let text = base_with("height = 8", "height = 16385");
    d.scene_fails(&text, line_of(&text, "height"), "film.height", &["1..=16384", "got 16385"]);
    let text = base_with("width = 8", "width = -8");
    d.scene_fails(&text, line_of(&text, "width"), "film.width", &["1..=16384"]);
}

#[test]
fn zero_spp() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    let msg = d.fails(&["render", "s.toml", "--spp", "0", "-o", "out.exr"], &["got 0"]);
    assert!(msg.starts_with("--spp: "), "{msg}");
    let text = base_with("spp = 1", "spp = 0");
    d.scene_fails(&text, line_of(&text, "spp"), "sampler.spp", &["got 0"]);
}

#[test]
fn singular_matrix() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]]\n");
    d.scene_fails(&text, line_of(&text, "to_world"), "shapes[0].to_world", &["singular"]);
    // a bad row is reported at its own line
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [\n  [1, 0, 0, 0],\n  [0, 1, 0],\n  [0, 0, 1, 0],\n  [0, 0, 0, 1],\n]\n");
    d.scene_fails(&text, line_of(&text, "[0, 1, 0],"), "shapes[0].to_world", &["row 1"]);
}

#[test]
fn zero_scale_step() {
    let d = Dir::new();
    // the step at fault is named by index and reported at its own line
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [\n  { translate = [0, 1, 0] },\n  { scale = [1, 0, 1] },\n]\n");
    d.scene_fails(&text, line_of(&text, "scale"), "shapes[0].to_world[1]", &["scale", "non-zero"]);
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [{ scale = 0 }]\n");
    d.scene_fails(&text, line_of(&text, "scale"), "shapes[0].to_world[0]", &["non-zero"]);
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [\n  { rotate = { axis = [0, 0, 0], angle = 30 } },\n]\n");
    d.scene_fails(&text, line_of(&text, "rotate"), "shapes[0].to_world[0]", &["axis"]);
    let text = with("\n[[shapes]]\ntype = \"cube\"\nto_world = [\n  { shear = [1, 0, 0] },\n]\n");
    d.scene_fails(&text, line_of(&text, "shear"), "shapes[0].to_world[0]", &["`shear`", "translate, rotate, scale"]);
}

#[test]
fn zero_area_emitter() {
    let d = Dir::new();
    // a rectangle squashed to (numerically) zero area by a tiny but non-zero scale
    let text = with("\n[[shapes]]\ntype = \"rectangle\"\nto_world = [{ scale = [1, 1e-30, 1] }]\nemitter = { radiance = 1 }\n");
    d.scene_fails(&text, line_of(&text, "to_world"), "shapes[0].to_world", &["zero area"]);
    // a sphere whose area underflows to zero
    let text = with("\n[[shapes]]\ntype = \"sphere\"\nradius = 1e-30\nemitter = { radiance = 1 }\n");
    d.scene_fails(&text, line_of(&text, "emitter"), "shapes[0].emitter", &["area"]);
    // an inline mesh whose only triangle is degenerate
    let text = with(
        "\n[[shapes]]\ntype = \"mesh\"\nvertices = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]\nindices = [[0, 1, 2]]\nemitter = { radiance = 1 }\n",
    );
    d.scene_fails(&text, line_of(&text, "emitter"), "shapes[0].emitter", &["positive finite area"]);
    // an OBJ mesh whose triangles are all degenerate
    d.write("flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nf 1 2 3\nf 2 3 4\n");
    let text = with("\n[[shapes]]\ntype = \"obj\"\nfile = \"flat.obj\"\nemitter = { radiance = 1 }\n");
    d.scene_fails(&text, line_of(&text, "emitter"), "shapes[0].emitter", &["positive finite area"]);
}

// ---------------------------------------------------------------- meshes

#[test]
fn nonexistent_obj_file() {
    let d = Dir::new();
    let text = with("\n[[shapes]]\ntype = \"obj\"\nfile = \"missing.obj\"\n");
    d.scene_fails(&text, line_of(&text, "missing.obj"), "shapes[0].file", &["missing.obj"]);
}

#[test]
fn malformed_obj() {
    let d = Dir::new();
    // the mesh path is relative to the scene file, and the message shows it that way
    d.write("sub/meshes/bad.obj", "# a triangle\nv 0 0 0\nv 1 0 x\nv 0 1 0\nf 1 2 3\n");
    d.write("sub/s.toml", with("\n[[shapes]]\ntype = \"obj\"\nfile = \"meshes/bad.obj\"\n"));
    let msg = d.fails(&["render", "sub/s.toml", "-o", "out.exr"], &["`x`"]);
    assert!(msg.starts_with("sub/meshes/bad.obj:3: v: "), "{msg}");
    d.write("short.obj", "v 0 0 0\nv 1 0\n");
    d.write("s.toml", with("\n[[shapes]]\ntype = \"obj\"\nfile = \"short.obj\"\n"));
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr"], &["3 numbers"]);
    assert!(msg.starts_with("short.obj:2: v: "), "{msg}");
    d.write("binary.obj", b"v 0 0 0\n\xff\xfe\x00garbage\n");
    d.write("s.toml", with("\n[[shapes]]\ntype = \"obj\"\nfile = \"binary.obj\"\n"));
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr"], &["UTF-8"]);
    assert!(msg.starts_with("binary.obj:2: "), "{msg}");
    d.write("empty.obj", "# nothing\n");
    d.write("s.toml", with("\n[[shapes]]\ntype = \"obj\"\nfile = \"empty.obj\"\n"));
    d.fails(&["render", "s.toml", "-o", "out.exr"], &["empty.obj", "no faces"]);
}

#[test]
fn obj_face_index_out_of_range() {
    let d = Dir::new();
    d.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
    d.write("s.toml", with("\n[[shapes]]\ntype = \"obj\"\nfile = \"range.obj\"\n"));
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr"], &["4", "out of range"]);
    assert!(msg.starts_with("range.obj:5: f: "), "{msg}");
    d.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    d.write("s.toml", with("\n[[shapes]]\ntype = \"obj\"\nfile = \"zero.obj\"\n"));
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr"], &["out of range"]);
    assert!(msg.starts_with("zero.obj:4: f: "), "{msg}");
}

#[test]
fn inline_mesh_index_out_of_range() {
    let d = Dir::new();
    let text =
        with("\n[[shapes]]\ntype = \"mesh\"\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [\n  [0, 1, 2],\n  [0, 1, 3],\n]\n");
    d.scene_fails(&text, line_of(&text, "[0, 1, 3]"), "shapes[0].indices[1]", &["[0, 1, 3]", "3 vertices", "0-based"]);
    let text = with("\n[[shapes]]\ntype = \"mesh\"\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, -1, 2]]\n");
    d.scene_fails(&text, line_of(&text, "indices"), "shapes[0].indices[0]", &["out of range"]);
    let text = with("\n[[shapes]]\ntype = \"mesh\"\nvertices = [\n  [0, 0, 0],\n  [1, nan, 0],\n  [0, 1, 0],\n]\nindices = [[0, 1, 2]]\n");
    d.scene_fails(&text, line_of(&text, "nan"), "shapes[0].vertices[1]", &["finite"]);
    let text =
        with("\n[[shapes]]\ntype = \"mesh\"\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\nnormals = [[0, 0, 1]]\n");
    d.scene_fails(&text, line_of(&text, "normals"), "shapes[0].normals", &["one normal per vertex"]);
}

// ---------------------------------------------------------------- outputs

#[test]
fn output_in_nonexistent_folder() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    d.fails(&["render", "s.toml", "-o", "nowhere/out.exr"], &["nowhere/out.exr", "nowhere"]);
    // the first output is fine, the second is not: neither is written
    d.fails(&["render", "s.toml", "-o", "out.png", "-o", "nowhere/out.exr"], &["nowhere/out.exr"]);
}

#[test]
fn output_in_unwritable_folder() {
    // the tests may run as root, which ignores permission bits: make the parent a regular file
    let d = Dir::new();
    d.write("s.toml", BASE);
    d.write("somefile.txt", "not a folder\n");
    d.fails(&["render", "s.toml", "-o", "somefile.txt/out.exr"], &["somefile.txt/out.exr"]);
    // an existing folder in the place of the output file
    std::fs::create_dir(d.path().join("out.exr")).expect("mkdir");
    d.fails(&["render", "s.toml", "-o", "out.exr"], &["out.exr", "folder"]);
}

#[test]
fn unknown_output_extension() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    d.fails(&["render", "s.toml", "-o", "out.jpg"], &["out.jpg", ".exr", ".png", ".pfm"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "-o", "noextension"], &["noextension", ".exr"]);
}

// ---------------------------------------------------------------- integrator and sampler

#[test]
fn unknown_integrator() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "foo"], &["`foo`", "allowed: irradiance, direct, distribution, path"]);
    assert!(msg.starts_with("-i foo: "), "{msg}");
}

#[test]
fn unknown_integrator_option() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:foo=1"], &["`foo`", "max_depth", "lighting", "rr_depth"]);
    assert!(msg.starts_with("-i path:foo=1: foo: "), "{msg}");
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:max_depth"], &["key=value"]);
}

#[test]
fn bad_integrator_option_value() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:max_depth=0"], &["got 0"]);
    assert!(msg.starts_with("-i path:max_depth=0: max_depth: "), "{msg}");
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:lighting=bogus"], &["lighting", "`bogus`", "implicit", "nee", "mis"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:rr=maybe"], &["`maybe`", "off", "reflectance", "weight", "throughput"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:rr_depth=0"], &["rr_depth"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:beta=-1"], &["beta"]);
}

#[test]
fn roulette_off_with_unlimited_depth() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:rr=off,max_depth=-1"], &["rr", "max_depth"]);
    // the default max_depth is -1 too
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:rr=off"], &["rr", "max_depth"]);
}

#[test]
fn integrator_table_errors_name_the_option_line() {
    let d = Dir::new();
    let text = with("\n[integrator]\ntype = \"path\"\nrr_depth = 3\nmax_depth = 0\n");
    d.scene_fails(&text, line_of(&text, "max_depth"), "max_depth", &["got 0"]);
    let text = with("\n[integrator]\nrr_depth = 3\ntype = \"bdpt\"\n");
    d.scene_fails(&text, line_of(&text, "bdpt"), "type", &["`bdpt`", "allowed: irradiance, direct, distribution, path"]);
    let text = with("\n[integrator]\ntype = \"path\"\nmax_depth = 4\nbogus = 1\n");
    d.scene_fails(&text, line_of(&text, "bogus"), "bogus", &["unknown field `bogus`", "max_depth"]);
    let text = with("\n[integrator]\ntype = \"path\"\nrr = \"off\"\n");
    d.scene_fails(&text, line_of(&text, "rr ="), "rr", &["max_depth"]);
    let text = with("\n[integrator]\nmax_depth = 4\n");
    d.scene_fails(&text, line_of(&text, "[integrator]"), "type", &["missing", "path"]);
    // the command line is checked against the file's options
    d.write("s.toml", with("\n[integrator]\ntype = \"path\"\nmax_depth = 4\n"));
    d.fails(&["render", "s.toml", "-o", "out.exr", "-i", "path:max_depth=0"], &["s.toml", "-i path:max_depth=0", "max_depth"]);
}

#[test]
fn stratified_needs_square_spp() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    let msg = d.fails(&["render", "s.toml", "-o", "out.exr", "--sampler", "stratified", "--spp", "8"], &["square", "got 8"]);
    assert!(msg.starts_with("--spp: "), "{msg}");
    // in the scene file, at the line of `spp`
    let text = base_with("spp = 1", "type = \"stratified\"\nspp = 8");
    d.scene_fails(&text, line_of(&text, "spp"), "sampler.spp", &["square", "got 8"]);
}

#[test]
fn unknown_sampler() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    let msg =
        d.fails(&["render", "s.toml", "-o", "out.exr", "--sampler", "halton"], &["`halton`", "independent", "stratified", "sobol", "pmj"]);
    assert!(msg.starts_with("--sampler: "), "{msg}");
    let text = base_with("spp = 1", "type = \"halton\"\nspp = 1");
    d.scene_fails(&text, line_of(&text, "halton"), "sampler.type", &["independent", "stratified", "sobol", "pmj"]);
}

#[test]
fn bad_time_budget() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    d.fails(&["render", "s.toml", "-o", "out.exr", "--time", "0"], &["--time"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "--time", "nan"], &["--time"]);
}

/// Errors of the argument parser itself (a flag's value that is not a number, an unknown
/// flag) are printed by clap with a usage block over several lines.
#[test]
fn argument_parser_errors_are_one_line() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    d.fails(&["render", "s.toml", "-o", "out.exr", "--spp", "many"], &["--spp"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "--bogus"], &["--bogus"]);
    d.fails(&["render"], &["SCENE"]);
}

/// `--size WxH`: a malformed size or a side outside 1..=16384 is refused by the argument
/// parser in one line; a good one sets the film (the PFM written has that size).
#[test]
fn film_size_flag() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    for bad in ["0x10", "10x0", "16385x8", "abc", "12x", "x12", "-3x4", "12x12x12", "1.5x2"] {
        d.fails(&["render", "s.toml", "-o", "out.exr", "--size", bad], &["--size", bad, "WIDTHxHEIGHT"]);
    }
    let r = d.run(&["render", "s.toml", "-q", "--spp", "1", "--size", "7x5", "-o", "small.pfm"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    let pfm = std::fs::read(d.path().join("small.pfm")).expect("read small.pfm");
    assert!(pfm.starts_with(b"PF\n7 5\n"), "header {:?}", String::from_utf8_lossy(&pfm[..pfm.len().min(12)]));
    assert_eq!(pfm.len(), b"PF\n7 5\n-1.0\n".len() + 7 * 5 * 3 * 4, "7x5 RGB f32 pixels");
}

// ---------------------------------------------------------------- raybench

fn header(magic: &[u8; 8], words: [u32; 4]) -> Vec<u8> {
    let mut v = magic.to_vec();
    for w in words {
        v.extend_from_slice(&w.to_le_bytes());
    }
    v
}

/// One triangle in the z = 0 plane and one ray hitting it.
fn raybench_files(d: &Dir) {
    let mut mesh = header(b"RBMESH1\0", [1, 3, 1, 0]);
    for f in [-1f32, -1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, 0.0] {
        mesh.extend_from_slice(&f.to_le_bytes());
    }
    for i in [0u32, 1, 2] {
        mesh.extend_from_slice(&i.to_le_bytes());
    }
    d.write("mesh.bin", &mesh);
    let mut rays = header(b"RBRAYS1\0", [1, 1, 8, 0]);
    for f in [0f32, 0.0, -5.0, 0.0, 0.0, 1.0, 0.0, 1e30] {
        rays.extend_from_slice(&f.to_le_bytes());
    }
    d.write("rays.bin", &rays);
}

#[test]
fn raybench_works() {
    let d = Dir::new();
    raybench_files(&d);
    let r = d.run(&["raybench", "mesh.bin", "rays.bin", "--reps", "1", "--build-reps", "2", "--hits", "hits.bin"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 1, "{}", r.stdout);
    assert!(r.stdout.contains("\"hits\":1"), "{}", r.stdout);
    // the first build and the two timed after it
    let all = r.stdout.split("\"build_all_ms\":[").nth(1).and_then(|s| s.split(']').next()).expect("build_all_ms");
    assert_eq!(all.split(',').count(), 3, "{}", r.stdout);
    let hits = std::fs::read(d.path().join("hits.bin")).expect("hits written");
    assert_eq!(&hits[..8], b"RBHITS1\0");
    let names: Vec<_> = d.listing().into_iter().collect();
    assert_eq!(names, [PathBuf::from("hits.bin"), "mesh.bin".into(), "rays.bin".into()], "no temporary files left");
}

#[test]
fn raybench_missing_file() {
    let d = Dir::new();
    raybench_files(&d);
    d.fails(&["raybench", "missing.bin", "rays.bin"], &["missing.bin"]);
    d.fails(&["raybench", "mesh.bin", "missing.bin"], &["missing.bin"]);
    d.fails(&["raybench", "mesh.bin", "rays.bin", "--hits", "nowhere/hits.bin"], &["nowhere/hits.bin"]);
}

#[test]
fn raybench_truncated_or_garbage_mesh() {
    let d = Dir::new();
    raybench_files(&d);
    let mesh = std::fs::read(d.path().join("mesh.bin")).expect("mesh");
    d.write("truncated.bin", &mesh[..mesh.len() - 5]);
    d.fails(&["raybench", "truncated.bin", "rays.bin"], &["truncated.bin", "size", "bytes"]);
    d.write("header.bin", &mesh[..10]);
    d.fails(&["raybench", "header.bin", "rays.bin"], &["header.bin", "header"]);
    d.write("garbage.bin", "this is not a mesh, just some text of some length\n");
    d.fails(&["raybench", "garbage.bin", "rays.bin"], &["garbage.bin", "magic", "RBMESH1"]);
    d.write("empty.bin", "");
    d.fails(&["raybench", "empty.bin", "rays.bin"], &["empty.bin"]);
    // counts that would need an absurd size
    d.write("huge.bin", header(b"RBMESH1\0", [1, u32::MAX, u32::MAX, 0]));
    d.fails(&["raybench", "huge.bin", "rays.bin"], &["huge.bin", "size"]);
    // a triangle referring to a vertex that does not exist
    let mut bad = mesh.clone();
    let n = bad.len();
    bad[n - 4..].copy_from_slice(&7u32.to_le_bytes());
    d.write("badindex.bin", &bad);
    d.fails(&["raybench", "badindex.bin", "rays.bin"], &["badindex.bin", "triangle 0", "out of range"]);
    // the ray file the wrong way round
    d.fails(&["raybench", "rays.bin", "mesh.bin"], &["rays.bin", "magic"]);
}

// ---------------------------------------------------------------- what works

#[test]
fn small_scene_renders() {
    let d = Dir::new();
    d.write("s.toml", format!("{BASE}{LIGHT}\n[[shapes]]\ntype = \"sphere\"\nmaterial = \"white\"\n"));
    let r = d.run(&["render", "s.toml", "--spp", "1", "-o", "out.exr", "-o", "out.png"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    assert!(r.stderr.is_empty(), "stderr: {}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 1, "one summary line: {}", r.stdout);
    assert!(lines[0].contains("1 spp") && lines[0].contains("8x8") && lines[0].contains("out.exr"), "{}", lines[0]);
    let exr = std::fs::read(d.path().join("out.exr")).expect("EXR written");
    assert_eq!(&exr[..4], &[0x76, 0x2f, 0x31, 0x01], "EXR magic");
    let png = std::fs::read(d.path().join("out.png")).expect("PNG written");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let names: Vec<_> = d.listing().into_iter().collect();
    assert_eq!(names, [PathBuf::from("out.exr"), "out.png".into(), "s.toml".into()], "no temporary files left");
}

#[test]
fn default_output_is_named_after_the_scene() {
    let d = Dir::new();
    d.write("tiny.toml", format!("{BASE}{LIGHT}"));
    let r = d.run(&["render", "tiny.toml", "--quiet"]);
    assert_eq!(r.code, Some(0), "stderr: {}", r.stderr);
    assert!(r.stdout.is_empty(), "--quiet: {}", r.stdout);
    assert!(d.path().join("tiny.exr").is_file());
}

/// The example scenes of `scenes/` and the complete example of docs/scene-format.md load and
/// render (1 spp, into a temporary folder).
#[test]
fn examples_render() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(root.join("scenes"))
        .expect("scenes/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 3, "{scenes:?}");
    let d = Dir::new();
    let doc = std::fs::read_to_string(root.join("docs/scene-format.md")).expect("docs/scene-format.md");
    let start = doc.find("<!-- complete example -->").expect("the complete example is marked");
    let body = &doc[start..];
    let open = body.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let close = body[open..].find("```").expect("end of block");
    scenes.push(d.write("doc-example.toml", &body[open..open + close]));
    for s in &scenes {
        let out = d.path().join("out.png");
        let r = d.run(&["render", s.to_str().expect("utf-8 path"), "--spp", "1", "-q", "-o", out.to_str().expect("utf-8 path")]);
        assert_eq!(r.code, Some(0), "{}: {}", s.display(), r.stderr);
        assert!(out.is_file(), "{}", s.display());
        std::fs::remove_file(&out).expect("remove");
    }
}

#[test]
fn adaptive_sampling_refuses_what_it_cannot_do() {
    let d = Dir::new();
    d.write("s.toml", BASE);
    fn render<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        [&["render", "s.toml", "-o", "out.exr"][..], extra].concat()
    }
    let msg = d.fails(&render(&["--adaptive", "3"]), &["even", "got 3"]);
    assert!(msg.starts_with("--adaptive: "), "{msg}");
    d.fails(&render(&["--adaptive", "0"]), &["--adaptive", "got 0"]);
    d.fails(&render(&["--adaptive", "--sampler", "stratified", "--spp", "16"]), &["--adaptive", "--sampler stratified"]);
    d.fails(&render(&["--adaptive", "--checkpoint", "c.ckpt"]), &["--adaptive", "--checkpoint"]);
    d.fails(&render(&["--adaptive", "--part", "0/2", "--spp", "4"]), &["--adaptive", "--part"]);
    // a wide filter splats samples into other pixels
    d.write("g.toml", base_with("[film]", "[film]\nfilter = \"gaussian\""));
    d.fails(&["render", "g.toml", "-o", "out.exr", "--adaptive"], &["--adaptive", "box filter"]);
    // the same in the scene file, at the line of `adaptive`
    let text = base_with("spp = 1", "spp = 1\nadaptive = 3");
    d.scene_fails(&text, line_of(&text, "adaptive"), "sampler.adaptive", &["even", "got 3"]);
    let text = base_with("spp = 1", "spp = 1\nadaptive = 0");
    d.scene_fails(&text, line_of(&text, "adaptive"), "sampler.adaptive", &["2"]);
    let text = base_with("spp = 1", "type = \"stratified\"\nspp = 1\nadaptive = 4");
    d.scene_fails(&text, line_of(&text, "adaptive"), "sampler.adaptive", &["stratified"]);
    let text = base_with("[film]", "[film]\nfilter = \"tent\"").replace("spp = 1", "spp = 1\nadaptive = 4");
    d.scene_fails(&text, line_of(&text, "adaptive"), "sampler.adaptive", &["box filter"]);
    // a scene that asks for it cannot be checkpointed, resumed or split
    d.write("a.toml", base_with("spp = 1", "spp = 1\nadaptive = 4"));
    d.fails(&["render", "a.toml", "-o", "out.exr", "--checkpoint", "c.ckpt"], &["--checkpoint", "[sampler] adaptive"]);
    d.fails(&["render", "a.toml", "-o", "out.exr", "--part", "0/2", "--spp", "4"], &["--part", "[sampler] adaptive"]);
}
