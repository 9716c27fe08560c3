//! Arbitrary bytes as the text of an OBJ file, through the OBJ loader and what the scene
//! builder does with a loaded mesh (its triangles, their areas, the BVH over them). The
//! counts of the scan made before parsing must agree with the mesh parsed.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::accel::Bvh;
use mcrt::geometry::Prim;
use mcrt::math::Transform;
use mcrt::sampling::Distribution1D;
use mcrt::scene::load::obj::{count_obj_bytes, load_obj_bytes, mesh_memory_bytes};

fuzz_target!(|data: &[u8]| {
    match load_obj_bytes(data, "fuzz.obj") {
        Ok(mesh) => {
            assert!(!mesh.indices.is_empty(), "a loaded mesh has faces");
            let counts = count_obj_bytes(data, "fuzz.obj").expect("the scan passed once");
            assert_eq!(counts.triangles, mesh.indices.len() as u64, "the scan counts the triangles parsed");
            assert!(mesh.positions.len() as u64 <= counts.vertices, "no more vertices than the scan allows for");
            assert!(mesh_memory_bytes(&counts, data.len() as u64) >= data.len() as u64);
            let n = mesh.positions.len();
            assert!(mesh.positions.iter().all(|p| p.is_finite()), "a vertex that is not finite");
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
