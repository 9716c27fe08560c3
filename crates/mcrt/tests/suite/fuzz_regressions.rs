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
        ("[materials.\"x\\ny\"]\ntype = \"velvet\"\n", "materials.x\\ny.type"),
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

/// A 600-byte single-level tiled EXR (found by the `exr` target) whose only chunk names
/// resolution level (8, 0) where the offset table places the tile of level (0, 0). The `exr`
/// crate (1.74.3) picks chunks by their place in the table and then trusts the coordinates
/// they name, and reached a `debug_assert_eq!` ("line should have been filtered"): in a build
/// with debug assertions the read panicked inside the decoder. The chunk check now refuses
/// every chunk that is not the block its table entry stands for, in every build.
#[test]
fn exr_chunk_of_another_resolution_level() {
    let bytes = data("exr-chunk-of-another-level");
    for r in [read_exr_bytes(&bytes, "fuzz.exr").err(), read_exr_channels_bytes(&bytes, "fuzz.exr").err()] {
        let msg = assert_one_line(&r.expect("refused"));
        assert!(msg.starts_with("fuzz.exr: EXR chunk 0 of part 0 (at byte "), "{msg}");
        assert!(msg.contains("of level (8, 0), not tile (0, 0) of level (0, 0)"), "{msg}");
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("fuzz.exr");
    std::fs::write(&p, &bytes).unwrap();
    assert_one_line(&read_exr(&p).expect_err("refused"));
    assert_one_line(&read_exr_channels(&p).expect_err("refused"));
}

/// Files as EXR writers make them pass the chunk check and read back: scan lines under each
/// compression and in both line orders, tiles, mip and rip maps, a data window away from the
/// origin, and two parts (the first is read).
#[test]
fn exr_chunk_check_passes_well_formed_files() {
    use exr::math::RoundingMode;
    use exr::prelude::*;
    let (w, h) = (7usize, 5usize);
    let values = |c: usize, size: Vec2<usize>| -> Vec<f32> { (0..size.area()).map(|i| (i * 3 + c) as f32 * 0.25).collect() };
    let flat = |name: &str, c: usize| AnyChannel::new(name, Levels::Singular(FlatSamples::F32(values(c, Vec2(w, h)))));
    let rgb = || AnyChannels::sort(vec![flat("R", 0), flat("G", 1), flat("B", 2)].into());
    let mip = |name: &str, c: usize| {
        let levels = exr::meta::mip_map_levels(RoundingMode::Down, Vec2(w, h)).map(|(_, s)| FlatSamples::F32(values(c, s))).collect();
        AnyChannel::new(name, Levels::Mip { level_data: levels, rounding_mode: RoundingMode::Down })
    };
    let rip = |name: &str, c: usize| {
        let sizes: Vec<_> = exr::meta::rip_map_levels(RoundingMode::Up, Vec2(w, h)).collect();
        let count = Vec2(exr::meta::compute_level_count(RoundingMode::Up, w), exr::meta::compute_level_count(RoundingMode::Up, h));
        let map_data = sizes.iter().map(|(_, s)| FlatSamples::F32(values(c, *s))).collect();
        AnyChannel::new(name, Levels::Rip { level_data: RipMaps { map_data, level_count: count }, rounding_mode: RoundingMode::Up })
    };
    let encode = |compression, blocks, line_order| Encoding { compression, blocks, line_order };
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut write = |what: String, image: Image<Layers<AnyChannels<Levels<FlatSamples>>>>| {
        let mut bytes = std::io::Cursor::new(Vec::new());
        image.write().to_buffered(&mut bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
        files.push((what, bytes.into_inner()));
    };
    let one = |enc: Encoding, channels: AnyChannels<Levels<FlatSamples>>, at: Vec2<i32>| {
        let mut attributes = LayerAttributes::named("main");
        attributes.layer_position = at;
        let layer = Layer::new((w, h), attributes, enc, channels);
        Image::new(ImageAttributes::new(IntegerBounds::new(at, (w, h))), vec![layer].into())
    };
    for compression in [Compression::Uncompressed, Compression::RLE, Compression::ZIP1, Compression::ZIP16, Compression::PIZ] {
        for order in [LineOrder::Increasing, LineOrder::Decreasing] {
            let enc = encode(compression, Blocks::ScanLines, order);
            write(format!("scan lines, {compression:?}, {order:?}"), one(enc, rgb(), Vec2(-3, 5)));
        }
        let enc = encode(compression, Blocks::Tiles(Vec2(2, 3)), LineOrder::Increasing);
        write(format!("tiles, {compression:?}"), one(enc, rgb(), Vec2(4, -2)));
    }
    let tiles = encode(Compression::ZIP1, Blocks::Tiles(Vec2(2, 2)), LineOrder::Increasing);
    let mips = AnyChannels::sort(vec![mip("R", 0), mip("G", 1), mip("B", 2)].into());
    write("mip maps".into(), one(tiles, mips, Vec2(0, 0)));
    let rips = AnyChannels::sort(vec![rip("R", 0), rip("G", 1), rip("B", 2)].into());
    write("rip maps".into(), one(tiles, rips, Vec2(1, 1)));
    let mut two = one(encode(Compression::ZIP16, Blocks::ScanLines, LineOrder::Increasing), rgb(), Vec2(0, 0));
    let mut second = two.layer_data[0].clone();
    second.attributes.layer_name = Some("second".into());
    second.encoding = tiles;
    two.layer_data.push(second);
    write("two parts".into(), two);

    let want: Vec<f32> = (0..w * h).flat_map(|i| [0, 1, 2].map(|c| (i * 3 + c) as f32 * 0.25)).collect();
    for (what, bytes) in &files {
        let (fw, fh, got) = read_exr_bytes(bytes, "ok.exr").unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!((fw as usize, fh as usize), (w, h), "{what}");
        assert_eq!(got, want, "{what}");
        let ch = read_exr_channels_bytes(bytes, "ok.exr").unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(ch.interleaved_rgb(Path::new("ok.exr"), "").unwrap(), want, "{what}");
    }
    assert_eq!(files.len(), 18);
}

/// Offset tables whose entries point at the wrong chunk, or outside the file, are refused
/// before decoding, whatever chunk the decoder would pick.
#[test]
fn exr_offset_table_that_misplaces_chunks() {
    use exr::prelude::*;
    let (w, h) = (7usize, 5usize);
    let channels = AnyChannels::sort(
        ["B", "G", "R"].map(|n| AnyChannel::new(n, FlatSamples::F32(vec![0.5; w * h]))).into_iter().collect::<Vec<_>>().into(),
    );
    let enc = Encoding { compression: Compression::Uncompressed, blocks: Blocks::ScanLines, line_order: LineOrder::Increasing };
    let image = Image::from_layer(Layer::new((w, h), LayerAttributes::default(), enc, channels));
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write().to_buffered(&mut bytes).unwrap();
    let bytes = bytes.into_inner();
    read_exr_bytes(&bytes, "ok.exr").expect("as written");
    // one chunk per row: its row, its size, then 7 pixels of 3 f32; the table just before
    let chunk = 4 + 4 + w * 3 * 4;
    let table = bytes.len() - h * chunk - h * 8;
    let entry = |b: &[u8], i: usize| u64::from_le_bytes(b[table + 8 * i..table + 8 * i + 8].try_into().unwrap());
    assert_eq!(entry(&bytes, 0), (table + h * 8) as u64, "the table found");
    let mut swapped = bytes.clone();
    swapped[table..table + 16].rotate_left(8);
    let msg = assert_one_line(&read_exr_bytes(&swapped, "t.exr").expect_err("refused"));
    assert!(msg.starts_with("t.exr: EXR chunk 0 of part 0 (at byte ") && msg.contains("starts at row 1, not in the block"), "{msg}");
    let mut outside = bytes.clone();
    outside[table + 16..table + 24].copy_from_slice(&(bytes.len() as u64).to_le_bytes());
    let msg = assert_one_line(&read_exr_channels_bytes(&outside, "t.exr").expect_err("refused"));
    assert!(msg.contains("EXR offset table: chunk 2 of part 0 at byte"), "{msg}");
}

/// A 137-byte serialized file (found by the `serialized` target) whose dictionary gives shape
/// 1 the offset 2^64 - 1: adding the 4 bytes of a shape header to it overflowed
/// (a panic with overflow checks on; built as shipped, a wrapped offset). The offset is now
/// compared without wrapping and the file refused with one line.
#[test]
fn serialized_offset_near_2_64() {
    use mcrt::scene::load::ply::MeshOptions;
    use mcrt::scene::load::serialized::load_serialized_bytes;
    let bytes = data("serialized-offset-near-2-64");
    let msg = assert_one_line(&load_serialized_bytes(&bytes, "fuzz.serialized", 1, MeshOptions::default()).expect_err("refused"));
    assert!(msg.starts_with("fuzz.serialized: serialized: shape 1 at byte 18446744073709551615, past the shapes' data"), "{msg}");
    // shape 0 needs no dictionary: its own stream is read
    if let Err(e) = load_serialized_bytes(&bytes, "fuzz.serialized", 0, MeshOptions::default()) {
        assert_one_line(&e);
    }
}

/// A PLY header (found by the `ply` target) with two `element vertex` lines of different
/// properties: the vertex properties were planned from the first and the plan applied to
/// both, an index out of bounds. A second `vertex` or `face` element is now refused at its line.
#[test]
fn ply_two_vertex_elements() {
    use mcrt::scene::load::ply::{load_ply_bytes, MeshOptions};
    let text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
                element vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float w\n\
                element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0 0 0 0\n";
    let msg = assert_one_line(&load_ply_bytes(text.as_bytes(), "fuzz.ply", MeshOptions::default()).expect_err("refused"));
    assert_eq!(msg, "fuzz.ply:7: ply header: a second `element vertex`");
    let bytes = data("ply-two-vertex-elements");
    assert_one_line(&load_ply_bytes(&bytes, "fuzz.ply", MeshOptions::default()).expect_err("refused"));
}
