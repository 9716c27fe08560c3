//! Mesh files as shapes of a scene: the same octahedron as a PLY file, a serialized file and
//! an OBJ file renders bit for bit as the inline `mesh` shape does; OBJ texture coordinates
//! (`vt`, flipped by default as Mitsuba does), `face_normals` and gzip; and the parameters of
//! the `ply`, `serialized` and `obj` kinds as the TOML file gives them.

use super::mesh_ply::{ply, El, Enc};
use mcrt::film::Film;
use mcrt::integrator::Integrator;
use mcrt::math::Vec2;
use mcrt::render::{render, Budget, RenderControl, RenderSettings};
use mcrt::sampling::SamplerKind;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::obj::{load_obj_bytes, load_obj_bytes_with, load_obj_with, MeshOptions, OBJ_DEFAULTS};
use mcrt::scene::load::Source;
use mcrt::Scene;
use std::io::Write;
use std::path::Path;

/// An octahedron of radius 1, each triangle counter-clockwise seen from outside, with a
/// normal per vertex that is not the position (so that interpolation shows).
const P: [[f64; 3]; 6] = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
const N: [[f64; 3]; 6] = [[0.8, 0.6, 0.0], [-0.8, 0.0, 0.6], [0.0, 1.0, 0.0], [0.0, -0.6, 0.8], [0.6, 0.0, 0.8], [0.0, 0.8, -0.6]];
const F: [[u32; 3]; 8] = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];

const SCENE: &str = r#"
background = 0.1
[camera]
origin = [0.6, 1.4, 3.5]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 40
[film]
width = 40
height = 30
[integrator]
type = "path"
lighting = "mis"
max_depth = 4
[materials.clay]
type = "diffuse"
reflectance = [0.7, 0.4, 0.3]
[[lights]]
type = "point"
position = [2.0, 3.0, 2.5]
intensity = 30
[[shapes]]
type = "rectangle"
to_world = [{ rotate = { axis = [1, 0, 0], angle = -90 } }, { translate = [0, 0, -1] }, { scale = 4 }]
[[shapes]]
material = "clay"
to_world = [{ rotate = { axis = [0, 1, 0], angle = 20 } }, { scale = [1.0, 0.8, 1.0] }]
"#;

fn list<const K: usize, T: std::fmt::Debug>(a: &[[T; K]]) -> String {
    let rows: Vec<String> = a.iter().map(|r| format!("[{}]", r.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(", "))).collect();
    format!("[{}]", rows.join(", "))
}

fn build(dir: &Path, shape: &str) -> Scene {
    let text = format!("{SCENE}{shape}\n");
    build_scene(&Source { name: "t.toml".into(), text, dir: dir.to_path_buf() }).unwrap_or_else(|e| panic!("{e}"))
}

fn film(scene: &Scene) -> Film {
    let integrator = Integrator::from_spec(scene.integrator.as_ref().unwrap()).unwrap();
    let settings = RenderSettings { budget: Budget::Spp(4), threads: 0, seed: 11, sampler: SamplerKind::Independent, adaptive: None };
    let mut film = Film::new(scene.width, scene.height);
    render(scene, &integrator, &settings, &mut film, 0, &RenderControl::default()).unwrap();
    film
}

fn bits(f: &Film) -> Vec<u64> {
    f.pixels.iter().flat_map(|p| p.sum.iter().chain(&p.sum_sq).map(|v| v.to_bits()).chain([p.count])).collect()
}

fn octahedron_ply() -> Vec<u8> {
    let vertex = El {
        name: "vertex",
        props: vec![("float", "x"), ("float", "y"), ("float", "z"), ("float", "nx"), ("float", "ny"), ("float", "nz")],
        rows: (0..6).map(|i| P[i].iter().chain(&N[i]).map(|&v| vec![v]).collect()).collect(),
    };
    let face = El {
        name: "face",
        props: vec![("list uchar uint", "vertex_indices")],
        rows: F.iter().map(|f| vec![f.map(|i| i as f64).to_vec()]).collect(),
    };
    ply(Enc::Big, &[vertex, face])
}

/// The octahedron as a serialized file (version 4, single precision, normals), written from
/// the format's layout.
fn octahedron_serialized() -> Vec<u8> {
    let mut b = 0x1001u32.to_le_bytes().to_vec();
    b.extend_from_slice(b"octahedron\0");
    b.extend_from_slice(&6u64.to_le_bytes());
    b.extend_from_slice(&8u64.to_le_bytes());
    for v in P.iter().chain(&N).flatten() {
        b.extend_from_slice(&(*v as f32).to_le_bytes());
    }
    for i in F.iter().flatten() {
        b.extend_from_slice(&i.to_le_bytes());
    }
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    z.write_all(&b).unwrap();
    let mut out = vec![0x1c, 0x04, 4, 0];
    out.extend_from_slice(&z.finish().unwrap());
    out.extend_from_slice(&0u64.to_le_bytes());
    out.extend_from_slice(&1u32.to_le_bytes());
    out
}

fn octahedron_obj() -> String {
    let mut s = String::new();
    for p in P {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for n in N {
        s += &format!("vn {} {} {}\n", n[0], n[1], n[2]);
    }
    for f in F {
        s += &format!("f {0}//{0} {1}//{1} {2}//{2}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s
}

#[test]
fn mesh_files_render_as_the_inline_mesh_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("o.ply"), octahedron_ply()).unwrap();
    std::fs::write(dir.path().join("o.serialized"), octahedron_serialized()).unwrap();
    std::fs::write(dir.path().join("o.obj"), octahedron_obj()).unwrap();
    let inline = build(dir.path(), &format!("type = \"mesh\"\nvertices = {}\nindices = {}\nnormals = {}", list(&P), list(&F), list(&N)));
    let reference = film(&inline);
    let m = reference.channel_means();
    assert!(m.iter().all(|&c| c > 0.01), "a black image: {m:?}");
    for shape in ["type = \"ply\"\nfile = \"o.ply\"", "type = \"serialized\"\nfile = \"o.serialized\"", "type = \"obj\"\nfile = \"o.obj\""]
    {
        let scene = build(dir.path(), shape);
        if !shape.contains("obj") {
            // (tobj numbers the vertices in the order the faces first use them)
            assert_eq!(scene.meshes[0], inline.meshes[0], "{shape}");
        }
        assert_eq!(bits(&film(&scene)), bits(&reference), "{shape}: not the inline mesh's image");
    }
    // flat shading is another image: the normals are used
    let flat = build(dir.path(), "type = \"ply\"\nfile = \"o.ply\"\nface_normals = true");
    assert_eq!(flat.meshes[0].normals, None);
    assert_ne!(bits(&film(&flat)), bits(&reference), "face_normals changes nothing");
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 0.75\nvt 0 0.75\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";

#[test]
fn obj_texture_coordinates_follow_mitsuba() {
    let m = load_obj_bytes(QUAD.as_bytes(), "q.obj").unwrap();
    let uvs = m.uvs.as_ref().expect("vt kept");
    // Mitsuba's default: v -> 1 - v
    let expect = [(0.0, 1.0), (1.0, 1.0), (1.0, 0.25), (0.0, 0.25)];
    for (i, &(u, v)) in expect.iter().enumerate() {
        let k = m.positions.iter().position(|p| p.x == [0.0, 1.0, 1.0, 0.0][i] && p.y == [0.0, 0.0, 1.0, 1.0][i]).unwrap();
        assert_eq!(uvs[k], Vec2::new(u, v), "vertex {i}");
    }
    assert!(m.normals.is_some());
    let raw = load_obj_bytes_with(QUAD.as_bytes(), "q.obj", MeshOptions { flip_tex_coords: false, face_normals: true }).unwrap();
    assert_eq!(raw.normals, None, "face_normals drops vn");
    let k = raw.positions.iter().position(|p| p.x == 1.0 && p.y == 1.0).unwrap();
    assert_eq!(raw.uvs.unwrap()[k], Vec2::new(1.0, 0.75));
    // a face without vt: no UVs for the mesh
    let partial = load_obj_bytes(format!("{QUAD}f 1 2 3\n").as_bytes(), "q.obj").unwrap();
    assert_eq!(partial.uvs, None);
}

#[test]
fn obj_gz_reads_as_the_plain_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(QUAD.as_bytes()).unwrap();
    std::fs::write(dir.path().join("q.obj.gz"), gz.finish().unwrap()).unwrap();
    std::fs::write(dir.path().join("q.obj"), QUAD).unwrap();
    let a = load_obj_with(&dir.path().join("q.obj.gz"), "q.obj.gz", OBJ_DEFAULTS, None).unwrap();
    let b = load_obj_with(&dir.path().join("q.obj"), "q.obj", OBJ_DEFAULTS, None).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.indices.len(), 2);
    // a bad line of a compressed file is found at its line
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap();
    std::fs::write(dir.path().join("bad.obj.gz"), gz.finish().unwrap()).unwrap();
    let e = load_obj_with(&dir.path().join("bad.obj.gz"), "bad.obj.gz", OBJ_DEFAULTS, None).unwrap_err();
    assert_eq!(e.to_string(), "bad.obj.gz:4: f: index 4 out of range (1..=3 defined so far)");
}

#[test]
fn shape_parameters_are_checked_by_the_table() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("o.ply"), octahedron_ply()).unwrap();
    std::fs::write(dir.path().join("o.serialized"), octahedron_serialized()).unwrap();
    let err = |shape: &str| {
        let text = format!("{SCENE}{shape}\n");
        build_scene(&Source { name: "t.toml".into(), text, dir: dir.path().to_path_buf() }).err().map(|e| e.to_string()).unwrap_or_default()
    };
    let line = SCENE.lines().count() + 1;
    assert_eq!(
        err("type = \"serialized\"\nfile = \"o.serialized\"\nflip_tex_coords = true"),
        format!(
            "t.toml:{}: shapes[1].flip_tex_coords: not a parameter of `serialized`; allowed: file, shape_index, face_normals, compute_normals",
            line + 2
        )
    );
    assert_eq!(
        err("type = \"serialized\"\nfile = \"o.serialized\"\nshape_index = -1"),
        format!("t.toml:{}: shapes[1].shape_index: must be in 0..=4294967295, got -1", line + 2)
    );
    let e = err("type = \"serialized\"\nfile = \"o.serialized\"\nshape_index = 1");
    assert!(e.ends_with("o.serialized: serialized: shape_index 1 out of range: the file's dictionary lists 1 shapes (0..=0)"), "{e}");
    let e = err("type = \"ply\"\nfile = \"missing.ply\"");
    assert!(
        e.starts_with(&format!("t.toml:{}: shapes[1].file: cannot read `", line + 1)) && e.ends_with("missing.ply`: no such file"),
        "{e}"
    );
    assert_eq!(
        err("type = \"ply\"\nfile = \"o.ply\"\nshape_index = 0"),
        format!(
            "t.toml:{}: shapes[1].shape_index: not a parameter of `ply`; allowed: file, face_normals, compute_normals, flip_tex_coords",
            line + 2
        )
    );
}
