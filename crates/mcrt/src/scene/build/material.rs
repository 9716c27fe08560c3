//! Materials: one entry of [`MATERIALS`] per BSDF model, its parameters and its
//! constructor. Adding a material is adding an entry here (and its model in `bsdf`).
//!
//! ```toml
//! [materials.gold]
//! type = "roughconductor"
//! alpha = 0.2
//! specular_reflectance = [1.0, 0.78, 0.34]
//! ```

use super::param::{build_one, Args, Default::Num, KindDef, Param, Rule, Ty, POSITIVE};
use crate::bsdf::{Bsdf, Dielectric, Diffuse, Mirror, Phong, RoughConductor};
use crate::error::Error;
use crate::math::Rgb;
use crate::scene::desc::Object;

/// A reflectance-like colour: each channel in `[0, 1]`.
const REFLECTANCE: Ty = Ty::Rgb(Some(1.0));
const ALPHA: Rule = Rule { ok: |a| (1e-4..=1.0).contains(&a), rule: "must be in [0.0001, 1]" };

/// Every material, in the order of [`Bsdf::NAMES`].
pub const MATERIALS: &[KindDef<Bsdf>] = &[
    KindDef {
        name: "diffuse",
        params: &[Param::new("reflectance", REFLECTANCE, Num(0.5))],
        build: |a, _| Ok(Bsdf::Diffuse(Diffuse { reflectance: a.rgb("reflectance") })),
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
        build: |a, _| Ok(Bsdf::Mirror(Mirror { reflectance: a.rgb("reflectance") })),
    },
    KindDef {
        name: "dielectric",
        params: &[
            Param::new("int_ior", Ty::Float(POSITIVE), Num(1.5)),
            Param::new("ext_ior", Ty::Float(POSITIVE), Num(1.0)),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
            Param::new("specular_transmittance", REFLECTANCE, Num(1.0)),
        ],
        build: |a, _| {
            Ok(Bsdf::Dielectric(Dielectric {
                int_ior: a.float("int_ior"),
                ext_ior: a.float("ext_ior"),
                specular_reflectance: a.rgb("specular_reflectance"),
                specular_transmittance: a.rgb("specular_transmittance"),
            }))
        },
    },
    KindDef {
        name: "roughconductor",
        params: &[Param::new("alpha", Ty::Float(ALPHA), Num(0.1)), Param::new("specular_reflectance", REFLECTANCE, Num(1.0))],
        build: |a, _| {
            Ok(Bsdf::RoughConductor(RoughConductor { alpha: a.float("alpha"), specular_reflectance: a.rgb("specular_reflectance") }))
        },
    },
];

/// Phong conserves energy: `kd + ks <= 1` in every channel.
fn phong(a: &Args, _: &mut ()) -> Result<Bsdf, Error> {
    let (kd, ks) = (a.rgb("kd"), a.rgb("ks"));
    let sum: Rgb = kd + ks;
    // a little slack for decimal inputs such as 0.7 + 0.3, inexact in binary
    if sum.max_component() > 1.0 + 1e-6 {
        let key = if a.given("ks").is_some() || a.given("kd").is_none() { "ks" } else { "kd" };
        return a.err(key, format!("kd + ks must be at most 1 in every channel (energy conservation), got kd + ks = {:?}", sum.to_array()));
    }
    Ok(Bsdf::Phong(Phong { kd, ks, exponent: a.float("exponent") }))
}

/// The material `obj` describes.
pub fn material(obj: &Object) -> Result<Bsdf, Error> {
    build_one(MATERIALS, obj, ("material", None, ""), &mut ())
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
