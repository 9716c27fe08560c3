//! BSDFs: how light scatters at a surface.
//!
//! **Contract.** Directions `wo` (towards the viewer) and `wi` (towards the light) point away
//! from the surface and are given in the local shading frame (z = shading normal).
//! - `eval(wo, wi)` is `f_r(wo, wi)`, *without* the cosine; it is 0 for delta lobes.
//! - `sample(wo, u_lobe, u)` draws `wi` and returns `f`, the pdf (per unit solid angle) and the
//!   sample's `weight = f |cos θ_i| / pdf`; for a delta lobe `pdf` is the discrete probability
//!   of the lobe and `weight` the lobe's throughput.
//! - `pdf(wo, wi)` is the solid-angle density `sample` draws `wi` with (0 for delta lobes).
//! - `albedo(wo)` is the directional albedo `ρ(wo) = ∫ f_r |cos θ_i| dω_i` (or an upper bound
//!   where it has no closed form), which Russian roulette "by reflectance" uses.
//!
//! **Models** (one file each, whose docs give the formula, the sampling strategy and its pdf,
//! the albedo and the scene-file snippet):
//!
//! | `type` | model | lobes | sides | `albedo` |
//! |---|---|---|---|---|
//! | `diffuse` | [`Diffuse`]: Lambertian `ρ/π` | diffuse | one | exact |
//! | `phong` | [`Phong`]: modified Phong, `k_d/π + k_s (n+2)/(2π) cos^n α` | diffuse + glossy | one | upper bound `k_d + k_s` |
//! | `mirror` | [`Mirror`]: perfect specular reflection | delta | one | exact |
//! | `dielectric` | [`Dielectric`]: smooth glass, Fresnel reflection + refraction | delta | two | exact (without the `1/η²` radiance scale) |
//! | `roughconductor` | [`RoughConductor`]: GGX microfacets, `F = 1` | glossy | one | upper bound `R` |
//!
//! The chi-square and consistency tests in `tests/suite/bsdfs.rs` and `tests/suite/bsdf_models.rs` check
//! the models against this contract.
//!
//! ```toml
//! [materials.white]
//! type = "diffuse"
//! reflectance = [0.8, 0.8, 0.8]
//! ```

mod dielectric;
mod diffuse;
mod material;
mod mirror;
mod phong;
mod roughconductor;

pub use dielectric::{fresnel_dielectric, Dielectric};
pub use diffuse::Diffuse;
pub use material::{Material, Slot};
pub use mirror::Mirror;
pub use phong::Phong;
pub use roughconductor::RoughConductor;

use crate::math::{Rgb, Vec2, Vec3};

/// The mirror reflection `(-w.x, -w.y, w.z)` of a local direction about the normal.
#[inline]
pub fn reflect(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// What kind of scattering a sample or model represents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lobe {
    Diffuse,
    Glossy,
    /// A Dirac delta (mirror reflection, smooth refraction): never enters an MIS weight.
    Specular,
}

/// A sampled direction and what it carries.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    pub wi: Vec3,
    /// `f_r(wo, wi)` (for a delta lobe: the weight times the pdf over |cos θ_i|).
    pub f: Rgb,
    pub pdf: f32,
    pub lobe: Lobe,
    /// Relative index of refraction along the sampled direction (1 for reflection).
    pub eta: f32,
    /// `f |cos θ_i| / pdf`.
    pub weight: Rgb,
}

impl BsdfSample {
    #[inline]
    pub fn is_delta(&self) -> bool {
        self.lobe == Lobe::Specular
    }
}

/// The operations every scattering model provides (see the module docs for the contract).
pub trait BsdfModel {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb;
    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample>;
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32;
    fn albedo(&self, wo: Vec3) -> Rgb;
    /// True when every lobe is a Dirac delta (light sampling is pointless there).
    fn is_delta(&self) -> bool;
}

/// Any BSDF of a scene (static dispatch over the models).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bsdf {
    Diffuse(Diffuse),
    Phong(Phong),
    Mirror(Mirror),
    Dielectric(Dielectric),
    RoughConductor(RoughConductor),
}

impl Bsdf {
    pub const NAMES: &'static [&'static str] = &["diffuse", "phong", "mirror", "dielectric", "roughconductor"];

    /// The material's reflectance colour, independent of direction: what the `albedo` AOV
    /// shows (and what a denoiser expects as albedo).
    ///
    /// | model | value |
    /// |---|---|
    /// | `diffuse` | `reflectance` |
    /// | `phong` | `k_d + k_s` (the bound its `albedo` uses) |
    /// | `mirror` | `reflectance` (1 for a perfect mirror) |
    /// | `dielectric` | `specular_transmittance` (1 for clear glass) |
    /// | `roughconductor` | `specular_reflectance`, its `F0` (the model has `F = 1`) |
    pub fn reflectance(&self) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.reflectance,
            Bsdf::Phong(b) => b.kd + b.ks,
            Bsdf::Mirror(b) => b.reflectance,
            Bsdf::Dielectric(b) => b.specular_transmittance,
            Bsdf::RoughConductor(b) => b.specular_reflectance,
        }
    }
}

impl Bsdf {
    /// Whether `sample` reads its `u_lobe` (a model with several lobes to choose from); the
    /// others ignore it, so the integrators need not draw it.
    #[inline]
    pub fn uses_lobe_number(&self) -> bool {
        matches!(self, Bsdf::Phong(_) | Bsdf::Dielectric(_))
    }
}

impl BsdfModel for Bsdf {
    #[inline(always)]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.eval(wo, wi),
            Bsdf::Phong(b) => b.eval(wo, wi),
            Bsdf::Mirror(b) => b.eval(wo, wi),
            Bsdf::Dielectric(b) => b.eval(wo, wi),
            Bsdf::RoughConductor(b) => b.eval(wo, wi),
        }
    }

    #[inline(always)]
    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse(b) => b.sample(wo, u_lobe, u),
            Bsdf::Phong(b) => b.sample(wo, u_lobe, u),
            Bsdf::Mirror(b) => b.sample(wo, u_lobe, u),
            Bsdf::Dielectric(b) => b.sample(wo, u_lobe, u),
            Bsdf::RoughConductor(b) => b.sample(wo, u_lobe, u),
        }
    }

    #[inline(always)]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(wo, wi),
            Bsdf::Phong(b) => b.pdf(wo, wi),
            Bsdf::Mirror(b) => b.pdf(wo, wi),
            Bsdf::Dielectric(b) => b.pdf(wo, wi),
            Bsdf::RoughConductor(b) => b.pdf(wo, wi),
        }
    }

    #[inline]
    fn albedo(&self, wo: Vec3) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.albedo(wo),
            Bsdf::Phong(b) => b.albedo(wo),
            Bsdf::Mirror(b) => b.albedo(wo),
            Bsdf::Dielectric(b) => b.albedo(wo),
            Bsdf::RoughConductor(b) => b.albedo(wo),
        }
    }

    #[inline]
    fn is_delta(&self) -> bool {
        match self {
            Bsdf::Diffuse(b) => b.is_delta(),
            Bsdf::Phong(b) => b.is_delta(),
            Bsdf::Mirror(b) => b.is_delta(),
            Bsdf::Dielectric(b) => b.is_delta(),
            Bsdf::RoughConductor(b) => b.is_delta(),
        }
    }
}
