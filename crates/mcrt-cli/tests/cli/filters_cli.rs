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
