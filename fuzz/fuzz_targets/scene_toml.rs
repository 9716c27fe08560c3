//! Arbitrary bytes, read as scene text (invalid UTF-8 replaced), through the parse and build
//! of a scene file and of the integrator it names. OBJ and EXR paths resolve against [`mcrt_fuzz::assets`].

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;

fuzz_target!(|data: &[u8]| {
    let src = Source { name: "fuzz.toml".into(), text: String::from_utf8_lossy(data).into_owned(), dir: mcrt_fuzz::assets().to_path_buf() };
    mcrt_fuzz::check_scene(build_scene(&src));
});
