//! Integrators: estimators of the radiance `L(x, ω)` arriving along a camera ray.
//!
//! Each integrator is one file whose docs give its estimator as a formula. They are built
//! from an [`IntegratorSpec`] — a name and options — which is both the `[integrator]` table
//! of a scene file and what a front end reads (the CLI's `-i name:key=value,…` flag); the flag's options override the
//! file's when the names agree. Unknown names, options and values are errors that list what
//! is allowed.
//!
//! ```toml
//! [integrator]
//! type = "path"
//! max_depth = 8
//! ```

mod direct;
mod distribution;
mod irradiance;
pub mod lighting;
mod observer;
mod options;
mod path;

pub use direct::{DirectIntegrator, DirectOptions, DirectStrategy, MisModel};
pub use distribution::{DistributionIntegrator, DistributionOptions};
pub use irradiance::{IrradianceIntegrator, IrradianceOptions, IrradianceStrategy};
pub use observer::{NoObserver, PathObserver};
pub use options::{IntegratorOptions, OptionKind};
pub use path::{Lighting, PathIntegrator, PathOptions, RrMode};

use crate::error::Error;
use crate::math::{Ray, Rgb};
use crate::sampling::Sampler;
use crate::scene::Scene;

/// Counters an integrator updates while it traces (per thread, summed by the renderer).
#[derive(Clone, Copy, Debug, Default)]
pub struct TraceStats {
    /// Rays traced: closest-hit and shadow queries.
    pub rays: u64,
}

pub use crate::scene::integrator_spec::IntegratorSpec;

impl IntegratorSpec {
    pub fn invalid(&self, field: &str, reason: impl std::fmt::Display) -> Error {
        Error::Invalid(format!("{}: {field}: {reason}", self.origin))
    }
}

/// Any integrator (static dispatch).
#[derive(Clone, Debug)]
pub enum Integrator {
    Irradiance(IrradianceIntegrator),
    Direct(DirectIntegrator),
    Distribution(DistributionIntegrator),
    Path(PathIntegrator),
}

impl Integrator {
    /// Validates a spec and builds the integrator. When a spec from a scene file is refused,
    /// the error names the line of the entry at fault: `type` alone is tried first, then
    /// `type` with each option alone in the order written; when only a combination fails,
    /// the table's own line.
    pub fn from_spec(spec: &IntegratorSpec) -> Result<Self, Error> {
        let err = match Self::build(spec) {
            Ok(i) => return Ok(i),
            Err(e) => e,
        };
        if let Some(at) = spec.origin_of("type") {
            Self::build(&spec.part(&[], at))?;
        }
        for (k, at) in spec.option_origins.iter().filter(|(k, _)| k != "type") {
            Self::build(&spec.part(&[k], at))?;
        }
        Err(err)
    }

    fn build(spec: &IntegratorSpec) -> Result<Self, Error> {
        match spec.name.as_str() {
            "irradiance" => Ok(Integrator::Irradiance(IrradianceIntegrator::new(spec.options_as()?, spec)?)),
            "direct" => Ok(Integrator::Direct(DirectIntegrator::new(spec.options_as()?, spec)?)),
            "distribution" => Ok(Integrator::Distribution(DistributionIntegrator::new(spec.options_as()?, spec)?)),
            "path" => Ok(Integrator::Path(PathIntegrator::new(spec.options_as::<PathOptions>()?, spec)?)),
            other => Err(spec.invalid("type", format!("unknown integrator `{other}`; allowed: {}", IntegratorSpec::NAMES.join(", ")))),
        }
    }

    /// Estimates the radiance arriving along `ray` (one sample).
    #[inline]
    pub fn li(&self, scene: &Scene, ray: Ray, sampler: &mut Sampler, stats: &mut TraceStats) -> Rgb {
        match self {
            Integrator::Irradiance(i) => i.li(scene, ray, sampler, stats),
            Integrator::Direct(i) => i.li(scene, ray, sampler, stats),
            Integrator::Distribution(i) => i.li(scene, ray, sampler, stats),
            Integrator::Path(i) => i.li(scene, ray, sampler, stats),
        }
    }
}
