//! Light transport steps that several integrators share: sampling a light from a surface
//! point (with its shadow ray), the light-sampling estimate of direct lighting
//! ([`estimate_light`]), the emission a ray finds where it ends, and the density with which
//! light sampling would have produced that ray (for MIS).

use super::TraceStats;
use crate::bsdf::{BsdfModel, SurfaceBsdf};
use crate::geometry::SurfaceInteraction;
use crate::light::LightSelection;
use crate::math::{Ray, Rgb, Vec2, Vec3};
use crate::sampling::{Dim, Sampler};
use crate::scene::Scene;

/// A light sample seen from a surface point, before its visibility is tested.
#[derive(Clone, Copy, Debug)]
pub struct DirectSample {
    /// World direction towards the light.
    pub wi: Vec3,
    /// Incident radiance (or `I / r²` for a point light).
    pub li: Rgb,
    /// Solid-angle density of `wi`, including the probability of choosing the light
    /// (for a delta light: the choice probability alone).
    pub pdf: f32,
    pub is_delta: bool,
    /// Where the sample lies on the light (for the shadow ray of [`unoccluded`]).
    pub p: Vec3,
    pub n: Vec3,
    pub dist: f32,
}

/// Picks a light with `u.x` and samples it with `u.x` rescaled to the chosen light's interval
/// and `u.y`, without tracing the shadow ray (see [`unoccluded`]): an integrator that finds the
/// BSDF zero for `wi` need not trace it. `None` when the light cannot contribute.
///
/// One 2D pattern serves the choice and the point (as in Mitsuba 3): with a low-discrepancy
/// sampler, the samples that choose one light are then still well spread over it, where a
/// choice of its own would hand each light a random subset of the pattern.
#[inline(always)]
pub fn sample_light(scene: &Scene, si: &SurfaceInteraction, how: LightSelection, u: Vec2) -> Option<DirectSample> {
    let (k, pmf, ux) = scene.selector(how).sample(u.x)?;
    let ls = scene.lights[k].sample_li(si.p, Vec2::new(ux, u.y))?;
    if ls.li.is_black() || ls.pdf <= 0.0 {
        return None;
    }
    Some(DirectSample { wi: ls.wi, li: ls.li, pdf: ls.pdf * pmf, is_delta: ls.is_delta, p: ls.p, n: ls.n, dist: ls.dist })
}

/// The numbers of a BSDF sample: the lobe (drawn only for a model with several) and the
/// direction.
#[inline(always)]
pub fn bsdf_numbers(bsdf: &SurfaceBsdf, sampler: &mut Sampler) -> (f32, Vec2) {
    let u_lobe = if bsdf.uses_lobe_number() { sampler.get_1d(Dim::BsdfLobe) } else { 0.5 };
    (u_lobe, sampler.get_2d(Dim::BsdfDir))
}

/// Traces the shadow ray from `si` to the light sample `ds`: whether it is visible. (The ray
/// is built here, so a sample the integrator drops costs nothing more.)
#[inline(always)]
pub fn unoccluded(scene: &Scene, si: &SurfaceInteraction, ds: &DirectSample, stats: &mut TraceStats) -> bool {
    stats.rays += 1;
    !scene.occluded(&scene.shadow_ray(si, ds.wi, ds.p, ds.n, ds.dist))
}

/// [`sample_light`] and [`unoccluded`]: `None` when the light cannot contribute or is occluded.
#[inline(always)]
pub fn sample_direct(scene: &Scene, si: &SurfaceInteraction, how: LightSelection, u: Vec2, stats: &mut TraceStats) -> Option<DirectSample> {
    let ds = sample_light(scene, si, how, u)?;
    unoccluded(scene, si, &ds, stats).then_some(ds)
}

/// The light-sampling estimate of the direct lighting at a surface point, before its shadow
/// ray is traced (see [`estimate_light`]). Small on purpose: the estimators pass it by value
/// in their inner loops; the light sample it came from travels beside it.
#[derive(Clone, Copy, Debug)]
pub struct LightEstimate {
    /// `f · Li · |cos θ| · w / p_light`: what the sample adds if the light is visible, with
    /// `w` the MIS weight the caller asked for (1 for a delta light or without MIS). Black
    /// when the BSDF is zero for the sampled direction: then no shadow ray is needed.
    pub contribution: Rgb,
    /// The MIS weight `w` inside `contribution` (0 when the BSDF is zero).
    pub mis_weight: f32,
    /// Solid-angle density of the direction under light sampling, with the probability of
    /// choosing the light (for a delta light: the choice probability alone).
    pub light_pdf: f32,
    /// Solid-angle density with which sampling the BSDF would have drawn the same direction
    /// (0 for a delta light, which BSDF sampling cannot reach, and when the BSDF is zero).
    pub bsdf_pdf: f32,
    /// The light is a delta light (a point): it takes no MIS weight.
    pub is_delta: bool,
}

/// One light-sampling estimate at `si` seen from `wo` (local), drawing the light choice and
/// then the point on the light from `sampler`, with the light sample it came from (the
/// target of the shadow ray). `mis_weight(light_pdf, bsdf_pdf)` gives the weight that enters
/// the contribution; it is asked only for a non-delta light the BSDF does not reject. The
/// BSDF is evaluated first, so a zero BSDF costs neither its pdf nor a shadow ray.
///
/// `shadow_ray` says when the shadow ray is traced:
/// - `None`: not here. The caller traces it with [`unoccluded`] and can compute with the
///   estimate meanwhile; a zero BSDF gives a black contribution, which needs no ray.
/// - `Some(stats)`: right after the BSDF test, before the pdf, the weight and the
///   contribution, which are then computed for visible samples only; the result is `None`
///   also for a zero BSDF or an occluded light.
///
/// `None` when no light sample was drawn.
///
/// With `candidates` = M > 1 the sample is chosen by resampled importance sampling (Talbot
/// et al. 2005): M candidates are drawn as above, each weighed by `w_j = p̂(y_j) / p(y_j)`
/// with `p̂` the mean of `f · Li · |cos θ|` (the unshadowed contribution), one is kept with
/// probability `w_j / Σ w`, and `1 / p` becomes `Σ w / (M p̂(y))`. Each candidate alone is
/// distributed as the light sample of `M = 1`, which is all the estimate's expectation
/// needs, so the candidates are one pattern's point shifted by a rank-1 lattice, and the
/// choice among them takes the strategy slot's number. The shadow ray is traced for the
/// kept sample only. `light_pdf` stays the density of the light technique without
/// resampling, and the MIS weights of both techniques are computed from it: they still sum
/// to 1 at every direction, so the combination stays unbiased.
///
/// With `candidates` = 0 every light gives one candidate, placed by the pattern's point as
/// if it had been chosen, and weighed by its own density without the choice: `1 / p`
/// becomes `Σ w / p̂(y)`. Each candidate is then a full estimate of its own light's share,
/// the choice of a light costs no variance beyond that of visibility, and the light
/// pattern keeps its stratification on every light. (Scenes of more than
/// [`MAX_CANDIDATES`] lights take that many candidates drawn as for M > 1.)
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn estimate_light(
    scene: &Scene,
    si: &SurfaceInteraction,
    bsdf: &SurfaceBsdf,
    wo: Vec3,
    how: LightSelection,
    candidates: u32,
    sampler: &mut Sampler,
    mis_weight: impl FnOnce(f32, f32) -> f32,
    shadow_ray: Option<&mut TraceStats>,
) -> Option<(LightEstimate, DirectSample)> {
    let u = sampler.get_2d(Dim::Light);
    // `denominator`: the light sample's density, or what resampling puts in its place
    let (ds, wi, f, denominator) = if candidates != 1 {
        resample_light(scene, si, bsdf, wo, how, candidates, u, sampler.get_1d(Dim::Strategy))?
    } else {
        let ds = sample_light(scene, si, how, u)?;
        let wi = si.frame.to_local(ds.wi);
        (ds, wi, bsdf.eval(wo, wi), ds.pdf)
    };
    let mut est = LightEstimate { contribution: Rgb::BLACK, mis_weight: 0.0, light_pdf: ds.pdf, bsdf_pdf: 0.0, is_delta: ds.is_delta };
    if let Some(stats) = shadow_ray {
        if f.is_black() || !unoccluded(scene, si, &ds, stats) {
            return None;
        }
    } else if f.is_black() {
        return Some((est, ds));
    }
    let w = if ds.is_delta {
        1.0
    } else {
        est.bsdf_pdf = bsdf.pdf(wo, wi);
        mis_weight(ds.pdf, est.bsdf_pdf)
    };
    est.mis_weight = w;
    est.contribution = f * ds.li * (wi.z.abs() * w / denominator);
    Some((est, ds))
}

/// The most candidates a light sample may resample.
pub const MAX_CANDIDATES: u32 = 64;

/// `light_candidates` must be 0 (one on each light) to [`MAX_CANDIDATES`].
pub fn check_candidates(candidates: u32, spec: &super::IntegratorSpec) -> Result<(), crate::error::Error> {
    if candidates > MAX_CANDIDATES {
        return Err(spec.invalid("light_candidates", format!("must be 0 (one on each light) to {MAX_CANDIDATES}, got {candidates}")));
    }
    Ok(())
}

/// The step between resampling candidates: the generator of the 2D Kronecker lattice of the
/// plastic number (`1/φ₂`, `1/φ₂²`), whose first points are well spread for any count.
const CANDIDATE_STEP: Vec2 = Vec2::new(0.754_877_7, 0.569_840_3);

/// The resampled light sample of [`estimate_light`]: the kept sample, its local direction,
/// the BSDF there and what replaces its density `p` (`M p̂ / Σ w`). A sample whose
/// candidates all have a zero contribution is returned with a black BSDF value (so that no
/// shadow ray is traced for it); `None` when no candidate was drawn.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn resample_light(
    scene: &Scene,
    si: &SurfaceInteraction,
    bsdf: &SurfaceBsdf,
    wo: Vec3,
    how: LightSelection,
    candidates: u32,
    u: Vec2,
    mut u_pick: f32,
) -> Option<(DirectSample, Vec3, Rgb, f32)> {
    let n = scene.lights.len() as u32;
    let each = candidates == 0 && n <= MAX_CANDIDATES;
    let count = if each {
        n
    } else if candidates == 0 {
        MAX_CANDIDATES
    } else {
        candidates.min(MAX_CANDIDATES)
    };
    let mut kept: Option<(DirectSample, Vec3, Rgb, f32)> = None;
    let mut w_sum = 0.0f32;
    for j in 0..count {
        // the candidate and the density its weight divides by (for one on each light: the
        // light's own, without the choice)
        let (ds, p) = if each {
            let Some(ls) = scene.lights[j as usize].sample_li(si.p, u) else { continue };
            if ls.li.is_black() || ls.pdf <= 0.0 {
                continue;
            }
            let pmf = scene.selector(how).pmf(j as usize);
            let ds = DirectSample { wi: ls.wi, li: ls.li, pdf: ls.pdf * pmf, is_delta: ls.is_delta, p: ls.p, n: ls.n, dist: ls.dist };
            (ds, ls.pdf)
        } else {
            let o = CANDIDATE_STEP * j as f32;
            let uj = Vec2::new((u.x + o.x).fract(), (u.y + o.y).fract());
            let Some(ds) = sample_light(scene, si, how, uj) else { continue };
            (ds, ds.pdf * count as f32)
        };
        let wi = si.frame.to_local(ds.wi);
        let f = bsdf.eval(wo, wi);
        let target = (f * ds.li).mean() * wi.z.abs();
        let w = if target > 0.0 { target / p } else { 0.0 };
        if !(w.is_finite() && w > 0.0) {
            if kept.is_none() {
                kept = Some((ds, wi, Rgb::BLACK, 0.0));
            }
            continue;
        }
        w_sum += w;
        // keep candidate j with probability w / w_sum; the number is rescaled to stay
        // uniform for the next decision
        let p = w / w_sum;
        if u_pick < p {
            u_pick /= p;
            kept = Some((ds, wi, f, target));
        } else {
            u_pick = (u_pick - p) / (1.0 - p);
        }
        u_pick = u_pick.min(crate::math::ONE_BELOW);
    }
    let (ds, wi, f, target) = kept?;
    if target <= 0.0 {
        return Some((ds, wi, Rgb::BLACK, 1.0));
    }
    Some((ds, wi, f, target / w_sum))
}

/// What a ray found where it ended: emitted radiance towards the ray's origin, and the
/// light it belongs to (`None` for no emission).
#[derive(Clone, Copy, Debug)]
pub struct Emission {
    pub le: Rgb,
    pub light: usize,
    /// The emitting point and its normal (unused for the environment).
    pub p: Vec3,
    pub n: Vec3,
}

/// Emission seen along `ray` when it hits `hit` (front side only) or escapes (environment).
#[inline(always)]
pub fn emission(scene: &Scene, ray: &Ray, hit: Option<&SurfaceInteraction>) -> Option<Emission> {
    match hit {
        Some(si) => {
            let k = scene.shapes[si.shape as usize].light? as usize;
            (si.ng.dot(ray.d) < 0.0).then(|| Emission { le: scene.area_radiance(k as u32, si.uv), light: k, p: si.p, n: si.ng })
        }
        None => {
            let k = scene.background?;
            Some(Emission { le: scene.background_radiance(ray.d), light: k, p: Vec3::ZERO, n: Vec3::ZERO })
        }
    }
}

/// The solid-angle density (with the choice probability) with which light sampling from
/// `from` would have produced the direction `dir` towards the emission `e`.
#[inline]
pub fn light_pdf(scene: &Scene, how: LightSelection, from: Vec3, dir: Vec3, e: &Emission) -> f32 {
    scene.selector(how).pmf(e.light) * scene.lights[e.light].pdf_li(from, dir, e.p, e.n)
}

/// Traces `ray` (counted in `stats`) and returns what it hits; [`emission`] gives the
/// emission found there. (Returned alone rather than in a pair with the emission: the hit is
/// then built in the caller's place, not copied; 2% of the instructions on `cornell`.)
#[inline(always)]
pub fn trace(scene: &Scene, ray: &Ray, stats: &mut TraceStats) -> Option<SurfaceInteraction> {
    stats.rays += 1;
    scene.intersect(ray)
}

/// Traces `ray` and returns the emission it finds where it ends.
#[inline(always)]
pub fn trace_emission(scene: &Scene, ray: &Ray, stats: &mut TraceStats) -> Option<Emission> {
    let hit = trace(scene, ray, stats);
    emission(scene, ray, hit.as_ref())
}
