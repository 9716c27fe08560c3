//! Light sources and how to sample them.
//!
//! **Contract.** `sample_li(p, u)` picks a point `y` on the light (or a direction) as seen from
//! the reference point `p` and returns the direction `wi` towards it, the distance, the
//! emitted radiance `Le(y, -wi)` and the pdf of `wi` **per unit solid angle** at `p`
//! (`p_area · dist² / |cos θ_y|` for area sampling); delta lights return `pdf = 1` and
//! `is_delta`, and never enter an MIS weight. `pdf_li` gives that same density for a
//! direction that hit the light some other way (by BSDF sampling), for MIS.
//!
//! Which light to sample is chosen by a [`LightSelector`] (uniformly or by power).
//!
//! ```toml
//! [[shapes]]                       # an area light: any shape with an emitter
//! type = "rectangle"
//! emitter = { radiance = [17, 12, 4] }
//!
//! [[lights]]
//! type = "point"                   # also "spot" (a cone) and "directional" (a sun)
//! position = [0, 1.9, 0]
//! intensity = [10, 10, 10]
//!
//! background = [0.1, 0.1, 0.1]     # a constant environment, or an image:
//! # background = { type = "envmap", file = "sky.exr", scale = 1.0 }
//! ```

mod area;
mod background;
mod directional;
mod envmap;
mod point;
mod projector;
mod select;
mod spot;

pub use area::{AreaLight, AreaShape, EmitterSampling, RadianceTexture};
pub use background::ConstantBackground;
pub use directional::DirectionalLight;
pub use envmap::EnvMap;
pub use point::PointLight;
pub use projector::Projector;
pub use select::{LightSelection, LightSelector};
pub use spot::SpotLight;

use crate::math::{Rgb, Vec2, Vec3};

/// A sampled light direction as seen from a reference point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the reference point towards the light.
    pub wi: Vec3,
    /// Distance to the sampled point (infinite for a direction on the environment).
    pub dist: f32,
    /// The sampled point on the light and its unit normal (unused for environments).
    pub p: Vec3,
    pub n: Vec3,
    /// Emitted radiance (or, for a point light, intensity over squared distance).
    pub li: Rgb,
    /// Density of `wi` per unit solid angle (1 for delta lights).
    pub pdf: f32,
    pub is_delta: bool,
}

/// Any light of a scene.
#[derive(Clone, Debug)]
pub enum Light {
    Area(AreaLight),
    Point(PointLight),
    Spot(SpotLight),
    Projector(Projector),
    Directional(DirectionalLight),
    Background(ConstantBackground),
    EnvMap(EnvMap),
}

impl Light {
    /// Samples a direction towards the light from `p`; `None` if it cannot contribute.
    #[inline(always)]
    pub fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        match self {
            Light::Area(l) => l.sample_li(p, u),
            Light::Point(l) => l.sample_li(p),
            Light::Spot(l) => l.sample_li(p),
            Light::Projector(l) => l.sample_li(p),
            Light::Directional(l) => l.sample_li(p),
            Light::Background(l) => l.sample_li(u),
            Light::EnvMap(l) => l.sample_li(u),
        }
    }

    /// Solid-angle density with which `sample_li(p, ·)` would have produced the point `y`
    /// with normal `n_y` (area lights) or the direction `wi` (environments).
    #[inline]
    pub fn pdf_li(&self, p: Vec3, wi: Vec3, y: Vec3, n_y: Vec3) -> f32 {
        match self {
            Light::Area(l) => l.pdf_li(p, y, n_y),
            Light::Point(_) | Light::Spot(_) | Light::Projector(_) | Light::Directional(_) => 0.0,
            Light::Background(l) => l.pdf_li(wi),
            Light::EnvMap(l) => l.pdf_li(wi),
        }
    }

    pub fn is_delta(&self) -> bool {
        matches!(self, Light::Point(_) | Light::Spot(_) | Light::Projector(_) | Light::Directional(_))
    }

    /// Total emitted power (flux), used by the power light selector. For the background it is
    /// the power through a sphere of radius `scene_radius`.
    pub fn power(&self, scene_radius: f32) -> f32 {
        match self {
            Light::Area(l) => l.power(),
            Light::Point(l) => l.power(),
            Light::Spot(l) => l.power(),
            Light::Projector(l) => l.power(),
            Light::Directional(l) => l.power(),
            Light::Background(l) => l.power(scene_radius),
            Light::EnvMap(l) => l.power(scene_radius),
        }
    }
}
