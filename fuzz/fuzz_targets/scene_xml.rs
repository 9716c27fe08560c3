//! Arbitrary bytes, read as a Mitsuba XML scene (invalid UTF-8 replaced), through the XML
//! front end and the build of the scene and of its integrator. Relative file names (meshes,
//! environment maps, includes) resolve against [`mcrt_fuzz::assets`].

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;

fuzz_target!(|data: &[u8]| {
    let src = Source { name: "fuzz.xml".into(), text: String::from_utf8_lossy(data).into_owned(), dir: mcrt_fuzz::assets().to_path_buf() };
    mcrt_fuzz::check_scene(build_scene(&src));
});
