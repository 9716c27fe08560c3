//! Materials: a BSDF whose parameters may be textures. The integrators never see a texture:
//! at a surface point, [`Material::bsdf_at`] looks every texture up at the point's texture
//! coordinates and returns the plain [`Bsdf`] of that point (pbrt-v4's split of materials
//! and BSDFs), so each model keeps its one contract and its tests.
//!
//! Around the model, a material may also be
//! - two-sided ([`Sides`], Mitsuba's `twosided`);
//! - a blend of two materials (Mitsuba's `blendbsdf`, [`Blend`]): at each scattering event one
//!   of the two is chosen, the second with the probability `weight`, and scatters alone
//!   (pbrt-v4's `MixMaterial` does the same). Since the light leaving a point is linear in
//!   its BSDF, the expected value of every estimator is that of the mixture
//!   `(1 - w) f₀ + w f₁`, while the [`Bsdf`] stays one plain model;
//! - partly transparent (Mitsuba's `mask`, [`Material::opacity`]): a ray stops at a point
//!   with the probability `opacity` and passes through unchanged otherwise, in the scene's
//!   intersection itself, so camera rays, scattered rays and shadow rays all see through
//!   (pbrt-v4's stochastic alpha). Mitsuba's `null` is opacity 0.

use super::{Bsdf, NormalMap, NormalSource, RoughConductor, RoughDielectric};
use crate::texture::{TexPoint, Texture};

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
    /// `principled`, `principledthin`: the other weights that Mitsuba lets a texture drive,
    /// scalars (the texture's luminance).
    Anisotropic,
    SpecTrans,
    SpecTint,
    Sheen,
    SheenTint,
    Flatness,
    /// `principled`: `clearcoat` and `clearcoat_gloss`.
    Clearcoat,
    ClearcoatGloss,
}

impl Slot {
    /// Sets the parameter of `b` to the texture's value at `uv`. (A slot the model does not
    /// have is left alone: the scene builder only pairs slots with their models.)
    #[inline]
    fn apply(self, b: &mut Bsdf, t: &Texture, at: &TexPoint) {
        match (self, b) {
            (Slot::Reflectance, Bsdf::Diffuse(d)) => d.reflectance = t.eval_at(at),
            (Slot::Kd, Bsdf::Phong(p)) => p.kd = t.eval_at(at),
            (Slot::Ks, Bsdf::Phong(p)) => p.ks = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::Dielectric(d)) => d.specular_reflectance = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::Conductor(c)) => c.specular_reflectance = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::RoughConductor(c)) => c.specular_reflectance = t.eval_at(at),
            (Slot::SpecularTransmittance, Bsdf::Dielectric(d)) => d.specular_transmittance = t.eval_at(at),
            (Slot::DiffuseReflectance, Bsdf::Plastic(d)) => d.diffuse_reflectance = t.eval_at(at),
            (Slot::DiffuseReflectance, Bsdf::RoughPlastic(d)) => d.diffuse_reflectance = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::Plastic(d)) => d.specular_reflectance = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::RoughPlastic(d)) => d.specular_reflectance = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::ThinDielectric(d)) => d.specular_reflectance = t.eval_at(at),
            (Slot::SpecularTransmittance, Bsdf::ThinDielectric(d)) => d.specular_transmittance = t.eval_at(at),
            (Slot::SpecularReflectance, Bsdf::RoughDielectric(d)) => d.specular_reflectance = t.eval_at(at),
            (Slot::SpecularTransmittance, Bsdf::RoughDielectric(d)) => d.specular_transmittance = t.eval_at(at),
            (Slot::Alpha | Slot::AlphaU | Slot::AlphaV, Bsdf::RoughConductor(RoughConductor { microfacet, .. }))
            | (Slot::Alpha | Slot::AlphaU | Slot::AlphaV, Bsdf::RoughDielectric(RoughDielectric { microfacet, .. })) => {
                let a = t.eval_1_at(at);
                match self {
                    Slot::Alpha => (microfacet.alpha_u, microfacet.alpha_v) = (a, a),
                    Slot::AlphaU => microfacet.alpha_u = a,
                    _ => microfacet.alpha_v = a,
                }
            }
            (Slot::BaseColor, Bsdf::Principled(p)) => p.base_color = t.eval_at(at),
            (Slot::BaseColor, Bsdf::PrincipledThin(p)) => p.base_color = t.eval_at(at),
            (slot, b) => {
                if let Some(w) = slot.principled_weight(b) {
                    *w = t.eval_1_at(at);
                }
            }
        }
    }
}

impl Slot {
    /// The scalar weight of a principled model that the slot drives, if it is one of them.
    #[inline]
    fn principled_weight(self, b: &mut Bsdf) -> Option<&mut f32> {
        Some(match (self, b) {
            (Slot::Roughness, Bsdf::Principled(p)) => &mut p.roughness,
            (Slot::Metallic, Bsdf::Principled(p)) => &mut p.metallic,
            (Slot::Anisotropic, Bsdf::Principled(p)) => &mut p.anisotropic,
            (Slot::SpecTrans, Bsdf::Principled(p)) => &mut p.spec_trans,
            (Slot::SpecTint, Bsdf::Principled(p)) => &mut p.spec_tint,
            (Slot::Sheen, Bsdf::Principled(p)) => &mut p.sheen,
            (Slot::SheenTint, Bsdf::Principled(p)) => &mut p.sheen_tint,
            (Slot::Flatness, Bsdf::Principled(p)) => &mut p.flatness,
            (Slot::Clearcoat, Bsdf::Principled(p)) => &mut p.clearcoat,
            (Slot::ClearcoatGloss, Bsdf::Principled(p)) => &mut p.clearcoat_gloss,
            (Slot::Roughness, Bsdf::PrincipledThin(p)) => &mut p.roughness,
            (Slot::Anisotropic, Bsdf::PrincipledThin(p)) => &mut p.anisotropic,
            (Slot::SpecTrans, Bsdf::PrincipledThin(p)) => &mut p.spec_trans,
            (Slot::SpecTint, Bsdf::PrincipledThin(p)) => &mut p.spec_tint,
            (Slot::Sheen, Bsdf::PrincipledThin(p)) => &mut p.sheen,
            (Slot::SheenTint, Bsdf::PrincipledThin(p)) => &mut p.sheen_tint,
            (Slot::Flatness, Bsdf::PrincipledThin(p)) => &mut p.flatness,
            _ => return None,
        })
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

/// Two materials and the probability of the second (Mitsuba's `blendbsdf`: `weight` is the
/// share of its second BSDF).
#[derive(Clone, Debug, PartialEq)]
pub struct Blend {
    /// The probability of `second` at a point: the texture's luminance, clamped to `[0, 1]`.
    pub weight: Texture,
    pub first: Material,
    pub second: Material,
}

/// A BSDF and the textures that drive some of its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The BSDF with every untextured parameter set (a textured one holds a placeholder; a
    /// blend holds its first material's).
    pub bsdf: Bsdf,
    pub textures: Vec<(Slot, Texture)>,
    pub sides: Sides,
    /// The probability that a ray stops at a point (the texture's luminance, clamped to
    /// `[0, 1]`); `None` for an opaque material.
    pub opacity: Option<Texture>,
    /// When set, the material is this blend of two others, and its own `bsdf` and `textures`
    /// are not used.
    pub blend: Option<Box<Blend>>,
    /// A normal map that tilts the shading frame (Mitsuba's `normalmap`).
    pub normal_map: Option<Box<NormalMap>>,
}

impl Blend {
    /// The material the blend's choice `u` takes at `uv` (module docs), for a viewer on the
    /// side `wo_z` of the surface as already turned (`flip`).
    #[inline(never)]
    fn choose(&self, at: &TexPoint, wo_z: f32, u: f32, flip: bool) -> (&Material, bool) {
        let w = self.weight.eval_1_at(at).clamp(0.0, 1.0);
        let (next, u) = if u < w { (&self.second, u / w) } else { (&self.first, (u - w) / (1.0 - w)) };
        let (leaf, again) = next.facing(at, wo_z, u.min(crate::math::ONE_BELOW));
        (leaf, flip != again)
    }
}

impl Material {
    /// A material without textures.
    pub fn constant(bsdf: Bsdf) -> Material {
        Material { bsdf, textures: Vec::new(), sides: Sides::One, opacity: None, blend: None, normal_map: None }
    }

    /// The blend of `first` and `second`, the second with the probability `weight`.
    pub fn blend(weight: Texture, first: Material, second: Material) -> Material {
        Material { blend: Some(Box::new(Blend { weight, first: first.clone(), second })), ..Material::constant(first.bsdf) }
    }

    /// The BSDF at `uv` for a viewer on the side `wo_z` gives (the local `z` of the direction
    /// to the viewer), and whether the surface must be turned over for it (two-sided
    /// materials seen from behind). `u ∈ [0, 1)` chooses between the materials of a blend.
    #[inline]
    pub fn bsdf_facing(&self, at: &TexPoint, wo_z: f32, u: f32) -> (Bsdf, bool) {
        let (m, flip) = self.facing(at, wo_z, u);
        (m.bsdf_at(at), flip)
    }

    /// The material that scatters at `uv` for a viewer on the side `wo_z` gives, and whether
    /// the surface must be turned over for it: the material itself, its back, or the one
    /// of a blend that `u ∈ [0, 1)` chooses.
    #[inline(always)]
    pub fn facing(&self, at: &TexPoint, wo_z: f32, u: f32) -> (&Material, bool) {
        let behind = wo_z < 0.0;
        let (m, flip) = match &self.sides {
            Sides::Both if behind => (self, true),
            Sides::Back(back) if behind => (&**back, true),
            _ => (self, false),
        };
        match &m.blend {
            None => (m, flip),
            Some(b) => b.choose(at, if flip { -wo_z } else { wo_z }, u, flip),
        }
    }

    /// The materials a blend may choose at `uv` for a viewer on the side `wo_z`, with their
    /// probabilities (one material with probability 1 when there is no blend), each as
    /// [`bsdf_facing`](Self::bsdf_facing) gives it. The expected value of a blend's BSDF is
    /// the sum of these, weighted.
    pub fn choices(&self, at: impl Into<TexPoint>, wo_z: f32) -> Vec<(f32, Bsdf, bool)> {
        let at = at.into();
        let (m, flip) = match &self.sides {
            Sides::Both if wo_z < 0.0 => (self, true),
            Sides::Back(back) if wo_z < 0.0 => (&**back, true),
            _ => (self, false),
        };
        let Some(b) = &m.blend else { return vec![(1.0, m.bsdf_at(&at), flip)] };
        let w = b.weight.eval_1_at(&at).clamp(0.0, 1.0);
        let z = if flip { -wo_z } else { wo_z };
        let scaled = |m: &Material, p: f32| m.choices(at, z).into_iter().map(move |(q, bsdf, f)| (p * q, bsdf, flip != f));
        scaled(&b.first, 1.0 - w).chain(scaled(&b.second, w)).filter(|c| c.0 > 0.0).collect()
    }

    /// Whether the material is a blend on either side (so that choosing its BSDF takes a
    /// random number).
    #[inline]
    pub fn blends(&self) -> bool {
        self.blend.is_some() || matches!(&self.sides, Sides::Back(b) if b.blend.is_some())
    }

    /// The probability that a ray stops at `uv` (1 for an opaque material).
    #[inline]
    pub fn opacity_at(&self, at: impl Into<TexPoint>) -> f32 {
        let at = at.into();
        self.opacity.as_ref().map_or(1.0, |t| t.eval_1_at(&at).clamp(0.0, 1.0))
    }

    /// Whether a texture drives any parameter, on either side or in either material of a
    /// blend.
    pub fn is_textured(&self) -> bool {
        let own = match &self.blend {
            Some(b) => !matches!(b.weight, Texture::Constant(_)) || b.first.is_textured() || b.second.is_textured(),
            None => !self.textures.is_empty(),
        };
        own || self.opacity.as_ref().is_some_and(|t| !matches!(t, Texture::Constant(_)))
            || self.normal_map.as_ref().is_some_and(|n| match &n.source {
                NormalSource::Map(t) | NormalSource::Bump { height: t, .. } => !matches!(t, Texture::Constant(_)),
            })
            || matches!(&self.sides, Sides::Back(b) if b.is_textured())
    }

    /// Whether a texture of the material reads mesh attributes (`mesh_attribute`), on either
    /// side or in either material of a blend.
    pub fn reads_attributes(&self) -> bool {
        let reads = |t: &Texture| matches!(t, Texture::Attribute(_));
        let own = match &self.blend {
            Some(b) => reads(&b.weight) || b.first.reads_attributes() || b.second.reads_attributes(),
            None => self.textures.iter().any(|(_, t)| reads(t)),
        };
        own || self.opacity.as_ref().is_some_and(reads) || matches!(&self.sides, Sides::Back(b) if b.reads_attributes())
    }

    /// Whether the material depends on the direction of the surface's tangents: roughness
    /// that differs along them (a texture of `alpha_u` or `alpha_v`, or unequal values), or
    /// a normal map, on either side or in either material of a blend.
    pub fn needs_tangent_frame(&self) -> bool {
        if self.normal_map.is_some() {
            return true;
        }
        if let Some(b) = &self.blend {
            return b.first.needs_tangent_frame()
                || b.second.needs_tangent_frame()
                || matches!(&self.sides, Sides::Back(b) if b.needs_tangent_frame());
        }
        let own = self.textures.iter().any(|(s, _)| matches!(s, Slot::AlphaU | Slot::AlphaV))
            || match &self.bsdf {
                Bsdf::RoughConductor(c) => c.microfacet.alpha_u != c.microfacet.alpha_v,
                Bsdf::RoughDielectric(c) => c.microfacet.alpha_u != c.microfacet.alpha_v,
                Bsdf::Principled(p) => p.anisotropic != 0.0,
                Bsdf::PrincipledThin(p) => p.anisotropic != 0.0,
                _ => false,
            };
        own || matches!(&self.sides, Sides::Back(b) if b.needs_tangent_frame())
    }

    /// The BSDF at a point (its texture coordinates, or a [`TexPoint`]). (The untextured case inlined: it
    /// is a copy into the caller's slot.)
    #[inline(always)]
    pub fn bsdf_at(&self, at: &TexPoint) -> Bsdf {
        if self.textures.is_empty() {
            self.bsdf
        } else {
            self.textured_bsdf_at(at)
        }
    }

    #[inline(never)]
    fn textured_bsdf_at(&self, at: &TexPoint) -> Bsdf {
        let mut b = self.bsdf;
        for (slot, t) in &self.textures {
            slot.apply(&mut b, t, at);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{Diffuse, Distribution, Microfacet, Principled, PrincipledThin, RoughConductor};
    use crate::math::{Rgb, Vec2};
    use crate::texture::{Checkerboard, UvTransform};

    #[test]
    fn a_textured_parameter_takes_the_texture_value_and_the_rest_stay() {
        let check =
            Texture::Checkerboard(Checkerboard { color0: Rgb::splat(0.8), color1: Rgb::new(0.1, 0.2, 0.3), to_uv: UvTransform::IDENTITY });
        let m = Material {
            bsdf: Bsdf::Diffuse(Diffuse { reflectance: Rgb::BLACK }),
            textures: vec![(Slot::Reflectance, check.clone())],
            ..Material::constant(Bsdf::Diffuse(Diffuse { reflectance: Rgb::BLACK }))
        };
        assert_eq!(m.bsdf_at(&Vec2::new(0.1, 0.1).into()), Bsdf::Diffuse(Diffuse { reflectance: Rgb::splat(0.8) }));
        assert_eq!(m.bsdf_at(&Vec2::new(0.6, 0.1).into()), Bsdf::Diffuse(Diffuse { reflectance: Rgb::new(0.1, 0.2, 0.3) }));
        let rough =
            RoughConductor { microfacet: Microfacet::isotropic(Distribution::Ggx, 0.3), ior: None, specular_reflectance: Rgb::splat(0.9) };
        let m = Material { textures: vec![(Slot::Alpha, check)], ..Material::constant(Bsdf::RoughConductor(rough)) };
        let Bsdf::RoughConductor(r) = m.bsdf_at(&Vec2::new(0.6, 0.1).into()) else { panic!() };
        assert_eq!(r.specular_reflectance, Rgb::splat(0.9));
        // a scalar checkerboard takes Mitsuba's swapped square: color0's mean where the colour is color1
        assert!((r.microfacet.alpha_u - 0.8).abs() < 1e-7);
        assert_eq!(r.microfacet.alpha_u, r.microfacet.alpha_v);
        assert_eq!(Material::constant(Bsdf::RoughConductor(rough)).bsdf_at(&Vec2::ZERO.into()), Bsdf::RoughConductor(rough));
    }

    #[test]
    fn the_principled_models_take_textured_colour_roughness_and_metal() {
        let check = |a: f32, b: f32| {
            Texture::Checkerboard(Checkerboard { color0: Rgb::splat(a), color1: Rgb::splat(b), to_uv: UvTransform::IDENTITY })
        };
        let textures = vec![(Slot::BaseColor, check(0.8, 0.1)), (Slot::Roughness, check(0.2, 0.9)), (Slot::Metallic, check(1.0, 0.0))];
        // scalars from a checkerboard take Mitsuba's swapped squares (texture::checkerboard)
        let m = Material { textures: textures.clone(), ..Material::constant(Bsdf::Principled(Principled::default())) };
        let Bsdf::Principled(p) = m.bsdf_at(&Vec2::new(0.6, 0.1).into()) else { panic!() };
        assert!(p.base_color == Rgb::splat(0.1) && (p.roughness - 0.2).abs() < 1e-6 && (p.metallic - 1.0).abs() < 1e-6, "{p:?}");
        let m = Material { textures, ..Material::constant(Bsdf::PrincipledThin(PrincipledThin::default())) };
        let Bsdf::PrincipledThin(p) = m.bsdf_at(&Vec2::new(0.1, 0.1).into()) else { panic!() };
        assert!(p.base_color == Rgb::splat(0.8) && (p.roughness - 0.9).abs() < 1e-6, "{p:?}");
    }

    /// Every other weight Mitsuba lets a texture drive takes its texture's scalar, each its
    /// own (distinct values, so that no slot writes another's field), on both models.
    #[test]
    fn the_principled_models_take_their_other_textured_weights() {
        let grey = |v: f32| Texture::Constant(Rgb::splat(v));
        let slots = [
            Slot::Anisotropic,
            Slot::SpecTrans,
            Slot::SpecTint,
            Slot::Sheen,
            Slot::SheenTint,
            Slot::Flatness,
            Slot::Clearcoat,
            Slot::ClearcoatGloss,
        ];
        let textures: Vec<_> = slots.iter().enumerate().map(|(i, &s)| (s, grey(0.1 * (i + 1) as f32))).collect();
        let at = Vec2::new(0.3, 0.7).into();
        let m = Material { textures: textures.clone(), ..Material::constant(Bsdf::Principled(Principled::default())) };
        let Bsdf::Principled(p) = m.bsdf_at(&at) else { panic!() };
        let got = [p.anisotropic, p.spec_trans, p.spec_tint, p.sheen, p.sheen_tint, p.flatness, p.clearcoat, p.clearcoat_gloss];
        for (i, g) in got.iter().enumerate() {
            assert!((g - 0.1 * (i + 1) as f32).abs() < 1e-6, "principled slot {:?}: {g}", slots[i]);
        }
        let m = Material { textures, ..Material::constant(Bsdf::PrincipledThin(PrincipledThin::default())) };
        let Bsdf::PrincipledThin(p) = m.bsdf_at(&at) else { panic!() };
        let got = [p.anisotropic, p.spec_trans, p.spec_tint, p.sheen, p.sheen_tint, p.flatness];
        for (i, g) in got.iter().enumerate() {
            assert!((g - 0.1 * (i + 1) as f32).abs() < 1e-6, "principledthin slot {:?}: {g}", slots[i]);
        }
    }
}
