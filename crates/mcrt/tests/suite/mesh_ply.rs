//! The PLY reader (`scene::load::ply`): one mesh written here by hand as ASCII, binary
//! little-endian and binary big-endian gives the same `Mesh` and attributes, with the values
//! written; Mitsuba's names for texture coordinates and attributes; the options; gzip; and
//! every kind of bad input refused with one line naming the file and the place.

use flate2::write::GzEncoder;
use mcrt::geometry::{Mesh, MeshAttribute};
use mcrt::math::{PackedVec3, Vec2};
use mcrt::scene::load::budget::{mesh_bytes, MeshCounts};
use mcrt::scene::load::ply::{load_ply, load_ply_bytes, LoadedMesh, MeshOptions};
use mcrt::Error;
use std::io::Write;

#[derive(Clone, Copy, PartialEq)]
pub enum Enc {
    Ascii,
    Little,
    Big,
}

/// One property: its type (`float`, `uchar`, …) or for a list `list COUNT ITEM`, and name.
pub type Prop = (&'static str, &'static str);

/// One element: name, properties, and per element the values of each property in order (a
/// list property takes its items; its count is written from their number).
pub struct El {
    pub name: &'static str,
    pub props: Vec<Prop>,
    pub rows: Vec<Vec<Vec<f64>>>,
}

fn put(out: &mut Vec<u8>, ty: &str, v: f64, enc: Enc) {
    if enc == Enc::Ascii {
        let s = if ty.starts_with("float") || ty == "double" { format!("{v} ") } else { format!("{} ", v as i64) };
        out.extend_from_slice(s.as_bytes());
        return;
    }
    let mut b: Vec<u8> = match ty {
        "char" | "int8" => vec![v as i8 as u8],
        "uchar" | "uint8" => vec![v as u8],
        "short" | "int16" => (v as i16).to_le_bytes().to_vec(),
        "ushort" | "uint16" => (v as u16).to_le_bytes().to_vec(),
        "int" | "int32" => (v as i32).to_le_bytes().to_vec(),
        "uint" | "uint32" => (v as u32).to_le_bytes().to_vec(),
        "float" | "float32" => (v as f32).to_le_bytes().to_vec(),
        "double" | "float64" => v.to_le_bytes().to_vec(),
        _ => panic!("type {ty}"),
    };
    if enc == Enc::Big {
        b.reverse();
    }
    out.extend_from_slice(&b);
}

/// A PLY file of `elements` in the encoding `enc`, written here independently of the reader.
pub fn ply(enc: Enc, elements: &[El]) -> Vec<u8> {
    let format = match enc {
        Enc::Ascii => "ascii",
        Enc::Little => "binary_little_endian",
        Enc::Big => "binary_big_endian",
    };
    let mut out = format!("ply\nformat {format} 1.0\ncomment written by the test\n").into_bytes();
    for el in elements {
        out.extend_from_slice(format!("element {} {}\n", el.name, el.rows.len()).as_bytes());
        for (ty, name) in &el.props {
            out.extend_from_slice(format!("property {ty} {name}\n").as_bytes());
        }
    }
    out.extend_from_slice(b"end_header\n");
    for el in elements {
        for row in &el.rows {
            for ((ty, _), vals) in el.props.iter().zip(row) {
                match ty.strip_prefix("list ") {
                    Some(rest) => {
                        let (count, item) = rest.split_once(' ').unwrap();
                        put(&mut out, count, vals.len() as f64, enc);
                        for &v in vals {
                            put(&mut out, item, v, enc);
                        }
                    }
                    None => put(&mut out, ty, vals[0], enc),
                }
            }
            if enc == Enc::Ascii {
                out.push(b'\n');
            }
        }
    }
    out
}

/// Five vertices of a square and an apex, with normals, UVs, an 8-bit colour, a `quality`
/// and a three-component `foo`; a quad (fanned into two triangles) and a triangle with an
/// `id`; an extra list per face and an `edge` element between the two, both to be skipped.
pub fn sample(uv: (&'static str, &'static str)) -> Vec<El> {
    let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 1.25]];
    let vertex = El {
        name: "vertex",
        props: vec![
            ("float", "x"),
            ("float", "y"),
            ("float", "z"),
            ("double", "nx"),
            ("double", "ny"),
            ("double", "nz"),
            ("float", uv.0),
            ("float", uv.1),
            ("uchar", "red"),
            ("uchar", "green"),
            ("uchar", "blue"),
            ("float", "quality"),
            ("list uchar int", "neighbours"),
            ("short", "foo_x"),
            ("short", "foo_y"),
            ("short", "foo_z"),
        ],
        rows: (0..5)
            .map(|i| {
                let f = i as f64;
                let mut r: Vec<Vec<f64>> = p[i].iter().map(|&c| vec![c]).collect();
                r.extend([vec![0.0], vec![0.0], vec![1.0], vec![p[i][0]], vec![0.25 * f]]);
                r.extend([vec![10.0 * f], vec![20.0 * f], vec![255.0 - f], vec![0.5 + f], vec![f, 1.0], vec![-f], vec![f], vec![100.0]]);
                r
            })
            .collect(),
    };
    let edge = El { name: "edge", props: vec![("int", "vertex1"), ("int", "vertex2")], rows: vec![vec![vec![0.0], vec![1.0]]; 3] };
    let face = El {
        name: "face",
        props: vec![("list uchar float", "texcoord"), ("list uchar int", "vertex_indices"), ("ushort", "id")],
        rows: vec![vec![vec![0.0, 1.0], vec![0.0, 1.0, 2.0, 3.0], vec![7.0]], vec![vec![], vec![0.0, 3.0, 4.0], vec![9.0]]],
    };
    vec![vertex, edge, face]
}

/// The mesh and attributes [`sample`] describes, written out from its numbers.
fn expected() -> LoadedMesh {
    let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 1.25]];
    let mesh = Mesh {
        positions: p.iter().map(|&q| PackedVec3::from_array(q)).collect(),
        indices: vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]],
        normals: Some(vec![PackedVec3::Z; 5]),
        uvs: Some((0..5).map(|i| Vec2::new(p[i][0], 0.25 * i as f32)).collect()),
    };
    let per_vertex = |f: &dyn Fn(f32) -> Vec<f32>| (0..5).flat_map(|i| f(i as f32)).collect::<Vec<f32>>();
    let attributes = vec![
        MeshAttribute { name: "vertex_color".into(), dim: 3, values: per_vertex(&|f| vec![10.0 * f, 20.0 * f, 255.0 - f]) },
        MeshAttribute { name: "vertex_quality".into(), dim: 1, values: per_vertex(&|f| vec![0.5 + f]) },
        MeshAttribute { name: "vertex_foo".into(), dim: 3, values: per_vertex(&|f| vec![-f, f, 100.0]) },
        // one value per triangle: the quad's for both of its triangles
        MeshAttribute { name: "face_id".into(), dim: 1, values: vec![7.0, 7.0, 9.0] },
    ];
    LoadedMesh { mesh, attributes: mcrt::geometry::MeshAttributes { list: attributes } }
}

pub fn read(bytes: &[u8]) -> Result<LoadedMesh, Error> {
    load_ply_bytes(bytes, "t.ply", MeshOptions::default())
}

/// The message of an error, checked to be one line naming the file.
pub fn one_line(e: &Error, file: &str) -> String {
    let m = e.to_string();
    assert!(!m.contains('\n') && !m.is_empty(), "{m:?}");
    assert!(m.starts_with(file), "the message names {file}: {m}");
    m
}

#[test]
fn ascii_and_both_binary_orders_give_the_same_mesh() {
    let want = expected();
    for enc in [Enc::Ascii, Enc::Little, Enc::Big] {
        let got = read(&ply(enc, &sample(("u", "v")))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(got, want, "encoding {}", enc as u8);
    }
}

#[test]
fn texture_coordinates_under_each_of_mitsubas_names() {
    let want = expected();
    for names in [("texture_u", "texture_v"), ("s", "t"), ("texture_s", "texture_t")] {
        let got = read(&ply(Enc::Little, &sample(names))).unwrap();
        assert_eq!(got.mesh.uvs, want.mesh.uvs, "{names:?}");
        assert!(got.attributes.list.iter().all(|a| !a.name.contains(names.0)), "{names:?} is not kept as an attribute too");
    }
}

#[test]
fn options_flip_uvs_and_drop_normals() {
    let bytes = ply(Enc::Big, &sample(("u", "v")));
    let want = expected();
    let flipped = load_ply_bytes(&bytes, "t.ply", MeshOptions { flip_tex_coords: true, face_normals: false }).unwrap();
    let flip: Vec<Vec2> = want.mesh.uvs.as_ref().unwrap().iter().map(|t| Vec2::new(t.x, 1.0 - t.y)).collect();
    assert_eq!(flipped.mesh.uvs, Some(flip));
    let flat = load_ply_bytes(&bytes, "t.ply", MeshOptions { flip_tex_coords: false, face_normals: true }).unwrap();
    assert_eq!(flat.mesh.normals, None);
    assert_eq!((flat.mesh.positions, flat.mesh.indices), (want.mesh.positions, want.mesh.indices));
}

#[test]
fn attribute_names_follow_mitsuba() {
    let vertex = El {
        name: "vertex",
        props: vec![
            ("float", "x"),
            ("float", "y"),
            ("float", "z"),
            ("float", "r"),
            ("float", "g"),
            ("float", "b"),
            ("float", "a"),
            ("float", "tint_r"),
            ("float", "tint_g"),
            ("float", "tint_b"),
            ("float", "w_0"),
            ("float", "w_1"),
            ("float", "k_1"),
            ("float", "k_2"),
            ("float", "k_3"),
            ("float", "k_4"),
        ],
        rows: vec![(0..16).map(|i| vec![i as f64]).collect(); 3],
    };
    let face = El { name: "face", props: vec![("list uint ushort", "vertex_index")], rows: vec![vec![vec![0.0, 1.0, 2.0]]] };
    let got = read(&ply(Enc::Ascii, &[vertex, face])).unwrap();
    let names: Vec<(&str, usize)> = got.attributes.list.iter().map(|a| (a.name.as_str(), a.dim)).collect();
    assert_eq!(names, [("vertex_color", 4), ("vertex_tint_color", 3), ("vertex_w", 2), ("vertex_k", 4)]);
    assert_eq!(got.attributes.get("vertex_w").unwrap().values, [10.0, 11.0].repeat(3));
    assert_eq!(got.mesh.indices, [[0, 1, 2]]);
    assert_eq!((got.mesh.normals, got.mesh.uvs), (None, None));
}

#[test]
fn gzip_files_read_as_plain_ones() {
    let plain = ply(Enc::Little, &sample(("u", "v")));
    let mut gz = GzEncoder::new(Vec::new(), flate2::Compression::default());
    gz.write_all(&plain).unwrap();
    let gz = gz.finish().unwrap();
    assert_eq!(read(&gz).unwrap(), expected());
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.ply.gz");
    std::fs::write(&p, &gz).unwrap();
    assert_eq!(load_ply(&p, "m.ply.gz", MeshOptions::default(), None).unwrap(), expected());
    let p = dir.path().join("m.ply");
    std::fs::write(&p, &plain).unwrap();
    assert_eq!(load_ply(&p, "m.ply", MeshOptions::default(), None).unwrap(), expected());
    let e = read(&gz[..gz.len() / 2]).unwrap_err();
    assert!(one_line(&e, "t.ply").contains("gzip"), "{e}");
}

#[test]
fn every_truncation_of_a_binary_file_is_refused() {
    for enc in [Enc::Little, Enc::Big] {
        let bytes = ply(enc, &sample(("u", "v")));
        for n in 0..bytes.len() {
            let e = read(&bytes[..n]).expect_err("a truncated file");
            one_line(&e, "t.ply");
        }
        let mut longer = bytes.clone();
        longer.push(0);
        let m = one_line(&read(&longer).unwrap_err(), "t.ply");
        assert!(m.contains("1 bytes after the last element"), "{m}");
    }
}

#[test]
fn corrupt_bytes_give_errors_not_panics() {
    // bytes overwritten at positions from a fixed LCG: any outcome but a panic, and an
    // error is one line naming the file
    let bytes = ply(Enc::Little, &sample(("u", "v")));
    let mut state = 12345u64;
    for _ in 0..3000 {
        let mut b = bytes.clone();
        for _ in 0..3 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let at = (state >> 33) as usize % b.len();
            b[at] = (state >> 20) as u8;
        }
        if let Err(e) = read(&b) {
            one_line(&e, "t.ply");
        }
    }
}

/// The error message of `text` (an ASCII PLY file), which must be refused.
fn refusal(text: &str) -> String {
    one_line(&read(text.as_bytes()).expect_err(text), "t.ply")
}

const HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                    element face 1\nproperty list uchar int vertex_indices\nend_header\n";

#[test]
fn bad_headers_and_values_name_the_line() {
    assert_eq!(refusal("plx\n"), "t.ply:1: ply header: not a PLY file: the first line is not `ply`");
    assert_eq!(
        refusal("ply\nformat ascii 2.0\n"),
        "t.ply:2: ply header: expected one `format ascii|binary_little_endian|binary_big_endian 1.0`"
    );
    assert_eq!(refusal("ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\n"), "t.ply:4: ply header: unknown type `flot`");
    assert_eq!(
        refusal("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"),
        "t.ply:5: ply header: the header ends before `end_header`"
    );
    assert!(refusal("ply\nformat ascii 1.0\nend_header\n").contains("no `element vertex`"));
    let ok = format!("{HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    assert_eq!(read(ok.as_bytes()).unwrap().mesh.indices, [[0, 1, 2]]);
    // the line of the value at fault
    assert_eq!(
        refusal(&format!("{HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")),
        "t.ply:13: face[0].vertex_indices: index 3 out of range: there are 3 vertices (0-based)"
    );
    assert_eq!(refusal(&format!("{HEAD}0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n")), "t.ply:11: vertex[1].y: `x` is not a number");
    assert_eq!(refusal(&format!("{HEAD}0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n")), "t.ply:11: vertex[1].y: NaN is not a finite number (as f32)");
    assert_eq!(refusal(&format!("{HEAD}0 0 0\n1 1e39 0\n0 1 0\n3 0 1 2\n")), "t.ply:11: vertex[1].y: 1e39 is not a finite number (as f32)");
    assert_eq!(
        refusal(&format!("{HEAD}0 0 0\n1 0 0\n0 1 0\n2 0 1\n")),
        "t.ply:13: face[0].vertex_indices: a face of 2 vertices; a face needs at least 3"
    );
    assert_eq!(
        refusal(&format!("{HEAD}0 0 0\n1 0 0\n0 1 0\n256 0 1\n")),
        "t.ply:13: face[0].vertex_indices: `256` is not an integer in 0..=255"
    );
    assert_eq!(
        refusal(&format!("{HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1\n")),
        "t.ply:13: face[0].vertex_indices: the file ends inside this element"
    );
    assert_eq!(refusal(&format!("{HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n7\n")), "t.ply:15: ply: more values after the last element");
    let no_list = HEAD.replace("property list uchar int vertex_indices", "property int vertex_indices");
    assert!(refusal(&format!("{no_list}0 0 0\n1 0 0\n0 1 0\n0\n")).contains("has no list property `vertex_index` or `vertex_indices`"));
}

#[test]
fn binary_errors_name_element_and_byte() {
    let mut sample = sample(("u", "v"));
    sample[2].rows[1][1] = vec![0.0, 3.0, 5.0];
    let bytes = ply(Enc::Little, &sample);
    let m = one_line(&read(&bytes).unwrap_err(), "t.ply");
    let end = bytes.len() - 2 - 4;
    assert_eq!(m, format!("t.ply: face[1].vertex_indices: at byte {end}: index 5 out of range: there are 5 vertices (0-based)"));
}

#[test]
fn counts_beyond_the_limits_are_refused_before_anything_is_allocated() {
    // 10^12 vertices: over the count limit, whatever the file holds
    let huge = HEAD.replace("element vertex 3", "element vertex 1000000000000");
    let m = refusal(&format!("{huge}0 0 0\n"));
    assert!(m.starts_with("t.ply:3: element vertex: 1000000000000 vertices; the limit is "), "{m}");
    // within the limit, but not in a file of a few bytes
    let many = HEAD.replace("format ascii", "format binary_little_endian").replace("element vertex 3", "element vertex 100000000");
    let m = refusal(&format!("{many}\0\0\0\0"));
    assert_eq!(m, "t.ply:3: element vertex: 100000000 elements of at least 12 bytes each do not fit in the 4 bytes after the header");
    let faces = HEAD.replace("element face 1", "element face 10000000");
    let m = refusal(&format!("{faces}0 0 0\n1 0 0\n0 1 0\n"));
    assert!(m.contains("element face: 10000000 elements of at least 2 bytes each do not fit"), "{m}");
    // the memory limit, before the mesh is allocated, naming the counts
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.ply");
    std::fs::write(&p, ply(Enc::Little, &sample(("u", "v")))).unwrap();
    // just less than the header's counts need (two faces counted as two triangles)
    let len = std::fs::metadata(&p).unwrap().len();
    let counts = MeshCounts { vertices: 5, triangles: 2, normals: true, uvs: true, attribute_values: 5 * 7 + 2 };
    let e = load_ply(&p, "m.ply", MeshOptions::default(), Some(mesh_bytes(&counts, len) - 1)).unwrap_err();
    let m = one_line(&e, "m.ply");
    assert!(m.contains("a mesh of 5 vertices and 2 triangles (counted before it is decoded) needs about"), "{m}");
    assert!(load_ply(&p, "m.ply", MeshOptions::default(), Some(1 << 30)).is_ok());
}
