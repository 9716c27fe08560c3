//! Materials: one entry of [`MATERIALS`] per BSDF model, its parameters and its
//! constructor. Adding a material is adding an entry here (and its model in `bsdf`).
//! A colour parameter (and the rough models' `alpha`, the principled models' `roughness` and
//! `metallic`) may be a texture
//! ([`super::texture`]); it must keep to the parameter's bounds everywhere.
//!
//! ```toml
//! [materials.gold]
//! type = "roughconductor"
//! alpha = 0.2
//! material = "Au"
//! ```

use super::param::{
    build_one, Args, Default::Absent, Default::Bool, Default::Name, Default::Num, Default::Required, KindDef, Param, Rule, Ty, ANY,
    NON_NEGATIVE, POSITIVE,
};
use super::texture::{texture, TexCx};
use crate::bsdf::fresnel::CONDUCTORS;
use crate::bsdf::plastic::specular_sampling_weight;
use crate::bsdf::{
    Bsdf, CoatingTable, ComplexIor, Conductor, Dielectric, Diffuse, Distribution, Material, Microfacet, NormalMap, NormalSource, Phong,
    Plastic, Principled, PrincipledThin, RoughConductor, RoughDielectric, RoughPlastic, Sides, Slot, ThinDielectric,
};
use crate::error::Error;
use crate::math::Rgb;
use crate::names::Named;
use crate::scene::desc::Object;
use crate::texture::Texture;

/// A reflectance-like colour: each channel in `[0, 1]`, or a texture.
const REFLECTANCE: Ty = Ty::Tex(Some(1.0));
const ALPHA: Rule = Rule { ok: |a| (1e-4..=1.0).contains(&a), rule: "must be in [0.0001, 1]" };
/// Weights and probabilities (the principled models' weights, a mask's opacity, a blend's weight).
const UNIT: Rule = Rule { ok: |a| (0.0..=1.0).contains(&a), rule: "must be in [0, 1]" };
const FINITE: Rule = Rule { ok: f32::is_finite, rule: "must be a finite number" };
const WEIGHT: Ty = Ty::Float(UNIT);
/// A weight that may be a texture (read as a scalar).
const WEIGHT_TEX: Ty = Ty::FloatTex(UNIT);
const RATE: Ty = Ty::Float(NON_NEGATIVE);

/// Every kind of material: one entry per model (and `twosided`), in the order messages list
/// them.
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
            let reflectance = t.colour("reflectance", Slot::SpecularReflectance)?;
            Ok(t.done(Bsdf::Conductor(Conductor::mirror(reflectance))))
        },
    },
    KindDef {
        name: "conductor",
        params: &[
            Param::new("material", Ty::Str, Absent),
            Param::new("eta", Ty::Rgb(None), Absent),
            Param::new("k", Ty::Rgb(None), Absent),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
        ],
        build: |a, cx| {
            let ior = complex_ior(a)?;
            let mut t = Textured::new(a, cx);
            let specular_reflectance = t.colour("specular_reflectance", Slot::SpecularReflectance)?;
            Ok(t.done(Bsdf::Conductor(Conductor { ior, specular_reflectance })))
        },
    },
    KindDef {
        name: "dielectric",
        params: DIELECTRIC,
        build: |a, cx| {
            let (t, int_ior, ext_ior, specular_reflectance, specular_transmittance) = interface(a, cx)?;
            Ok(t.done(Bsdf::Dielectric(Dielectric { int_ior, ext_ior, specular_reflectance, specular_transmittance })))
        },
    },
    KindDef {
        name: "thindielectric",
        params: DIELECTRIC,
        build: |a, cx| {
            let (t, int_ior, ext_ior, specular_reflectance, specular_transmittance) = interface(a, cx)?;
            Ok(t.done(Bsdf::ThinDielectric(ThinDielectric { int_ior, ext_ior, specular_reflectance, specular_transmittance })))
        },
    },
    KindDef {
        name: "roughconductor",
        params: &[
            Param::new("distribution", Ty::Name(Distribution::NAMES, "distribution"), Name("ggx")),
            Param::new("alpha", Ty::FloatTex(ALPHA), Num(0.1)),
            Param::new("alpha_u", Ty::FloatTex(ALPHA), Absent),
            Param::new("alpha_v", Ty::FloatTex(ALPHA), Absent),
            Param::new("sample_visible", Ty::Bool, Bool(true)),
            Param::new("material", Ty::Str, Absent),
            Param::new("eta", Ty::Rgb(None), Absent),
            Param::new("k", Ty::Rgb(None), Absent),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
        ],
        build: |a, cx| {
            let ior = complex_ior(a)?;
            let mut t = Textured::new(a, cx);
            let microfacet = t.microfacet()?;
            let specular_reflectance = t.colour("specular_reflectance", Slot::SpecularReflectance)?;
            Ok(t.done(Bsdf::RoughConductor(RoughConductor { microfacet, ior, specular_reflectance })))
        },
    },
    KindDef {
        name: "roughdielectric",
        params: &[
            Param::new("distribution", Ty::Name(Distribution::NAMES, "distribution"), Name("ggx")),
            Param::new("alpha", Ty::FloatTex(ALPHA), Num(0.1)),
            Param::new("alpha_u", Ty::FloatTex(ALPHA), Absent),
            Param::new("alpha_v", Ty::FloatTex(ALPHA), Absent),
            Param::new("sample_visible", Ty::Bool, Bool(true)),
            Param::new("int_ior", Ty::Ior, Num(1.5)),
            Param::new("ext_ior", Ty::Ior, Num(1.0)),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
            Param::new("specular_transmittance", REFLECTANCE, Num(1.0)),
        ],
        build: |a, cx| {
            let (int_ior, ext_ior) = (a.float("int_ior"), a.float("ext_ior"));
            if int_ior == ext_ior {
                return a.err("int_ior", "int_ior and ext_ior must differ (an interface that does not refract has no half vector)");
            }
            let mut t = Textured::new(a, cx);
            let microfacet = t.microfacet()?;
            let specular_reflectance = t.colour("specular_reflectance", Slot::SpecularReflectance)?;
            let specular_transmittance = t.colour("specular_transmittance", Slot::SpecularTransmittance)?;
            Ok(t.done(Bsdf::RoughDielectric(RoughDielectric {
                microfacet,
                int_ior,
                ext_ior,
                specular_reflectance,
                specular_transmittance,
            })))
        },
    },
    KindDef {
        name: "plastic",
        params: &[
            Param::new("diffuse_reflectance", REFLECTANCE, Num(0.5)),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
            Param::new("int_ior", Ty::Ior, Num(1.49)),
            Param::new("ext_ior", Ty::Ior, Num(1.0)),
            Param::new("nonlinear", Ty::Bool, Bool(false)),
        ],
        build: |a, cx| {
            let (t, c) = coating(a, cx)?;
            let (diffuse_reflectance, specular_reflectance, eta, nonlinear, specular_sampling_weight) = c;
            Ok(t.done(Bsdf::Plastic(Plastic { diffuse_reflectance, specular_reflectance, eta, nonlinear, specular_sampling_weight })))
        },
    },
    KindDef {
        name: "roughplastic",
        params: &[
            Param::new("distribution", Ty::Name(Distribution::NAMES, "distribution"), Name("ggx")),
            Param::new("alpha", Ty::Float(ALPHA), Num(0.1)),
            Param::new("sample_visible", Ty::Bool, Bool(true)),
            Param::new("diffuse_reflectance", REFLECTANCE, Num(0.5)),
            Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
            Param::new("int_ior", Ty::Ior, Num(1.49)),
            Param::new("ext_ior", Ty::Ior, Num(1.0)),
            Param::new("nonlinear", Ty::Bool, Bool(false)),
        ],
        build: |a, cx| {
            let (t, c) = coating(a, cx)?;
            let (diffuse_reflectance, specular_reflectance, eta, nonlinear, specular_sampling_weight) = c;
            let distribution = Distribution::from_name(a.name("distribution")).unwrap_or(Distribution::Ggx);
            let alpha = a.float("alpha");
            let microfacet = Microfacet { distribution, alpha_u: alpha, alpha_v: alpha, sample_visible: a.flag("sample_visible") };
            let table = CoatingTable::of(distribution, alpha, eta);
            Ok(t.done(Bsdf::RoughPlastic(RoughPlastic {
                microfacet,
                diffuse_reflectance,
                specular_reflectance,
                eta,
                nonlinear,
                specular_sampling_weight,
                table,
            })))
        },
    },
    KindDef {
        name: "principled",
        params: &[
            Param::new("base_color", REFLECTANCE, Num(0.5)),
            Param::new("roughness", Ty::FloatTex(UNIT), Num(0.5)),
            Param::new("anisotropic", WEIGHT_TEX, Num(0.0)),
            Param::new("metallic", Ty::FloatTex(UNIT), Num(0.0)),
            Param::new("spec_trans", WEIGHT_TEX, Num(0.0)),
            Param::new("eta", Ty::Ior, Absent),
            Param::new("specular", WEIGHT, Num(0.5)),
            Param::new("spec_tint", WEIGHT_TEX, Num(0.0)),
            Param::new("sheen", WEIGHT_TEX, Num(0.0)),
            Param::new("sheen_tint", WEIGHT_TEX, Num(0.0)),
            Param::new("flatness", WEIGHT_TEX, Num(0.0)),
            Param::new("clearcoat", WEIGHT_TEX, Num(0.0)),
            Param::new("clearcoat_gloss", WEIGHT_TEX, Num(0.0)),
            Param::new("diffuse_reflectance_sampling_rate", RATE, Num(1.0)),
            Param::new("main_specular_sampling_rate", RATE, Num(1.0)),
            Param::new("clearcoat_sampling_rate", RATE, Num(1.0)),
        ],
        build: |a, cx| {
            if a.given("eta").is_some() && a.given("specular").is_some() {
                return a.err("specular", "give `eta` or `specular`, not both");
            }
            let mut t = Textured::new(a, cx);
            let spec_trans = t.scalar("spec_trans", Slot::SpecTrans, UNIT)?;
            // the transmission lobe exists where `spec_trans` is a texture or not 0
            let transmission = spec_trans != 0.0 || a.object("spec_trans").is_some();
            let eta = Principled::eta_of(a.given("eta").map(|_| a.float("eta")), a.float("specular"), transmission);
            let base_color = t.colour("base_color", Slot::BaseColor)?;
            let roughness = t.scalar("roughness", Slot::Roughness, UNIT)?;
            let metallic = t.scalar("metallic", Slot::Metallic, UNIT)?;
            let bsdf = Bsdf::Principled(Principled {
                base_color,
                roughness,
                anisotropic: t.scalar("anisotropic", Slot::Anisotropic, UNIT)?,
                metallic,
                spec_trans,
                spec_tint: t.scalar("spec_tint", Slot::SpecTint, UNIT)?,
                sheen: t.scalar("sheen", Slot::Sheen, UNIT)?,
                sheen_tint: t.scalar("sheen_tint", Slot::SheenTint, UNIT)?,
                flatness: t.scalar("flatness", Slot::Flatness, UNIT)?,
                clearcoat: t.scalar("clearcoat", Slot::Clearcoat, UNIT)?,
                clearcoat_gloss: t.scalar("clearcoat_gloss", Slot::ClearcoatGloss, UNIT)?,
                eta,
                diffuse_sampling_rate: a.float("diffuse_reflectance_sampling_rate"),
                specular_sampling_rate: a.float("main_specular_sampling_rate"),
                clearcoat_sampling_rate: a.float("clearcoat_sampling_rate"),
                transmission,
            });
            Ok(t.done(bsdf))
        },
    },
    KindDef {
        name: "principledthin",
        params: &[
            Param::new("base_color", REFLECTANCE, Num(0.5)),
            Param::new("roughness", Ty::FloatTex(UNIT), Num(0.5)),
            Param::new("anisotropic", WEIGHT_TEX, Num(0.0)),
            Param::new("spec_trans", WEIGHT_TEX, Num(0.0)),
            Param::new("eta", Ty::Ior, Num(1.5)),
            Param::new("spec_tint", WEIGHT_TEX, Num(0.0)),
            Param::new("sheen", WEIGHT_TEX, Num(0.0)),
            Param::new("sheen_tint", WEIGHT_TEX, Num(0.0)),
            Param::new("flatness", WEIGHT_TEX, Num(0.0)),
            Param::new("diff_trans", Ty::Float(Rule { ok: |x| (0.0..=2.0).contains(&x), rule: "must be in [0, 2]" }), Num(0.0)),
            Param::new("specular_reflectance_sampling_rate", RATE, Num(1.0)),
            Param::new("specular_transmittance_sampling_rate", RATE, Num(1.0)),
            Param::new("diffuse_reflectance_sampling_rate", RATE, Num(1.0)),
            Param::new("diffuse_transmittance_sampling_rate", RATE, Num(1.0)),
        ],
        build: |a, cx| {
            let mut t = Textured::new(a, cx);
            let base_color = t.colour("base_color", Slot::BaseColor)?;
            let roughness = t.scalar("roughness", Slot::Roughness, UNIT)?;
            let bsdf = Bsdf::PrincipledThin(PrincipledThin {
                base_color,
                roughness,
                anisotropic: t.scalar("anisotropic", Slot::Anisotropic, UNIT)?,
                spec_trans: t.scalar("spec_trans", Slot::SpecTrans, UNIT)?,
                spec_tint: t.scalar("spec_tint", Slot::SpecTint, UNIT)?,
                sheen: t.scalar("sheen", Slot::Sheen, UNIT)?,
                sheen_tint: t.scalar("sheen_tint", Slot::SheenTint, UNIT)?,
                flatness: t.scalar("flatness", Slot::Flatness, UNIT)?,
                diff_trans: 0.5 * a.float("diff_trans"),
                eta: a.float("eta"),
                specular_reflectance_sampling_rate: a.float("specular_reflectance_sampling_rate"),
                specular_transmittance_sampling_rate: a.float("specular_transmittance_sampling_rate"),
                diffuse_reflectance_sampling_rate: a.float("diffuse_reflectance_sampling_rate"),
                diffuse_transmittance_sampling_rate: a.float("diffuse_transmittance_sampling_rate"),
            });
            Ok(t.done(bsdf))
        },
    },
    KindDef {
        name: "twosided",
        params: &[Param::new("bsdf", Ty::Object, Required), Param::new("back", Ty::Object, Absent)],
        build: |a, cx| {
            let side = |name: &str, cx: &mut TexCx| -> Result<Option<Material>, Error> {
                let Some(o) = a.object(name) else { return Ok(None) };
                let m = material(o, cx)?;
                if m.sides != Sides::One {
                    return a.err(name, "a two-sided material cannot hold another");
                }
                Ok(Some(m))
            };
            let mut front = side("bsdf", cx)?.expect("a required parameter");
            front.sides = match side("back", cx)? {
                Some(back) if back.opacity.is_some() => {
                    return a.err("back", "the back cannot be a mask: put the mask around the two-sided material")
                }
                Some(back) => Sides::Back(Box::new(back)),
                None => Sides::Both,
            };
            Ok(front)
        },
    },
    KindDef {
        name: "mask",
        params: &[Param::new("opacity", Ty::FloatTex(UNIT), Num(0.5)), Param::new("bsdf", Ty::Object, Required)],
        build: |a, cx| {
            let mut m = material(a.object("bsdf").expect("a required parameter"), cx)?;
            if m.opacity.is_some() {
                return a.err("bsdf", "a mask cannot hold another mask (or null)");
            }
            m.opacity = Some(scalar_texture(a, "opacity", cx)?);
            Ok(m)
        },
    },
    KindDef {
        name: "null",
        params: &[],
        build: |_, _| {
            Ok(Material {
                opacity: Some(Texture::Constant(Rgb::BLACK)),
                ..Material::constant(Bsdf::Diffuse(Diffuse { reflectance: Rgb::BLACK }))
            })
        },
    },
    KindDef {
        name: "blendbsdf",
        params: &[
            Param::new("weight", Ty::FloatTex(UNIT), Required),
            Param::new("bsdf_0", Ty::Object, Required),
            Param::new("bsdf_1", Ty::Object, Required),
        ],
        build: |a, cx| {
            let weight = scalar_texture(a, "weight", cx)?;
            let mut pair = Vec::new();
            for name in ["bsdf_0", "bsdf_1"] {
                let m = material(a.object(name).expect("a required parameter"), cx)?;
                if m.opacity.is_some() {
                    return a.err(name, "a blend cannot hold a mask (or null): put the mask around the blend");
                }
                pair.push(m);
            }
            let second = pair.pop().expect("two materials");
            Ok(Material::blend(weight, pair.pop().expect("two materials"), second))
        },
    },
    KindDef {
        name: "normalmap",
        params: &[
            Param::new("normalmap", Ty::Tex(Some(1.0)), Required),
            Param::new("bsdf", Ty::Object, Required),
            Param::new("flip_invalid_normals", Ty::Bool, Bool(true)),
            Param::new("use_shadowing_function", Ty::Bool, Bool(true)),
        ],
        build: |a, cx| {
            let m = material(a.object("bsdf").expect("a required parameter"), cx)?;
            let texture = match a.object("normalmap") {
                Some(o) => texture(o, cx)?,
                None => Texture::Constant(a.rgb("normalmap")),
            };
            no_attribute(a, "normalmap", &texture)?;
            tilted(a, m, NormalSource::Map(texture))
        },
    },
    KindDef {
        name: "bumpmap",
        params: &[
            Param::new("height", Ty::FloatTex(ANY), Required),
            Param::new("scale", Ty::Float(FINITE), Num(1.0)),
            Param::new("bsdf", Ty::Object, Required),
            Param::new("flip_invalid_normals", Ty::Bool, Bool(true)),
            Param::new("use_shadowing_function", Ty::Bool, Bool(true)),
        ],
        build: |a, cx| {
            let m = material(a.object("bsdf").expect("a required parameter"), cx)?;
            let height = scalar_texture(a, "height", cx)?;
            no_attribute(a, "height", &height)?;
            tilted(a, m, NormalSource::Bump { height, scale: a.float("scale") })
        },
    },
];

/// `m` under a normal or bump map from `source`, with the flags of `a`.
fn tilted(a: &Args, m: Material, source: NormalSource) -> Result<Material, Error> {
    let map = NormalMap {
        source,
        flip_invalid_normals: a.flag("flip_invalid_normals"),
        use_shadowing_function: a.flag("use_shadowing_function"),
    };
    match with_normal_map(m, &map) {
        Some(m) => Ok(m),
        None => a.err("bsdf", "a normal or bump map cannot hold another one"),
    }
}

/// `m` with the normal map `map` (on each material of a blend); `None` where one is there.
fn with_normal_map(mut m: Material, map: &NormalMap) -> Option<Material> {
    if m.normal_map.is_some() {
        return None;
    }
    if let Some(b) = m.blend.as_mut() {
        b.first = with_normal_map(b.first.clone(), map)?;
        b.second = with_normal_map(b.second.clone(), map)?;
        return Some(m);
    }
    m.normal_map = Some(Box::new(map.clone()));
    Some(m)
}

/// A scalar parameter that may be a texture, as a texture (a number as a constant one).
fn scalar_texture(a: &Args, name: &str, cx: &mut TexCx) -> Result<Texture, Error> {
    match a.object(name) {
        Some(o) => {
            let t = texture(o, cx)?;
            scalar_attribute(a, name, &t)?;
            Ok(t)
        }
        None => Ok(Texture::Constant(Rgb::splat(a.float(name)))),
    }
}

/// Refuses a `mesh_attribute` texture of three components for the scalar parameter `name`
/// (as Mitsuba: a colour is no number).
fn scalar_attribute(a: &Args, name: &str, t: &Texture) -> Result<(), Error> {
    match t {
        Texture::Attribute(x) if x.dim() != 1 => {
            a.err(name, format!("a scalar parameter reads a mesh attribute of one component, not {}", x.dim()))
        }
        _ => Ok(()),
    }
}

/// Refuses a `mesh_attribute` texture for a normal or bump map, which reads its texture
/// around the point in texture coordinates.
fn no_attribute(a: &Args, name: &str, t: &Texture) -> Result<(), Error> {
    match t {
        Texture::Attribute(_) => a.err(name, "a normal or bump map cannot read a mesh_attribute texture"),
        _ => Ok(()),
    }
}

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

    /// A colour parameter as [`colour`](Self::colour), and the mean of its channels (over the
    /// image, for a texture).
    fn colour_and_mean(&mut self, name: &str, slot: Slot) -> Result<(Rgb, f32), Error> {
        let c = self.colour(name, slot)?;
        let mean = match self.textures.last() {
            Some((s, t)) if *s == slot => t.mean().mean(),
            _ => c.mean(),
        };
        Ok((c, mean))
    }

    /// A scalar parameter that obeys `rule`: its value, or a texture's greatest luminance
    /// after checking that the rule holds for all of them.
    fn scalar(&mut self, name: &str, slot: Slot, rule: Rule) -> Result<f32, Error> {
        let Some(t) = self.texture(name)? else { return Ok(self.a.float(name)) };
        scalar_attribute(self.a, name, &t)?;
        let (lo, hi) = t.range_1();
        if !((rule.ok)(lo) && (rule.ok)(hi)) {
            return self.a.err(name, format!("a {} texture whose luminance spans [{lo}, {hi}]: {}", t.kind(), rule.rule));
        }
        self.textures.push((slot, t));
        Ok(hi)
    }

    /// The distribution of normals: `distribution`, `sample_visible`, and `alpha` or both of
    /// `alpha_u` and `alpha_v`.
    fn microfacet(&mut self) -> Result<Microfacet, Error> {
        let distribution = Distribution::from_name(self.a.name("distribution")).unwrap_or(Distribution::Ggx);
        let sample_visible = self.a.flag("sample_visible");
        let (alpha_u, alpha_v) = match (self.a.given("alpha_u").is_some(), self.a.given("alpha_v").is_some()) {
            (false, false) => {
                let a = self.scalar("alpha", Slot::Alpha, ALPHA)?;
                (a, a)
            }
            (true, true) if self.a.given("alpha").is_some() => {
                return self.a.err("alpha", "give `alpha` or `alpha_u` and `alpha_v`, not both")
            }
            (true, true) => (self.scalar("alpha_u", Slot::AlphaU, ALPHA)?, self.scalar("alpha_v", Slot::AlphaV, ALPHA)?),
            (u, _) => {
                let (given, missing) = if u { ("alpha_u", "alpha_v") } else { ("alpha_v", "alpha_u") };
                return self.a.err(given, format!("anisotropic roughness needs `{missing}` too"));
            }
        };
        Ok(Microfacet { distribution, alpha_u, alpha_v, sample_visible })
    }

    fn done(self, bsdf: Bsdf) -> Material {
        Material { textures: self.textures, ..Material::constant(bsdf) }
    }
}

/// The parameters of a smooth dielectric interface.
const DIELECTRIC: &[Param] = &[
    Param::new("int_ior", Ty::Ior, Num(1.5)),
    Param::new("ext_ior", Ty::Ior, Num(1.0)),
    Param::new("specular_reflectance", REFLECTANCE, Num(1.0)),
    Param::new("specular_transmittance", REFLECTANCE, Num(1.0)),
];

/// A dielectric interface's indices and tints (the textures read so far, then `int_ior`,
/// `ext_ior`, `specular_reflectance`, `specular_transmittance`).
fn interface<'a, 'b>(a: &'a Args<'b>, cx: &'a mut TexCx) -> Result<(Textured<'a, 'b>, f32, f32, Rgb, Rgb), Error> {
    let mut t = Textured::new(a, cx);
    let r = t.colour("specular_reflectance", Slot::SpecularReflectance)?;
    let tr = t.colour("specular_transmittance", Slot::SpecularTransmittance)?;
    Ok((t, a.float("int_ior"), a.float("ext_ior"), r, tr))
}

/// A plastic's base and coating: the diffuse and specular reflectances, `η`, `nonlinear`
/// and the specular sampling weight (from the reflectances' means, a texture's over its
/// image).
#[allow(clippy::type_complexity)]
fn coating<'a, 'b>(a: &'a Args<'b>, cx: &'a mut TexCx) -> Result<(Textured<'a, 'b>, (Rgb, Rgb, f32, bool, f32)), Error> {
    let mut t = Textured::new(a, cx);
    let (diffuse, d_mean) = t.colour_and_mean("diffuse_reflectance", Slot::DiffuseReflectance)?;
    let (specular, s_mean) = t.colour_and_mean("specular_reflectance", Slot::SpecularReflectance)?;
    let eta = a.float("int_ior") / a.float("ext_ior");
    Ok((t, (diffuse, specular, eta, a.flag("nonlinear"), specular_sampling_weight(d_mean, s_mean))))
}

/// A conductor's complex index: the named `material` (`none`, the default, is `F = 1`), or
/// `eta` and `k`.
fn complex_ior(a: &Args) -> Result<Option<ComplexIor>, Error> {
    let (eta, k) = (a.given("eta").is_some(), a.given("k").is_some());
    if let Some(name) = a.str("material") {
        if eta || k {
            return a.err(if eta { "eta" } else { "k" }, "give `material` or `eta` and `k`, not both");
        }
        if name == "none" {
            return Ok(None);
        }
        return match ComplexIor::named(name) {
            Some(ior) => Ok(Some(ior)),
            None => {
                let names: Vec<&str> = CONDUCTORS.iter().map(|c| c.0).collect();
                a.err("material", format!("unknown conductor `{name}`; known: none, {}", names.join(", ")))
            }
        };
    }
    match (eta, k) {
        (false, false) => Ok(None),
        (true, true) => Ok(Some(ComplexIor { eta: a.rgb("eta"), k: a.rgb("k") })),
        (true, false) => a.err("eta", "a complex index needs `k` too"),
        (false, true) => a.err("k", "a complex index needs `eta` too"),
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
