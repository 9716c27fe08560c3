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
//! | `mirror`, `conductor` | [`Conductor`]: specular reflection, `F = 1` (mirror) or a metal's Fresnel factor | delta | one | exact |
//! | `dielectric` | [`Dielectric`]: smooth glass, Fresnel reflection + refraction | delta | two | exact (without the `1/η²` radiance scale) |
//! | `thindielectric` | [`ThinDielectric`]: a thin sheet, reflection `2F/(1+F)` and straight transmission | delta | two | exact |
//! | `roughconductor` | [`RoughConductor`]: GGX or Beckmann microfacets, anisotropic, a metal's Fresnel factor or `F = 1` | glossy | one | upper bound `R` |
//! | `roughdielectric` | [`RoughDielectric`]: microfacet reflection and refraction | glossy | two | upper bound `max(R, T)` |
//! | `plastic` | [`Plastic`]: a Lambertian base under a smooth coating | delta + diffuse | one | upper bound within 1% |
//! | `roughplastic` | [`RoughPlastic`]: a Lambertian base under a rough coating | glossy + diffuse | one | upper bound `R_s + ρ''` |
//! | `principled` | [`Principled`]: Burley's principled BSDF (diffuse, sheen, metal, rough glass, clearcoat) | glossy + diffuse | two | upper bound |
//! | `principledthin` | [`PrincipledThin`]: its thin-sheet form, with diffuse and specular transmission | glossy + diffuse | two | upper bound |
//!
//! Shared pieces: [`fresnel`] (dielectric and conductor Fresnel factors, named indices of
//! refraction), [`microfacet`] (distributions of normals, masking, their samplers) and
//! `disney` (the principled models' Schlick, diffuse, sheen and clearcoat terms).
//!
//! Around the models: [`Material`] (textured parameters, two sides, blends, masks) and
//! [`SurfaceBsdf`], the model a surface point scatters by, tilted by a normal map
//! ([`NormalMap`]) when its material has one.
//!
//! The chi-square and consistency tests in `tests/suite/bsdfs.rs` and `tests/suite/bsdf_models.rs` check
//! the models against this contract.
//!
//! ```toml
//! [materials.white]
//! type = "diffuse"
//! reflectance = [0.8, 0.8, 0.8]
//! ```

mod conductor;
mod dielectric;
mod diffuse;
mod disney;
pub mod fresnel;
mod material;
pub mod microfacet;
mod perturbed;
mod phong;
pub mod plastic;
mod principled;
mod principledthin;
mod roughconductor;
mod roughdielectric;
mod roughplastic;
mod thindielectric;

pub use conductor::Conductor;
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use fresnel::{fresnel_dielectric, ComplexIor};
pub use material::{Blend, Material, Sides, Slot};
pub use microfacet::{Distribution, Microfacet};
pub use perturbed::{NormalMap, NormalSource, SurfaceBsdf, Tilt};
pub use phong::Phong;
pub use plastic::Plastic;
pub use principled::Principled;
pub use principledthin::PrincipledThin;
pub use roughconductor::RoughConductor;
pub use roughdielectric::RoughDielectric;
pub use roughplastic::{CoatingTable, RoughPlastic};
pub use thindielectric::ThinDielectric;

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
    Conductor(Conductor),
    Dielectric(Dielectric),
    RoughConductor(RoughConductor),
    ThinDielectric(ThinDielectric),
    RoughDielectric(RoughDielectric),
    Plastic(Plastic),
    RoughPlastic(RoughPlastic),
    Principled(Principled),
    PrincipledThin(PrincipledThin),
}

impl Bsdf {
    /// The material's reflectance colour, independent of direction: what the `albedo` AOV
    /// shows (and what a denoiser expects as albedo).
    ///
    /// | model | value |
    /// |---|---|
    /// | `diffuse` | `reflectance` |
    /// | `phong` | `k_d + k_s` (the bound its `albedo` uses) |
    /// | `mirror`, `conductor` | `specular_reflectance` times `F` at normal incidence |
    /// | `dielectric`, `thindielectric`, `roughdielectric` | `specular_transmittance` (1 for clear glass) |
    /// | `plastic`, `roughplastic` | `diffuse_reflectance` (the base's colour) |
    /// | `roughconductor` | `specular_reflectance` times `F` at normal incidence |
    /// | `principled`, `principledthin` | `base_color` |
    pub fn reflectance(&self) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.reflectance,
            Bsdf::Phong(b) => b.kd + b.ks,
            Bsdf::Conductor(b) => b.reflectance_at(1.0),
            Bsdf::Dielectric(b) => b.specular_transmittance,
            Bsdf::RoughConductor(b) => b.specular_reflectance * b.ior.map_or(Rgb::WHITE, |i| i.fresnel(1.0)),
            Bsdf::ThinDielectric(b) => b.specular_transmittance,
            Bsdf::RoughDielectric(b) => b.specular_transmittance,
            Bsdf::Plastic(b) => b.diffuse_reflectance,
            Bsdf::RoughPlastic(b) => b.diffuse_reflectance,
            Bsdf::Principled(b) => b.base_color,
            Bsdf::PrincipledThin(b) => b.base_color,
        }
    }
}

impl Bsdf {
    /// Whether `sample` reads its `u_lobe` (a model with several lobes to choose from); the
    /// others ignore it, so the integrators need not draw it.
    #[inline]
    pub fn uses_lobe_number(&self) -> bool {
        matches!(
            self,
            Bsdf::Phong(_)
                | Bsdf::Dielectric(_)
                | Bsdf::ThinDielectric(_)
                | Bsdf::RoughDielectric(_)
                | Bsdf::Plastic(_)
                | Bsdf::RoughPlastic(_)
                | Bsdf::Principled(_)
                | Bsdf::PrincipledThin(_)
        )
    }
}

impl BsdfModel for Bsdf {
    #[inline(always)]
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.eval(wo, wi),
            Bsdf::Phong(b) => b.eval(wo, wi),
            Bsdf::Conductor(b) => b.eval(wo, wi),
            Bsdf::Dielectric(b) => b.eval(wo, wi),
            Bsdf::RoughConductor(b) => b.eval(wo, wi),
            Bsdf::ThinDielectric(b) => b.eval(wo, wi),
            Bsdf::RoughDielectric(b) => b.eval(wo, wi),
            Bsdf::Plastic(b) => b.eval(wo, wi),
            Bsdf::RoughPlastic(b) => b.eval(wo, wi),
            Bsdf::Principled(b) => b.eval(wo, wi),
            Bsdf::PrincipledThin(b) => b.eval(wo, wi),
        }
    }

    #[inline(always)]
    fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse(b) => b.sample(wo, u_lobe, u),
            Bsdf::Phong(b) => b.sample(wo, u_lobe, u),
            Bsdf::Conductor(b) => b.sample(wo, u_lobe, u),
            Bsdf::Dielectric(b) => b.sample(wo, u_lobe, u),
            Bsdf::RoughConductor(b) => b.sample(wo, u_lobe, u),
            Bsdf::ThinDielectric(b) => b.sample(wo, u_lobe, u),
            Bsdf::RoughDielectric(b) => b.sample(wo, u_lobe, u),
            Bsdf::Plastic(b) => b.sample(wo, u_lobe, u),
            Bsdf::RoughPlastic(b) => b.sample(wo, u_lobe, u),
            Bsdf::Principled(b) => b.sample(wo, u_lobe, u),
            Bsdf::PrincipledThin(b) => b.sample(wo, u_lobe, u),
        }
    }

    #[inline(always)]
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Bsdf::Diffuse(b) => b.pdf(wo, wi),
            Bsdf::Phong(b) => b.pdf(wo, wi),
            Bsdf::Conductor(b) => b.pdf(wo, wi),
            Bsdf::Dielectric(b) => b.pdf(wo, wi),
            Bsdf::RoughConductor(b) => b.pdf(wo, wi),
            Bsdf::ThinDielectric(b) => b.pdf(wo, wi),
            Bsdf::RoughDielectric(b) => b.pdf(wo, wi),
            Bsdf::Plastic(b) => b.pdf(wo, wi),
            Bsdf::RoughPlastic(b) => b.pdf(wo, wi),
            Bsdf::Principled(b) => b.pdf(wo, wi),
            Bsdf::PrincipledThin(b) => b.pdf(wo, wi),
        }
    }

    #[inline]
    fn albedo(&self, wo: Vec3) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.albedo(wo),
            Bsdf::Phong(b) => b.albedo(wo),
            Bsdf::Conductor(b) => b.albedo(wo),
            Bsdf::Dielectric(b) => b.albedo(wo),
            Bsdf::RoughConductor(b) => b.albedo(wo),
            Bsdf::ThinDielectric(b) => b.albedo(wo),
            Bsdf::RoughDielectric(b) => b.albedo(wo),
            Bsdf::Plastic(b) => b.albedo(wo),
            Bsdf::RoughPlastic(b) => b.albedo(wo),
            Bsdf::Principled(b) => b.albedo(wo),
            Bsdf::PrincipledThin(b) => b.albedo(wo),
        }
    }

    #[inline]
    fn is_delta(&self) -> bool {
        match self {
            Bsdf::Diffuse(b) => b.is_delta(),
            Bsdf::Phong(b) => b.is_delta(),
            Bsdf::Conductor(b) => b.is_delta(),
            Bsdf::Dielectric(b) => b.is_delta(),
            Bsdf::RoughConductor(b) => b.is_delta(),
            Bsdf::ThinDielectric(b) => b.is_delta(),
            Bsdf::RoughDielectric(b) => b.is_delta(),
            Bsdf::Plastic(b) => b.is_delta(),
            Bsdf::RoughPlastic(b) => b.is_delta(),
            Bsdf::Principled(b) => b.is_delta(),
            Bsdf::PrincipledThin(b) => b.is_delta(),
        }
    }
}
