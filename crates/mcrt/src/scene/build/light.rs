//! Lights that are not shapes, and the background: one entry per kind, each with its
//! parameters and constructor.
//!
//! ```toml
//! [[lights]]
//! type = "point"
//! position = [0, 1.9, 0]
//! intensity = [2, 2, 2]
//!
//! background = [0.2, 0.3, 0.5]                                # a constant emitter, or
//! background = { type = "envmap", file = "sky.exr", scale = 1 }
//! ```

use super::param::{build_one, Args, Default::*, KindDef, Param, Ty, NON_NEGATIVE, POSITIVE};
use super::texture::{texture, TexCx};
use super::MAX_RESOLUTION;
use crate::camera::{focal_length_to_fov, FovAxis};
use crate::error::Error;
use crate::light::{ConstantBackground, DirectionalLight, EnvMap, Light, PointLight, Projector, SpotLight};
use crate::math::{Frame, Vec3};
use crate::scene::desc::Object;
use crate::texture::Texture;
use std::path::PathBuf;

/// Every kind of `[[lights]]` entry.
pub const LIGHTS: &[KindDef<Light, TexCx>] = &[
    KindDef {
        name: "point",
        params: &[Param::new("position", Ty::Vec3, Required), Param::new("intensity", Ty::Rgb(None), Required)],
        build: |a, _| Ok(Light::Point(PointLight { position: a.vec3("position"), intensity: a.rgb("intensity") })),
    },
    KindDef {
        name: "spot",
        params: &[
            Param::new("position", Ty::Vec3, Absent),
            Param::new("direction", Ty::Vec3, Absent),
            Param::new("to_world", Ty::Transform, Absent),
            Param::new("intensity", Ty::Rgb(None), Required),
            Param::new("cutoff_angle", Ty::Float(ANGLE), Num(20.0)),
            Param::new("beam_width", Ty::Float(ANGLE), Absent),
            Param::new("texture", Ty::Tex(None), Absent),
        ],
        build: |a, cx| {
            let (position, frame) = placed(a, true)?;
            let cutoff = a.float("cutoff_angle");
            let beam = if a.given("beam_width").is_some() { a.float("beam_width") } else { 0.75 * cutoff };
            if beam > cutoff {
                return a.err("beam_width", format!("must be at most cutoff_angle ({cutoff}), got {beam}"));
            }
            let mut spot = SpotLight::oriented(position, frame, a.rgb("intensity"), cutoff, beam);
            spot.texture = a.object("texture").map(|o| texture(o, cx)).transpose()?;
            Ok(Light::Spot(spot))
        },
    },
    KindDef {
        name: "projector",
        params: &[
            Param::new("to_world", Ty::Transform, Required),
            Param::new("irradiance", Ty::Tex(None), Required),
            Param::new("scale", Ty::Float(NON_NEGATIVE), Num(1.0)),
            Param::new("fov", Ty::Float(ANGLE), Absent),
            Param::new("fov_axis", Ty::Name(FovAxis::NAMES, "axis"), Name("x")),
            Param::new("focal_length", Ty::Float(POSITIVE), Absent),
        ],
        build: |a, cx| {
            let (position, frame) = placed(a, false)?;
            let irradiance = match a.object("irradiance") {
                Some(o) => texture(o, cx)?,
                None => Texture::Constant(a.rgb("irradiance")),
            };
            // the image's shape gives the aspect, as a film's
            let (w, h) = match &irradiance {
                Texture::Bitmap(b) => (b.texels.width as u32, b.texels.height as u32),
                _ => (1, 1),
            };
            let (fov, axis) = match (a.given("fov"), a.given("focal_length")) {
                (Some(_), Some(_)) => return a.err("focal_length", "give fov or focal_length, not both"),
                (Some(_), None) => (a.float("fov"), FovAxis::from_name(a.name("fov_axis")).unwrap_or_default()),
                (None, f) => (focal_length_to_fov(if f.is_some() { a.float("focal_length") } else { 50.0 }), FovAxis::Diagonal),
            };
            let (tan_x, tan_y) = axis.tangents(fov, w, h);
            if !(tan_x.is_finite() && tan_y.is_finite() && tan_x > 0.0 && tan_y > 0.0) {
                return a.err("fov", "gives no field of view for this image");
            }
            Ok(Light::Projector(Projector { position, frame, irradiance, scale: a.float("scale"), tan_x, tan_y }))
        },
    },
    KindDef {
        name: "directional",
        params: &[Param::new("direction", Ty::Vec3, Required), Param::new("irradiance", Ty::Rgb(None), Required)],
        build: |a, _| {
            let direction = a.vec3("direction");
            if direction.length_squared() == 0.0 {
                return a.err("direction", "must not be the zero vector");
            }
            Ok(Light::Directional(DirectionalLight::new(direction, a.rgb("irradiance"))))
        },
    },
];

/// Where a light sits and its axes: `to_world` (its origin, its local axes, `n` the local
/// +z it shines along), or, when `direction_allowed`, `position` and `direction`.
fn placed(a: &Args, direction_allowed: bool) -> Result<(Vec3, Frame), Error> {
    if a.given("to_world").is_some() {
        for k in ["position", "direction"] {
            if direction_allowed && a.given(k).is_some() {
                return a.err(k, "give `position` and `direction` or `to_world`, not both");
            }
        }
        let t = a.transform("to_world");
        let axis = |v: Vec3| t.vector(v).normalize();
        let (s, tt, n) = (axis(Vec3::X), axis(Vec3::Y), axis(Vec3::Z));
        if !(s.is_finite() && tt.is_finite() && n.is_finite()) {
            return a.err("to_world", "must keep the light's axes (no zero scale)");
        }
        // orthonormal about the axis (a shear or unequal scale only tilts the image)
        return Ok((t.point(Vec3::ZERO), Frame::from_normal_tangent(n, s)));
    }
    let (Some(_), Some(_)) = (a.given("position"), a.given("direction")) else {
        let missing = if a.given("position").is_none() { "position" } else { "direction" };
        return a.err(missing, "a spot light needs `position` and `direction`, or `to_world`");
    };
    let direction = a.vec3("direction");
    if direction.length_squared() == 0.0 {
        return a.err("direction", "must not be the zero vector");
    }
    Ok((a.vec3("position"), Frame::from_normal(direction.normalize())))
}

/// A spot light's angles, in degrees.
const ANGLE: super::param::Rule = super::param::Rule { ok: |x| x > 0.0 && x < 180.0, rule: "must be an angle in (0, 180) degrees" };

/// The light `obj` describes.
pub fn light(obj: &Object, cx: &mut TexCx) -> Result<Light, Error> {
    build_one(LIGHTS, obj, ("light", None, ""), cx)
}

/// Where a background's files are, and the files read.
pub struct Files {
    pub dir: PathBuf,
    pub read: Vec<PathBuf>,
}

/// Every kind of background; `None` for a black one (no light at all).
pub const BACKGROUNDS: &[KindDef<Option<Light>, Files>] = &[
    KindDef {
        name: "constant",
        params: &[Param::new("radiance", Ty::Rgb(None), Required)],
        build: |a, _| {
            let radiance = a.rgb("radiance");
            Ok((!radiance.is_black()).then_some(Light::Background(ConstantBackground { radiance })))
        },
    },
    KindDef {
        name: "envmap",
        params: &[
            Param::new("file", Ty::Str, Required),
            Param::new("scale", Ty::Float(NON_NEGATIVE), Num(1.0)),
            Param::new("to_world", Ty::Transform, Absent),
            Param::new("filter", Ty::Name(&["nearest", "bilinear"], "filter"), Name("nearest")),
        ],
        build: envmap,
    },
];

/// A lat-long EXR, every pixel finite and non-negative, times `scale`.
fn envmap(a: &Args, files: &mut Files) -> Result<Option<Light>, Error> {
    let path = files.dir.join(a.str("file").unwrap_or_default());
    if !path.is_file() {
        return a.err("file", format!("cannot read `{}`: no such file", path.display()));
    }
    let (w, h, mut rgb) = crate::image::read_exr(&path)?;
    files.read.push(path.clone());
    if w as i64 > MAX_RESOLUTION || h as i64 > MAX_RESOLUTION || w == 0 || h == 0 {
        return a.err("file", format!("{}: {w}x{h} pixels; each side must be in 1..={MAX_RESOLUTION}", path.display()));
    }
    if let Some(i) = rgb.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        let px = i / 3;
        let (x, y) = (px % w as usize, px / w as usize);
        return a.err("file", format!("{}: pixel ({x}, {y}) is {} (must be finite and non-negative)", path.display(), rgb[i]));
    }
    let scale = a.float("scale");
    rgb.iter_mut().for_each(|v| *v *= scale);
    let mut map = EnvMap::new(w as usize, h as usize, &rgb);
    if a.given("to_world").is_some() {
        // directions only: the rotation part, which must be one (no scale, no mirror)
        let t = a.transform("to_world");
        let m = glam::Mat3::from_mat4(t.m);
        let ortho = (m.transpose() * m - glam::Mat3::IDENTITY).to_cols_array().iter().all(|x| x.abs() < 1e-4);
        if !ortho || m.determinant() < 0.0 {
            return a.err("to_world", "an environment map's transform must be a rotation (no scale or mirror)");
        }
        map = map.rotated(m);
    }
    if a.name("filter") == "bilinear" {
        map = map.bilinear();
    }
    Ok(Some(Light::EnvMap(map)))
}

/// The environment light `obj` describes, if it gives any light.
pub fn background(obj: &Object, files: &mut Files) -> Result<Option<Light>, Error> {
    build_one(BACKGROUNDS, obj, ("background", None, " (or an RGB colour)"), files)
}
