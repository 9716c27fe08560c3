//! The film, the sampler and the camera, each read by its table of parameters. Names and
//! defaults are Mitsuba's (`hdrfilm`, the `rfilter`s, `perspective`, `thinlens`,
//! `orthographic`) except where mcrt keeps its own so that its images do not change: the
//! filter is `box` and the pixel format `rgb` unless the file says otherwise.
//!
//! ```toml
//! [camera]
//! type = "perspective"          # or thinlens, orthographic
//! origin = [0, 1, 4]            # origin, target and up, or a to_world transform
//! target = [0, 1, 0]
//! up = [0, 1, 0]
//! fov = 40                      # degrees, on fov_axis (x, y, diagonal, smaller, larger);
//!                               # or focal_length (mm on 35 mm film; 50 when neither)
//!
//! [film]
//! width = 256
//! height = 256
//! filter = "box"                # or tent, gaussian, or { type = "gaussian", stddev = 0.5 }
//!
//! [sampler]
//! type = "sobol"                # or pmj, stratified, independent
//! spp = 64
//! adaptive = 32                 # adaptive sampling after a 32-spp pilot (left out: none)
//! ```

use super::param::{build_one, Args, Default::*, KindDef, Param, Rule, Ty, ANY, NON_NEGATIVE, POSITIVE};
use super::MAX_RESOLUTION;
use crate::camera::{focal_length_to_fov, Camera, CameraFrame, FovAxis, Orthographic, Perspective, Projection, ThinLens};
use crate::error::Error;
use crate::film::Filter;
use crate::math::{Vec2, Vec3};
use crate::sampling::{SamplerKind, MAX_SPP};
use crate::scene::desc::Object;

const SIDE: Ty = Ty::Int(1, MAX_RESOLUTION);
const OFFSET: Ty = Ty::Int(0, MAX_RESOLUTION - 1);

/// `[film]`: its size (each side in `1..=MAX_RESOLUTION`), its filter, the window of it
/// that is rendered (Mitsuba's crop) and whether images keep an alpha channel.
pub const FILM: &[Param] = &[
    Param::new("width", SIDE, Required),
    Param::new("height", SIDE, Required),
    Param::new("filter", Ty::Kind, Name("box")),
    Param::new("crop_offset_x", OFFSET, Int(0)),
    Param::new("crop_offset_y", OFFSET, Int(0)),
    Param::new("crop_width", SIDE, Absent),
    Param::new("crop_height", SIDE, Absent),
    Param::new("pixel_format", Ty::Name(&["rgb", "rgba"], "pixel format"), Name("rgb")),
];

const FILTER_RADIUS: Rule = Rule { ok: |x| x > 0.0 && x <= 16.0, rule: "must be in (0, 16] pixels" };
const STDDEV: Rule = Rule { ok: |x| x > 0.0 && x <= 4.0, rule: "must be in (0, 4] pixels" };

/// The kinds of reconstruction filter.
pub const FILTERS: &[KindDef<Filter>] = &[
    KindDef { name: "box", params: &[], build: |_, _| Ok(Filter::Box) },
    KindDef {
        name: "tent",
        params: &[Param::new("radius", Ty::Float(FILTER_RADIUS), Num(1.0))],
        build: |a, _| Ok(Filter::Tent { radius: a.float("radius") }),
    },
    KindDef {
        name: "gaussian",
        params: &[Param::new("stddev", Ty::Float(STDDEV), Num(0.5))],
        build: |a, _| Ok(Filter::gaussian(a.float("stddev"))),
    },
];

/// What `[film]` says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmSpec {
    /// The full film, which the camera frames.
    pub width: u32,
    pub height: u32,
    pub filter: Filter,
    /// The window rendered: offset and size, within the full film.
    pub crop: [u32; 4],
    pub alpha: bool,
}

impl FilmSpec {
    /// A `width × height` film, box-filtered, uncropped, without alpha.
    pub fn plain(width: u32, height: u32) -> Self {
        FilmSpec { width, height, filter: Filter::Box, crop: [0, 0, width, height], alpha: false }
    }
}

/// `[film]` (256 x 256 without it).
pub fn film(obj: Option<&Object>) -> Result<FilmSpec, Error> {
    let Some(obj) = obj else { return Ok(FilmSpec::plain(256, 256)) };
    let a = Args::read(obj, "film", (&[], FILM), std::iter::empty(), false)?;
    let (width, height) = (a.int("width") as u32, a.int("height") as u32);
    let filter = match a.object("filter") {
        Some(f) => build_one(FILTERS, f, ("filter", None, ""), &mut ())?,
        None => Filter::Box,
    };
    let (ox, oy) = (a.int("crop_offset_x") as u32, a.int("crop_offset_y") as u32);
    let cw = a.given("crop_width").map_or(width.saturating_sub(ox), |_| a.int("crop_width") as u32);
    let ch = a.given("crop_height").map_or(height.saturating_sub(oy), |_| a.int("crop_height") as u32);
    for (name, off, size, full, side) in [("x", ox, cw, width, "width"), ("y", oy, ch, height, "height")] {
        if off >= full {
            return a.err(&format!("crop_offset_{name}"), format!("must be less than the film's {side} ({full}), got {off}"));
        }
        if off + size > full {
            return a.err(&format!("crop_{side}"), format!("the crop window ({off} + {size}) must lie within the film's {side} ({full})"));
        }
    }
    Ok(FilmSpec { width, height, filter, crop: [ox, oy, cw, ch], alpha: a.name("pixel_format") == "rgba" })
}

/// `[sampler]`: the kind is one of [`SamplerKind::NAMES`]; `adaptive` is the pilot of
/// adaptive sampling (`crate::render::adaptive`), none when left out.
pub const SAMPLER: &[Param] =
    &[Param::new("spp", Ty::Int(1, MAX_SPP as i64), Int(64)), Param::new("adaptive", Ty::Int(2, MAX_SPP as i64), Absent)];

/// What `[sampler]` asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplerSpec {
    pub kind: SamplerKind,
    pub spp: u32,
    pub adaptive: Option<u32>,
}

/// The sampler, its samples per pixel ([`SamplerKind::DEFAULT`], 64 without `[sampler]`) and
/// adaptive sampling, on a film whose filter is the box filter when `box_filter`.
pub fn sampler(obj: Option<&Object>, box_filter: bool) -> Result<SamplerSpec, Error> {
    let Some(obj) = obj else { return Ok(SamplerSpec { kind: SamplerKind::DEFAULT, spp: 64, adaptive: None }) };
    let kind = match &obj.kind {
        None => SamplerKind::DEFAULT,
        Some(k) => SamplerKind::from_name(&k.name)
            .ok_or_else(|| k.origin.error(format!("unknown sampler `{}`; allowed: {}", k.name, SamplerKind::NAMES.join(", "))))?,
    };
    let name = obj.kind.as_ref().map_or(SamplerKind::DEFAULT.name(), |k| k.name.as_str());
    let a = Args::read(obj, name, (&[], SAMPLER), std::iter::empty(), true)?;
    let spp = a.int("spp");
    let root = (spp as f64).sqrt().round() as i64;
    if kind == SamplerKind::Stratified && root * root != spp {
        return a.err("spp", format!("the stratified sampler needs a square number of samples (1, 4, 9, 16, …), got {spp}"));
    }
    let adaptive = a.given("adaptive").map(|_| a.int("adaptive"));
    if let Some(p) = adaptive {
        if p % 2 != 0 {
            return a.err("adaptive", format!("the pilot must be an even number of samples per pixel, got {p}"));
        }
        if kind == SamplerKind::Stratified {
            return a.err("adaptive", "needs a progressive sampler (not stratified: its strata need a planned count)");
        }
        if !box_filter {
            return a.err("adaptive", crate::film::filter::ADAPTIVE_NEEDS_BOX);
        }
    }
    Ok(SamplerSpec { kind, spp: spp as u32, adaptive: adaptive.map(|p| p as u32) })
}

const FOV: Rule = Rule { ok: |x| x > 0.0 && x < 180.0, rule: "must be in (0, 180) degrees" };
const FINITE: Rule = Rule { ok: f32::is_finite, rule: "must be a finite number" };

/// What a camera is built from besides its parameters: the full film's size.
pub struct Film {
    pub width: u32,
    pub height: u32,
}

macro_rules! placement {
    () => {
        [
            Param::new("origin", Ty::Vec3, Absent),
            Param::new("target", Ty::Vec3, Absent),
            Param::new("up", Ty::Vec3, Absent),
            Param::new("to_world", Ty::Transform, Absent),
            Param::new("near_clip", Ty::Float(NON_NEGATIVE), Num(0.01)),
            Param::new("far_clip", Ty::Float(ANY), Num(10000.0)),
        ]
    };
}

macro_rules! opening {
    () => {
        [
            Param::new("fov", Ty::Float(FOV), Absent),
            Param::new("fov_axis", Ty::Name(FovAxis::NAMES, "axis"), Name("x")),
            Param::new("focal_length", Ty::Float(POSITIVE), Absent),
        ]
    };
}

const fn cat<const A: usize, const B: usize, const C: usize>(a: [Param; A], b: [Param; B]) -> [Param; C] {
    let mut out = [a[0]; C];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    while i < C {
        out[i] = b[i - A];
        i += 1;
    }
    out
}

const PERSPECTIVE: [Param; 11] = cat(
    cat::<6, 3, 9>(placement!(), opening!()),
    [
        Param::new("principal_point_offset_x", Ty::Float(FINITE), Num(0.0)),
        Param::new("principal_point_offset_y", Ty::Float(FINITE), Num(0.0)),
    ],
);
const THINLENS: [Param; 11] = cat(
    cat::<6, 3, 9>(placement!(), opening!()),
    [Param::new("aperture_radius", Ty::Float(NON_NEGATIVE), Required), Param::new("focus_distance", Ty::Float(POSITIVE), Absent)],
);
const ORTHOGRAPHIC: [Param; 6] = placement!();

/// The kinds of camera.
pub const CAMERAS: &[KindDef<Camera, Film>] = &[
    KindDef { name: "perspective", params: &PERSPECTIVE, build: perspective },
    KindDef { name: "thinlens", params: &THINLENS, build: thinlens },
    KindDef { name: "orthographic", params: &ORTHOGRAPHIC, build: orthographic },
];

/// The camera's frame: `look_at(origin, target, up)`, or `to_world` (identity when neither
/// is given, as in Mitsuba), with the length of the transform's z column.
fn frame(a: &Args) -> Result<(CameraFrame, f32), Error> {
    let given: Vec<&str> = ["origin", "target", "up"].into_iter().filter(|n| a.given(n).is_some()).collect();
    if a.given("to_world").is_some() {
        if let Some(n) = given.first() {
            return a.err(n, "give either to_world or origin, target and up, not both");
        }
        let t = a.transform("to_world");
        let Some(f) = CameraFrame::from_transform(&t) else { return a.err("to_world", "must not flatten the camera's axes") };
        return Ok((f, t.vector(Vec3::Z).length()));
    }
    if given.is_empty() {
        return Ok((CameraFrame::from_transform(&crate::math::Transform::IDENTITY).expect("identity"), 1.0));
    }
    if let Some(n) = ["origin", "target", "up"].into_iter().find(|n| a.given(n).is_none()) {
        return a.err(n, format!("missing field `{n}` (origin, target and up go together; or give to_world)"));
    }
    let (origin, target, up) = (a.vec3("origin"), a.vec3("target"), a.vec3("up"));
    if (target - origin).length_squared() == 0.0 {
        return a.err("target", "must differ from camera.origin");
    }
    match CameraFrame::look_at(origin, target, up) {
        Some(f) => Ok((f, 1.0)),
        None => a.err("up", "must not be zero or parallel to the viewing direction"),
    }
}

fn clip(a: &Args) -> Result<(f32, f32), Error> {
    let (near, far) = (a.float("near_clip"), a.float("far_clip"));
    if far <= near || far.is_nan() {
        return a.err("far_clip", format!("must be greater than near_clip ({near}), got {far}"));
    }
    Ok((near, far))
}

/// The pinhole part shared by `perspective` and `thinlens`.
fn projection(a: &Args, film: &Film, offset: Vec2) -> Result<(CameraFrame, Projection), Error> {
    let (frame, _) = frame(a)?;
    if !frame.is_rigid(1e-3) {
        return a.err("to_world", "a perspective camera's to_world must not scale or shear (a scale of -1 mirrors and is allowed)");
    }
    let (near, far) = clip(a)?;
    let axis = FovAxis::from_name(a.name("fov_axis")).unwrap_or_default();
    let (fov, axis) = match (a.given("fov"), a.given("focal_length")) {
        (Some(_), Some(_)) => return a.err("focal_length", "give fov or focal_length, not both"),
        (Some(_), None) => (a.float("fov"), axis),
        // Mitsuba: a 35 mm-equivalent focal length, 50 mm when neither is given, on the diagonal
        (None, f) => (focal_length_to_fov(if f.is_some() { a.float("focal_length") } else { 50.0 }), FovAxis::Diagonal),
    };
    let (tan_x, tan_y) = axis.tangents(fov, film.width, film.height);
    Ok((frame, Projection { width: film.width, height: film.height, tan_x, tan_y, offset, near, far }))
}

fn perspective(a: &Args, film: &mut Film) -> Result<Camera, Error> {
    let offset = Vec2::new(a.float("principal_point_offset_x"), a.float("principal_point_offset_y"));
    let (frame, p) = projection(a, film, offset)?;
    Ok(Camera::Perspective(Perspective::new(&frame, &p)))
}

fn thinlens(a: &Args, film: &mut Film) -> Result<Camera, Error> {
    let (frame, p) = projection(a, film, Vec2::ZERO)?;
    // Mitsuba focuses at the far clip distance when no focus distance is given
    let focus = if a.given("focus_distance").is_some() { a.float("focus_distance") } else { p.far };
    if !focus.is_finite() {
        return a.err("focus_distance", "must be given when far_clip is infinite");
    }
    Ok(Camera::ThinLens(ThinLens::new(Perspective::new(&frame, &p), a.float("aperture_radius"), focus)))
}

fn orthographic(a: &Args, film: &mut Film) -> Result<Camera, Error> {
    let (frame, depth_scale) = frame(a)?;
    let (near, far) = clip(a)?;
    if !(far - near).is_finite() {
        return a.err("far_clip", "an orthographic camera needs a finite far_clip");
    }
    Ok(Camera::Orthographic(Orthographic::new(&frame, depth_scale, film.width, film.height, near, far)))
}

/// The camera, for a full film of `width` x `height`.
pub fn camera(obj: &Object, width: u32, height: u32) -> Result<Camera, Error> {
    build_one(CAMERAS, obj, ("camera", Some("perspective"), ""), &mut Film { width, height })
}
