//! Limits are checked before any work is done, and a run over one fails like any bad input:
//! exit code 2, one line `error: FILE:LINE: field: reason` or `error: FLAG: reason` that
//! states the limit, nothing written. Files "over the size limit" are sparse: they take no
//! disk space.

use crate::common;

use common::Dir;
use std::path::Path;

/// A tiny valid scene, 8x8 at 1 spp.
const BASE: &str = "[camera]\norigin = [0, 0, 4]\ntarget = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n\n\
[film]\nwidth = 8\nheight = 8\n\n[sampler]\nspp = 1\n\n[materials.white]\ntype = \"diffuse\"\nreflectance = 0.8\n\n\
[[shapes]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"white\"\n";

/// A temporary folder holding `s.toml`, the scene [`BASE`].
fn new_dir() -> Dir {
    let d = Dir::new();
    d.write("s.toml", BASE);
    d
}

/// A file of `len` bytes in `d` that holds none: its size is all there is to it.
fn sparse(d: &Dir, name: &str, len: u64) {
    std::fs::File::create(d.file(name)).and_then(|f| f.set_len(len)).expect("sparse file");
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle") + 1
}

#[test]
fn film_memory_is_estimated_before_rendering() {
    let d = new_dir();
    // 256x256 at 264 bytes per pixel (two films of 104 bytes, the images and their copies)
    d.fails(
        &["render", "cornell", "-o", "out.exr", "--max-memory", "1M"],
        &["--max-memory: a 256x256 film needs about 17.3 MB (264 bytes per pixel), more than the 1.0 MB allowed"],
    );
    for bad in ["0", "abc", "-5", "1X", "", "nanG"] {
        let flag = format!("--max-memory={bad}");
        d.fails(&["render", "s.toml", "-o", "out.exr", &flag], &["--max-memory: expected a size in bytes"]);
    }
    d.ok(&["render", "s.toml", "-o", "out.exr", "--max-memory", "24K"]);
    // adaptive sampling keeps the weight and sums of the pilot's first half and a share per
    // pixel: 40 bytes more per pixel (8x8 pixels: 16 896 + 2 560 bytes, over 17 KiB, under
    // 20 KiB)
    d.ok(&["render", "s.toml", "-o", "out.exr", "--max-memory", "17K"]);
    d.fails(&["render", "s.toml", "-o", "out.exr", "--max-memory", "17K", "--adaptive"], &["--max-memory", "304 bytes per pixel"]);
    d.ok(&["render", "s.toml", "-o", "out.exr", "--max-memory", "20K", "--adaptive"]);
    // the largest film allowed needs about 70.9 GB: refused where that much is not available
    let big = BASE.replace("width = 8", "width = 16384").replace("height = 8", "height = 16384");
    d.write("big.toml", &big);
    match mcrt::memory::available_memory() {
        Some(avail) if avail < mcrt::render::film_memory_bytes(16384, 16384) => {
            let line = line_of(&big, "[film]");
            d.fails(
                &["render", "big.toml", "-o", "big.exr"],
                &[&format!("big.toml:{line}: film: 16384x16384 pixels need about 70.9 GB of memory"), "available"],
            );
        }
        other => println!("skipped the 16384x16384 case: {other:?} bytes of memory are available"),
    }
}

#[test]
fn counts_are_limited() {
    let d = new_dir();
    d.fails(&["render", "s.toml", "--spp", "16777217"], &["--spp: must be in 1..=16777216, got 16777217"]);
    let text = BASE.replace("spp = 1", "spp = 16777217");
    d.write("spp.toml", &text);
    d.fails(&["render", "spp.toml"], &[&format!("spp.toml:{}: sampler.spp: must be in 1..=16777216", line_of(&text, "spp ="))]);
    let text = BASE.replace("width = 8", "width = 16385");
    d.write("wide.toml", &text);
    d.fails(&["render", "wide.toml"], &[&format!("wide.toml:{}: film.width: must be in 1..=16384", line_of(&text, "width"))]);
    d.fails(&["render", "s.toml", "--threads", "1025"], &["--threads: must be in 0..=1024"]);
}

#[test]
fn input_files_are_limited_by_size() {
    let d = new_dir();
    // a scene file one byte over 64 MiB
    sparse(&d, "huge.toml", (64 << 20) + 1);
    d.fails(&["render", "huge.toml"], &["huge.toml:1: file: scene file is 67108865 bytes; the limit is 67108864"]);
    // a mesh one byte over 4 GiB
    sparse(&d, "huge.obj", (4 << 30) + 1);
    let text = format!("{BASE}\n[[shapes]]\ntype = \"obj\"\nfile = \"huge.obj\"\n");
    d.write("mesh.toml", &text);
    d.fails(&["render", "mesh.toml"], &["huge.obj", "4294967297 bytes", "limit is 4294967296"]);
    // an environment map one byte over 4 GiB
    sparse(&d, "huge.exr", (4 << 30) + 1);
    let text = BASE.replace("[camera]", "background = { type = \"envmap\", file = \"huge.exr\" }\n\n[camera]");
    d.write("env.toml", &text);
    d.fails(&["render", "env.toml"], &["huge.exr", "4294967297 bytes", "limit is 4294967296"]);
}

/// Writes an OBJ file of one vertex and `faces` faces of `corners` corners each (all the same
/// vertex), then `tail`; returns the line of the last face.
fn degenerate_obj(path: &Path, faces: u64, corners: usize, tail: &str) -> u64 {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).expect("create"));
    let mut face = String::from("f");
    for _ in 0..corners {
        face.push_str(" 1");
    }
    face.push('\n');
    out.write_all(b"v 0 0 0\n").unwrap();
    for _ in 0..faces {
        out.write_all(face.as_bytes()).unwrap();
    }
    out.write_all(tail.as_bytes()).unwrap();
    out.flush().unwrap();
    1 + faces
}

#[test]
fn meshes_over_the_triangle_limit_are_refused_before_parsing() {
    let d = new_dir();
    let text = format!("{BASE}\n[[shapes]]\ntype = \"obj\"\nfile = \"huge.obj\"\n");
    d.write("mesh.toml", &text);
    // 998 triangles per face of 1000 corners: the face that goes over 64 Mi triangles, then
    // a line no parse would accept. A loader that parsed (or checked) the whole file before
    // counting would name that line; the scan stops at the face and names what it counted.
    let limit = mcrt::scene::load::obj::MAX_TRIANGLES as u64;
    let faces = limit / 998 + 1;
    let last = degenerate_obj(&d.file("huge.obj"), faces, 1000, "v not a number\nf 1 2 3 4 5\n");
    let triangles = faces * 998;
    d.fails(
        &["render", "mesh.toml", "-o", "out.exr"],
        &[
            &format!("huge.obj:{last}: f: {triangles} triangles in the {faces} faces up to here"),
            "counted before the file is parsed",
            &format!("the limit is {limit}"),
        ],
    );
    // one face fewer is within the limit: the last line is the first error found
    let bad = degenerate_obj(&d.file("huge.obj"), faces - 1, 1000, "v not a number\n") + 1;
    d.fails(&["render", "mesh.toml", "-o", "out.exr"], &[&format!("huge.obj:{bad}: v: `not` is not a finite number")]);

    // without that line, a mesh of 64 Mi triangles whose estimate (one vertex per corner)
    // exceeds the memory available is refused before it is read into memory
    let path = d.file("huge.obj");
    degenerate_obj(&path, faces - 1, 1000, "");
    let len = std::fs::metadata(&path).unwrap().len();
    let counts = mcrt::scene::load::obj::count_obj_bytes(&std::fs::read(&path).unwrap(), "huge.obj").expect("within the limits");
    assert_eq!(counts.triangles, (faces - 1) * 998);
    let need = mcrt::scene::load::obj::mesh_memory_bytes(&counts, len);
    match mcrt::memory::available_memory() {
        // with a margin, as the memory available changes from one moment to the next
        Some(avail) if need / 5 * 4 > avail => {
            d.fails(
                &["render", "mesh.toml", "-o", "out.exr"],
                &[&format!("huge.obj:1: obj: a mesh of {} triangles (1 `v` lines, {} faces", counts.triangles, counts.faces), "available"],
            );
        }
        other => println!("skipped the memory case: {need} bytes needed, {other:?} available"),
    }
}

/// The header of an uncompressed scan-line EXR file of `w × h` pixels in `channels` half
/// channels, followed by `extra` zero bytes (no pixels: the header alone must be refused).
fn exr_header(w: i32, h: i32, channels: usize, extra: usize) -> Vec<u8> {
    fn attr(out: &mut Vec<u8>, name: &str, kind: &str, data: &[u8]) {
        out.extend_from_slice(name.as_bytes());
        out.push(0);
        out.extend_from_slice(kind.as_bytes());
        out.push(0);
        out.extend_from_slice(&(data.len() as i32).to_le_bytes());
        out.extend_from_slice(data);
    }
    let mut list = Vec::new();
    for c in 0..channels {
        list.extend_from_slice(format!("C{c:02}").as_bytes());
        list.push(0);
        // half, linear 0, reserved, sampling 1 x 1
        for v in [1i32, 0, 1, 1] {
            list.extend_from_slice(&v.to_le_bytes());
        }
    }
    list.push(0);
    let window: Vec<u8> = [0i32, 0, w - 1, h - 1].iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut out = Vec::new();
    out.extend_from_slice(&20000630i32.to_le_bytes());
    out.extend_from_slice(&2i32.to_le_bytes());
    attr(&mut out, "channels", "chlist", &list);
    attr(&mut out, "compression", "compression", &[0]);
    attr(&mut out, "dataWindow", "box2i", &window);
    attr(&mut out, "displayWindow", "box2i", &window);
    attr(&mut out, "lineOrder", "lineOrder", &[0]);
    attr(&mut out, "pixelAspectRatio", "float", &1f32.to_le_bytes());
    attr(&mut out, "screenWindowCenter", "v2f", &[0; 8]);
    attr(&mut out, "screenWindowWidth", "float", &1f32.to_le_bytes());
    out.push(0);
    out.resize(out.len() + extra, 0);
    out
}

#[test]
fn exr_headers_announcing_huge_images_are_refused_before_decoding() {
    let d = new_dir();
    let text = BASE.replace("[camera]", "background = { type = \"envmap\", file = \"map.exr\" }\n\n[camera]");
    d.write("env.toml", &text);
    // a million pixels a side: decoding would ask for terabytes
    d.write("map.exr", exr_header(1_000_000, 1_000_000, 3, 64));
    d.fails(&["render", "env.toml"], &["map.exr", "1000000x1000000", "16384"]);
    d.write("map.exr", exr_header(20_000, 10, 3, 64));
    d.fails(&["render", "env.toml"], &["map.exr", "20000x10", "16384"]);
    // the same through `mcrt compare`, which reads EXR files too
    d.fails(&["compare", "map.exr", "map.exr"], &["map.exr", "20000x10", "16384"]);
}

#[test]
fn deep_nesting_is_refused() {
    let d = new_dir();
    let text = format!("{BASE}x = {}{}\n", "[".repeat(10_000), "]".repeat(10_000));
    d.write("deep.toml", &text);
    let line = text.lines().count();
    d.fails(&["render", "deep.toml"], &[&format!("deep.toml:{line}: toml: arrays and inline tables nested 33 deep; the limit is 32")]);
    let text = format!("{BASE}x = {}1{}\n", "{ a = ".repeat(5_000), " }".repeat(5_000));
    d.write("deep2.toml", &text);
    d.fails(&["render", "deep2.toml"], &["deep2.toml:", "the limit is 32"]);
    // 32 levels pass the check (and fail later, as an unknown field)
    let text = format!("{BASE}x = {}{}\n", "[".repeat(32), "]".repeat(32));
    d.write("ok.toml", &text);
    d.fails(&["render", "ok.toml"], &["ok.toml:", "x"]);
}

#[test]
fn outputs_that_cannot_be_written_are_found_first() {
    let d = new_dir();
    d.fails(&["render", "s.toml", "-o", "missing/out.exr"], &["missing/out.exr", "does not exist"]);
    d.write("file", "a file, not a folder");
    d.fails(&["render", "s.toml", "-o", "file/out.exr"], &["file/out.exr", "is not a folder"]);
    std::fs::create_dir(d.file("dir.exr")).unwrap();
    d.fails(&["render", "s.toml", "-o", "dir.exr"], &["dir.exr: is a folder"]);
    d.fails(&["render", "s.toml", "-o", "ok.exr", "--checkpoint", "file/c.ckpt"], &["--checkpoint: file/c.ckpt", "is not a folder"]);
    // a folder without write permission: root writes there all the same, so the case only
    // means something for other users
    let ro = d.file("ro");
    std::fs::create_dir(&ro).unwrap();
    set_mode(&ro, 0o555);
    if std::fs::write(ro.join("probe"), b"x").is_ok() {
        std::fs::remove_file(ro.join("probe")).unwrap();
        println!("skipped the read-only folder case: this user writes in read-only folders (root)");
    } else {
        d.fails(&["render", "s.toml", "-o", "ro/out.exr"], &["ro/out.exr", "cannot write in"]);
        d.fails(&["render", "s.toml", "-o", "ok.exr", "--checkpoint", "ro/c.ckpt"], &["--checkpoint: ro/c.ckpt", "cannot write in"]);
    }
    set_mode(&ro, 0o755);
}

fn set_mode(p: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode)).unwrap();
}

/// `--max-memory` holds OBJ meshes too, checked on the counts before the file is parsed: a
/// mesh of 20 000 triangles (a few MB by the estimate) is refused at 1 MB with a message that
/// names the file and the counts, although the 8x8 film alone fits; the same scene renders
/// with 64 MB.
#[test]
fn meshes_are_held_against_max_memory() {
    let d = new_dir();
    let n = 100usize;
    let mut obj = String::new();
    for j in 0..=n {
        for i in 0..=n {
            obj += &format!("v {} {} 0\n", i as f32 / n as f32 - 0.5, j as f32 / n as f32 - 0.5);
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i + 1;
            obj += &format!("f {} {} {}\nf {} {} {}\n", a, a + 1, a + n + 2, a, a + n + 2, a + n + 1);
        }
    }
    d.write("grid.obj", &obj);
    let scene = BASE.replace("type = \"sphere\"\nradius = 1\n", "type = \"obj\"\nfile = \"grid.obj\"\n");
    d.write("grid.toml", &scene);
    let msg = d.fails(&["render", "grid.toml", "-o", "g.exr", "--max-memory", "1M"], &["grid.obj", "20000 triangles", "--max-memory"]);
    assert!(msg.contains("counted before the file is parsed"), "{msg}");
    d.ok(&["render", "grid.toml", "-o", "g.exr", "--max-memory", "64M"]);
}
