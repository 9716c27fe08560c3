//! Materials: one entry of [`MATERIALS`] per BSDF model, its parameters and its
//! constructor. Adding a material is adding an entry here (and its model in `bsdf`).
//! A colour parameter (and `roughconductor`'s `alpha`) may be a texture
//! ([`super::texture`]); it must keep to the parameter's bounds everywhere.
//!
//! ```toml
//! [materials.gold]
//! type = "roughconductor"
//! alpha = 0.2
//! specular_reflectance = [1.0, 0.78, 0.34]
//! ```

use super::param::{build_one, Args, Default::Num, KindDef, Param, Rule, Ty, POSITIVE};
use super::texture::{texture, TexCx};
use crate::bsdf::{Bsdf, Dielectric, Diffuse, Material, Mirror, Phong, RoughConductor, Slot};
use crate::error::Error;
use crate::math::Rgb;
use crate::scene::desc::Object;
use crate::texture::Texture;

/// A reflectance-like colour: each channel in `[0, 1]`, or a texture.
const REFLECTANCE: Ty = Ty::Tex(Some(1.0));
const ALPHA: Rule = Rule { ok: |a| (1e-4..=1.0).contains(&a), rule: "must be in [0.0001, 1]" };

/// Every material, in the order of [`Bsdf::NAMES`].
pub const MATERIALS: &[KindDef<Material, TexCx>] = &[
    KindDef {
        name: "diffuse",
        params: &[Param::new("reflectance", REFLECTANCE, Num(0.5))],
        build: |a, cx| {
            let mut t = Textured::new(a, cx);
            let reflectance = t.colour("reflectance", Slot::Reflectance)?;
            Ok(t.done(Bsdf::Diffuse(Diffuse { reflectance })))
        },
    },
    KindDef {
        name: "phong",
        params: &[
            Param::new("kd", REFLECTANCE, Num(0.5)),
            Param::new("ks", REFLECTANCE, Num(0.2)),
            Param::new("exponent", Ty::Float(POSITIVE), Num(30.0)),
        ],
        build: phong,
    },
    KindDef {
        name: "mirror",
        params: &[Param::new("reflectance", REFLECTANCE, Num(1.0))],
        build: |a, cx| {
            let mut t = Textured::new(a, cx);
            let reflectance = t.colour("reflectance", Slot::Reflectance)?;
            Ok(t.done(Bsdf::Mirror(Mirror { reflectance })))
        },
    },
    KindDef {
        name: "dielectric",
        params: &[
            Param::new("int_ior", Ty::Float(POSITIVE), Num(1.5)),
            Param::new("ext_ior", Ty::Float(POSITIVE), Num(1.0)),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
            Param::new("specular_transmittance", REFLECTANCE, Num(1.0)),
        ],
        build: |a, cx| {
            let mut t = Textured::new(a, cx);
            let specular_reflectance = t.colour("specular_reflectance", Slot::SpecularReflectance)?;
            let specular_transmittance = t.colour("specular_transmittance", Slot::SpecularTransmittance)?;
            Ok(t.done(Bsdf::Dielectric(Dielectric {
                int_ior: a.float("int_ior"),
                ext_ior: a.float("ext_ior"),
                specular_reflectance,
                specular_transmittance,
            })))
        },
    },
    KindDef {
        name: "roughconductor",
        params: &[Param::new("alpha", Ty::FloatTex(ALPHA), Num(0.1)), Param::new("specular_reflectance", REFLECTANCE, Num(1.0))],
        build: |a, cx| {
            let mut t = Textured::new(a, cx);
            let alpha = t.scalar("alpha", Slot::Alpha, ALPHA)?;
            let specular_reflectance = t.colour("specular_reflectance", Slot::SpecularReflectance)?;
            Ok(t.done(Bsdf::RoughConductor(RoughConductor { alpha, specular_reflectance })))
        },
    },
];

/// The textures of one material as its parameters are read.
struct Textured<'a, 'b> {
    a: &'a Args<'b>,
    cx: &'a mut TexCx,
    textures: Vec<(Slot, Texture)>,
}

impl<'a, 'b> Textured<'a, 'b> {
    fn new(a: &'a Args<'b>, cx: &'a mut TexCx) -> Self {
        Textured { a, cx, textures: Vec::new() }
    }

    /// The texture given for `name`, if one is.
    fn texture(&mut self, name: &str) -> Result<Option<Texture>, Error> {
        self.a.object(name).map(|o| texture(o, self.cx)).transpose()
    }

    /// A colour parameter: its constant value, or (for a texture) the greatest value of each
    /// channel, after checking that the texture stays within `[0, 1]`.
    fn colour(&mut self, name: &str, slot: Slot) -> Result<Rgb, Error> {
        let Some(t) = self.texture(name)? else { return Ok(self.a.rgb(name)) };
        let (lo, hi) = t.range();
        if !(lo >= 0.0 && hi <= 1.0) {
            return self.a.err(name, format!("a {} texture with values in [{lo}, {hi}]; a reflectance must stay in [0, 1]", t.kind()));
        }
        let max = t.max_rgb();
        self.textures.push((slot, t));
        Ok(max)
    }

    /// A scalar parameter that obeys `rule`: its value, or a texture's greatest luminance
    /// after checking that the rule holds for all of them.
    fn scalar(&mut self, name: &str, slot: Slot, rule: Rule) -> Result<f32, Error> {
        let Some(t) = self.texture(name)? else { return Ok(self.a.float(name)) };
        let (lo, hi) = t.range_1();
        if !((rule.ok)(lo) && (rule.ok)(hi)) {
            return self.a.err(name, format!("a {} texture whose luminance spans [{lo}, {hi}]: {}", t.kind(), rule.rule));
        }
        self.textures.push((slot, t));
        Ok(hi)
    }

    fn done(self, bsdf: Bsdf) -> Material {
        Material { bsdf, textures: self.textures }
    }
}

/// Phong conserves energy: `kd + ks <= 1` in every channel (for textures, their greatest
/// values).
fn phong(a: &Args, cx: &mut TexCx) -> Result<Material, Error> {
    let mut t = Textured::new(a, cx);
    let (kd, ks) = (t.colour("kd", Slot::Kd)?, t.colour("ks", Slot::Ks)?);
    let sum: Rgb = kd + ks;
    // a little slack for decimal inputs such as 0.7 + 0.3, inexact in binary
    if sum.max_component() > 1.0 + 1e-6 {
        let key = if a.given("ks").is_some() || a.given("kd").is_none() { "ks" } else { "kd" };
        return a.err(key, format!("kd + ks must be at most 1 in every channel (energy conservation), got kd + ks = {:?}", sum.to_array()));
    }
    Ok(t.done(Bsdf::Phong(Phong { kd, ks, exponent: a.float("exponent") })))
}

/// The material `obj` describes.
pub fn material(obj: &Object, cx: &mut TexCx) -> Result<Material, Error> {
    build_one(MATERIALS, obj, ("material", None, ""), cx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_lists_every_model_in_order() {
        let names: Vec<&str> = MATERIALS.iter().map(|k| k.name).collect();
        assert_eq!(names, Bsdf::NAMES);
    }
}
