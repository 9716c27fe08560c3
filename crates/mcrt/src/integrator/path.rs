//! Path tracing (Kajiya 1986): one path per sample, extended by sampling the BSDF.
//!
//! With throughput `β_0 = 1` and, at vertex `x_k`, a direction drawn from the BSDF with
//! weight `f cos θ / p`, the estimator is `L = Σ_k β_k L_k`, where the radiance `L_k`
//! gathered at vertex `k` depends on `lighting`:
//! - `implicit` — the lecture's pseudocode: emission is added when a path hits an emitter,
//!   `L_k = Le(x_k)`; nothing else. Point lights are never found this way.
//! - `nee` — next-event estimation: at every non-delta vertex one light sample,
//!   `L_k = f Le G V / (P(light) p_A)`, and emission hit by a BSDF-sampled ray counts only
//!   after a delta bounce (or on the camera ray), so no light is counted twice.
//! - `mis` — both, weighted by the heuristic (power, β = 2 by default, as Mitsuba):
//!   `w_light = h(p_light, p_bsdf)`, `w_bsdf = h(p_bsdf, p_light)`.
//!
//! Russian roulette from vertex `rr_depth` on: the path survives with probability `q` and
//! its throughput is divided by `q` (unbiased for any `q > 0`):
//! - `throughput`: `q = min(max(β) η², 0.95)` after the BSDF update (Mitsuba's rule);
//! - `reflectance`: `q = max(ρ(wo))` before sampling (ρ = the BSDF's albedo) — with ideal
//!   importance sampling the update `f cos/(p q)` is then exactly 1;
//! - `weight`: sample the direction first, `q = min(1, max(f cos θ / p))` — for when ρ cannot
//!   be computed; equal to `reflectance` under ideal sampling;
//! - `off`: no roulette (needs a finite `max_depth`).
//!
//! `max_depth` counts segments including the camera ray: 1 = emitters seen directly,
//! 2 = direct lighting, -1 = unlimited.
//!
//! ```toml
//! [integrator]
//! type = "path"
//! lighting = "mis"       # implicit | nee | mis
//! rr = "throughput"      # off | reflectance | weight | throughput
//! rr_depth = 5
//! max_depth = 8
//! heuristic = "power"    # average | balance | power | max
//! beta = 2.0
//! light_selection = "uniform"  # uniform | power
//! light_candidates = 1   # 0 or > 1: resampled light samples (lighting::estimate_light)
//! ```

use super::{lighting, IntegratorSpec, NoObserver, PathObserver, TraceStats};
use crate::bsdf::{BsdfModel, SurfaceBsdf};
use crate::error::Error;
use crate::geometry::SurfaceInteraction;
use crate::light::LightSelection;
use crate::math::{Ray, Rgb, Vec3};
use crate::names::{name_table, serde_by_name};
use crate::sampling::mis::Heuristic;
use crate::sampling::{Dim, Sampler};
use crate::scene::Scene;
use serde::Deserialize;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Lighting {
    Implicit,
    Nee,
    #[default]
    Mis,
}

name_table!(Lighting { Implicit => "implicit", Nee => "nee", Mis => "mis" });
serde_by_name!(Lighting);

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RrMode {
    Off,
    Reflectance,
    Weight,
    #[default]
    Throughput,
}

name_table!(RrMode { Off => "off", Reflectance => "reflectance", Weight => "weight", Throughput => "throughput" });
serde_by_name!(RrMode);

/// The options of `path` (see the module docs).
#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PathOptions {
    pub max_depth: i64,
    pub rr_depth: i64,
    pub lighting: Lighting,
    pub rr: RrMode,
    pub heuristic: Heuristic,
    pub beta: f32,
    pub light_selection: LightSelection,
    /// Candidates per light sample, resampled by their contribution (1: none; 0: one on
    /// each light; see
    /// [`lighting::estimate_light`]).
    pub light_candidates: u32,
    /// Do not show emitters seen directly by the camera.
    pub hide_emitters: bool,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions {
            max_depth: -1,
            rr_depth: 5,
            lighting: Lighting::Mis,
            rr: RrMode::Throughput,
            heuristic: Heuristic::Power,
            beta: 2.0,
            light_selection: LightSelection::Uniform,
            light_candidates: 1,
            hide_emitters: false,
        }
    }
}

#[derive(Clone, Debug)]
pub struct PathIntegrator {
    pub opt: PathOptions,
}

/// The scattering vertex a ray left from, for the MIS weight of the emission it finds.
#[derive(Clone, Copy)]
struct Prev {
    p: Vec3,
    pdf: f32,
    delta: bool,
}

impl PathIntegrator {
    pub fn new(opt: PathOptions, spec: &IntegratorSpec) -> Result<Self, Error> {
        if opt.max_depth < -1 || opt.max_depth == 0 {
            return Err(spec.invalid("max_depth", format!("must be -1 (unlimited) or at least 1, got {}", opt.max_depth)));
        }
        if opt.rr_depth < 1 {
            return Err(spec.invalid("rr_depth", format!("must be at least 1, got {}", opt.rr_depth)));
        }
        if opt.rr == RrMode::Off && opt.max_depth == -1 {
            return Err(spec.invalid("rr", "rr=off needs a finite max_depth (paths would never end)"));
        }
        if !(opt.beta.is_finite() && opt.beta > 0.0) {
            return Err(spec.invalid("beta", format!("must be a positive number, got {}", opt.beta)));
        }
        lighting::check_candidates(opt.light_candidates, spec)?;
        Ok(PathIntegrator { opt })
    }

    /// MIS weight of emission found by a BSDF-sampled ray from `prev`; `light_pdf` is the
    /// solid-angle density with which light sampling would have chosen the same direction.
    #[inline]
    fn emission_weight(&self, prev: Option<Prev>, light_pdf: impl FnOnce(&Prev) -> f32) -> f32 {
        match prev {
            None => {
                if self.opt.hide_emitters {
                    0.0
                } else {
                    1.0
                }
            }
            Some(p) if p.delta => 1.0,
            Some(p) => match self.opt.lighting {
                Lighting::Implicit => 1.0,
                Lighting::Nee => 0.0,
                Lighting::Mis => {
                    let pl = light_pdf(&p);
                    if pl > 0.0 {
                        self.opt.heuristic.weight2(p.pdf, pl, self.opt.beta)
                    } else {
                        1.0
                    }
                }
            },
        }
    }

    /// One light sample at `si`: `f Le |cos| w / (P(k) p_ω)`.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn sample_light<O: PathObserver>(
        &self,
        scene: &Scene,
        si: &SurfaceInteraction,
        bsdf: &SurfaceBsdf,
        wo: Vec3,
        sampler: &mut Sampler,
        stats: &mut TraceStats,
        obs: &mut O,
    ) -> Rgb {
        let o = &self.opt;
        // the MIS weight and the contribution come before the shadow ray: they do not depend
        // on it, and their arithmetic then overlaps with the traversal
        let mis = |p_light, p_bsdf| if o.lighting == Lighting::Nee { 1.0 } else { o.heuristic.weight2(p_light, p_bsdf, o.beta) };
        let Some((est, ds)) = lighting::estimate_light(scene, si, bsdf, wo, o.light_selection, o.light_candidates, sampler, mis, None)
        else {
            obs.no_light_sample();
            return Rgb::BLACK;
        };
        if est.contribution.is_black() {
            obs.light_sample(&ds, est.mis_weight, Rgb::BLACK);
            return Rgb::BLACK;
        }
        if !lighting::unoccluded(scene, si, &ds, stats) {
            obs.no_light_sample();
            return Rgb::BLACK;
        }
        obs.light_sample(&ds, est.mis_weight, est.contribution);
        est.contribution
    }

    #[inline(always)]
    pub fn li(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> Rgb {
        self.li_observed(scene, ray, sampler, stats, &mut NoObserver)
    }

    /// [`Self::li`], telling `obs` about every step of the path (`--debug-sample`).
    pub fn li_observed<O: PathObserver>(
        &self,
        scene: &Scene,
        mut ray: Ray,
        sampler: &mut Sampler,
        stats: &mut TraceStats,
        obs: &mut O,
    ) -> Rgb {
        let o = &self.opt;
        let mut l = Rgb::BLACK;
        let mut beta = Rgb::WHITE;
        let mut prev: Option<Prev> = None;
        let mut vertex: i64 = 0;
        let mut eta_scale = 1.0f32;
        loop {
            let mut hit = lighting::trace(scene, &ray, stats);
            if let Some(e) = lighting::emission(scene, &ray, hit.as_ref()) {
                let w = self.emission_weight(prev, |p| lighting::light_pdf(scene, o.light_selection, p.p, ray.d, &e));
                l += beta * e.le * w;
                obs.emission(&e, w, beta);
            }
            // the hit where it is, not a copy
            let Some(si) = hit.as_mut() else {
                obs.end("the ray leaves the scene");
                break;
            };
            vertex += 1;
            sampler.start_vertex(vertex as u32);
            obs.vertex(vertex, si);
            let wo_world = -ray.d;
            if o.max_depth >= 0 && vertex >= o.max_depth {
                obs.end("max_depth reached");
                break;
            }
            let n_before = si.frame.n;
            let (bsdf, wo) = scene.scattering(si, wo_world);
            let bsdf = &bsdf;
            obs.scattering(bsdf, wo, si.frame.n != n_before);
            // The continuation is sampled before the light: the two are independent, and the
            // sampling arithmetic then overlaps with the shadow ray's traversal.
            let (u_lobe, u) = lighting::bsdf_numbers(bsdf, sampler);
            let bs = bsdf.sample(wo, u_lobe, u);
            if o.lighting != Lighting::Implicit && !bsdf.is_delta() {
                l += beta * self.sample_light(scene, si, bsdf, wo, sampler, stats, obs);
            }
            let roulette = o.rr != RrMode::Off && vertex >= o.rr_depth;
            let mut q = 1.0f32;
            if roulette && o.rr == RrMode::Reflectance {
                q = bsdf.albedo(wo).max_component().min(1.0);
                if sampler.get_1d(Dim::Roulette) >= q {
                    obs.end("Russian roulette");
                    break;
                }
            }
            let Some(bs) = bs else {
                obs.end("the BSDF gave no sample");
                break;
            };
            eta_scale *= bs.eta;
            if roulette {
                match o.rr {
                    RrMode::Weight => q = bs.weight.max_component().min(1.0),
                    RrMode::Throughput => q = ((beta * bs.weight).max_component() * eta_scale * eta_scale).min(0.95),
                    _ => {}
                }
                if o.rr != RrMode::Reflectance && sampler.get_1d(Dim::Roulette) >= q {
                    obs.end("Russian roulette");
                    break;
                }
            }
            beta *= bs.weight * (1.0 / q);
            obs.bsdf_sample(&bs, q, beta);
            if beta.is_black() {
                obs.end("zero throughput");
                break;
            }
            let wi = si.frame.to_world(bs.wi);
            prev = Some(Prev { p: si.p, pdf: bs.pdf, delta: bs.is_delta() });
            ray = Ray::new(si.spawn_origin(wi), wi);
        }
        l
    }
}
