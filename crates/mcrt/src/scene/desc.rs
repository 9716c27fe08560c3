//! The scene description: serde structs of the TOML scene format (docs/scene-format.md).
//!
//! These mirror the file one to one and keep each value's position in the file (`Spanned`),
//! so that [`super::build`] can name the line of any value it rejects. Values with several
//! accepted forms (colours, transforms) are kept as raw TOML values and parsed there.

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::{Spanned, Value};

/// A whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    pub name: Option<String>,
    pub camera: Spanned<CameraDesc>,
    pub film: Option<Spanned<FilmDesc>>,
    pub sampler: Option<Spanned<SamplerDesc>>,
    /// `type` plus the integrator's options; validated by `integrator::IntegratorSpec`.
    /// Each value keeps its position so that an error can name the option's line.
    pub integrator: Option<Spanned<BTreeMap<String, Spanned<Value>>>>,
    #[serde(default)]
    pub materials: BTreeMap<String, Spanned<MaterialDesc>>,
    #[serde(default)]
    pub shapes: Vec<Spanned<ShapeDesc>>,
    #[serde(default)]
    pub lights: Vec<Spanned<LightDesc>>,
    /// Constant environment radiance (RGB or one number).
    pub background: Option<Spanned<Value>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDesc {
    #[serde(rename = "type")]
    pub kind: Option<Spanned<String>>,
    pub origin: Spanned<[f32; 3]>,
    pub target: Spanned<[f32; 3]>,
    pub up: Spanned<[f32; 3]>,
    /// Full field of view in degrees.
    pub fov: Spanned<f32>,
    pub fov_axis: Option<Spanned<String>>,
    pub near_clip: Option<Spanned<f32>>,
    pub far_clip: Option<Spanned<f32>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilmDesc {
    pub width: Spanned<i64>,
    pub height: Spanned<i64>,
    pub filter: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplerDesc {
    #[serde(rename = "type")]
    pub kind: Option<Spanned<String>>,
    pub spp: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialDesc {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    // diffuse, mirror (colour)
    pub reflectance: Option<Spanned<Value>>,
    // phong (colours, number)
    pub kd: Option<Spanned<Value>>,
    pub ks: Option<Spanned<Value>>,
    pub exponent: Option<Spanned<f32>>,
    // dielectric (numbers, colours)
    pub int_ior: Option<Spanned<f32>>,
    pub ext_ior: Option<Spanned<f32>>,
    pub specular_transmittance: Option<Spanned<Value>>,
    // dielectric, roughconductor (colour)
    pub specular_reflectance: Option<Spanned<Value>>,
    // roughconductor (number)
    pub alpha: Option<Spanned<f32>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeDesc {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub name: Option<String>,
    pub material: Option<Spanned<String>>,
    /// A 4x4 row-major matrix, or a list of `{translate}`, `{rotate}`, `{scale}` steps.
    pub to_world: Option<Spanned<ToWorldDesc>>,
    pub emitter: Option<Spanned<EmitterDesc>>,
    /// Turns the front side (normals, emission, one-sided BSDFs) inside out.
    pub flip_normals: Option<Spanned<bool>>,
    // sphere
    pub center: Option<Spanned<[f32; 3]>>,
    pub radius: Option<Spanned<f32>>,
    // obj
    pub file: Option<Spanned<String>>,
    // inline mesh
    pub vertices: Option<Spanned<Vec<Spanned<[f32; 3]>>>>,
    pub indices: Option<Spanned<Vec<Spanned<[i64; 3]>>>>,
    pub normals: Option<Spanned<Vec<Spanned<[f32; 3]>>>>,
}

/// The entries of `to_world` (matrix rows or steps, told apart by the builder), each with
/// its position. Anything but an array is rejected here, naming both accepted forms.
#[derive(Debug)]
pub struct ToWorldDesc(pub Vec<Spanned<Value>>);

impl<'de> Deserialize<'de> for ToWorldDesc {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Entries;
        impl<'de> serde::de::Visitor<'de> for Entries {
            type Value = ToWorldDesc;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a 4x4 matrix or a list of steps such as [{ translate = [x, y, z] }]")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<ToWorldDesc, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element()? {
                    v.push(x);
                }
                Ok(ToWorldDesc(v))
            }
        }
        d.deserialize_seq(Entries)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmitterDesc {
    #[serde(rename = "type")]
    pub kind: Option<Spanned<String>>,
    pub radiance: Spanned<Value>,
    /// `area` (default) or `solid_angle` (spheres only).
    pub sampling: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub position: Option<Spanned<[f32; 3]>>,
    pub intensity: Option<Spanned<Value>>,
}
