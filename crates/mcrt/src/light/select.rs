//! Light selection: which light a light-sampling step samples, with probability `P(k)`.
//! The estimator divides by `P(k)` as well as by the light's own pdf.
//!
//! ```toml
//! [integrator]
//! light_selection = "uniform"   # or "power": P(k) proportional to the light's flux
//! ```

use super::Light;
use crate::names::{name_table, serde_by_name};
use crate::sampling::Distribution1D;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LightSelection {
    #[default]
    Uniform,
    Power,
}

name_table!(LightSelection { Uniform => "uniform", Power => "power" });
serde_by_name!(LightSelection);

/// A discrete distribution over the scene's lights.
#[derive(Clone, Debug)]
pub struct LightSelector {
    dist: Option<Distribution1D>,
}

impl LightSelector {
    pub fn new(lights: &[Light], how: LightSelection, scene_radius: f32) -> Self {
        let weights: Vec<f32> = match how {
            LightSelection::Uniform => vec![1.0; lights.len()],
            LightSelection::Power => lights.iter().map(|l| l.power(scene_radius).max(0.0)).collect(),
        };
        let dist = Distribution1D::new(&weights).or_else(|| Distribution1D::new(&vec![1.0; lights.len()]));
        LightSelector { dist }
    }

    /// `(light index, probability, u rescaled)`, or `None` when the scene has no lights.
    #[inline(always)]
    pub fn sample(&self, u: f32) -> Option<(usize, f32, f32)> {
        match &self.dist {
            // one light (the common case): no search
            Some(d) if d.len() == 1 => Some((0, d.pmf(0), u)),
            Some(d) => Some(d.sample(u)),
            None => None,
        }
    }

    #[inline]
    pub fn pmf(&self, light: usize) -> f32 {
        self.dist.as_ref().map_or(0.0, |d| d.pmf(light))
    }
}
