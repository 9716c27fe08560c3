//! **mcrt** — a Monte Carlo path tracer whose estimators follow a course on Monte Carlo
//! rendering, each switchable on any scene.
//!
//! # Conventions (used everywhere, tested where they can be)
//! - Colour is linear RGB, `f32` per channel ([`math::Rgb`]); the film accumulates in `f64`.
//! - Directions `wo`, `wi` point away from the surface; inside a BSDF they are in the local
//!   shading frame (z = normal). A pdf is per unit solid angle unless its name says `_area`;
//!   delta events carry a flag and never enter an MIS weight.
//! - [`bsdf::BsdfModel::eval`] returns `f_r` without the cosine.
//! - `max_depth` counts path segments including the camera ray (1 = emitters seen directly,
//!   2 = direct lighting only), as Mitsuba does; `-1` = unlimited.
//! - Scene units; angles in degrees in files, radians in code.
//! - Right-handed world; the image's x runs along `forward × up`, its top along `up`;
//!   pixel (0,0) is the top-left one.
//! - Random numbers of a sample depend on (seed, pixel, sample index) only, so images are
//!   bit-identical for any number of threads.
//!
//! # Map
//! [`math`], [`sampling`], [`geometry`], [`accel`] (the BVH), [`bsdf`], [`light`],
//! [`camera`], [`integrator`], [`film`], [`scene`] (format, loading, built-ins), [`image`],
//! [`render`] (the one render loop) and [`aov`] (albedo, normal, depth and the direct-MIS
//! split, in a second pass over the same samples). [`names`] holds the one name table of
//! each enum whose variants have names.

pub mod accel;
pub mod aov;
pub mod atomic;
pub mod bsdf;
pub mod camera;
pub mod checkpoint;
pub mod debug;
pub mod error;
pub mod film;
pub mod geometry;
pub mod image;
pub mod integrator;
pub mod layers;
pub mod light;
pub mod math;
pub mod mc;
pub mod memory;
pub mod names;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod texture;

pub use error::{Error, Result, Setting, Text};
pub use scene::Scene;
