//! Inputs that made a fuzz target (`fuzz/`, docs/fuzzing.md) fail, each run through the same
//! path as its target. Every one must now give `Ok` or an error of one line. The inputs are
//! the files in `tests/data/fuzz/`, named `TARGET-what-it-exercised`, or are built here.

use mcrt::image::{read_exr, read_exr_bytes, read_exr_channels, read_exr_channels_bytes, write_image, ImageLayers};
use mcrt::scene::build::build_scene;
use mcrt::scene::load::obj::{load_obj, load_obj_bytes};
use mcrt::scene::load::Source;
use std::path::Path;

fn data(name: &str) -> Vec<u8> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz").join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// What the `scene_toml` target does with its bytes.
fn scene_toml(bytes: &[u8]) -> Result<mcrt::Scene, mcrt::Error> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    build_scene(&Source { name: "fuzz.toml".into(), text: String::from_utf8_lossy(bytes).into_owned(), dir })
}

fn assert_one_line(e: &mcrt::Error) -> String {
    let msg = e.to_string();
    assert!(!msg.is_empty() && !msg.contains('\n') && !msg.contains('\r'), "not one line: {msg:?}");
    msg
}

/// A key holding a carriage return (and NUL bytes) in a malformed line: the parser's error
/// named the field by quoting the line, so the message spanned two lines. Messages now
/// write control characters as escapes.
#[test]
fn scene_toml_control_char_in_key() {
    let e = scene_toml(&data("scene_toml-control-char-in-key")).err().expect("malformed TOML");
    let msg = assert_one_line(&e);
    assert!(msg.starts_with("fuzz.toml:8: "), "{msg}");
    assert!(msg.contains("\\r") && msg.contains("\\0"), "escaped: {msg}");
}

/// The same through the builder: names and values quoted from the file (a shape type, a
/// material name, a file name) may hold line breaks.
#[test]
fn scene_toml_line_breaks_in_quoted_values() {
    let base = "[camera]\norigin = [0, 0, 4]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n";
    for (extra, field) in [
        ("[[shapes]]\ntype = \"tor\\nus\"\n", "shapes[0].type"),
        ("[[shapes]]\ntype = \"sphere\"\nmaterial = \"a\\r\\nb\"\n", "shapes[0].material"),
        ("[[shapes]]\ntype = \"obj\"\nfile = \"no\\nsuch.obj\"\n", "shapes[0].file"),
        ("[materials.\"x\\ny\"]\ntype = \"plastic\"\n", "materials.x\\ny.type"),
    ] {
        let text = format!("{base}{extra}");
        let e = scene_toml(text.as_bytes()).err().expect("invalid scene");
        let msg = assert_one_line(&e);
        assert!(msg.contains(field), "`{field}` in {msg}");
    }
}

/// Writes a 1x1 RGB EXR with our writer and returns its bytes.
fn tiny_exr(dir: &Path) -> Vec<u8> {
    let p = dir.join("one.exr");
    let img = ImageLayers { width: 1, height: 1, rgb: &[0.25, 0.5, 1.0], extra: vec![], mono: vec![], exposure: 0.0 };
    write_image(&p, &img).expect("write");
    std::fs::read(&p).expect("read back")
}

/// `bytes` with the data window of its (only) header set to `(0, 0)..=(x_max, y_max)`.
fn with_data_window(mut bytes: Vec<u8>, x_max: i32, y_max: i32) -> Vec<u8> {
    let tag = b"dataWindow\0box2i\0";
    let at = bytes.windows(tag.len()).position(|w| w == tag).expect("a dataWindow attribute") + tag.len() + 4;
    bytes[at + 8..at + 12].copy_from_slice(&x_max.to_le_bytes());
    bytes[at + 12..at + 16].copy_from_slice(&y_max.to_le_bytes());
    bytes
}

/// A few hundred bytes whose header announces 16384 x 16384 pixels in 3 channels: within
/// the side and decoded-size limits, but no file that small can hold that many samples.
/// It used to allocate gigabytes for the pixels before finding out that the data is missing.
#[test]
fn exr_header_announcing_more_pixels_than_the_file_holds() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = with_data_window(tiny_exr(dir.path()), 16383, 16383);
    for r in [read_exr_bytes(&bytes, "huge.exr").err(), read_exr_channels_bytes(&bytes, "huge.exr").err()] {
        let msg = assert_one_line(&r.expect("refused"));
        assert!(msg.contains("huge.exr: EXR header announces 16384x16384 pixels in 3 channels"), "{msg}");
    }
    let p = dir.path().join("huge.exr");
    std::fs::write(&p, &bytes).unwrap();
    let msg = assert_one_line(&read_exr(&p).expect_err("refused"));
    assert!(msg.contains("more than a file of"), "{msg}");
    // larger than a side may be: refused by the side limit first
    let bytes = with_data_window(tiny_exr(dir.path()), 20000, 0);
    let msg = assert_one_line(&read_exr_bytes(&bytes, "wide.exr").expect_err("refused"));
    assert!(msg.contains("each side must be at most 16384"), "{msg}");
}

/// The in-memory readers give what the file readers give.
#[test]
fn in_memory_readers_match_the_file_readers() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = tiny_exr(dir.path());
    let p = dir.path().join("one.exr");
    assert_eq!(read_exr_bytes(&bytes, "one.exr").unwrap(), read_exr(&p).unwrap());
    let (a, b) = (read_exr_channels_bytes(&bytes, "one.exr").unwrap(), read_exr_channels(&p).unwrap());
    assert_eq!((a.width, a.height, &a.channels), (b.width, b.height, &b.channels));
    let truncated = &bytes[..bytes.len() - 3];
    assert_one_line(&read_exr_bytes(truncated, "cut.exr").expect_err("a truncated file"));
    assert_one_line(&read_exr_channels_bytes(truncated, "cut.exr").expect_err("a truncated file"));

    let obj = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/meshes/icosahedron.obj");
    let from_file = load_obj(&obj, "ico.obj").unwrap();
    let from_bytes = load_obj_bytes(&std::fs::read(&obj).unwrap(), "ico.obj").unwrap();
    assert_eq!((from_file.positions, from_file.indices), (from_bytes.positions, from_bytes.indices));
}

/// A 616-byte tiled EXR (found by the `exr` target) whose header announces tiles of
/// 2^30 x 2^30 pixels for a 3x2 image, and whose first chunk claims 1.8 GB of data: the
/// decoder set aside room for the whole chunk before reading it. Tiles larger than an image
/// may be, and blocks of more samples than the file could hold, are now refused by the
/// header check.
#[test]
fn exr_huge_tile_size() {
    let bytes = data("exr-huge-tile-size");
    for r in [read_exr_bytes(&bytes, "fuzz.exr").err(), read_exr_channels_bytes(&bytes, "fuzz.exr").err()] {
        let msg = assert_one_line(&r.expect("refused"));
        assert!(msg.starts_with("fuzz.exr: EXR tiles of "), "{msg}");
    }
}

/// A 600-byte single-level tiled EXR (found by the `exr` target) with a chunk that names
/// resolution level (8, 0). The `exr` crate (1.74.3) reaches a `debug_assert_eq!` on it
/// ("line should have been filtered"), so in a build with debug assertions the read panics
/// inside the decoder; built as `mcrt` ships (release, `cargo test --release`) it returns
/// without panicking. Not fixed in `mcrt`: nothing in the header tells this file apart.
#[test]
#[cfg_attr(debug_assertions, ignore = "panics in a debug assertion of the exr crate; run with --release")]
fn exr_chunk_of_another_resolution_level() {
    let bytes = data("exr-chunk-of-another-level");
    if let Err(e) = read_exr_bytes(&bytes, "fuzz.exr") {
        assert_one_line(&e);
    }
    if let Err(e) = read_exr_channels_bytes(&bytes, "fuzz.exr") {
        assert_one_line(&e);
    }
}
