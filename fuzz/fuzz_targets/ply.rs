//! Arbitrary bytes as a PLY file (plain or gzip-compressed), through the PLY reader with the
//! options its first byte picks, and what the scene builder does with a loaded mesh (its
//! transform, triangles, areas and BVH). A loaded mesh must keep the reader's promises:
//! faces, every index in range, one normal and UV per vertex, every number finite, and each
//! attribute `dim` values per vertex or per triangle.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::accel::Bvh;
use mcrt::geometry::Prim;
use mcrt::math::Transform;
use mcrt::sampling::Distribution1D;
use mcrt::scene::load::ply::{load_ply_bytes, MeshOptions};

fuzz_target!(|data: &[u8]| {
    let first = data.first().copied().unwrap_or(0);
    let opt = MeshOptions { face_normals: first & 1 != 0, flip_tex_coords: first & 2 != 0 };
    match load_ply_bytes(data, "fuzz.ply", opt) {
        Ok(loaded) => {
            let mesh = loaded.mesh;
            let (n, t) = (mesh.positions.len(), mesh.indices.len());
            assert!(t > 0, "a loaded mesh has faces");
            assert!(mesh.positions.iter().all(|p| p.is_finite()), "a vertex that is not finite");
            assert!(mesh.indices.iter().flatten().all(|&i| (i as usize) < n), "an index out of range");
            if let Some(ns) = &mesh.normals {
                assert!(!opt.face_normals, "normals kept with face_normals");
                assert_eq!(ns.len(), n, "one normal per vertex");
                assert!(ns.iter().all(|v| v.is_finite()));
            }
            if let Some(uvs) = &mesh.uvs {
                assert_eq!(uvs.len(), n, "one UV per vertex");
                assert!(uvs.iter().all(|v| v.is_finite()));
            }
            for a in &loaded.attributes.list {
                let per = if a.name.starts_with("vertex_") { n } else { t };
                assert!(a.name.starts_with("vertex_") || a.name.starts_with("face_"), "{}", a.name);
                assert!((1..=4).contains(&a.dim), "{} has {} components", a.name, a.dim);
                assert_eq!(a.values.len(), a.dim * per, "{}: dim values per element", a.name);
                assert!(a.values.iter().all(|v| v.is_finite()));
            }
            let mesh = mesh.transformed(&Transform::IDENTITY);
            let tris: Vec<_> = (0..t).map(|i| mesh.triangle(i, 0)).collect();
            let _ = mesh.shading(t - 1, 0.25, 0.25);
            let areas: Vec<f32> = tris.iter().map(|t| t.area()).collect();
            let _ = Distribution1D::new(&areas);
            let bvh = Bvh::build(tris.into_iter().map(Prim::Triangle).collect());
            assert_eq!(bvh.prims().len(), t);
        }
        Err(e) => mcrt_fuzz::check_error(&e),
    }
});
