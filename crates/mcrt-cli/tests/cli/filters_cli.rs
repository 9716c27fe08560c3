//! A splatted (gaussian) render through the command line: the same image files for 1 and 2
//! threads, and for a render stopped at a checkpoint and resumed.

use crate::common::{cornell_toml, Dir};

#[test]
fn a_gaussian_render_is_the_same_for_any_threads_and_across_a_resume() {
    let d = Dir::new();
    let text = cornell_toml(20).replace("filter = \"box\"", "filter = { type = \"gaussian\", stddev = 0.7 }");
    assert!(text.contains("gaussian"));
    d.write("g.toml", text);
    d.ok(&["render", "g.toml", "--spp", "6", "--threads", "1", "-o", "one.exr"]);
    d.ok(&["render", "g.toml", "--spp", "6", "--threads", "2", "-o", "two.exr"]);
    let read = |n: &str| std::fs::read(d.file(n)).expect("image");
    assert!(read("one.exr") == read("two.exr"), "1 and 2 threads differ");
    // 4 spp with a checkpoint, then on to 6 from it
    d.ok(&["render", "g.toml", "--spp", "4", "--threads", "2", "-o", "part.exr", "--checkpoint", "g.ckpt"]);
    assert_eq!(crate::common::checkpoint_spp(&d.file("g.ckpt")), Some(4));
    let out = d.ok(&["render", "g.toml", "--spp", "6", "--threads", "1", "-o", "resumed.exr", "--resume", "g.ckpt"]);
    assert!(out.contains("resumed at 4 spp"), "{out}");
    assert!(read("resumed.exr") == read("one.exr"), "a resumed render differs from one render");
    assert!(read("part.exr") != read("one.exr"));
}

/// `pixel_format = "rgba"` adds the alpha channel `A` to EXR files: 1 where the camera sees
/// the box, 0 where its rays leave through the open front (none here: the crop is the
/// middle of the image), and a crop renders at the window's size.
#[test]
fn rgba_films_write_alpha_and_crops_their_window() {
    let d = Dir::new();
    let text = cornell_toml(32).replace(
        "filter = \"box\"",
        "filter = \"tent\"\npixel_format = \"rgba\"\ncrop_offset_x = 8\ncrop_offset_y = 4\ncrop_width = 16\ncrop_height = 12",
    );
    d.write("a.toml", text);
    d.ok(&["render", "a.toml", "--spp", "2", "-o", "a.exr"]);
    let ch = mcrt::image::read_exr_channels(&d.file("a.exr")).expect("exr");
    let alpha = ch.get("A").expect("an A channel");
    assert_eq!(alpha.len(), 16 * 12);
    assert!(alpha.iter().all(|a| *a == 1.0), "{alpha:?}");
    d.ok(&["render", "cornell", "--size", "8x8", "--spp", "1", "-o", "b.exr"]);
    assert!(mcrt::image::read_exr_channels(&d.file("b.exr")).expect("exr").get("A").is_none());
}
