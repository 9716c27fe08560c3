//! The scene description: serde structs of the TOML scene format (docs/scene-format.md).
//!
//! These mirror the file one to one and keep each value's position in the file (`Spanned`),
//! so that [`super::build`] can name the line of any value it rejects. Values with several
//! accepted forms (colours, transforms) are kept as raw TOML values and parsed there.

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::{Spanned, Table, Value};

/// A whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    pub name: Option<String>,
    pub camera: Spanned<CameraDesc>,
    pub film: Option<Spanned<FilmDesc>>,
    pub sampler: Option<Spanned<SamplerDesc>>,
    /// `type` plus the integrator's options; validated by `integrator::IntegratorSpec`.
    pub integrator: Option<Spanned<Table>>,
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
    pub reflectance: Option<Spanned<Value>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeDesc {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub name: Option<String>,
    pub material: Option<Spanned<String>>,
    /// A 4x4 row-major matrix, or a list of `{translate}`, `{rotate}`, `{scale}` steps.
    pub to_world: Option<Spanned<Value>>,
    pub emitter: Option<Spanned<EmitterDesc>>,
    // sphere
    pub center: Option<Spanned<[f32; 3]>>,
    pub radius: Option<Spanned<f32>>,
    // obj
    pub file: Option<Spanned<String>>,
    // inline mesh
    pub vertices: Option<Spanned<Vec<[f32; 3]>>>,
    pub indices: Option<Spanned<Vec<[i64; 3]>>>,
    pub normals: Option<Spanned<Vec<[f32; 3]>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmitterDesc {
    #[serde(rename = "type")]
    pub kind: Option<Spanned<String>>,
    pub radiance: Spanned<Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    #[serde(rename = "type")]
    pub kind: Spanned<String>,
    pub position: Option<Spanned<[f32; 3]>>,
    pub intensity: Option<Spanned<Value>>,
}
