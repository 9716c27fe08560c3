//! Instances of shape groups: a ray finds the same surface on an instance as on the same
//! shapes placed directly (distance, point, normals, texture coordinates, shape), the nearer
//! of an instance and an ordinary shape wins, shadow rays see instances, and bad groups and
//! instances are refused with their place.

use mcrt::math::{Ray, Vec3};
use mcrt::Scene;
use std::path::Path;

/// Two materials: `a` reads a texture (so hits on its shapes carry texture coordinates to
/// compare), `b` does not.
const MATERIALS: &str = r#"
[materials.a]
type = "diffuse"
reflectance = { type = "checkerboard", color0 = 0.3, color1 = 0.35, to_uv = [{ scale = [7, 5, 1] }] }
[materials.b]
type = "diffuse"
reflectance = 0.7
"#;

fn build(dir: &Path, body: &str) -> Result<Scene, String> {
    super::common::build_small(dir, &format!("{MATERIALS}{body}"))
}

/// Shapes as TOML tables (flat: `key = value` entries separated by `; `), the transforms
/// each family accepts: any affine one for cubes, rectangles and meshes, similarities for
/// spheres.
const AFFINE_SHAPES: [&str; 3] = [
    r#"type = "cube"; to_world = [{ scale = 0.3 }, { translate = [-0.6, 0.2, 0.1] }]; material = "b""#,
    r#"type = "rectangle"; to_world = [{ scale = 0.4 }, { translate = [0.5, 0.4, 0.2] }]; material = "a""#,
    r#"type = "mesh"; vertices = [[-1, -1, -0.5], [1, -1, -0.5], [0, 1, -0.8]]; indices = [[0, 1, 2]]; material = "a""#,
];
const SIMILAR_SHAPES: [&str; 2] = [
    r#"type = "sphere"; center = [0.3, 0.1, 0]; radius = 0.5; material = "a""#,
    r#"type = "cube"; to_world = [{ scale = 0.3 }, { translate = [-0.6, 0.2, 0.1] }]; material = "b""#,
];

/// A rotation, an unequal scale and a translation; and a similarity.
const AFFINE: &str = r#"[{ translate = [0.4, -0.2, 0.3] }, { rotate = { axis = [1, 2, 0.5], angle = 35 } }, { scale = [1.3, 0.8, 1.1] }]"#;
const SIMILAR: &str = r#"[{ translate = [0.4, -0.2, 0.3] }, { rotate = { axis = [1, 2, 0.5], angle = 35 } }, { scale = 1.2 }]"#;

/// The shapes as one group with one instance placed by `place`, and the same shapes placed
/// directly (`place` applied after each one's own transform).
fn both(shapes: &[&str], place: &str) -> (String, String) {
    let inline = |s: &str| format!("{{ {} }}", s.replace("; ", ", "));
    let group = format!(
        "[groups.g]\nshapes = [{}]\n[[shapes]]\ntype = \"instance\"\ngroup = \"g\"\nto_world = {place}\n",
        shapes.iter().map(|s| inline(s)).collect::<Vec<_>>().join(", ")
    );
    let steps = &place[1..place.len() - 1];
    let direct = shapes
        .iter()
        .map(|s| {
            let s = if s.contains("to_world = [") {
                s.replace("to_world = [", &format!("to_world = [{steps}, "))
            } else {
                format!("{s}; to_world = {place}")
            };
            format!("[[shapes]]\n{}\n", s.replace("; ", "\n"))
        })
        .collect();
    (group, direct)
}

#[test]
fn an_instance_shows_what_its_shapes_show_placed_directly() {
    let dir = tempfile::tempdir().unwrap();
    for (shapes, place) in [(&AFFINE_SHAPES[..], AFFINE), (&SIMILAR_SHAPES[..], SIMILAR)] {
        let (group, direct) = both(shapes, place);
        let inst = build(dir.path(), &group).unwrap_or_else(|e| panic!("{e}\n{group}"));
        let flat = build(dir.path(), &direct).unwrap_or_else(|e| panic!("{e}\n{direct}"));
        assert!(inst.instances.is_some() && flat.instances.is_none());
        let mut hits = 0;
        let mut rng = mcrt::sampling::Pcg32::new(3, 1);
        for _ in 0..4000 {
            let o = Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 4.0 - 2.0, 4.0);
            let target = Vec3::new(rng.next_f32() * 3.0 - 1.5, rng.next_f32() * 3.0 - 1.5, 0.0);
            let ray = Ray::new(o, target - o);
            let (a, b) = (inst.intersect(&ray), flat.intersect(&ray));
            assert_eq!(a.is_some(), b.is_some(), "ray {ray:?}");
            let (Some(a), Some(b)) = (a, b) else { continue };
            hits += 1;
            assert!((a.t - b.t).abs() < 1e-4 * b.t.max(1.0), "t {} vs {}", a.t, b.t);
            assert!((a.p - b.p).length() < 1e-4, "p {} vs {}", a.p, b.p);
            assert!((a.ng - b.ng).length() < 1e-3, "ng {} vs {}", a.ng, b.ng);
            assert!((a.frame.n - b.frame.n).length() < 1e-3, "ns {} vs {}", a.frame.n, b.frame.n);
            assert!((a.uv - b.uv).abs().max_element() < 1e-3, "uv {} vs {}", a.uv, b.uv);
            assert_eq!(inst.bsdf(&a), flat.bsdf(&b));
            assert_eq!(inst.occluded(&ray), flat.occluded(&ray));
        }
        // a guard that the rays reach the shapes at all (the seed is fixed: 889 of the 4000
        // hit the affine set, more the other); each hit is compared in full above
        assert!(hits > 500, "only {hits} hits");
    }
}

#[test]
fn the_nearer_of_an_instance_and_a_shape_is_hit() {
    let dir = tempfile::tempdir().unwrap();
    let body = r#"
[groups.g]
shapes = [{ type = "sphere", radius = 0.5, material = "a" }]
[[shapes]]
type = "instance"
group = "g"
to_world = [{ translate = [0, 0, 1.2] }]
[[shapes]]
type = "sphere"
radius = 0.5
material = "b"
[[shapes]]
type = "instance"
group = "g"
to_world = [{ translate = [0, 0, -1.2] }]
"#;
    let s = build(dir.path(), body).unwrap();
    let si = s.intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z)).unwrap();
    // material `a` (of the instances' sphere) has colours 0.3 and 0.35, `b` (the plain one) 0.7
    let is_a = |si: &mcrt::geometry::SurfaceInteraction| s.bsdf(si).reflectance().r < 0.5;
    assert!((si.t - 3.3).abs() < 1e-5 && is_a(&si), "{}", si.t);
    // between the instance above and the plain sphere: the plain one, nearer
    let gap = s.intersect(&Ray::new(Vec3::new(0.0, 0.0, 0.6), -Vec3::Z)).unwrap();
    assert!((gap.t - 0.1).abs() < 1e-5, "the plain sphere at z = 0.5: {}", gap.t);
    assert!(!is_a(&gap));
    // below the plain sphere: the instance below
    let beyond = s.intersect(&Ray::new(Vec3::new(0.0, 0.0, -0.6), -Vec3::Z)).unwrap();
    assert!((beyond.t - 0.1).abs() < 1e-5 && is_a(&beyond));
    assert!(s.occluded(&Ray::segment(Vec3::new(0.0, 0.0, -5.0), Vec3::new(0.0, 0.0, 4.0), 1.0)), "the instance below, from z = -5 to -1");
    assert!(!s.occluded(&Ray::segment(Vec3::new(0.0, 3.0, -5.0), Vec3::new(0.0, 0.0, 10.0), 1.0)));
}

#[test]
fn bad_groups_and_instances_are_refused_with_their_place() {
    let dir = tempfile::tempdir().unwrap();
    let g = "[groups.g]\nshapes = [{ type = \"sphere\" }]\n";
    let cases = [
        (format!("{g}[[shapes]]\ntype = \"instance\"\ngroup = \"h\""), "unknown shape group `h`; defined: g"),
        (format!("{g}[[shapes]]\ntype = \"instance\""), "missing field `group`"),
        (format!("{g}[[shapes]]\ntype = \"instance\"\ngroup = \"g\"\nmaterial = \"a\""), "takes its materials from its group"),
        (format!("{g}[[shapes]]\ntype = \"instance\"\ngroup = \"g\"\nto_world = [{{ scale = [1, 0, 1] }}]"), "scale"),
        ("[groups.g]\nshapes = [{ type = \"sphere\", emitter = { type = \"area\", radiance = 1 } }]".to_string(), "cannot emit"),
        ("[groups.g]\nshapes = []".to_string(), "has no shapes"),
        ("[groups.g]\nshapes = [{ type = \"instance\", group = \"g\" }]".to_string(), "cannot hold an instance"),
    ];
    for (body, needle) in cases {
        let e = build(dir.path(), &body).err().unwrap_or_else(|| panic!("accepted:\n{body}"));
        assert!(e.contains(needle) && e.starts_with("t.toml:") && !e.contains('\n'), "{body}\n=> {e}");
    }
}
