//! Arbitrary bytes as a Mitsuba serialized file, through the serialized reader for shapes 0
//! and 1 (the second through the dictionary at the end of the file), with the options its
//! last byte picks, and what the scene builder does with a loaded mesh. A loaded mesh must
//! have faces, every index in range, one normal and UV per vertex and finite numbers.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::accel::Bvh;
use mcrt::geometry::Prim;
use mcrt::math::Transform;
use mcrt::scene::load::ply::MeshOptions;
use mcrt::scene::load::serialized::load_serialized_bytes;

fuzz_target!(|data: &[u8]| {
    let last = data.last().copied().unwrap_or(0);
    let opt = MeshOptions { face_normals: last & 1 != 0, flip_tex_coords: last & 2 != 0 };
    for index in [0, 1] {
        match load_serialized_bytes(data, "fuzz.serialized", index, opt) {
            Ok(loaded) => {
                let mesh = loaded.mesh;
                let (n, t) = (mesh.positions.len(), mesh.indices.len());
                assert!(t > 0 && n > 0, "a loaded mesh has faces");
                assert!(mesh.positions.iter().all(|p| p.is_finite()), "a vertex that is not finite");
                assert!(mesh.indices.iter().flatten().all(|&i| (i as usize) < n), "an index out of range");
                if let Some(ns) = &mesh.normals {
                    assert_eq!(ns.len(), n, "one normal per vertex");
                }
                if let Some(uvs) = &mesh.uvs {
                    assert_eq!(uvs.len(), n, "one UV per vertex");
                }
                for a in &loaded.attributes.list {
                    assert_eq!(a.values.len(), a.dim * n, "{}", a.name);
                }
                let mesh = mesh.transformed(&Transform::IDENTITY);
                let bvh = Bvh::build((0..t).map(|i| Prim::Triangle(mesh.triangle(i, 0))).collect());
                assert_eq!(bvh.prims().len(), t);
            }
            Err(e) => mcrt_fuzz::check_error(&e),
        }
    }
});
