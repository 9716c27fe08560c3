//! Irradiance at the first surface a camera ray hits: `E(x) = ∫_Ω L_i(x, ω) cos θ dω`, with
//! the normal turned towards the camera. Only emitted radiance is gathered (direct
//! irradiance), so the three strategies estimate the same integral:
//!
//! | `strategy` | density | estimator of one sample |
//! |---|---|---|
//! | `uniform` | `p(ω) = 1/(2π)` | `2π L_i(ω) cos θ` |
//! | `cosine` | `p(ω) = cos θ / π` | `π L_i(ω)` (zero variance under a constant sky) |
//! | `light` | `p_A(y) = 1/A` on a light chosen with `P(k)` | `L_e(y) cos θ cos θ_y / (|x−y|² P(k) p_A)` ·V |
//!
//! The pixel value is the mean over `samples` such estimates, in W/m² (not radiance: a
//! diffuse surface of albedo ρ would reflect `ρ E / π`). Point lights are found only by
//! `light` sampling; the other two strategies miss them (and say so in the docs, not by an
//! error: that is the lecture's point).
//!
//! ```toml
//! [integrator]
//! type = "irradiance"
//! strategy = "cosine"     # uniform | cosine | light
//! samples = 4
//! light_selection = "uniform"
//! ```

use super::{lighting, IntegratorSpec, TraceStats};
use crate::error::Error;
use crate::light::LightSelection;
use crate::math::{Frame, Ray, Rgb};
use crate::names::{name_table, serde_by_name};
use crate::sampling::{warp, Dim, Sampler};
use crate::scene::Scene;
use serde::Deserialize;
use std::f32::consts::PI;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum IrradianceStrategy {
    Uniform,
    #[default]
    Cosine,
    Light,
}

name_table!(IrradianceStrategy { Uniform => "uniform", Cosine => "cosine", Light => "light" });
serde_by_name!(IrradianceStrategy);

#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IrradianceOptions {
    pub strategy: IrradianceStrategy,
    /// Directions (or light points) per camera sample.
    pub samples: u32,
    pub light_selection: LightSelection,
}

impl Default for IrradianceOptions {
    fn default() -> Self {
        IrradianceOptions { strategy: IrradianceStrategy::Cosine, samples: 1, light_selection: LightSelection::Uniform }
    }
}

#[derive(Clone, Debug)]
pub struct IrradianceIntegrator {
    pub opt: IrradianceOptions,
}

impl IrradianceIntegrator {
    pub fn new(opt: IrradianceOptions, spec: &IntegratorSpec) -> Result<Self, Error> {
        if !(1..=1 << 16).contains(&opt.samples) {
            return Err(spec.invalid("samples", format!("must be in 1..=65536, got {}", opt.samples)));
        }
        Ok(IrradianceIntegrator { opt })
    }

    pub fn li(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> Rgb {
        stats.rays += 1;
        let Some(si) = scene.intersect(&ray) else { return Rgb::BLACK };
        // irradiance on the side facing the camera
        let n = if si.ng.dot(ray.d) > 0.0 { -si.ng } else { si.ng };
        let frame = Frame::from_normal(n);
        let mut e = Rgb::BLACK;
        for _ in 0..self.opt.samples {
            e += match self.opt.strategy {
                IrradianceStrategy::Uniform | IrradianceStrategy::Cosine => {
                    let u = sampler.get_2d(Dim::BsdfDir);
                    // the sample's weight cos θ / p(ω)
                    let (local, weight) = if self.opt.strategy == IrradianceStrategy::Uniform {
                        let w = warp::square_to_uniform_hemisphere(u);
                        (w, w.z * 2.0 * PI)
                    } else {
                        (warp::square_to_cosine_hemisphere(u), PI)
                    };
                    if local.z <= 0.0 {
                        continue;
                    }
                    let wi = frame.to_world(local);
                    let r = Ray::new(crate::math::offset_origin(si.p, n, wi), wi);
                    let emitted = lighting::trace_emission(scene, &r, stats);
                    match emitted {
                        Some(em) => em.le * weight,
                        None => Rgb::BLACK,
                    }
                }
                IrradianceStrategy::Light => {
                    let u = sampler.get_2d(Dim::Light);
                    match lighting::sample_direct(scene, &si, self.opt.light_selection, u, stats) {
                        Some(ds) => {
                            let cos = ds.wi.dot(n);
                            if cos > 0.0 {
                                ds.li * (cos / ds.pdf)
                            } else {
                                Rgb::BLACK
                            }
                        }
                        None => Rgb::BLACK,
                    }
                }
            };
        }
        e * (1.0 / self.opt.samples as f32)
    }
}
