//! Distribution ray tracing (Cook, Porter & Carpenter 1984): a recursive estimator that
//! branches into `branching` directions at every diffuse or glossy hit,
//!
//! `L(x→v) = L_e(x→v) + L_direct(x→v) + (1/n) Σ_{j=1..n} f_r cos θ_j / p(ω_j) · L_ind(x_j→x)`,
//!
//! with one light sample per hit for `L_direct` and `L_ind` the same estimator without the
//! emission term (emission reached by a branch is already counted by the light sample of
//! the hit it left from; after a delta bounce it is counted, since no light sample was taken
//! there). The recursion stops at `max_depth` path segments, the camera ray included: the
//! hit that ends segment `max_depth − 1` takes its light sample (the last segment, towards
//! the light) and branches no further, since all a further segment could bring is emission
//! that sample has counted; behind a delta BSDF there, which takes no light sample, segment
//! `max_depth` is still traced for the emission it reaches. The result is thus the series of
//! light transport truncated after `max_depth` segments (the bias the lecture names), the
//! same series that `path` estimates with the same `max_depth`, through mirrors and glass
//! too. A further bias comes, ad hoc, where the throughput of a branch falls below
//! `min_contribution` (always downwards). With branching factor `n` a camera ray spawns up to
//! `n + n² + … + n^(d−1)` rays: the summary's rays per sample shows the explosion.
//!
//! ```toml
//! [integrator]
//! type = "distribution"
//! branching = 4
//! max_depth = 3          # path segments including the camera ray (>= 1)
//! min_contribution = 0   # 0 = only max_depth ends a branch
//! light_selection = "uniform"
//! ```

use super::{lighting, IntegratorSpec, TraceStats};
use crate::bsdf::BsdfModel;
use crate::error::Error;
use crate::light::LightSelection;
use crate::math::{Ray, Rgb};
use crate::sampling::Sampler;
use crate::scene::Scene;
use serde::Deserialize;

/// Largest number of rays one camera sample may spawn (`Σ branching^k`).
pub const MAX_RAYS_PER_SAMPLE: f64 = 1e7;

#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DistributionOptions {
    pub branching: u32,
    pub max_depth: i64,
    pub min_contribution: f32,
    pub light_selection: LightSelection,
}

impl Default for DistributionOptions {
    fn default() -> Self {
        DistributionOptions { branching: 4, max_depth: 3, min_contribution: 0.0, light_selection: LightSelection::Uniform }
    }
}

#[derive(Clone, Debug)]
pub struct DistributionIntegrator {
    pub opt: DistributionOptions,
}

impl DistributionIntegrator {
    pub fn new(opt: DistributionOptions, spec: &IntegratorSpec) -> Result<Self, Error> {
        if opt.branching < 1 {
            return Err(spec.invalid("branching", "must be at least 1"));
        }
        if opt.max_depth < 1 {
            return Err(spec.invalid(
                "max_depth",
                format!("must be at least 1 (distribution ray tracing needs a finite depth), got {}", opt.max_depth),
            ));
        }
        let rays: f64 = (0..opt.max_depth).map(|k| (opt.branching as f64).powi(k as i32)).sum();
        if rays > MAX_RAYS_PER_SAMPLE {
            return Err(spec.invalid(
                "branching",
                format!(
                    "branching={} with max_depth={} spawns up to {rays:.3e} rays per camera sample; the limit is {MAX_RAYS_PER_SAMPLE:.0e}",
                    opt.branching, opt.max_depth
                ),
            ));
        }
        if !(opt.min_contribution.is_finite() && opt.min_contribution >= 0.0) {
            return Err(spec.invalid("min_contribution", format!("must be a non-negative number, got {}", opt.min_contribution)));
        }
        Ok(DistributionIntegrator { opt })
    }

    pub fn li(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> Rgb {
        self.radiance(scene, ray, 1, Rgb::WHITE, true, sampler, stats)
    }

    /// Radiance along `ray`, the `depth`-th segment of its path, whose throughput so far is
    /// `beta` (only used for `min_contribution`); `count_emission` after a camera ray or a
    /// delta bounce.
    #[allow(clippy::too_many_arguments)]
    fn radiance(
        &self,
        scene: &Scene,
        ray: Ray,
        depth: i64,
        beta: Rgb,
        count_emission: bool,
        sampler: &mut Sampler,
        stats: &mut TraceStats,
    ) -> Rgb {
        let hit = lighting::trace(scene, &ray, stats);
        let mut l = match lighting::emission(scene, &ray, hit.as_ref()) {
            Some(e) if count_emission => e.le,
            _ => Rgb::BLACK,
        };
        let Some(mut si) = hit else { return l };
        if depth >= self.opt.max_depth {
            return l;
        }
        let (bsdf, wo) = scene.scattering(&mut si, -ray.d);
        let bsdf = &bsdf;
        let delta = bsdf.is_delta();
        let vertex = depth as u32;
        if !delta {
            sampler.start_vertex(vertex);
            let no_mis = |_, _| 1.0;
            if let Some((est, _)) =
                lighting::estimate_light(scene, &si, bsdf, wo, self.opt.light_selection, 1, sampler, no_mis, Some(stats))
            {
                l += est.contribution;
            }
        }
        if depth + 1 >= self.opt.max_depth && !delta {
            // the next segment, the last one allowed, could only carry emission, which the light
            // sample has counted; behind a delta BSDF no light sample was taken, so that segment
            // is still traced for the emission it finds
            return l;
        }
        // a delta BSDF has one direction: no branching needed
        let n = if delta { 1 } else { self.opt.branching };
        let mut acc = Rgb::BLACK;
        for _ in 0..n {
            sampler.start_vertex(vertex);
            let (u_lobe, u) = lighting::bsdf_numbers(bsdf, sampler);
            let Some(bs) = bsdf.sample(wo, u_lobe, u) else { continue };
            let b = beta * bs.weight * (1.0 / n as f32);
            if b.max_component() < self.opt.min_contribution || b.is_black() {
                continue;
            }
            let wi = si.frame.to_world(bs.wi);
            let next = Ray::new(si.spawn_origin(wi), wi);
            acc += bs.weight * self.radiance(scene, next, depth + 1, b, bs.is_delta(), sampler, stats);
        }
        l + acc * (1.0 / n as f32)
    }
}
