//! Direct illumination with a general BRDF: `L(x→v) = L_e(x→v) + ∫_Ω f_r(ω, v) L_e(ω) cos θ dω`,
//! where `L_e(ω)` is the radiance emitted by the first surface (or the environment) seen in
//! direction ω. Estimators of the integral, by `strategy`:
//!
//! | `strategy` | technique | one sample |
//! |---|---|---|
//! | `uniform` | directions uniform on the hemisphere, `p = 1/(2π)` | `f L_e cos θ / p` |
//! | `cosine` | cosine-weighted directions, `p = cos θ / π` | `π f L_e` |
//! | `bsdf` | the BSDF's own sampling | `weight · L_e` |
//! | `light` | a light chosen with `P(k)`, a point on it by area | `f L_e cos θ cos θ_y V / (|x−y|² P(k) p_A)` |
//! | `mis` | `light_samples = n` light and `bsdf_samples = m` BSDF samples combined | see below |
//!
//! The first three and `light` average `light_samples` (or `bsdf_samples` for the
//! directional ones) samples. **Multiple importance sampling** (Veach & Guibas 1995), with
//! `q_l = n p_light(ω)`, `q_b = m p_bsdf(ω)` and `w_t = h(q_t; q_l, q_b)` from the
//! `heuristic` (average, balance, power with `beta`, max; `sampling::mis`):
//! - `mis = "multi"`: `F = (1/n) Σ_j w_l f L_e cos/p_light + (1/m) Σ_k w_b f L_e cos/p_bsdf`;
//! - `mis = "one"`: the one-sample model: each of the `n + m` samples picks the light technique
//!   with probability `c_l = n/(n+m)` (else the BSDF), and contributes
//!   `w_t f L_e cos / (c_t p_t)`, averaged over the `n + m` samples.
//!
//! Delta lights are reached only by light sampling and delta BSDFs only by BSDF sampling;
//! both get weight 1. Every strategy is unbiased; they differ in variance.
//!
//! ```toml
//! [integrator]
//! type = "direct"
//! strategy = "mis"        # uniform | cosine | bsdf | light | mis
//! light_samples = 1
//! bsdf_samples = 1
//! heuristic = "balance"   # average | balance | power | max
//! beta = 2.0
//! mis = "multi"           # multi | one
//! light_selection = "uniform"
//! light_candidates = 1    # 0 or > 1: resampled light samples (lighting::estimate_light)
//! ```

use super::lighting::{self, LightEstimate};
use super::{IntegratorSpec, TraceStats};
use crate::bsdf::{BsdfModel, SurfaceBsdf};
use crate::error::Error;
use crate::geometry::SurfaceInteraction;
use crate::light::LightSelection;
use crate::math::{Ray, Rgb, Vec3};
use crate::names::{name_table, serde_by_name};
use crate::sampling::mis::Heuristic;
use crate::sampling::{warp, Dim, Sampler};
use crate::scene::Scene;
use serde::Deserialize;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DirectStrategy {
    Uniform,
    Cosine,
    Bsdf,
    Light,
    #[default]
    Mis,
}

name_table!(DirectStrategy { Uniform => "uniform", Cosine => "cosine", Bsdf => "bsdf", Light => "light", Mis => "mis" });
serde_by_name!(DirectStrategy);

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MisModel {
    #[default]
    Multi,
    One,
}

name_table!(MisModel { Multi => "multi", One => "one" });
serde_by_name!(MisModel);

#[derive(Clone, Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DirectOptions {
    pub strategy: DirectStrategy,
    pub light_samples: u32,
    pub bsdf_samples: u32,
    pub heuristic: Heuristic,
    pub beta: f32,
    pub mis: MisModel,
    pub light_selection: LightSelection,
    /// Candidates per light sample, resampled by their contribution (1: none; 0: one on
    /// each light; see
    /// [`lighting::estimate_light`]).
    pub light_candidates: u32,
    pub hide_emitters: bool,
}

impl Default for DirectOptions {
    fn default() -> Self {
        DirectOptions {
            strategy: DirectStrategy::Mis,
            light_samples: 1,
            bsdf_samples: 1,
            heuristic: Heuristic::Balance,
            beta: 2.0,
            mis: MisModel::Multi,
            light_selection: LightSelection::Uniform,
            light_candidates: 1,
            hide_emitters: false,
        }
    }
}

#[derive(Clone, Debug)]
pub struct DirectIntegrator {
    pub opt: DirectOptions,
}

/// Which technique drew a sample.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Technique {
    Light,
    Bsdf,
}

/// A directional sample (uniform, cosine or BSDF) that found emission.
#[derive(Clone, Copy)]
struct DirectionSample {
    /// `f · Le · |cos θ| / p_dir`: the sample's weight times the emission it found.
    contribution: Rgb,
    /// Solid-angle density with which light sampling would have drawn the same direction
    /// (with the choice probability); 0 after a delta BSDF, whose directions it cannot reach.
    light_pdf: f32,
    /// Density of the direction under the technique that drew it (for a delta BSDF: the
    /// probability of its lobe).
    dir_pdf: f32,
    /// The direction came from a delta lobe: it takes no MIS weight.
    is_delta: bool,
}

/// `(1/count) Σ weigh(s)` over `count` samples `s` drawn by `draw` (a sample that finds
/// nothing adds nothing).
#[inline(always)]
fn average<S>(count: u32, mut draw: impl FnMut() -> Option<S>, weigh: impl Fn(&S) -> Rgb) -> Rgb {
    let mut acc = Rgb::BLACK;
    for _ in 0..count {
        if let Some(s) = draw() {
            acc += weigh(&s);
        }
    }
    acc * (1.0 / count as f32)
}

/// What the estimator accumulates into: a plain sum ([`Rgb`]) or the split
/// `(light, bsdf)` of [`DirectIntegrator::li_split`].
trait Parts: Copy {
    const ZERO: Self;
    /// Emission seen directly along the camera ray.
    fn emitted(le: Rgb) -> Self;
    /// A contribution of light sampling.
    fn light(c: Rgb) -> Self;
    /// A contribution of directional (BSDF, uniform, cosine) sampling.
    fn bsdf(c: Rgb) -> Self;
    fn add(self, o: Self) -> Self;
    fn scale(self, s: f32) -> Self;
}

impl Parts for Rgb {
    const ZERO: Self = Rgb::BLACK;
    #[inline(always)]
    fn emitted(le: Rgb) -> Self {
        le
    }
    #[inline(always)]
    fn light(c: Rgb) -> Self {
        c
    }
    #[inline(always)]
    fn bsdf(c: Rgb) -> Self {
        c
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline(always)]
    fn scale(self, s: f32) -> Self {
        self * s
    }
}

impl Parts for (Rgb, Rgb) {
    const ZERO: Self = (Rgb::BLACK, Rgb::BLACK);
    #[inline(always)]
    fn emitted(le: Rgb) -> Self {
        (Rgb::BLACK, le)
    }
    #[inline(always)]
    fn light(c: Rgb) -> Self {
        (c, Rgb::BLACK)
    }
    #[inline(always)]
    fn bsdf(c: Rgb) -> Self {
        (Rgb::BLACK, c)
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        (self.0 + o.0, self.1 + o.1)
    }
    #[inline(always)]
    fn scale(self, s: f32) -> Self {
        (self.0 * s, self.1 * s)
    }
}

impl DirectIntegrator {
    pub fn new(opt: DirectOptions, spec: &IntegratorSpec) -> Result<Self, Error> {
        let (n, m) = (opt.light_samples, opt.bsdf_samples);
        if n > 1 << 16 || m > 1 << 16 {
            return Err(spec.invalid("light_samples", "light_samples and bsdf_samples must be at most 65536"));
        }
        match opt.strategy {
            DirectStrategy::Mis if n == 0 && m == 0 => {
                return Err(spec.invalid("light_samples", "mis needs light_samples + bsdf_samples > 0"))
            }
            DirectStrategy::Light if n == 0 => return Err(spec.invalid("light_samples", "strategy=light needs light_samples >= 1")),
            DirectStrategy::Uniform | DirectStrategy::Cosine | DirectStrategy::Bsdf if m == 0 => {
                return Err(spec.invalid("bsdf_samples", "this strategy draws bsdf_samples directions; it must be >= 1"))
            }
            _ => {}
        }
        if !(opt.beta.is_finite() && opt.beta > 0.0) {
            return Err(spec.invalid("beta", format!("must be a positive number, got {}", opt.beta)));
        }
        lighting::check_candidates(opt.light_candidates, spec)?;
        Ok(DirectIntegrator { opt })
    }

    /// MIS weight of a sample of technique `t` with densities `p_light`, `p_bsdf`.
    #[inline]
    fn mis_weight(&self, t: Technique, p_light: f32, p_bsdf: f32) -> f32 {
        let ql = self.opt.light_samples as f32 * p_light;
        let qb = self.opt.bsdf_samples as f32 * p_bsdf;
        match t {
            Technique::Light => self.opt.heuristic.weight2(ql, qb, self.opt.beta),
            Technique::Bsdf => self.opt.heuristic.weight2(qb, ql, self.opt.beta),
        }
    }

    /// A light sample that reaches `si`, unweighted; `None` when none does. Kept out of line:
    /// inlined into the loops of [`Self::estimate`] it made `strategy=mis` run 1% more
    /// instructions (callgrind, cornell).
    #[inline(never)]
    fn light_sample(
        &self,
        scene: &Scene,
        si: &SurfaceInteraction,
        bsdf: &SurfaceBsdf,
        wo: Vec3,
        sampler: &mut Sampler,
        stats: &mut TraceStats,
    ) -> Option<LightEstimate> {
        // unweighted: the estimator applies its MIS weight to the contribution
        let no_mis = |_, _| 1.0;
        lighting::estimate_light(scene, si, bsdf, wo, self.opt.light_selection, self.opt.light_candidates, sampler, no_mis, Some(stats))
            .map(|(est, _)| est)
    }

    /// A directional sample (uniform, cosine or BSDF) and the emission it finds; `None` when
    /// it finds none.
    #[inline]
    fn direction_sample(
        &self,
        scene: &Scene,
        si: &SurfaceInteraction,
        bsdf: &SurfaceBsdf,
        wo: Vec3,
        sampler: &mut Sampler,
        stats: &mut TraceStats,
    ) -> Option<DirectionSample> {
        let (u_lobe, u) = lighting::bsdf_numbers(bsdf, sampler);
        let (wi_local, weight, pdf, delta) = match self.opt.strategy {
            DirectStrategy::Uniform | DirectStrategy::Cosine => {
                let (w, pdf) = if self.opt.strategy == DirectStrategy::Uniform {
                    let w = warp::square_to_uniform_hemisphere(u);
                    (w, warp::uniform_hemisphere_pdf(w))
                } else {
                    let w = warp::square_to_cosine_hemisphere(u);
                    (w, warp::cosine_hemisphere_pdf(w))
                };
                if pdf <= 0.0 {
                    return None;
                }
                (w, bsdf.eval(wo, w) * (w.z / pdf), pdf, false)
            }
            _ => {
                let bs = bsdf.sample(wo, u_lobe, u)?;
                (bs.wi, bs.weight, bs.pdf, bs.is_delta())
            }
        };
        if weight.is_black() {
            return None;
        }
        let wi = si.frame.to_world(wi_local);
        let ray = Ray::new(si.spawn_origin(wi), wi);
        let emitted = lighting::trace_emission(scene, &ray, stats);
        let e = emitted?;
        let light_pdf = if delta { 0.0 } else { lighting::light_pdf(scene, self.opt.light_selection, si.p, wi, &e) };
        Some(DirectionSample { contribution: weight * e.le, light_pdf, dir_pdf: pdf, is_delta: delta })
    }

    /// The MIS weight of a light sample (1 for a delta light: a weight of exactly 1 leaves the
    /// contribution's bits unchanged).
    #[inline(always)]
    fn light_weight(&self, est: &LightEstimate) -> f32 {
        if est.is_delta {
            1.0
        } else {
            self.mis_weight(Technique::Light, est.light_pdf, est.bsdf_pdf)
        }
    }

    /// The MIS weight of a directional sample: 1 after a delta BSDF, without light samples,
    /// or at a point the light technique cannot produce.
    #[inline(always)]
    fn direction_weight(&self, ds: &DirectionSample) -> f32 {
        if ds.is_delta || self.opt.light_samples == 0 || ds.light_pdf == 0.0 {
            1.0
        } else {
            self.mis_weight(Technique::Bsdf, ds.light_pdf, ds.dir_pdf)
        }
    }

    /// One sample of the estimator of the module docs.
    pub fn li(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> Rgb {
        self.estimate::<Rgb>(scene, ray, sampler, stats)
    }

    /// The sample [`DirectIntegrator::li`] takes from the same sampler state, split into
    /// `(light, bsdf)` by the technique that produced each part. Each part already carries
    /// its MIS weight and the `1/n`, `1/m` or `1/(n+m)` of its average:
    /// - `light`: the contributions of the light samples;
    /// - `bsdf`: the contributions of the directional samples (BSDF, uniform or cosine), plus
    ///   the emission `L_e` the camera ray sees directly. That term is found the way a BSDF
    ///   sample finds an emitter, by tracing a ray, with weight 1; counting it here keeps
    ///   `light + bsdf` the whole sample.
    ///
    /// The random numbers are drawn in the same order as in `li` (both run one generic
    /// estimator), so this is the same sample: `light + bsdf` equals what `li` returns up
    /// to the rounding of the order of the additions.
    pub fn li_split(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> (Rgb, Rgb) {
        self.estimate::<(Rgb, Rgb)>(scene, ray, sampler, stats)
    }

    /// The estimator, accumulating into `P`: a plain sum for `li` (the same floating-point
    /// operations in the same order as a hand-written sum) or the split by technique.
    #[inline(always)]
    fn estimate<P: Parts>(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> P {
        let o = &self.opt;
        let hit = lighting::trace(scene, &ray, stats);
        let mut l = match lighting::emission(scene, &ray, hit.as_ref()) {
            Some(e) if !o.hide_emitters => P::emitted(e.le),
            _ => P::ZERO,
        };
        let Some(mut si) = hit else { return l };
        let (bsdf, wo) = scene.scattering(&mut si, -ray.d);
        let bsdf = &bsdf;
        let (n, m) = (o.light_samples, o.bsdf_samples);
        match o.strategy {
            DirectStrategy::Light => {
                let draw = || self.light_sample(scene, &si, bsdf, wo, sampler, stats);
                l = l.add(P::light(average(n, draw, |e| e.contribution)));
            }
            DirectStrategy::Uniform | DirectStrategy::Cosine | DirectStrategy::Bsdf => {
                let draw = || self.direction_sample(scene, &si, bsdf, wo, sampler, stats);
                l = l.add(P::bsdf(average(m, draw, |d| d.contribution)));
            }
            DirectStrategy::Mis => match o.mis {
                MisModel::Multi => {
                    let mut acc = P::ZERO;
                    if n > 0 && !bsdf.is_delta() {
                        let draw = || self.light_sample(scene, &si, bsdf, wo, sampler, stats);
                        let weigh = |e: &LightEstimate| e.contribution * self.light_weight(e);
                        acc = acc.add(P::light(average(n, draw, weigh)));
                    }
                    if m > 0 {
                        let draw = || self.direction_sample(scene, &si, bsdf, wo, sampler, stats);
                        let weigh = |d: &DirectionSample| d.contribution * self.direction_weight(d);
                        acc = acc.add(P::bsdf(average(m, draw, weigh)));
                    }
                    l = l.add(acc);
                }
                MisModel::One => {
                    let total = n + m;
                    let c_light = n as f32 / total as f32;
                    let mut acc = P::ZERO;
                    for _ in 0..total {
                        let s = if sampler.get_1d(Dim::Strategy) < c_light {
                            self.light_sample(scene, &si, bsdf, wo, sampler, stats)
                                .map(|e| P::light(e.contribution * (self.light_weight(&e) / c_light)))
                        } else {
                            self.direction_sample(scene, &si, bsdf, wo, sampler, stats)
                                .map(|d| P::bsdf(d.contribution * (self.direction_weight(&d) / (1.0 - c_light))))
                        };
                        if let Some(s) = s {
                            acc = acc.add(s);
                        }
                    }
                    l = l.add(acc.scale(1.0 / total as f32));
                }
            },
        }
        l
    }
}
