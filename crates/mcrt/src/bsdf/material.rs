//! Materials: a BSDF whose parameters may be textures. The integrators never see a texture:
//! at a surface point, [`Material::bsdf_at`] looks every texture up at the point's texture
//! coordinates and returns the plain [`Bsdf`] of that point (pbrt-v4's split of materials
//! and BSDFs), so each model keeps its one contract and its tests.

use super::{Bsdf, RoughConductor, RoughDielectric};
use crate::math::Vec2;
use crate::texture::Texture;

/// A parameter of a model that a texture may drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// `diffuse`: `reflectance`.
    Reflectance,
    /// `plastic`, `roughplastic`: `diffuse_reflectance`.
    DiffuseReflectance,
    /// `phong`: `kd`.
    Kd,
    /// `phong`: `ks`.
    Ks,
    /// `mirror` (its `reflectance`), the conductors, the dielectrics and the plastics:
    /// `specular_reflectance`.
    SpecularReflectance,
    /// `dielectric`, `thindielectric`, `roughdielectric`: `specular_transmittance`.
    SpecularTransmittance,
    /// `roughconductor`, `roughdielectric`: `alpha`, a scalar (the texture's luminance),
    /// both roughnesses.
    Alpha,
    /// `roughconductor`, `roughdielectric`: `alpha_u`.
    AlphaU,
    /// `roughconductor`, `roughdielectric`: `alpha_v`.
    AlphaV,
    /// `principled`, `principledthin`: `base_color`.
    BaseColor,
    /// `principled`, `principledthin`: `roughness`, a scalar (the texture's luminance).
    Roughness,
    /// `principled`: `metallic`, a scalar (the texture's luminance).
    Metallic,
}

impl Slot {
    /// Sets the parameter of `b` to the texture's value at `uv`. (A slot the model does not
    /// have is left alone: the scene builder only pairs slots with their models.)
    #[inline]
    fn apply(self, b: &mut Bsdf, t: &Texture, uv: Vec2) {
        match (self, b) {
            (Slot::Reflectance, Bsdf::Diffuse(d)) => d.reflectance = t.eval(uv),
            (Slot::Kd, Bsdf::Phong(p)) => p.kd = t.eval(uv),
            (Slot::Ks, Bsdf::Phong(p)) => p.ks = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::Dielectric(d)) => d.specular_reflectance = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::Conductor(c)) => c.specular_reflectance = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::RoughConductor(c)) => c.specular_reflectance = t.eval(uv),
            (Slot::SpecularTransmittance, Bsdf::Dielectric(d)) => d.specular_transmittance = t.eval(uv),
            (Slot::DiffuseReflectance, Bsdf::Plastic(d)) => d.diffuse_reflectance = t.eval(uv),
            (Slot::DiffuseReflectance, Bsdf::RoughPlastic(d)) => d.diffuse_reflectance = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::Plastic(d)) => d.specular_reflectance = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::RoughPlastic(d)) => d.specular_reflectance = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::ThinDielectric(d)) => d.specular_reflectance = t.eval(uv),
            (Slot::SpecularTransmittance, Bsdf::ThinDielectric(d)) => d.specular_transmittance = t.eval(uv),
            (Slot::SpecularReflectance, Bsdf::RoughDielectric(d)) => d.specular_reflectance = t.eval(uv),
            (Slot::SpecularTransmittance, Bsdf::RoughDielectric(d)) => d.specular_transmittance = t.eval(uv),
            (Slot::Alpha | Slot::AlphaU | Slot::AlphaV, Bsdf::RoughConductor(RoughConductor { microfacet, .. }))
            | (Slot::Alpha | Slot::AlphaU | Slot::AlphaV, Bsdf::RoughDielectric(RoughDielectric { microfacet, .. })) => {
                let a = t.eval_1(uv);
                match self {
                    Slot::Alpha => (microfacet.alpha_u, microfacet.alpha_v) = (a, a),
                    Slot::AlphaU => microfacet.alpha_u = a,
                    _ => microfacet.alpha_v = a,
                }
            }
            (Slot::BaseColor, Bsdf::Principled(p)) => p.base_color = t.eval(uv),
            (Slot::BaseColor, Bsdf::PrincipledThin(p)) => p.base_color = t.eval(uv),
            (Slot::Roughness, Bsdf::Principled(p)) => p.roughness = t.eval_1(uv),
            (Slot::Roughness, Bsdf::PrincipledThin(p)) => p.roughness = t.eval_1(uv),
            (Slot::Metallic, Bsdf::Principled(p)) => p.metallic = t.eval_1(uv),
            _ => {}
        }
    }
}

/// Which sides of a surface scatter.
#[derive(Clone, Debug, PartialEq)]
pub enum Sides {
    /// The front only: the model's own convention (one-sided models are black behind).
    One,
    /// Both, alike: seen from behind, the model is evaluated with the surface turned over
    /// (Mitsuba's `twosided` with one BSDF).
    Both,
    /// Both, the back with its own material (`twosided` with two BSDFs).
    Back(Box<Material>),
}

/// A BSDF and the textures that drive some of its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The BSDF with every untextured parameter set (a textured one holds a placeholder).
    pub bsdf: Bsdf,
    pub textures: Vec<(Slot, Texture)>,
    pub sides: Sides,
}

impl Material {
    /// A material without textures.
    pub fn constant(bsdf: Bsdf) -> Material {
        Material { bsdf, textures: Vec::new(), sides: Sides::One }
    }

    /// The BSDF at `uv` for a viewer on the side `wo_z` gives (the local `z` of the direction
    /// to the viewer), and whether the surface must be turned over for it (two-sided
    /// materials seen from behind).
    #[inline]
    pub fn bsdf_facing(&self, uv: Vec2, wo_z: f32) -> (Bsdf, bool) {
        match &self.sides {
            Sides::Both if wo_z < 0.0 => (self.bsdf_at(uv), true),
            Sides::Back(back) if wo_z < 0.0 => (back.bsdf_at(uv), true),
            _ => (self.bsdf_at(uv), false),
        }
    }

    /// Whether a texture drives any parameter, on either side.
    pub fn is_textured(&self) -> bool {
        !self.textures.is_empty() || matches!(&self.sides, Sides::Back(b) if b.is_textured())
    }

    /// Whether the material's roughness differs along the surface's two tangents (a texture
    /// of `alpha_u` or `alpha_v`, or unequal values), on either side.
    pub fn is_anisotropic(&self) -> bool {
        let own = self.textures.iter().any(|(s, _)| matches!(s, Slot::AlphaU | Slot::AlphaV))
            || match &self.bsdf {
                Bsdf::RoughConductor(c) => c.microfacet.alpha_u != c.microfacet.alpha_v,
                Bsdf::RoughDielectric(c) => c.microfacet.alpha_u != c.microfacet.alpha_v,
                Bsdf::Principled(p) => p.anisotropic != 0.0,
                Bsdf::PrincipledThin(p) => p.anisotropic != 0.0,
                _ => false,
            };
        own || matches!(&self.sides, Sides::Back(b) if b.is_anisotropic())
    }

    /// The BSDF at a point with texture coordinates `uv`.
    #[inline]
    pub fn bsdf_at(&self, uv: Vec2) -> Bsdf {
        let mut b = self.bsdf;
        for (slot, t) in &self.textures {
            slot.apply(&mut b, t, uv);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{Diffuse, Distribution, Microfacet, Principled, PrincipledThin, RoughConductor};
    use crate::math::Rgb;
    use crate::texture::{Checkerboard, UvTransform};

    #[test]
    fn a_textured_parameter_takes_the_texture_value_and_the_rest_stay() {
        let check =
            Texture::Checkerboard(Checkerboard { color0: Rgb::splat(0.8), color1: Rgb::new(0.1, 0.2, 0.3), to_uv: UvTransform::IDENTITY });
        let m = Material {
            bsdf: Bsdf::Diffuse(Diffuse { reflectance: Rgb::BLACK }),
            textures: vec![(Slot::Reflectance, check.clone())],
            sides: Sides::One,
        };
        assert_eq!(m.bsdf_at(Vec2::new(0.1, 0.1)), Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.8) }));
        assert_eq!(m.bsdf_at(Vec2::new(0.6, 0.1)), Bsdf::Diffuse(Diffuse { reflectance: Rgb::new(0.1, 0.2, 0.3) }));
        let rough =
            RoughConductor { microfacet: Microfacet::isotropic(Distribution::Ggx, 0.3), ior: None, specular_reflectance: Rgb::splat(0.9) };
        let m = Material { bsdf: Bsdf::RoughConductor(rough), textures: vec![(Slot::Alpha, check)], sides: Sides::One };
        let Bsdf::RoughConductor(r) = m.bsdf_at(Vec2::new(0.6, 0.1)) else { panic!() };
        assert_eq!(r.specular_reflectance, Rgb::splat(0.9));
        assert!((r.microfacet.alpha_u - Rgb::new(0.1, 0.2, 0.3).luminance()).abs() < 1e-7);
        assert_eq!(r.microfacet.alpha_u, r.microfacet.alpha_v);
        assert_eq!(Material::constant(Bsdf::RoughConductor(rough)).bsdf_at(Vec2::ZERO), Bsdf::RoughConductor(rough));
    }

    #[test]
    fn the_principled_models_take_textured_colour_roughness_and_metal() {
        let check = |a: f32, b: f32| {
            Texture::Checkerboard(Checkerboard { color0: Rgb::splat(a), color1: Rgb::splat(b), to_uv: UvTransform::IDENTITY })
        };
        let textures = vec![(Slot::BaseColor, check(0.8, 0.1)), (Slot::Roughness, check(0.2, 0.9)), (Slot::Metallic, check(1.0, 0.0))];
        let m = Material { bsdf: Bsdf::Principled(Principled::default()), textures: textures.clone(), sides: Sides::One };
        let Bsdf::Principled(p) = m.bsdf_at(Vec2::new(0.6, 0.1)) else { panic!() };
        assert!(p.base_color == Rgb::splat(0.1) && (p.roughness - 0.9).abs() < 1e-6 && p.metallic.abs() < 1e-6, "{p:?}");
        let m = Material { bsdf: Bsdf::PrincipledThin(PrincipledThin::default()), textures, sides: Sides::One };
        let Bsdf::PrincipledThin(p) = m.bsdf_at(Vec2::new(0.1, 0.1)) else { panic!() };
        assert!(p.base_color == Rgb::splat(0.8) && (p.roughness - 0.2).abs() < 1e-6, "{p:?}");
    }
}
