//! Arbitrary bytes, read as a Mitsuba XML scene (invalid UTF-8 replaced), through the XML
//! front end and the build of the scene and of its integrator. Relative file names (meshes,
//! environment maps, includes) resolve against [`mcrt_fuzz::assets`].

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::scene::build::build_scene;
use mcrt::scene::load::Source;

fuzz_target!(|data: &[u8]| {
    let src = Source { name: "fuzz.xml".into(), text: String::from_utf8_lossy(data).into_owned(), dir: mcrt_fuzz::assets().to_path_buf() };
    match build_scene(&src) {
        Ok(scene) => {
            assert!((1..=16384).contains(&scene.width) && (1..=16384).contains(&scene.height));
            assert!(scene.spp >= 1);
            assert!(scene.shapes.iter().all(|s| (s.material as usize) < scene.materials.len()));
            assert!(scene.shapes.iter().filter_map(|s| s.light).all(|l| (l as usize) < scene.lights.len()));
            if let Some(spec) = &scene.integrator {
                if let Err(e) = mcrt::integrator::Integrator::from_spec(spec) {
                    mcrt_fuzz::check_error(&e);
                }
            }
        }
        Err(e) => mcrt_fuzz::check_error(&e),
    }
});
