//! Shared pieces of the fuzz targets: the folder of small valid files that scene text may
//! refer to, and the checks every error must pass.

use mcrt::image::{write_image, write_png_rgb8, ImageLayers};
use std::path::Path;
use std::sync::OnceLock;

/// A temporary folder, created once per process, holding files a fuzzed scene may name:
/// `mesh.obj` (the icosahedron of `scenes/meshes`), `quad.obj` (two triangles with
/// normals) and `sky.exr` (a 4x2 lat-long map). Any other name fails to read.
pub fn assets() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temp dir");
        let p = dir.path();
        std::fs::write(p.join("mesh.obj"), include_bytes!("../../scenes/meshes/icosahedron.obj")).expect("write mesh.obj");
        std::fs::write(p.join("quad.obj"), QUAD_OBJ).expect("write quad.obj");
        let rgb: Vec<f32> = (0..24).map(|i| 0.1 * (i % 7) as f32).collect();
        let img = ImageLayers { width: 4, height: 2, rgb: &rgb, extra: vec![], mono: vec![], exposure: 0.0 };
        write_image(&p.join("sky.exr"), &img).expect("write sky.exr");
        // a 2 x 2 PNG for bitmap textures
        write_png_rgb8(&p.join("tex.png"), 2, 2, vec![0, 0, 0, 255, 0, 0, 0, 255, 0, 255, 255, 255]).expect("write tex.png");
        dir
    })
    .path()
}

const QUAD_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3 4//4\n";

/// Every error of the library is one line (the command line prints it after `error: `):
/// a message that spans lines is a bug, reported as a crash.
pub fn check_error(e: &mcrt::Error) {
    let msg = e.to_string();
    assert!(!msg.is_empty(), "empty error message");
    assert!(!msg.contains('\n') && !msg.contains('\r'), "error message spans lines: {msg:?}");
}

/// What the builder promises of the result of `build_scene`, whatever the front end: an
/// accepted scene has its sizes, material and light indices in range, and its integrator
/// table builds or fails with a one-line error; a refused one fails with a one-line error.
pub fn check_scene(result: Result<mcrt::Scene, mcrt::Error>) {
    match result {
        Ok(scene) => {
            assert!((1..=16384).contains(&scene.width) && (1..=16384).contains(&scene.height));
            assert!(scene.spp >= 1);
            assert!(scene.shapes.iter().all(|s| (s.material as usize) < scene.materials.len()));
            assert!(scene.shapes.iter().filter_map(|s| s.light).all(|l| (l as usize) < scene.lights.len()));
            assert!(scene.background.is_none_or(|b| b < scene.lights.len()));
            // the `[integrator]` table is checked when the integrator is built
            if let Some(spec) = &scene.integrator {
                if let Err(e) = mcrt::integrator::Integrator::from_spec(spec) {
                    check_error(&e);
                }
            }
        }
        Err(e) => check_error(&e),
    }
}
