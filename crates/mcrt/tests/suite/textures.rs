//! Textures through the scene builder: the texture coordinates of every shape where a ray
//! hits it (against Mitsuba 3.9.1's own `si.uv` for the same rays), a texture on a material
//! looked up at the hit point, one image decoded once for several textures, and bad
//! textures refused with the file, the line and the field.

use mcrt::math::{Ray, Rgb, Vec2, Vec3};
use mcrt::texture::Texture;

use super::common::{build_small as build, SMALL_CAMERA as CAMERA};

/// A material that reads a texture: shapes get their texture coordinates only when one does.
const TEXTURED: &str = "[materials.t]\ntype = \"diffuse\"\nreflectance = { type = \"checkerboard\" }\n";

/// `(origin, direction, Mitsuba's uv)` for rays at a shape of the kind `kind` with its
/// default placement, measured with Mitsuba 3.9.1 (`scene.ray_intersect(ray).uv`).
fn mitsuba_uvs(kind: &str) -> Vec<([f32; 3], [f32; 3], [f32; 2])> {
    match kind {
        "sphere" => vec![
            ([5.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.5]),
            ([0.0, 5.0, 0.0], [0.0, -1.0, 0.0], [0.25, 0.5]),
            ([0.0, -5.0, 0.0], [0.0, 1.0, 0.0], [0.75, 0.5]),
            ([-5.0, 0.3, 0.0], [1.0, 0.0, 0.0], [0.4515, 0.5]),
            ([0.3, 0.4, 5.0], [0.0, 0.0, -1.0], [0.1476, 0.1667]),
        ],
        "rectangle" => vec![([0.5, 0.25, 5.0], [0.0, 0.0, -1.0], [0.75, 0.625]), ([-0.9, -0.9, 5.0], [0.0, 0.0, -1.0], [0.05, 0.05])],
        "disk" => vec![
            ([0.5, 0.0, 5.0], [0.0, 0.0, -1.0], [0.5, 0.0]),
            ([0.0, 0.5, 5.0], [0.0, 0.0, -1.0], [0.5, 0.25]),
            ([-0.25, -0.25, 5.0], [0.0, 0.0, -1.0], [0.3536, 0.625]),
        ],
        "cube" => vec![
            ([0.5, 0.25, 5.0], [0.0, 0.0, -1.0], [0.625, 0.75]),
            ([0.5, 0.25, -5.0], [0.0, 0.0, 1.0], [0.375, 0.75]),
            ([5.0, 0.5, 0.25], [-1.0, 0.0, 0.0], [0.75, 0.375]),
            ([-5.0, 0.5, 0.25], [1.0, 0.0, 0.0], [0.75, 0.625]),
            ([0.5, 5.0, 0.25], [0.0, -1.0, 0.0], [0.25, 0.375]),
            ([0.5, -5.0, 0.25], [0.0, 1.0, 0.0], [0.625, 0.75]),
        ],
        _ => unreachable!(),
    }
}

#[test]
fn every_shape_has_mitsubas_texture_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    for kind in ["sphere", "rectangle", "disk", "cube"] {
        let scene = build(dir.path(), &format!("{TEXTURED}[[shapes]]\ntype = \"{kind}\"\nmaterial = \"t\"")).unwrap();
        for (o, d, uv) in mitsuba_uvs(kind) {
            let si = scene.intersect(&Ray::new(Vec3::from_array(o), Vec3::from_array(d))).unwrap_or_else(|| panic!("{kind}: no hit"));
            // Mitsuba's values are rounded to 4 decimals
            assert!((si.uv - Vec2::from_array(uv)).abs().max_element() < 1e-4, "{kind} from {o:?}: uv {} (Mitsuba {uv:?})", si.uv);
        }
    }
}

#[test]
fn a_turned_sphere_measures_its_coordinates_in_its_own_frame() {
    // turned 90° about x (y goes to z, z to -y): the local pole +z is at world -y
    let dir = tempfile::tempdir().unwrap();
    let body = format!(
        "{TEXTURED}[[shapes]]\ntype = \"sphere\"\nmaterial = \"t\"\nto_world = [{{ rotate = {{ axis = [1, 0, 0], angle = 90 }} }}]"
    );
    let scene = build(dir.path(), &body).unwrap();
    // the world point (0, 1, 0) is the local (0, 0, -1): the other pole, v = 1; world
    // (0, 0, -1) is local (0, -1, 0): u = 0.75 on the equator
    let top = scene.intersect(&Ray::new(Vec3::new(0.0, 5.0, 0.0), -Vec3::Y)).unwrap();
    assert!((top.uv.y - 1.0).abs() < 1e-4, "{}", top.uv);
    let back = scene.intersect(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z)).unwrap();
    assert!((back.uv - Vec2::new(0.75, 0.5)).abs().max_element() < 1e-4, "{}", back.uv);
}

#[test]
fn a_texture_is_looked_up_at_the_hit_and_one_image_is_decoded_once() {
    let dir = tempfile::tempdir().unwrap();
    // a 2 x 1 PNG: left texel black, right texel white
    let img = image::RgbImage::from_raw(2, 1, vec![0, 0, 0, 255, 255, 255]).unwrap();
    img.save(dir.path().join("bw.png")).unwrap();
    let body = r#"
[materials.a]
type = "diffuse"
reflectance = { type = "bitmap", file = "bw.png", filter = "nearest" }
[materials.b]
type = "mirror"
reflectance = { type = "bitmap", file = "bw.png", wrap = "clamp" }
[materials.c]
type = "diffuse"
reflectance = { type = "bitmap", file = "bw.png", raw = true }
[[shapes]]
type = "rectangle"
material = "a"
"#;
    let scene = build(dir.path(), body).unwrap();
    let texels = |m: usize| match &scene.materials[m].textures[0].1 {
        Texture::Bitmap(b) => b.texels.clone(),
        other => panic!("{other:?}"),
    };
    assert!(std::sync::Arc::ptr_eq(&texels(0), &texels(1)), "the same file with the same `raw` is decoded once");
    assert!(!std::sync::Arc::ptr_eq(&texels(0), &texels(2)), "raw texels are their own");
    // u < 1/2 on the rectangle's left half (x < 0): black; right half: white
    for (x, want) in [(-0.5, 0.0), (0.5, 1.0)] {
        let si = scene.intersect(&Ray::new(Vec3::new(x, 0.0, 5.0), -Vec3::Z)).unwrap();
        assert_eq!(scene.bsdf(&si).reflectance(), Rgb::splat(want), "at x = {x}");
    }
}

#[test]
fn bad_textures_are_refused_with_their_place() {
    let dir = tempfile::tempdir().unwrap();
    image::RgbImage::from_raw(1, 1, vec![10, 20, 30]).unwrap().save(dir.path().join("one.png")).unwrap();
    std::fs::write(dir.path().join("broken.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let shape = "[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n";
    let cases = [
        ("type = \"diffuse\"\nreflectance = { type = \"bitmap\", file = \"none.png\" }", "none.png"),
        ("type = \"diffuse\"\nreflectance = { type = \"bitmap\", file = \"broken.png\" }", "broken.png"),
        ("type = \"diffuse\"\nreflectance = { type = \"bitmap\", file = \"one.png\", wrap = \"tile\" }", "unknown wrap mode `tile`"),
        ("type = \"diffuse\"\nreflectance = { type = \"marble\" }", "marble"),
        ("type = \"diffuse\"\nreflectance = { type = \"checkerboard\", color0 = 2 }", "must stay in [0, 1]"),
        ("type = \"diffuse\"\nreflectance = \"wood\"", "or a texture"),
        ("type = \"roughconductor\"\nalpha = { type = \"checkerboard\", color1 = 0 }", "must be in [0.0001, 1]"),
    ];
    let line = CAMERA.lines().count() + 1;
    for (material, needle) in cases {
        let e = build(dir.path(), &format!("[materials.m]\n{material}\n{shape}")).err().unwrap_or_else(|| panic!("{material}: accepted"));
        assert!(e.contains(needle) && e.contains(&format!("t.toml:{}", line + 2)), "{material}: {e}");
        assert!(e.contains("materials.m.") && !e.contains('\n'), "{material}: {e}");
    }
}

/// A textured emitter gives a light sample the radiance the surface shows where a ray along
/// the sample's direction hits it: the texture coordinates found for a sampled point are
/// those of the hit, on every kind of shape (each alone in its scene, seen from a point off
/// every axis).
#[test]
fn a_textured_light_samples_the_radiance_its_surface_shows() {
    use mcrt::light::Light;
    let dir = tempfile::tempdir().unwrap();
    let img = image::RgbImage::from_fn(5, 3, |x, y| image::Rgb([(40 * x + 30) as u8, (70 * y + 20) as u8, 200]));
    img.save(dir.path().join("ramp.png")).unwrap();
    let radiance = r#"radiance = { type = "bitmap", file = "ramp.png", filter = "nearest", to_uv = [{ scale = [3, 2, 1] }] }"#;
    let shapes = [
        "type = \"rectangle\"\nto_world = [{ rotate = { axis = [1, 0.3, 0], angle = 30 } }]",
        "type = \"disk\"\nto_world = [{ rotate = { axis = [0.2, 1, 0], angle = 20 } }]",
        "type = \"sphere\"\nradius = 0.8\nto_world = [{ rotate = { axis = [1, 1, 0], angle = 50 } }]",
        "type = \"cylinder\"\np0 = [0, -0.5, 0]\np1 = [0.2, 0.6, 0.1]\nradius = 0.4",
        "type = \"cube\"\nto_world = [{ rotate = { axis = [0.3, 1, 0.2], angle = 40 } }, { scale = 0.6 }]",
        "type = \"mesh\"\nvertices = [[-1, -1, 0], [1, -1, 0.2], [0, 1, -0.1], [1, 1, 0.3]]\nindices = [[0, 1, 2], [1, 3, 2]]",
    ];
    let x = Vec3::new(0.7, 0.9, 3.0);
    for s in shapes {
        let scene = build(dir.path(), &format!("[[shapes]]\n{s}\nemitter = {{ type = \"area\", {radiance} }}"))
            .unwrap_or_else(|e| panic!("{s}: {e}"));
        let Light::Area(light) = &scene.lights[0] else { panic!() };
        let mut rng = mcrt::sampling::Pcg32::new(9, 2);
        let mut checked = 0;
        for _ in 0..2000 {
            let Some(ls) = light.sample_li(x, Vec2::new(rng.next_f32(), rng.next_f32())) else { continue };
            let Some(si) = scene.intersect(&Ray::new(x, ls.wi)) else { continue };
            // the sampled point is the first the ray meets (else another part of the surface
            // hides it, and shows its own texel)
            if (si.p - ls.p).length() > 1e-3 {
                continue;
            }
            let seen = scene.area_radiance(0, si.uv);
            // texel borders: a point within rounding of one may fall either side
            if seen.to_array().iter().zip(ls.li.to_array()).all(|(a, b)| (a - b).abs() < 1e-6) {
                checked += 1;
            } else {
                let near_border =
                    (si.uv * Vec2::new(15.0, 6.0)).fract().min_element().min((1.0 - (si.uv * Vec2::new(15.0, 6.0)).fract()).min_element())
                        < 1e-3;
                assert!(near_border, "{s}: sampled {:?} at {}, the hit shows {:?} (uv {})", ls.li, ls.p, seen, si.uv);
            }
        }
        assert!(checked > 300, "{s}: only {checked} samples checked");
    }
}

/// A square of two triangles in the plane z = 0, `[-1, 1]²`, as an ASCII PLY: vertex colours
/// (red, green, blue, white at the corners), a one-component vertex quantity `q_x` and a
/// per-face `weight_x`, all under Mitsuba's names (`vertex_color`, `vertex_q`,
/// `face_weight`).
const ATTRIBUTE_SQUARE: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float q_x\nelement face 2\n\
property list uchar int vertex_indices\nproperty float weight_x\nend_header\n\
-1 -1 0 1 0 0 0.1\n1 -1 0 0 1 0 0.5\n1 1 0 0 0 1 0.9\n-1 1 0 1 1 1 0.3\n3 0 1 2 0.2\n3 0 2 3 0.8\n";

/// The value at `(x, y)` of the square of [`ATTRIBUTE_SQUARE`] of a vertex quantity `v` (one
/// value per vertex), interpolated linearly over the triangle the point lies in; and the
/// face's index.
fn on_square(v: [f32; 4], x: f32, y: f32) -> (f32, usize) {
    // triangle 0 = (v0, v1, v2) below the diagonal y = x, triangle 1 = (v0, v2, v3) above;
    // the barycentrics of the plane's affine coordinates written out by hand
    let (s, t) = ((x + 1.0) / 2.0, (y + 1.0) / 2.0);
    if t <= s {
        ((1.0 - s) * v[0] + (s - t) * v[1] + t * v[2], 0)
    } else {
        ((1.0 - t) * v[0] + s * v[2] + (t - s) * v[3], 1)
    }
}

/// `mesh_attribute` textures (as Mitsuba's): a vertex attribute interpolated across each
/// triangle by the hit's barycentrics, a face attribute constant on its triangle, one
/// component read as a grey and times `scale`; the values checked against the plane's
/// affine interpolation written out by hand, at points spread over both triangles.
#[test]
fn mesh_attributes_are_read_where_the_ray_hits_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("sq.ply"), ATTRIBUTE_SQUARE).unwrap();
    let scene = |reflectance: &str| {
        let body = format!("[materials.m]\ntype = \"diffuse\"\nreflectance = {reflectance}\n[[shapes]]\ntype = \"ply\"\nfile = \"sq.ply\"\nmaterial = \"m\"\n");
        build(dir.path(), &body).unwrap_or_else(|e| panic!("{e}"))
    };
    let colour = scene("{ type = \"mesh_attribute\", name = \"vertex_color\" }");
    let grey = scene("{ type = \"mesh_attribute\", name = \"vertex_q\", scale = 0.5 }");
    let face = scene("{ type = \"mesh_attribute\", name = \"face_weight\" }");
    let reflectance = |s: &mcrt::Scene, x: f32, y: f32| {
        let si = s.intersect(&Ray::new(Vec3::new(x, y, 5.0), -Vec3::Z)).expect("the square is hit");
        s.bsdf(&si).reflectance()
    };
    let mut seen = [0; 2];
    for i in 0..15 {
        for j in 0..15 {
            let (x, y) = (-0.93 + 0.13 * i as f32, -0.91 + 0.13 * j as f32);
            let (r, tri) = on_square([1.0, 0.0, 0.0, 1.0], x, y);
            let (g, _) = on_square([0.0, 1.0, 0.0, 1.0], x, y);
            let (b, _) = on_square([0.0, 0.0, 1.0, 1.0], x, y);
            let (q, _) = on_square([0.1, 0.5, 0.9, 0.3], x, y);
            seen[tri] += 1;
            let close = |got: Rgb, want: Rgb| (got.to_array().iter().zip(want.to_array())).all(|(a, b)| (a - b).abs() < 1e-5);
            let got = reflectance(&colour, x, y);
            assert!(close(got, Rgb::new(r, g, b)), "vertex_color at ({x}, {y}): {got:?}, want {:?}", (r, g, b));
            let got = reflectance(&grey, x, y);
            assert!(close(got, Rgb::splat(0.5 * q)), "vertex_q at ({x}, {y}): {got:?}, want {}", 0.5 * q);
            assert_eq!(reflectance(&face, x, y), Rgb::splat([0.2, 0.8][tri]), "face_weight at ({x}, {y})");
        }
    }
    assert!(seen[0] > 90 && seen[1] > 90, "both triangles are sampled: {seen:?}");
}

/// A `mesh_attribute` texture refused where it cannot be read, on one line naming the file,
/// the line and the field: an attribute the mesh lacks (with those it has), a name without
/// `vertex_`/`face_`, a shape that is no mesh, a colour where a scalar is read, a bump map.
#[test]
fn mesh_attributes_are_refused_where_they_cannot_be_read() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("sq.ply"), ATTRIBUTE_SQUARE).unwrap();
    let ply = "[[shapes]]\ntype = \"ply\"\nfile = \"sq.ply\"\nmaterial = \"m\"\n";
    let sphere = "[[shapes]]\ntype = \"sphere\"\nmaterial = \"m\"\n";
    let cases = [
        (
            "type = \"diffuse\"\nreflectance = { type = \"mesh_attribute\", name = \"vertex_colour\" }",
            ply,
            &["no attribute `vertex_colour`", "vertex_color", "face_weight", "sq.ply"][..],
        ),
        ("type = \"diffuse\"\nreflectance = { type = \"mesh_attribute\", name = \"color\" }", ply, &["starts with `vertex_` or `face_`"]),
        ("type = \"diffuse\"\nreflectance = { type = \"mesh_attribute\", name = \"vertex_color\" }", sphere, &["only a mesh has"]),
        ("type = \"roughconductor\"\nalpha = { type = \"mesh_attribute\", name = \"vertex_color\" }", ply, &["one component, not 3"]),
        (
            "type = \"bumpmap\"\nheight = { type = \"mesh_attribute\", name = \"vertex_q\" }\nbsdf = { type = \"diffuse\" }",
            ply,
            &["cannot read a mesh_attribute"],
        ),
    ];
    for (material, shape, needles) in cases {
        let e = build(dir.path(), &format!("[materials.m]\n{material}\n{shape}")).err().unwrap_or_else(|| panic!("{material}: accepted"));
        assert!(needles.iter().all(|n| e.contains(n)) && e.contains("t.toml:") && !e.contains('\n'), "{material}: {e}");
    }
}
