//! Arbitrary bytes as the text of an OBJ file, through the OBJ loader and what the scene
//! builder does with a loaded mesh (its triangles, their areas, the BVH over them).

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::accel::Bvh;
use mcrt::geometry::Prim;
use mcrt::math::Transform;
use mcrt::sampling::Distribution1D;
use mcrt::scene::load::obj::load_obj_bytes;

fuzz_target!(|data: &[u8]| {
    match load_obj_bytes(data, "fuzz.obj") {
        Ok(mesh) => {
            assert!(!mesh.indices.is_empty(), "a loaded mesh has faces");
            let n = mesh.positions.len();
            assert!(mesh.indices.iter().flatten().all(|&i| (i as usize) < n), "an index out of range");
            if let Some(ns) = &mesh.normals {
                assert_eq!(ns.len(), n, "one normal per vertex");
            }
            let mesh = mesh.transformed(&Transform::IDENTITY);
            let tris: Vec<_> = (0..mesh.indices.len()).map(|i| mesh.triangle(i, 0)).collect();
            let areas: Vec<f32> = tris.iter().map(|t| t.area()).collect();
            let _ = Distribution1D::new(&areas);
            let bvh = Bvh::build(tris.into_iter().map(Prim::Triangle).collect());
            assert_eq!(bvh.prims().len(), mesh.indices.len());
        }
        Err(e) => mcrt_fuzz::check_error(&e),
    }
});
