//! The film, the sampler and the camera, each read by its table of parameters.
//!
//! ```toml
//! [camera]
//! type = "perspective"          # the only kind so far
//! origin = [0, 1, 4]
//! target = [0, 1, 0]
//! up = [0, 1, 0]
//! fov = 40                      # degrees, on fov_axis (x, y or smaller)
//!
//! [film]
//! width = 256
//! height = 256
//! filter = "box"
//!
//! [sampler]
//! type = "stratified"           # or independent
//! spp = 64
//! ```

use super::param::{build_one, Args, Default::*, KindDef, Param, Rule, Ty, ANY, NON_NEGATIVE};
use super::MAX_RESOLUTION;
use crate::camera::{FovAxis, Pinhole};
use crate::error::Error;
use crate::sampling::{SamplerKind, MAX_SPP};
use crate::scene::desc::Object;

const SIDE: Ty = Ty::Int(1, MAX_RESOLUTION);

/// `[film]`: its size (each side in `1..=MAX_RESOLUTION`) and its filter.
pub const FILM: &[Param] = &[
    Param::new("width", SIDE, Required),
    Param::new("height", SIDE, Required),
    Param::new("filter", Ty::Name(&["box"], "filter"), Name("box")),
];

/// `[sampler]`: the kind is one of [`SamplerKind::NAMES`].
pub const SAMPLER: &[Param] = &[Param::new("spp", Ty::Int(1, MAX_SPP as i64), Int(64))];

/// The film's width and height (256 x 256 without `[film]`).
pub fn film(obj: Option<&Object>) -> Result<(u32, u32), Error> {
    let Some(obj) = obj else { return Ok((256, 256)) };
    let a = Args::read(obj, "film", (&[], FILM), std::iter::empty(), false)?;
    Ok((a.int("width") as u32, a.int("height") as u32))
}

/// The sampler and its samples per pixel (independent, 64 without `[sampler]`).
pub fn sampler(obj: Option<&Object>) -> Result<(SamplerKind, u32), Error> {
    let Some(obj) = obj else { return Ok((SamplerKind::Independent, 64)) };
    let kind = match &obj.kind {
        None => SamplerKind::Independent,
        Some(k) => SamplerKind::from_name(&k.name)
            .ok_or_else(|| k.origin.error(format!("unknown sampler `{}`; allowed: {}", k.name, SamplerKind::NAMES.join(", "))))?,
    };
    let name = obj.kind.as_ref().map_or("independent", |k| k.name.as_str());
    let a = Args::read(obj, name, (&[], SAMPLER), std::iter::empty(), true)?;
    let spp = a.int("spp");
    let root = (spp as f64).sqrt().round() as i64;
    if kind == SamplerKind::Stratified && root * root != spp {
        return a.err("spp", format!("the stratified sampler needs a square number of samples (1, 4, 9, 16, …), got {spp}"));
    }
    Ok((kind, spp as u32))
}

const FINITE3: Ty = Ty::Vec3;
const FOV: Rule = Rule { ok: |x| x > 0.0 && x < 180.0, rule: "must be in (0, 180) degrees" };

/// What a camera is built from besides its parameters: the film size.
pub struct Film {
    pub width: u32,
    pub height: u32,
}

/// The kinds of camera.
pub const CAMERAS: &[KindDef<Pinhole, Film>] = &[KindDef {
    name: "perspective",
    params: &[
        Param::new("origin", FINITE3, Required),
        Param::new("target", FINITE3, Required),
        Param::new("up", FINITE3, Required),
        Param::new("fov", Ty::Float(FOV), Required),
        Param::new("fov_axis", Ty::Name(&["x", "y", "smaller"], "axis"), Name("smaller")),
        Param::new("near_clip", Ty::Float(NON_NEGATIVE), Num(1e-3)),
        Param::new("far_clip", Ty::Float(ANY), Num(f32::INFINITY)),
    ],
    build: perspective,
}];

fn perspective(a: &Args, film: &mut Film) -> Result<Pinhole, Error> {
    let (origin, target, up) = (a.vec3("origin"), a.vec3("target"), a.vec3("up"));
    let axis = match a.name("fov_axis") {
        "x" => FovAxis::X,
        "y" => FovAxis::Y,
        _ => FovAxis::Smaller,
    };
    let (near, far) = (a.float("near_clip"), a.float("far_clip"));
    if far <= near || far.is_nan() {
        return a.err("far_clip", format!("must be greater than near_clip ({near}), got {far}"));
    }
    if (target - origin).length_squared() == 0.0 {
        return a.err("target", "must differ from camera.origin");
    }
    match Pinhole::new(origin, target, up, a.float("fov"), axis, film.width, film.height, near, far) {
        Some(p) => Ok(p),
        None => a.err("up", "must not be zero or parallel to the viewing direction"),
    }
}

/// The camera, for a film of `width` x `height`.
pub fn camera(obj: &Object, width: u32, height: u32) -> Result<Pinhole, Error> {
    build_one(CAMERAS, obj, ("camera", Some("perspective"), ""), &mut Film { width, height })
}
