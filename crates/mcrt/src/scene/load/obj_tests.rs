//! Tests of the OBJ loader's scan, limits and parse.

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
    // line breaks as `tobj` sees them; invalid UTF-8 is found at its line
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
fn counts_what_tobj_makes() {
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
    // each object on its own: `tobj` gives each object its own vertices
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
    // a mesh of 64 Mi triangles that share their vertices needs more than 15 GB
    let big =
        ObjCounts { positions: 32 << 20, faces: 64 << 20, corners: 3 << 26, vertices: 32 << 20, triangles: 64 << 20, ..Default::default() };
    assert!(mesh_memory_bytes(&big, 2 << 30) > 15_000_000_000);
}

#[test]
fn counts_are_limited_as_they_grow() {
    let small = |t: u64, v: u64| Scan::new(t, v, 100);
    // the limit is reached at a line, and what follows it is not looked at
    let text: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 1\nf 1 2 3\nnot even OBJ: \xff\n";
    assert_eq!(scan_within(text, "t.obj", small(4, 9)).unwrap_err().to_string(), "t.obj:7: obj: not valid UTF-8 text");
    let e = scan_within(text, "t.obj", small(3, 9)).unwrap_err().to_string();
    assert_eq!(
        e,
        "t.obj:6: f: 4 triangles in the 3 faces up to here (a face of n vertices makes n - 2; counted before the file is \
         parsed); the limit is 3"
    );
    let e = scan_within(text, "t.obj", small(9, 2)).unwrap_err().to_string();
    assert_eq!(
        e,
        "t.obj:3: v: 3 `v` lines up to here (counted before the file is parsed); the limit is 2 vertices, three per \
         triangle of the largest mesh"
    );
    let e = scan_within("v 0 0 0\nl 1 1 1 1\n".as_bytes(), "t.obj", small(1, 9)).unwrap_err().to_string();
    assert!(e.starts_with("t.obj:2: l: 2 triangles in the 1 faces"), "{e}");
}

#[test]
fn long_lines_are_refused() {
    let scan = |text: &[u8]| scan_within(text, "t.obj", Scan::new(9, 9, 10)).map_err(|e| e.to_string());
    assert_eq!(scan(b"v 0 0 0\n#23456789012"), Err("t.obj:2: obj: a line longer than 10 bytes".into()));
    assert_eq!(scan(b"v 0 0 0\n#2345678901\n"), Err("t.obj:2: obj: a line longer than 10 bytes".into()));
    assert_eq!(scan(b"v 0 0 0\n#2345678901\r\n"), Err("t.obj:2: obj: a line longer than 10 bytes".into()));
    // ten bytes and the line break, or the end of the file
    assert!(scan(b"v 0 0 0\n#234567890\r\n#234567890\n#234567890").is_ok());
}
