//! Tests of the OBJ loader's count, limits and parse.

use super::*;

/// The line of the first error, if any.
fn bad_line(text: &str) -> Option<usize> {
    match count_obj_bytes(text.as_bytes(), "t.obj") {
        Ok(_) => None,
        Err(Error::Scene { line, .. }) => Some(line),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn finds_bad_lines() {
    assert_eq!(bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), None);
    assert_eq!(bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), Some(4));
    assert_eq!(bad_line("v 0 0\n"), Some(1));
    assert_eq!(bad_line("v 0 0 0\nv nan 0 0\n"), Some(2));
    assert_eq!(bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3\n"), None);
    assert_eq!(bad_line("v 0 0 0\nf 1 x 1\n"), Some(2));
    assert_eq!(bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n"), Some(4));
    assert_eq!(bad_line("v 0 0 0\nvt 0.5\n"), Some(2));
    assert_eq!(bad_line("v 0 0 0 1 1\n"), Some(1));
    assert_eq!(bad_line("v 0 0 0 0\n"), Some(1));
    assert_eq!(bad_line("v 1e30 0 0 1e-30\n"), Some(1));
    assert_eq!(bad_line("v 0 0 0 2\nv 0 0 0 1 0.5 0\n"), None);
    assert_eq!(bad_line("v 0 0 0\nl\n"), Some(2));
    assert_eq!(bad_line("v 0 0 0\nl 1 2\n"), Some(2));
    // no line continuation: a backslash is a word like another
    assert_eq!(bad_line("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n3\n"), Some(4));
    // line breaks as `BufRead::lines` reads them; invalid UTF-8 is found at its line
    assert_eq!(bad_line("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 4\r\n"), Some(4));
    assert_eq!(count_obj_bytes(b"v 0 0 0\n\xff\n", "t.obj").unwrap_err().to_string(), "t.obj:2: obj: not valid UTF-8 text");
}

#[test]
fn trailing_comments_are_comments() {
    // a trailing comment on a vertex, a face and the last line (no newline), and a
    // whole-line one: the same mesh as without them
    let with = load_obj_bytes(b"# a triangle\nv 0 0 0 # origin\nv 1 0 0\r\nv 0 1 0\t# top\nf 1 2 3 # the face\n# end", "t.obj").unwrap();
    let without = load_obj_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj").unwrap();
    assert_eq!(with.positions, without.positions);
    assert_eq!(with.indices, without.indices);
    assert_eq!(with.indices.len(), 1);
    let text: &[u8] = b"# a triangle\nv 0 0 0 # origin\nv 1 0 0\r\nv 0 1 0\t# top\nf 1 2 3 # the face\n# end";
    assert_eq!(count_obj_bytes(text, "t.obj").unwrap().trailing_comments, 3);
}

#[test]
fn counts_what_the_parse_makes() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\nvn 0 0 1\nvt 0 0\n\
                f 1 2 3\nf 1 2 3 4\nf 1 2 3 4 5\nl 1 2\nl 1 2 3\nl 1\ng other\nf 1//1 2//1 3//1\n";
    let c = count_obj_bytes(text.as_bytes(), "t.obj").unwrap();
    // vertices: 5 positions in the first object, 3 corners in the second
    let expect = ObjCounts {
        lines: 15,
        trailing_comments: 0,
        positions: 5,
        colours: 0,
        tex_coords: 1,
        normals: 1,
        faces: 5,
        corners: 18,
        polygon_corners: 5,
        vertices: 8,
        triangles: 8,
    };
    assert_eq!(c, expect);
    let mesh = load_obj_bytes(text.as_bytes(), "t.obj").unwrap();
    assert_eq!(mesh.indices.len() as u64, c.triangles);
    assert_eq!(mesh.positions.len(), 8);
}

#[test]
fn vertices_are_bounded_by_corners_and_positions() {
    let vertices = |text: &str| {
        let c = count_obj_bytes(text.as_bytes(), "t.obj").unwrap();
        let mesh = load_obj_bytes(text.as_bytes(), "t.obj").unwrap();
        assert!(mesh.positions.len() as u64 <= c.vertices, "{text}");
        c.vertices
    };
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvt 0 0\n";
    // one index per reference: the positions, once per form used
    assert_eq!(vertices(&format!("{quad}f 1 2 3\nf 1 3 4\n")), 4);
    assert_eq!(vertices(&format!("{quad}f 1//1 2//2 3//3\nf 1//1 3//3 4//4\n")), 4);
    assert_eq!(vertices(&format!("{quad}f 1//1 2//2 3//3\nf 1 3 4\n")), 6);
    // references that name other indices: a vertex per corner
    assert_eq!(vertices(&format!("{quad}f 1//4 2//4 3//4\nf 1//4 3//4 4//4\n")), 6);
    assert_eq!(vertices(&format!("{quad}f 1/1 2/1 3/1 4/1\n")), 4);
    // each object on its own: each object has its own vertices
    assert_eq!(vertices(&format!("{quad}f 1 2 3\no b\nf 1 3 4\ng\ng c\nf 1 2 3 4\n")), 10);
}

#[test]
fn memory_is_checked_before_parsing() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.obj");
    // a valid file but for its last line: a check after the parse would name that line
    std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 1 2 3\nv x\n").unwrap();
    let e = load_obj_within(&p, "m.obj", Some(10)).unwrap_err().to_string();
    assert_eq!(e, "m.obj:6: v: `x` is not a finite number", "the scan comes first");
    std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 1 2 3\n").unwrap();
    let c = count_obj_bytes(&std::fs::read(&p).unwrap(), "m.obj").unwrap();
    let need = mesh_memory_bytes(&c, std::fs::metadata(&p).unwrap().len());
    let e = load_obj_within(&p, "m.obj", Some(need - 1)).unwrap_err().to_string();
    assert!(e.starts_with("m.obj:1: obj: a mesh of 5 triangles (3 `v` lines, 2 faces with 9 corners"), "{e}");
    assert!(e.ends_with("allowed (--max-memory)"), "{e}");
    assert_eq!(load_obj_within(&p, "m.obj", Some(need)).unwrap().indices.len(), 5);
    // a mesh of 64 Mi triangles that share their vertices needs what the scene's stages
    // take for each triangle beside the mesh, more than 10 GB
    let big =
        ObjCounts { positions: 32 << 20, faces: 64 << 20, corners: 3 << 26, vertices: 32 << 20, triangles: 64 << 20, ..Default::default() };
    let need = mesh_memory_bytes(&big, 2 << 30);
    assert!(need >= (64u64 << 20) * crate::scene::load::budget::scene_bytes_per_triangle() && need > 10_000_000_000, "{need}");
}

#[test]
fn counts_are_limited_as_they_grow() {
    let small = |t: u64, v: u64| Limits { triangles: t, vertices: v, line: 100 };
    // the limit is reached at a line, and what follows it is not looked at
    let text: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 1\nf 1 2 3\nnot even OBJ: \xff\n";
    assert_eq!(check_within(text, "t.obj", &small(4, 9), 5).unwrap_err().to_string(), "t.obj:7: obj: not valid UTF-8 text");
    let e = check_within(text, "t.obj", &small(3, 9), 5).unwrap_err().to_string();
    assert_eq!(
        e,
        "t.obj:6: f: 4 triangles in the 3 faces up to here (a face of n vertices makes n - 2; counted before the file is \
         parsed); the limit is 3"
    );
    let e = check_within(text, "t.obj", &small(9, 2), 5).unwrap_err().to_string();
    assert_eq!(
        e,
        "t.obj:3: v: 3 `v` lines up to here (counted before the file is parsed); the limit is 2 vertices, three per \
         triangle of the largest mesh"
    );
    let e = check_within("v 0 0 0\nl 1 1 1 1\n".as_bytes(), "t.obj", &small(1, 9), 1).unwrap_err().to_string();
    assert!(e.starts_with("t.obj:2: l: 2 triangles in the 1 faces"), "{e}");
}

#[test]
fn long_lines_are_refused() {
    let scan = |text: &[u8]| check_within(text, "t.obj", &Limits { triangles: 9, vertices: 9, line: 10 }, 4).map_err(|e| e.to_string());
    assert_eq!(scan(b"v 0 0 0\n#23456789012"), Err("t.obj:2: obj: a line longer than 10 bytes".into()));
    assert_eq!(scan(b"v 0 0 0\n#2345678901\n"), Err("t.obj:2: obj: a line longer than 10 bytes".into()));
    assert_eq!(scan(b"v 0 0 0\n#2345678901\r\n"), Err("t.obj:2: obj: a line longer than 10 bytes".into()));
    // ten bytes and the line break, or the end of the file
    assert!(scan(b"v 0 0 0\n#234567890\r\n#234567890\n#234567890").is_ok());
}

/// A file that uses what the loader reads: CRLF line breaks, comments (the last line one
/// without its line break), weights, a polygon, negative indices to vertices many lines up,
/// every form of reference, `l` statements, and objects over several lines.
const MIXED: &str = "# mixed\r\nv 0 0 0\r\nv 1 0 0 # right\nv 1 1 0\nv 0 1 0\nv 2 2 2 2\nvt 0.25 0.5\nvt 0.75 0.5\n\
                     vn 0 0 1\nvn 0 1 0\n\nf 5 1 2 3 4\nf -1 -2 -3\r\nl 1 2\nf 1/1 2/2 3/1\nusemtl red\ng second\n\
                     f 1//1 2//2 3//-1\nf 3/2/1 2/1/2 1/-2/-2 4/2/1\nl 1 2 3\no\ng third\nv 0 0 1\t# last\n\
                     f 1/1/1 -1/-1/-1 2/1/1\n# the end";

fn load_in(text: &str, size: usize) -> Result<Mesh, String> {
    load_text(text.as_bytes(), "t.obj", OBJ_DEFAULTS, None, size).map_err(|e| e.to_string())
}

#[test]
fn pieces_are_whole_lines() {
    for size in 1..=MIXED.len() + 1 {
        let pieces = pieces(MIXED.as_bytes(), size);
        assert_eq!(pieces.concat(), MIXED.as_bytes(), "size {size}");
        for (i, p) in pieces.iter().enumerate() {
            let last = i + 1 == pieces.len();
            assert!(last || (p.ends_with(b"\n") && p.len() >= size), "size {size}, piece {i}");
            // each ends at the first line break from its byte `size`
            let from = (size - 1).min(p.len() - 1);
            assert!(!p[from..p.len() - 1].contains(&b'\n'), "size {size}, piece {i}");
        }
    }
    assert_eq!(pieces(b"", 4).len(), 0);
    assert_eq!(pieces(b"v 0 0 0\nv 1 0 0\n", 1), [&b"v 0 0 0\n"[..], &b"v 1 0 0\n"[..]]);
}

/// `text` with the first `from` made `to`.
fn replaced(text: &str, from: &str, to: &[u8]) -> Vec<u8> {
    let at = text.find(from).unwrap();
    let b = text.as_bytes();
    [&b[..at], to, &b[at + from.len()..]].concat()
}

#[test]
fn every_cut_into_pieces_gives_the_same_mesh() {
    let whole = load_in(MIXED, usize::MAX).unwrap();
    let counts = check_within(MIXED.as_bytes(), "t.obj", &LIMITS, usize::MAX).unwrap();
    assert_eq!((counts.lines, counts.positions, counts.faces, counts.trailing_comments), (25, 6, 7, 2));
    assert_eq!(counts.triangles, whole.indices.len() as u64);
    assert_eq!(whole.indices.len(), 10);
    assert!(whole.positions.len() as u64 <= counts.vertices);
    for size in 1..=MIXED.len() {
        assert_eq!(load_in(MIXED, size).as_ref(), Ok(&whole), "pieces of {size} bytes");
        assert_eq!(check_within(MIXED.as_bytes(), "t.obj", &LIMITS, size).unwrap(), counts, "pieces of {size} bytes");
    }
    // an error at any line is named the same way however the file is cut
    for (from, to, expect) in [
        ("f 1/1 2/2 3/1", &b"f 1/1 2/2 3/3"[..], "t.obj:15: f: index 3 out of range (1..=2 defined so far)"),
        ("v 2 2 2 2", b"v 2 2 2 0", "t.obj:6: v: the weight (the fourth number) is zero"),
        ("# the end", b"# the \xff", "t.obj:25: obj: not valid UTF-8 text"),
        ("l 1 2\n", b"l\r\n", "t.obj:14: l: a line needs at least one vertex"),
    ] {
        let broken = replaced(MIXED, from, to);
        for size in 1..=broken.len() {
            let e = load_text(&broken, "t.obj", OBJ_DEFAULTS, None, size).unwrap_err().to_string();
            assert_eq!(e, expect, "pieces of {size} bytes");
        }
    }
}

#[test]
fn faces_are_fanned_and_corners_made_vertices_in_order() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 2 2 2\nvt 0.25 0.5\nvn 0 0 1\n\
                f 5 1 2 3 4\nf -1 -2 -3\nf 1/1 2/1 3/1\ng second\nf 1 2 3\nf 3 2 1\n";
    let m = load_obj_bytes(text.as_bytes(), "t.obj").unwrap();
    let p = |i: usize| [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]][i];
    // the polygon's corners in order, then the same positions with a texture coordinate,
    // then the second object's own vertices
    let expect: Vec<[f32; 3]> = [0, 1, 2, 3, 4, 1, 2, 3, 1, 2, 3].iter().map(|&i| p(i)).collect();
    assert_eq!(m.positions.iter().map(|v| v.to_array()).collect::<Vec<_>>(), expect);
    assert_eq!(m.indices, [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 3], [5, 6, 7], [8, 9, 10], [10, 9, 8]]);
    assert_eq!((m.normals, m.uvs), (None, None), "not every corner has them");
    // the same position with other indices is another vertex; the same indices are one
    let m = load_obj_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 1\nf 1/1 2/1 3/1\nf 1/2 2/1 3/2\nf 3/2 1/1 2/1", "t.obj").unwrap();
    assert_eq!(m.indices, [[0, 1, 2], [3, 1, 4], [4, 0, 1]]);
    assert_eq!(m.uvs.unwrap(), [Vec2::new(0.0, 1.0), Vec2::new(0.0, 1.0), Vec2::new(0.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 0.0)]);
}

#[test]
fn colours_are_for_every_vertex_or_none() {
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert!(load_obj_bytes(b"v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n", "t.obj").is_ok());
    let e = load_obj_bytes(b"v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj").unwrap_err().to_string();
    assert!(e.starts_with("t.obj:4: f: vertex 3 has no colour"), "{e}");
    // colours given before the object ends count for its faces, after it not
    assert!(load_obj_bytes(format!("{tri}v 0 0 0 1 1 1\n").as_bytes(), "t.obj").is_err());
    assert!(load_obj_bytes(format!("{tri}g\nv 0 0 0 1 1 1\n").as_bytes(), "t.obj").is_ok());
}

#[test]
fn materials_are_named() {
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert!(load_obj_bytes(format!("mtllib a.mtl\nusemtl red\n{tri}usemtl blue # blue\n").as_bytes(), "t.obj").is_ok());
    for bad in ["usemtl", "usemtl # none", "usemtl\tred"] {
        let e = load_obj_bytes(format!("{tri}{bad}\n").as_bytes(), "t.obj").unwrap_err().to_string();
        assert_eq!(e, "t.obj:5: usemtl: a material name is missing", "{bad}");
    }
}

#[test]
fn a_streamed_check_agrees_with_the_check_in_memory() {
    let lim = Limits { triangles: 100, vertices: 100, line: 40 };
    let broken = MIXED.replace("f -1 -2 -3", "f -1 -2 -9");
    for text in [MIXED, &broken, "v 0 0 0\n#234567890123456789012345678901234567890\n"] {
        let expect = check_within(text.as_bytes(), "t.obj", &lim, 7).map_err(|e| e.to_string());
        for block in 1..=text.len() as u64 + 1 {
            let got = check_stream(&mut text.as_bytes(), "t.obj", &lim, block).map_err(|e| e.to_string());
            assert_eq!(got, expect, "blocks of {block} bytes");
        }
    }
}

#[test]
fn integers_and_references_read_as_the_standard_library_reads_them() {
    for s in [
        "0",
        "7",
        "+7",
        "-7",
        "007",
        "-0",
        "+",
        "-",
        "",
        "+-1",
        "-+1",
        " 1",
        "1 ",
        "1a",
        "9223372036854775807",
        "9223372036854775808",
        "-9223372036854775808",
        "-9223372036854775809",
        "99999999999999999999",
        "١",
    ] {
        assert_eq!(integer(s.as_bytes()), s.parse::<i64>().ok(), "{s:?}");
    }
    let parts = |a: &'static str| {
        let (n, p) = parts(a.as_bytes());
        (n, p.map(|p| std::str::from_utf8(p).unwrap()))
    };
    assert_eq!(parts("1"), (1, ["1", "", ""]));
    assert_eq!(parts("1//3"), (3, ["1", "", "3"]));
    assert_eq!(parts("1/2/3"), (3, ["1", "2", "3"]));
    assert_eq!(parts("1/2/3/"), (4, ["1", "2", "3"]));
    assert_eq!(parts("1/2/3/4/5"), (4, ["1", "2", "3"]));
    assert_eq!(parts("/"), (2, ["", "", ""]));
    // the parts are checked in order, and a fourth one after the first three
    let defined = [3, 2, 1];
    assert_eq!(reference("-1/-2/1", defined), Ok([2, 0, 0]));
    assert_eq!(reference("2//", defined), Ok([1, NONE, NONE]));
    assert_eq!(reference("0/1/1/1", defined), Err("index 0 out of range (1..=3 defined so far)".into()));
    assert_eq!(reference("1/1/1/1", defined), Err("`1/1/1/1` is not a vertex reference (more than three parts)".into()));
    assert_eq!(reference("/1", defined), Err("`/1` is not a vertex reference".into()));
    assert_eq!(reference("1/x", defined), Err("`1/x` is not a vertex reference".into()));
}
