//! Shapes: the parameters every shape takes ([`COMMON`]), one entry of [`SHAPES`] per kind
//! with its own parameters and geometry, and the area emitter a shape may carry. A shape's
//! orientation (`flip_normals`) is decided before its primitives are made.
//!
//! ```toml
//! [[shapes]]
//! type = "sphere"
//! center = [0, 1, 0]
//! radius = 0.5
//! material = "glass"
//! to_world = [{ translate = [0, 0.5, 0] }]
//! emitter = { type = "area", radiance = 4, sampling = "solid_angle" }
//! flip_normals = false
//! ```

use super::param::{build_one, find_kind, Args, Default::*, KindDef, Param, Ty, POSITIVE};
use super::MAX_TRIANGLES;
use crate::error::Error;
use crate::geometry::{Cylinder, Mesh, MeshAttributes, Planar, PlanarKind, Prim, Sphere};
use crate::light::{AreaLight, AreaShape};
use crate::math::{PackedVec3, Transform, Vec3};
use crate::sampling::Distribution1D;
use crate::scene::desc::Object;
use crate::scene::load::obj::load_obj_with;
use crate::scene::load::ply::{load_ply, MeshOptions};
use crate::scene::load::serialized::load_serialized;
use std::path::PathBuf;
use std::sync::Arc;

/// What every shape takes besides the parameters of its kind.
pub const COMMON: &[Param] = &[
    Param::new("name", Ty::Str, Absent),
    Param::new("material", Ty::Ref, Absent),
    Param::new("to_world", Ty::Transform, Absent),
    Param::new("emitter", Ty::Object, Absent),
    Param::new("flip_normals", Ty::Bool, Bool(false)),
];

/// What the geometry of a shape is built in: where its files are, what it may take, and
/// the shape's transform, orientation and index.
pub struct Geo {
    pub dir: PathBuf,
    pub max_memory: Option<u64>,
    /// The files read so far.
    pub files: Vec<PathBuf>,
    pub to_world: Transform,
    /// Front side inside out (`flip_normals`).
    pub flip: bool,
    pub shape: u32,
}

/// The geometry of one shape, oriented.
pub struct Geometry {
    /// The primitives, but for those of the mesh (its triangles).
    pub prims: Vec<Prim>,
    /// What an emitter on the shape samples (for a mesh, made by [`mesh_area`] instead).
    pub area: AreaShape,
    pub mesh: Option<Mesh>,
    /// The orientation is applied where the surface is shaded (spheres), not in the prims.
    pub flip_at_hit: bool,
    /// For an instance: the name of its shape group (and no primitives of its own).
    pub instance: Option<String>,
    /// The named attributes read beside a mesh (a PLY file's vertex colours, …), for the
    /// `mesh_attribute` textures of its material.
    pub attributes: Option<Arc<MeshAttributes>>,
}

/// Every kind of shape.
pub const SHAPES: &[KindDef<Geometry, Geo>] = &[
    KindDef { name: "rectangle", params: &[], build: |a, g| planar(a, g, PlanarKind::Rectangle) },
    KindDef { name: "disk", params: &[], build: |a, g| planar(a, g, PlanarKind::Disk) },
    KindDef { name: "cube", params: &[], build: cube },
    KindDef {
        name: "instance",
        params: &[Param::new("group", Ty::Ref, Required)],
        build: |a, _| {
            let none = AreaShape::Mesh { triangles: Vec::new(), by_area: None };
            Ok(Geometry {
                prims: Vec::new(),
                area: none,
                mesh: None,
                flip_at_hit: false,
                instance: a.str("group").map(str::to_string),
                attributes: None,
            })
        },
    },
    KindDef {
        name: "cylinder",
        params: &[
            Param::new("p0", Ty::Vec3, Num(0.0)),
            Param::new("p1", Ty::Vec3, Absent),
            Param::new("radius", Ty::Float(POSITIVE), Num(1.0)),
        ],
        build: cylinder,
    },
    KindDef {
        name: "sphere",
        params: &[Param::new("center", Ty::Vec3, Num(0.0)), Param::new("radius", Ty::Float(POSITIVE), Num(1.0))],
        build: sphere,
    },
    KindDef {
        name: "obj",
        params: &[
            Param::new("file", Ty::Str, Required),
            Param::new("face_normals", Ty::Bool, Bool(false)),
            Param::new("compute_normals", Ty::Bool, Bool(false)),
            Param::new("flip_tex_coords", Ty::Bool, Bool(true)),
        ],
        build: obj,
    },
    KindDef {
        name: "ply",
        params: &[
            Param::new("file", Ty::Str, Required),
            Param::new("face_normals", Ty::Bool, Bool(false)),
            Param::new("compute_normals", Ty::Bool, Bool(false)),
            Param::new("flip_tex_coords", Ty::Bool, Bool(false)),
        ],
        build: ply,
    },
    KindDef {
        name: "serialized",
        params: &[
            Param::new("file", Ty::Str, Required),
            Param::new("shape_index", Ty::Int(0, u32::MAX as i64), Int(0)),
            Param::new("face_normals", Ty::Bool, Bool(false)),
            Param::new("compute_normals", Ty::Bool, Bool(false)),
        ],
        build: serialized,
    },
    KindDef {
        name: "mesh",
        params: &[
            Param::new("vertices", Ty::Points, Required),
            Param::new("indices", Ty::Triples, Required),
            Param::new("normals", Ty::Points, Absent),
        ],
        build: inline_mesh,
    },
];

fn planar(a: &Args, g: &mut Geo, kind: PlanarKind) -> Result<Geometry, Error> {
    let Some(mut p) = Planar::new(kind, &g.to_world, g.shape) else { return a.err("to_world", "the transform gives the shape zero area") };
    if g.flip {
        p.flip();
    }
    Ok(Geometry {
        prims: vec![Prim::Planar(Box::new(p))],
        area: AreaShape::Planar(p),
        mesh: None,
        flip_at_hit: false,
        instance: None,
        attributes: None,
    })
}

/// Six parallelograms: the surface of Mitsuba's twelve-triangle cube, with half the
/// primitives and a cheaper test per primitive.
fn cube(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let t = &g.to_world;
    let mut faces = Vec::with_capacity(6);
    for (n, u, v) in Mesh::cube_faces() {
        let Some(mut f) = Planar::from_axes(PlanarKind::Rectangle, t.point(n), t.vector(u), t.vector(v), g.shape) else {
            return a.err("to_world", "the transform gives a face of the cube zero area");
        };
        if g.flip {
            f.flip();
        }
        // the face's uv map, affine in its local (s, t): its value at (0, 0), (1, 0), (0, 1)
        let at = |s: f32, t: f32| Mesh::cube_uv(n, n + u * s + v * t);
        let (o, ds, dt) = (at(0.0, 0.0), at(1.0, 0.0) - at(0.0, 0.0), at(0.0, 1.0) - at(0.0, 0.0));
        f.uv = [[ds.x, dt.x, o.x], [ds.y, dt.y, o.y]];
        faces.push(f);
    }
    let Some(by_area) = Distribution1D::new(&faces.iter().map(|f| f.area()).collect::<Vec<_>>()) else {
        return a.err("to_world", "the transform gives the cube no finite area");
    };
    let prims = faces.iter().map(|f| Prim::Planar(Box::new(*f))).collect();
    Ok(Geometry { prims, area: AreaShape::Faces { faces, by_area }, mesh: None, flip_at_hit: false, instance: None, attributes: None })
}

fn sphere(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let Some(scale) = g.to_world.uniform_scale(1e-4) else {
        return a.err("to_world", "a sphere's transform must be a similarity (rotation, uniform scale, translation)");
    };
    let s = Sphere { center: g.to_world.point(a.vec3("center")), radius: a.float("radius") * scale, shape: g.shape };
    Ok(Geometry {
        prims: vec![Prim::Sphere(s)],
        area: AreaShape::Sphere(s),
        mesh: None,
        flip_at_hit: g.flip,
        instance: None,
        attributes: None,
    })
}

/// Mitsuba's cylinder: the unit tube about local z from 0 to 1, placed by `p0`, `p1` and
/// `radius` (its frame about `p1 - p0` as Mitsuba builds it), then by `to_world`, which may
/// stretch it along its axis but must keep its section a circle.
fn cylinder(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let (p0, p1) = (a.vec3("p0"), if a.given("p1").is_some() { a.vec3("p1") } else { Vec3::Z });
    let Some(dir) = (p1 - p0).try_normalize() else { return a.err("p1", "p0 and p1 must differ") };
    let f = crate::math::Frame::from_normal(dir);
    let r = a.float("radius");
    let t = &g.to_world;
    let (x, y, axis) = (t.vector(f.s * r), t.vector(f.t * r), t.vector(p1 - p0));
    let (rx, ry) = (x.length(), y.length());
    let round = (rx - ry).abs() <= 1e-4 * rx && x.dot(y).abs() <= 1e-4 * rx * ry;
    let square = x.dot(axis).abs() <= 1e-4 * rx * axis.length() && y.dot(axis).abs() <= 1e-4 * ry * axis.length();
    if !(rx > 0.0 && axis.length() > 0.0 && round && square) {
        return a.err("to_world", "a cylinder's transform must keep its section a circle (no shear, no unequal scale across the axis)");
    }
    let c = Cylinder { base: t.point(p0), axis: axis.normalize(), x: x / rx, y: y / ry, length: axis.length(), radius: rx, shape: g.shape };
    Ok(Geometry {
        prims: vec![Prim::Cylinder(Box::new(c))],
        area: AreaShape::Cylinder(c),
        mesh: None,
        flip_at_hit: g.flip,
        instance: None,
        attributes: None,
    })
}

/// The path of the shape's `file`, which must exist.
fn mesh_file(a: &Args, g: &Geo) -> Result<(PathBuf, String), Error> {
    let path = g.dir.join(a.str("file").unwrap_or_default());
    let shown = path.display().to_string();
    if !path.is_file() {
        return a.err("file", format!("cannot read `{shown}`: no such file"));
    }
    Ok((path, shown))
}

/// The options of a mesh file's shape: `face_normals`, and `flip_tex_coords` where the kind
/// has it.
fn mesh_options(a: &Args) -> MeshOptions {
    let flip = a.kind != "serialized" && a.flag("flip_tex_coords");
    MeshOptions { face_normals: a.flag("face_normals"), flip_tex_coords: flip }
}

/// A mesh read from the shape's file, checked and placed.
fn file_mesh(a: &Args, g: &mut Geo, path: PathBuf, mesh: Mesh) -> Result<Geometry, Error> {
    g.files.push(path);
    if mesh.indices.len() > MAX_TRIANGLES {
        return a.err("file", format!("{} triangles; the limit is {MAX_TRIANGLES}", mesh.indices.len()));
    }
    let mut mesh = mesh.transformed(&g.to_world);
    // Mitsuba's rule: a mesh file without normals is shaded smooth unless face_normals
    if a.flag("compute_normals") && !a.flag("face_normals") && mesh.normals.is_none() {
        mesh.normals = Some(crate::geometry::normals::angle_weighted(&mesh.positions, &mesh.indices));
    }
    Ok(mesh_geometry(mesh, g))
}

fn obj(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let (path, shown) = mesh_file(a, g)?;
    let mesh = load_obj_with(&path, &shown, mesh_options(a), g.max_memory)?;
    file_mesh(a, g, path, mesh)
}

/// A PLY mesh, with its named attributes.
fn ply(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let (path, shown) = mesh_file(a, g)?;
    let loaded = load_ply(&path, &shown, mesh_options(a), g.max_memory)?;
    with_attributes(file_mesh(a, g, path, loaded.mesh)?, loaded.attributes)
}

/// A serialized mesh, with its vertex colours as an attribute.
fn serialized(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let (path, shown) = mesh_file(a, g)?;
    let loaded = load_serialized(&path, &shown, a.int("shape_index") as u32, mesh_options(a), g.max_memory)?;
    with_attributes(file_mesh(a, g, path, loaded.mesh)?, loaded.attributes)
}

/// `geo` keeping `attributes` (none for an empty list).
fn with_attributes(mut geo: Geometry, attributes: MeshAttributes) -> Result<Geometry, Error> {
    geo.attributes = (!attributes.list.is_empty()).then(|| Arc::new(attributes));
    Ok(geo)
}

fn inline_mesh(a: &Args, g: &mut Geo) -> Result<Geometry, Error> {
    let positions: Vec<PackedVec3> = a.points("vertices").unwrap_or_default().iter().map(|&p| p.into()).collect();
    let triples = a.triples("indices").unwrap_or_default();
    let mut indices = Vec::with_capacity(triples.len());
    for (at, t) in triples {
        if t.iter().any(|&k| k < 0 || k as usize >= positions.len()) {
            return Err(at.error(format!("index out of range in {t:?}: there are {} vertices (0-based)", positions.len())));
        }
        indices.push([t[0] as u32, t[1] as u32, t[2] as u32]);
    }
    if indices.is_empty() {
        return a.err("indices", "a mesh needs at least one triangle");
    }
    let normals: Option<Vec<PackedVec3>> = a.points("normals").map(|ns| ns.iter().map(|&n| n.into()).collect());
    if let Some(n) = &normals {
        if n.len() != positions.len() {
            return a.err("normals", format!("needs one normal per vertex ({}), got {}", positions.len(), n.len()));
        }
    }
    Ok(mesh_geometry(Mesh { positions, indices, normals, uvs: None }.transformed(&g.to_world), g))
}

/// A mesh wound (and its shading normals turned) the way the shape faces. Its triangles
/// (`mesh.triangle(i, shape)`) are its primitives, which the scene's BVH reads from the
/// mesh; what an emitter on it samples is made by [`mesh_area`], for an emitter only.
fn mesh_geometry(mut mesh: Mesh, g: &Geo) -> Geometry {
    if g.flip {
        mesh.indices.iter_mut().for_each(|ix| ix.swap(1, 2));
        if let Some(ns) = &mut mesh.normals {
            ns.iter_mut().for_each(|v| *v = -*v);
        }
    }
    let none = AreaShape::Mesh { triangles: Vec::new(), by_area: None };
    Geometry { prims: Vec::new(), area: none, mesh: Some(mesh), flip_at_hit: false, instance: None, attributes: None }
}

/// What an emitter on the mesh of shape `shape` samples: its triangles, by area.
pub fn mesh_area(mesh: &Mesh, shape: u32) -> AreaShape {
    let triangles: Vec<_> = (0..mesh.indices.len()).map(|i| mesh.triangle(i, shape)).collect();
    let areas: Vec<f32> = triangles.iter().map(|t| t.area()).collect();
    // None for an all-degenerate mesh: zero area, which the emitter check rejects
    let by_area = Distribution1D::new(&areas);
    AreaShape::Mesh { triangles, by_area }
}

/// The shape `obj` describes, with its arguments (for the common parameters).
pub fn shape<'a>(obj: &'a Object, g: &mut Geo) -> Result<(Args<'a>, Geometry), Error> {
    let kind = find_kind(SHAPES, obj, "shape", None, "")?;
    let a = Args::read(obj, kind.name, (COMMON, kind.params), SHAPES.iter().map(|k| k.params), true)?;
    g.to_world = a.transform("to_world");
    g.flip = a.flag("flip_normals");
    let geometry = (kind.build)(&a, g)?;
    Ok((a, geometry))
}

/// What an area emitter is attached to.
pub struct Host {
    pub area: Option<AreaShape>,
    pub shape: u32,
    pub flip: bool,
}

/// The kinds of emitter a shape may carry.
pub const EMITTERS: &[KindDef<AreaLight, Host>] = &[KindDef {
    name: "area",
    params: &[
        // a texture is built by the caller (`Shapes::add`), which has the texture files
        Param::new("radiance", Ty::Tex(None), Required),
        Param::new("sampling", Ty::Name(&["area", "solid_angle"], "sampling"), Name("area")),
    ],
    build: area,
}];

fn area(a: &Args, h: &mut Host) -> Result<AreaLight, Error> {
    let Some(shape) = h.area.take() else { return Err(a.obj.origin.error("an emitter needs a shape")) };
    let area = shape.area();
    if !(area > 0.0 && area.is_finite()) {
        return Err(a.obj.origin.error(format!("an emitter needs a positive finite area, got {area}")));
    }
    let mut light = AreaLight::new(shape, a.rgb("radiance"), h.shape);
    light.flip = h.flip;
    if a.name("sampling") == "solid_angle" {
        light = match light.with_solid_angle_sampling() {
            Some(l) => l,
            None => return a.err("sampling", "solid_angle sampling is for spheres only; use area"),
        };
    }
    Ok(light)
}

/// The area light of the emitter `obj` on a shape.
pub fn emitter(obj: &Object, host: &mut Host) -> Result<AreaLight, Error> {
    build_one(EMITTERS, obj, ("emitter", Some("area"), ""), host)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_kind_repeats_a_common_parameter() {
        for k in SHAPES {
            assert!(k.params.iter().all(|p| COMMON.iter().all(|c| c.name != p.name)), "{}", k.name);
        }
    }

    #[test]
    fn element_origins_name_the_index() {
        let at = crate::scene::desc::Origin { file: "f".into(), line: 3, field: "shapes[0].indices".into() };
        let it = crate::scene::desc::Item { value: crate::scene::desc::Value::Int(1), line: 5 };
        let e = super::super::param::element(&at, 2, &it);
        assert_eq!((e.line, e.field.as_str()), (5, "shapes[0].indices[2]"));
    }
}
