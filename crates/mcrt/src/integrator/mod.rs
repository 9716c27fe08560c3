//! Integrators: estimators of the radiance `L(x, ω)` arriving along a camera ray.
//!
//! Each integrator is one file whose docs give its estimator as a formula. They are built
//! from an [`IntegratorSpec`] — a name and options — which is both the `[integrator]` table
//! of a scene file and the `-i name:key=value,…` flag; the flag's options override the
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
mod path;

pub use direct::{DirectIntegrator, DirectOptions, DirectStrategy, MisModel};
pub use distribution::{DistributionIntegrator, DistributionOptions};
pub use irradiance::{IrradianceIntegrator, IrradianceOptions, IrradianceStrategy};
pub use observer::{NoObserver, PathObserver};
pub use path::{Lighting, PathIntegrator, PathOptions, RrMode};

use crate::error::Error;
use crate::math::{Ray, Rgb};
use crate::sampling::Sampler;
use crate::scene::Scene;
use serde::de::DeserializeOwned;
use toml::{Table, Value};

/// Counters an integrator updates while it traces (per thread, summed by the renderer).
#[derive(Clone, Copy, Debug, Default)]
pub struct TraceStats {
    /// Rays traced: closest-hit and shadow queries.
    pub rays: u64,
}

pub use crate::scene::integrator_spec::IntegratorSpec;

impl IntegratorSpec {
    /// Parses the command-line form `name` or `name:key=value,key=value`. Values are read as
    /// TOML values (numbers, booleans), else taken as strings.
    pub fn parse_cli(s: &str) -> Result<Self, Error> {
        let origin = format!("-i {s}");
        let (name, rest) = match s.split_once(':') {
            Some((n, r)) => (n.trim(), r),
            None => (s.trim(), ""),
        };
        let mut options = Table::new();
        for kv in rest.split(',').map(str::trim).filter(|kv| !kv.is_empty()) {
            let Some((k, v)) = kv.split_once('=') else {
                return Err(Error::Invalid(format!("{origin}: {kv}: expected key=value")));
            };
            let (k, v) = (k.trim(), v.trim());
            let value = toml::from_str::<Table>(&format!("x = {v}"))
                .ok()
                .and_then(|mut t| t.remove("x"))
                .unwrap_or_else(|| Value::String(v.to_string()));
            if options.insert(k.to_string(), value).is_some() {
                return Err(Error::Invalid(format!("{origin}: {k}: given twice")));
            }
        }
        Ok(IntegratorSpec { name: name.to_string(), options, origin, option_origins: Vec::new() })
    }

    /// Deserialises the options into an integrator's option struct, with a one-line error.
    pub fn options_as<T: DeserializeOwned>(&self) -> Result<T, Error> {
        let parse = |t: &Table| Value::Table(t.clone()).try_into::<T>().map_err(|e| e.message().trim().replace('\n', " "));
        parse(&self.options).map_err(|msg| {
            let named = ["unknown field `", "missing field `"]
                .iter()
                .find_map(|p| msg.find(p).map(|i| msg[i + p.len()..].split('`').next().unwrap_or("").to_string()));
            // otherwise find the option that fails on its own (every option has a default)
            let (field, msg) = match named {
                Some(f) => (f, msg),
                None => self
                    .options
                    .iter()
                    .find_map(|(k, v)| {
                        let one: Table = [(k.clone(), v.clone())].into_iter().collect();
                        parse(&one).err().map(|m| (k.clone(), m))
                    })
                    .unwrap_or((self.name.clone(), msg)),
            };
            let msg = if msg.contains("unit variant") { "expected a name (a string); see `mcrt render --help`".to_string() } else { msg };
            Error::Invalid(format!("{}: {field}: {msg}", self.origin))
        })
    }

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
