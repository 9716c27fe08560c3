//! The reader of Mitsuba's serialized meshes (`scene::load::serialized`): files built here
//! from the format's documented layout (versions 3 and 4, single and double precision, with
//! and without normals, UVs and colours, several shapes and the dictionary), the files of
//! `scripts/mesh_reference_files.py` (which Mitsuba 3 reads back as written) and the PLY file
//! Mitsuba 3 itself wrote; and bad input refused with one line naming file and shape.

use super::mesh_ply::one_line;
use flate2::write::ZlibEncoder;
use mcrt::geometry::{Mesh, MeshAttribute};
use mcrt::math::{PackedVec3, Vec2};
use mcrt::scene::load::ply::{load_ply, LoadedMesh, MeshOptions};
use mcrt::scene::load::serialized::{load_serialized, load_serialized_bytes};
use std::io::Write;
use std::path::PathBuf;

/// One shape to write: its flags besides precision, and its arrays.
#[derive(Clone, Default)]
struct Shape {
    name: &'static str,
    positions: Vec<[f64; 3]>,
    normals: Option<Vec<[f64; 3]>>,
    uvs: Option<Vec<[f64; 2]>>,
    colors: Option<Vec<[f64; 3]>>,
    face_normals: bool,
    triangles: Vec<[u32; 3]>,
}

/// A serialized file of `shapes` in `version`, reals as f64 when `double`.
fn file(version: u16, double: bool, shapes: &[Shape]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut offsets = Vec::new();
    for s in shapes {
        offsets.push(out.len() as u64);
        out.extend_from_slice(&0x041Cu16.to_le_bytes());
        out.extend_from_slice(&version.to_le_bytes());
        let mut flags: u32 = if double { 0x2000 } else { 0x1000 };
        flags |= s.normals.is_some() as u32 | (s.uvs.is_some() as u32) << 1 | (s.colors.is_some() as u32) << 3;
        flags |= (s.face_normals as u32) << 4;
        let mut b = Vec::new();
        b.extend_from_slice(&flags.to_le_bytes());
        if version == 4 {
            b.extend_from_slice(s.name.as_bytes());
            b.push(0);
        }
        b.extend_from_slice(&(s.positions.len() as u64).to_le_bytes());
        b.extend_from_slice(&(s.triangles.len() as u64).to_le_bytes());
        let mut real = |v: f64| if double { b.extend_from_slice(&v.to_le_bytes()) } else { b.extend_from_slice(&(v as f32).to_le_bytes()) };
        s.positions.iter().flatten().for_each(|&v| real(v));
        s.normals.iter().flatten().flatten().for_each(|&v| real(v));
        s.uvs.iter().flatten().flatten().for_each(|&v| real(v));
        s.colors.iter().flatten().flatten().for_each(|&v| real(v));
        s.triangles.iter().flatten().for_each(|i| b.extend_from_slice(&i.to_le_bytes()));
        let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(&b).unwrap();
        out.extend_from_slice(&z.finish().unwrap());
    }
    for o in offsets {
        if version == 4 {
            out.extend_from_slice(&o.to_le_bytes());
        } else {
            out.extend_from_slice(&(o as u32).to_le_bytes());
        }
    }
    out.extend_from_slice(&(shapes.len() as u32).to_le_bytes());
    out
}

// the numbers of scripts/mesh_reference_files.py
const TETRA_P: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
const TETRA_N: [[f64; 3]; 4] = [[-0.5, -0.5, -0.5], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
const TETRA_UV: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.5]];
const TETRA_F: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
const QUAD_P: [[f64; 3]; 4] = [[-1.0, -1.0, 2.0], [1.0, -1.0, 2.0], [1.0, 1.0, 2.0], [-1.0, 1.0, 2.0]];
const QUAD_C: [[f64; 3]; 4] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.25, 0.5, 0.75]];
const QUAD_F: [[u32; 3]; 2] = [[0, 1, 2], [0, 2, 3]];

fn tetra() -> Shape {
    Shape {
        name: "tetra",
        positions: TETRA_P.to_vec(),
        normals: Some(TETRA_N.to_vec()),
        uvs: Some(TETRA_UV.to_vec()),
        triangles: TETRA_F.to_vec(),
        ..Shape::default()
    }
}

fn quad() -> Shape {
    Shape { name: "quad", positions: QUAD_P.to_vec(), colors: Some(QUAD_C.to_vec()), triangles: QUAD_F.to_vec(), ..Shape::default() }
}

fn v3(a: &[[f64; 3]]) -> Vec<PackedVec3> {
    a.iter().map(|p| PackedVec3::new(p[0] as f32, p[1] as f32, p[2] as f32)).collect()
}

/// What a shape should read as.
fn expected(s: &Shape) -> LoadedMesh {
    let mesh = Mesh {
        positions: v3(&s.positions),
        indices: s.triangles.clone(),
        normals: s.normals.as_deref().filter(|_| !s.face_normals).map(v3),
        uvs: s.uvs.as_ref().map(|t| t.iter().map(|t| Vec2::new(t[0] as f32, t[1] as f32)).collect()),
    };
    let mut attributes = mcrt::geometry::MeshAttributes::default();
    if let Some(c) = &s.colors {
        attributes.list.push(MeshAttribute {
            name: "vertex_color".into(),
            dim: 3,
            values: c.iter().flatten().map(|&v| v as f32).collect(),
        });
    }
    LoadedMesh { mesh, attributes }
}

fn read(bytes: &[u8], index: u32) -> Result<LoadedMesh, mcrt::Error> {
    load_serialized_bytes(bytes, "t.serialized", index, MeshOptions::default())
}

#[test]
fn both_versions_and_precisions_read_every_shape() {
    let bare = Shape { normals: None, uvs: None, colors: None, ..tetra() };
    let flat = Shape { face_normals: true, ..tetra() };
    let shapes = [tetra(), quad(), bare, flat];
    for version in [3, 4] {
        for double in [false, true] {
            let bytes = file(version, double, &shapes);
            for (k, s) in shapes.iter().enumerate() {
                let got = read(&bytes, k as u32).unwrap_or_else(|e| panic!("v{version} double {double} shape {k}: {e}"));
                assert_eq!(got, expected(s), "v{version} double {double} shape {k}");
            }
            let m = one_line(&read(&bytes, 4).unwrap_err(), "t.serialized");
            assert_eq!(m, "t.serialized: serialized: shape_index 4 out of range: the file's dictionary lists 4 shapes (0..=3)");
        }
    }
    // the option drops the file's normals too
    let bytes = file(4, false, &[tetra()]);
    let got = load_serialized_bytes(&bytes, "t.serialized", 0, MeshOptions { face_normals: true, flip_tex_coords: false }).unwrap();
    assert_eq!(got.mesh.normals, None);
    let got = load_serialized_bytes(&bytes, "t.serialized", 0, MeshOptions { face_normals: false, flip_tex_coords: true }).unwrap();
    assert_eq!(got.mesh.uvs.unwrap()[1], Vec2::new(1.0, 1.0), "v -> 1 - v");
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshes").join(name)
}

#[test]
fn the_reference_files_read_as_the_script_wrote_them() {
    for name in ["two_shapes.serialized", "two_shapes_v3.serialized"] {
        for (k, s) in [tetra(), quad()].iter().enumerate() {
            let got = load_serialized(&data(name), name, k as u32, MeshOptions::default(), None).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(got, expected(s), "{name} shape {k}");
        }
    }
}

#[test]
fn a_ply_file_written_by_mitsuba_reads_as_its_numbers() {
    let got = load_ply(&data("mitsuba_tetra.ply"), "mitsuba_tetra.ply", MeshOptions::default(), None).unwrap();
    let mut want = expected(&tetra());
    // Mitsuba writes its attributes as `color_0 color_1 color_2` and `weight_0`
    want.attributes.list = vec![
        MeshAttribute { name: "vertex_color".into(), dim: 3, values: QUAD_C.iter().flatten().map(|&v| v as f32).collect() },
        MeshAttribute { name: "face_weight".into(), dim: 1, values: vec![0.5, 1.5, 2.5, 3.5] },
    ];
    assert_eq!(got, want);
}

#[test]
fn bad_files_are_refused_with_one_line() {
    let bytes = file(4, false, &[tetra(), quad()]);
    // every truncation of the first shape's stream, and of the dictionary
    for n in 0..bytes.len() {
        for k in [0, 1] {
            if let Err(e) = read(&bytes[..n], k) {
                one_line(&e, "t.serialized");
            }
        }
    }
    let first = file(4, false, &[tetra()]);
    let stream_end = first.len() - 12;
    for n in 0..stream_end {
        one_line(&read(&first[..n], 0).expect_err("a truncated stream"), "t.serialized");
    }
    // corrupt bytes: any outcome but a panic
    let mut state = 99u64;
    for _ in 0..3000 {
        let mut b = bytes.clone();
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let at = (state >> 33) as usize % b.len();
        b[at] ^= 1 << ((state >> 20) % 8);
        for k in [0, 1] {
            if let Err(e) = read(&b, k) {
                one_line(&e, "t.serialized");
            }
        }
    }
    let refusal = |b: &[u8], k: u32| one_line(&read(b, k).expect_err("refused"), "t.serialized");
    assert_eq!(refusal(b"PK\x03\x04", 0), "t.serialized: serialized: not a Mitsuba serialized file (format id 0x4b50, expected 0x041c)");
    assert_eq!(refusal(b"\x1c\x04\x05\x00", 0), "t.serialized: serialized: format version 5; versions 3 and 4 are read");
    // without its dictionary, the stream's last bytes read as one that does not fit or has no
    // shape 1
    let m = refusal(&first[..stream_end], 1);
    assert!(m.contains("dictionary"), "{m}");
    let bad_index = Shape { triangles: vec![[0, 1, 4]], ..tetra() };
    assert_eq!(
        refusal(&file(4, false, &[bad_index]), 0),
        "t.serialized: serialized shape 0: triangle 0: index 4 out of range: there are 4 vertices (0-based)"
    );
    let nan = Shape { positions: vec![[0.0, f64::NAN, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], ..tetra() };
    assert_eq!(refusal(&file(3, true, &[nan]), 0), "t.serialized: serialized shape 0: vertex positions: value 1 is not a finite number");
}

/// A stream whose counts are `vertices` and `triangles` and that holds nothing more.
fn claiming(vertices: u64, triangles: u64) -> Vec<u8> {
    let mut b = 0x1000u32.to_le_bytes().to_vec();
    b.extend_from_slice(b"big\0");
    b.extend_from_slice(&vertices.to_le_bytes());
    b.extend_from_slice(&triangles.to_le_bytes());
    let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(&b).unwrap();
    let mut out = vec![0x1c, 0x04, 4, 0];
    out.extend_from_slice(&z.finish().unwrap());
    out
}

#[test]
fn counts_beyond_the_limits_are_refused_before_anything_is_allocated() {
    let m = one_line(&read(&claiming(1_000_000_000_000, 1), 0).unwrap_err(), "t.serialized");
    assert!(m.starts_with("t.serialized: serialized shape 0: 1000000000000 vertices; the limit is "), "{m}");
    let m = one_line(&read(&claiming(3, 1 << 40), 0).unwrap_err(), "t.serialized");
    assert!(m.starts_with("t.serialized: serialized shape 0: 1099511627776 triangles; the limit is 67108864"), "{m}");
    // within the limits, refused by the memory it would take, before it is decoded
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.serialized");
    std::fs::write(&p, claiming(30_000_000, 60_000_000)).unwrap();
    let e = load_serialized(&p, "big.serialized", 0, MeshOptions::default(), Some(1 << 30)).unwrap_err();
    let m = one_line(&e, "big.serialized");
    assert!(m.contains("a mesh of 30000000 vertices and 60000000 triangles (counted before it is decoded) needs about"), "{m}");
    // with room enough, the missing data is found
    let m = one_line(&read(&claiming(3, 1), 0).unwrap_err(), "t.serialized");
    assert_eq!(m, "t.serialized: serialized shape 0: the compressed data ends in vertex positions (after 24 bytes decompressed)");
}
