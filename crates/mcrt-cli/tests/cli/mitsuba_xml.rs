//! Mitsuba XML scenes through the `mcrt` binary: rendering, `-D`, `--lenient`, `convert`
//! (bit-identical images) and `info`, and every kind of bad input refused on one line with
//! the file and line, exit code 2 and no output.

use crate::common::Dir;

/// A small valid scene: `$spp` and `$res` with defaults, a diffuse sphere under an area light.
const SCENE: &str = r#"<scene version="3.0.0">
    <default name="spp" value="4"/>
    <default name="res" value="8"/>
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/><integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8"/></bsdf>
    <shape type="sphere"><float name="radius" value="0.7"/><ref id="white"/></shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <emitter type="area"><rgb name="radiance" value="5"/></emitter>
    </shape>
MORE</scene>
"#;

fn scene(more: &str) -> String {
    SCENE.replace("MORE", more)
}

/// Line of the `MORE` placeholder (where appended elements start).
const MORE_LINE: usize = 20;

#[test]
fn an_xml_scene_renders_and_d_sets_its_parameters() {
    let d = Dir::new();
    d.write("s.xml", scene(""));
    d.ok_quiet(&["render", "s.xml", "-o", "a.exr", "-q"]);
    let film = mcrt::image::read_exr(&d.file("a.exr")).unwrap();
    assert_eq!((film.0, film.1), (8, 8));
    d.ok_quiet(&["render", "s.xml", "-D", "res=6", "-D", "spp=2", "-o", "b.exr", "-q"]);
    let film = mcrt::image::read_exr(&d.file("b.exr")).unwrap();
    assert_eq!((film.0, film.1), (6, 6));
    // the light is seen: the image is not black
    assert!(film.2.iter().any(|&v| v > 0.0));
}

#[test]
fn a_converted_scene_renders_bit_for_bit_as_the_xml() {
    let d = Dir::new();
    d.write("s.xml", scene(r#"<emitter type="constant"><rgb name="radiance" value="0.1, 0.2, 0.3"/></emitter>"#));
    d.ok_quiet(&["convert", "s.xml", "-o", "s.toml"]);
    let toml = std::fs::read_to_string(d.file("s.toml")).unwrap();
    assert!(toml.contains("[camera]") && toml.contains("[[shapes]]"), "{toml}");
    d.ok_quiet(&["render", "s.xml", "-o", "x.exr", "-q", "--seed", "3"]);
    d.ok_quiet(&["render", "s.toml", "-o", "t.exr", "-q", "--seed", "3"]);
    assert_eq!(std::fs::read(d.file("x.exr")).unwrap(), std::fs::read(d.file("t.exr")).unwrap());
}

#[test]
fn info_says_what_the_scene_holds() {
    let d = Dir::new();
    d.write("s.xml", scene(""));
    let out = d.ok_quiet(&["info", "s.xml"]);
    for needle in ["film        8 x 8", "independent at 4 spp", "path:", "max_depth=3", "1 spheres", "1 planar", "1 area", "bounds"] {
        assert!(out.contains(needle), "`{needle}` in:\n{out}");
    }
}

#[test]
fn lenient_renders_what_it_can_and_warns_once_per_plugin() {
    let d = Dir::new();
    let more = r#"<bsdf type="measured" id="p"/>
    <bsdf type="measured" id="q"/>
    <emitter type="directionalarea"/>
    <bsdf type="diffuse" id="v"><texture type="volume" name="reflectance"/></bsdf>
"#;
    d.write("s.xml", scene(more));
    d.fails(&["render", "s.xml", "-o", "a.exr"], &["s.xml:20", "measured", "not supported", "diffuse, conductor"]);
    let r = d.run(&["render", "s.xml", "--lenient", "-o", "a.exr", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let warnings: Vec<&str> = r.stderr.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(warnings.len(), 4, "one per plugin (two measured BSDFs are two objects): {}", r.stderr);
    assert!(r.stderr.contains("grey diffuse") && r.stderr.contains("left out") && r.stderr.contains("rendered as 0.5"), "{}", r.stderr);
    assert!(d.file("a.exr").is_file());
}

#[test]
fn bad_xml_is_refused_on_one_line_naming_file_and_line() {
    let d = Dir::new();
    let cases: &[(&str, usize, &[&str])] = &[
        // malformed XML
        ("<shape type=\"sphere\">", MORE_LINE, &["xml"]),
        // a parameter no plugin of the kind takes, with what it accepts
        (r#"<shape type="sphere"><float name="radiuss" value="1"/></shape>"#, MORE_LINE, &["radiuss", "accepts", "center", "radius"]),
        // a plugin mcrt does not have
        (r#"<shape type="linearcurve"/>"#, MORE_LINE, &["linearcurve", "not supported", "sphere"]),
        // a bad number
        (r#"<shape type="sphere"><float name="radius" value="1,5x"/></shape>"#, MORE_LINE, &["radius", "not a number"]),
        // a value the builder refuses, at its own line
        (r#"<shape type="sphere"><float name="radius" value="-1"/></shape>"#, MORE_LINE, &["radius"]),
        // an unset $name
        (r#"<shape type="sphere"><float name="radius" value="$r"/></shape>"#, MORE_LINE, &["$r", "-D r="]),
        // a missing include, naming where it was looked for
        (r#"<include filename="nope.xml"/>"#, MORE_LINE, &["nope.xml", "looked for"]),
        // a missing mesh
        (r#"<shape type="obj"><string name="filename" value="gone.obj"/></shape>"#, MORE_LINE, &["gone.obj", "not found"]),
        // a reference to nothing
        (r#"<shape type="sphere"><ref id="nothing"/></shape>"#, MORE_LINE, &["nothing"]),
        // an id given twice
        (r#"<bsdf type="diffuse" id="white"/>"#, MORE_LINE, &["white", "already used"]),
        // a property of the wrong type
        (r#"<shape type="obj"><float name="filename" value="1"/></shape>"#, MORE_LINE, &["filename", "string"]),
    ];
    for (more, line, needles) in cases {
        d.write("bad.xml", scene(more));
        let at = format!("bad.xml:{line}");
        let mut all: Vec<&str> = vec![&at];
        all.extend_from_slice(needles);
        d.fails(&["render", "bad.xml", "-o", "out.exr"], &all);
    }
    // an include cycle
    d.write("loop.xml", r#"<scene version="3.0.0"><include filename="loop.xml"/></scene>"#);
    d.fails(&["render", "loop.xml", "-o", "out.exr"], &["loop.xml:1", "nested more than"]);
    // no version, no sensor
    d.write("nov.xml", "<scene>\n</scene>\n");
    d.fails(&["render", "nov.xml", "-o", "out.exr"], &["nov.xml:1", "version"]);
    d.write("nosensor.xml", "<scene version=\"3.0.0\">\n</scene>\n");
    d.fails(&["render", "nosensor.xml", "-o", "out.exr"], &["nosensor.xml:1", "sensor"]);
    // -D on a TOML scene, and a malformed -D
    d.write("s.toml", crate::common::cornell_toml(8));
    d.fails(&["render", "s.toml", "-D", "a=1", "-o", "out.exr"], &["-D a=", "only Mitsuba XML"]);
    d.write("s.xml", scene(""));
    d.fails(&["render", "s.xml", "-D", "novalue", "-o", "out.exr"], &["NAME=VALUE"]);
    // convert refuses what render refuses, and writes nothing
    d.write("bad.xml", scene(r#"<shape type="linearcurve"/>"#));
    d.fails(&["convert", "bad.xml", "-o", "out.toml"], &["bad.xml:20", "linearcurve"]);
}

/// Copies the test scene `scene` and its `files` from the library's Mitsuba test data into
/// `d`, converts it to TOML, renders both at 4 spp with one seed and asserts the two images
/// are the same bytes; returns the TOML text.
fn converts_bit_for_bit(d: &Dir, scene: &str, files: &[&str]) -> String {
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../mcrt/tests/data/mitsuba");
    for f in std::iter::once(&scene).chain(files) {
        std::fs::copy(data.join(f), d.file(f)).unwrap();
    }
    d.ok_quiet(&["convert", scene, "-o", "t.toml"]);
    for (s, out) in [(scene, "x.exr"), ("t.toml", "t.exr")] {
        d.ok_quiet(&["render", s, "-o", out, "-q", "--spp", "4", "--seed", "5"]);
    }
    assert_eq!(std::fs::read(d.file("x.exr")).unwrap(), std::fs::read(d.file("t.exr")).unwrap(), "{scene}");
    std::fs::read_to_string(d.file("t.toml")).unwrap()
}

#[test]
fn a_textured_scene_converts_bit_for_bit_and_info_counts_its_textures() {
    let d = Dir::new();
    let toml = converts_bit_for_bit(&d, "textures.xml", &["tiles.png", "rough.png", "uvsphere.obj"]);
    assert!(toml.contains("type = \"bitmap\"") && toml.contains("file = \"tiles.png\""), "{toml}");
    let info = d.ok_quiet(&["info", "textures.xml"]);
    assert!(info.contains("textures    6 (4 bitmap, 2 checkerboard), 2 images decoded"), "{info}");
}

#[test]
fn an_instanced_scene_converts_bit_for_bit_and_info_counts_its_instances() {
    let d = Dir::new();
    let toml = converts_bit_for_bit(&d, "instances.xml", &["tiles.png", "uvsphere.obj"]);
    assert!(toml.contains("[[groups.thing.shapes]]") && toml.contains("type = \"instance\""), "{toml}");
    let info = d.ok_quiet(&["info", "instances.xml"]);
    assert!(info.contains("instances   5 of 1 groups"), "{info}");
}

#[test]
fn cylinders_and_textured_emitters_convert_bit_for_bit() {
    let d = Dir::new();
    let toml = converts_bit_for_bit(&d, "cylinders.xml", &[]);
    assert!(toml.contains("type = \"cylinder\""), "{toml}");
    let d = Dir::new();
    let toml = converts_bit_for_bit(&d, "emitters.xml", &["tiles.png", "uvsphere.obj"]);
    // every emitter's radiance is a texture, written as a table of its own
    assert_eq!(toml.matches("[shapes.emitter.radiance]").count(), 4, "{toml}");
    // and `info` counts the emitters' textures with the materials'
    let info = d.ok_quiet(&["info", "emitters.xml"]);
    assert!(info.contains("textures    4 (2 bitmap, 2 checkerboard), 1 images decoded"), "{info}");
}

#[test]
fn an_environment_map_converts_bit_for_bit_and_info_gives_its_size() {
    let d = Dir::new();
    let toml = converts_bit_for_bit(&d, "envmap.xml", &["sky.exr"]);
    assert!(toml.contains("type = \"envmap\""), "{toml}");
    let info = d.ok_quiet(&["info", "envmap.xml"]);
    // 32 x 16 texels of three floats
    assert!(info.contains("lights      1 envmap") && info.contains("envmap      32 x 16, 6.1 kB"), "{info}");
}

#[test]
fn mesh_attribute_textures_convert_bit_for_bit() {
    let d = Dir::new();
    let toml = converts_bit_for_bit(&d, "attributes.xml", &["attributes.ply"]);
    assert_eq!(toml.matches("type = \"mesh_attribute\"").count(), 3, "{toml}");
    assert!(toml.contains("name = \"vertex_q\"") && toml.contains("scale = 0.9"), "{toml}");
}
