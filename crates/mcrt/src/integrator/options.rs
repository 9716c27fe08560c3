//! Every integrator's options as a list of keys and kinds. [`IntegratorSpec::options_as`]
//! checks a spec's options against the list (unknown keys, wrong kinds, unknown names) before
//! the options struct is built, and [`Integrator::canonical`] writes an integrator with every
//! option from it: a text that depends on the options' values alone.

use super::{
    DirectOptions, DirectStrategy, DistributionOptions, Integrator, IntegratorSpec, IrradianceOptions, IrradianceStrategy, Lighting,
    MisModel, PathOptions, RrMode,
};
use crate::error::Error;
use crate::light::LightSelection;
use crate::names::Named;
use crate::sampling::mis::Heuristic;
use serde::de::DeserializeOwned;
use toml::Value;

/// What values an option takes.
#[derive(Clone, Copy)]
pub enum OptionKind {
    /// A whole number (`i64`).
    Int,
    /// A whole number in `0..=u32::MAX`.
    Count,
    /// A number (whole or not).
    Number,
    Bool,
    /// One of the names the function lists (a name table's).
    Name(fn() -> Vec<&'static str>),
}

impl OptionKind {
    fn name<T: Named>() -> Self {
        OptionKind::Name(T::names)
    }

    /// Why `v` is not a value of this kind; `None` when it is one.
    fn check(self, v: &Value) -> Option<String> {
        let shown = match v {
            Value::String(s) => format!("`{}`", s.escape_debug()),
            other => format!("`{other}`"),
        };
        match (self, v) {
            (OptionKind::Int, Value::Integer(_)) | (OptionKind::Number, Value::Integer(_) | Value::Float(_)) => None,
            (OptionKind::Bool, Value::Boolean(_)) => None,
            (OptionKind::Count, Value::Integer(i)) if u32::try_from(*i).is_ok() => None,
            (OptionKind::Count, Value::Integer(i)) => Some(format!("must be a whole number in 0..={}, got {i}", u32::MAX)),
            (OptionKind::Int | OptionKind::Count, _) => Some(format!("expected a whole number, got {shown}")),
            (OptionKind::Number, _) => Some(format!("expected a number, got {shown}")),
            (OptionKind::Bool, _) => Some(format!("expected true or false, got {shown}")),
            (OptionKind::Name(names), Value::String(s)) if names().contains(&s.as_str()) => None,
            (OptionKind::Name(names), Value::String(_)) => Some(format!("unknown value {shown}; allowed: {}", names().join(", "))),
            (OptionKind::Name(names), _) => Some(format!("expected a name (a string), got {shown}; allowed: {}", names().join(", "))),
        }
    }
}

/// An integrator's options struct, described key by key.
pub trait IntegratorOptions: DeserializeOwned {
    /// Every option with its kind.
    fn keys() -> Vec<(&'static str, OptionKind)>;
    /// The value of every option, in the order of [`IntegratorOptions::keys`], as the text
    /// `name:key=value` writes it (`8`, `0.5`, `mis`, `true`).
    fn values(&self) -> Vec<String>;
}

fn num(v: f32) -> String {
    format!("{v:?}")
}

impl IntegratorOptions for PathOptions {
    fn keys() -> Vec<(&'static str, OptionKind)> {
        vec![
            ("max_depth", OptionKind::Int),
            ("rr_depth", OptionKind::Int),
            ("lighting", OptionKind::name::<Lighting>()),
            ("rr", OptionKind::name::<RrMode>()),
            ("heuristic", OptionKind::name::<Heuristic>()),
            ("beta", OptionKind::Number),
            ("light_selection", OptionKind::name::<LightSelection>()),
            ("light_candidates", OptionKind::Count),
            ("hide_emitters", OptionKind::Bool),
        ]
    }
    fn values(&self) -> Vec<String> {
        let o = self;
        vec![
            o.max_depth.to_string(),
            o.rr_depth.to_string(),
            o.lighting.name().into(),
            o.rr.name().into(),
            o.heuristic.name().into(),
            num(o.beta),
            o.light_selection.name().into(),
            o.light_candidates.to_string(),
            o.hide_emitters.to_string(),
        ]
    }
}

impl IntegratorOptions for DirectOptions {
    fn keys() -> Vec<(&'static str, OptionKind)> {
        vec![
            ("strategy", OptionKind::name::<DirectStrategy>()),
            ("light_samples", OptionKind::Count),
            ("bsdf_samples", OptionKind::Count),
            ("heuristic", OptionKind::name::<Heuristic>()),
            ("beta", OptionKind::Number),
            ("mis", OptionKind::name::<MisModel>()),
            ("light_selection", OptionKind::name::<LightSelection>()),
            ("light_candidates", OptionKind::Count),
            ("hide_emitters", OptionKind::Bool),
        ]
    }
    fn values(&self) -> Vec<String> {
        let o = self;
        vec![
            o.strategy.name().into(),
            o.light_samples.to_string(),
            o.bsdf_samples.to_string(),
            o.heuristic.name().into(),
            num(o.beta),
            o.mis.name().into(),
            o.light_selection.name().into(),
            o.light_candidates.to_string(),
            o.hide_emitters.to_string(),
        ]
    }
}

impl IntegratorOptions for IrradianceOptions {
    fn keys() -> Vec<(&'static str, OptionKind)> {
        vec![
            ("strategy", OptionKind::name::<IrradianceStrategy>()),
            ("samples", OptionKind::Count),
            ("light_selection", OptionKind::name::<LightSelection>()),
        ]
    }
    fn values(&self) -> Vec<String> {
        vec![self.strategy.name().into(), self.samples.to_string(), self.light_selection.name().into()]
    }
}

impl IntegratorOptions for DistributionOptions {
    fn keys() -> Vec<(&'static str, OptionKind)> {
        vec![
            ("branching", OptionKind::Count),
            ("max_depth", OptionKind::Int),
            ("min_contribution", OptionKind::Number),
            ("light_selection", OptionKind::name::<LightSelection>()),
        ]
    }
    fn values(&self) -> Vec<String> {
        let o = self;
        vec![o.branching.to_string(), o.max_depth.to_string(), num(o.min_contribution), o.light_selection.name().into()]
    }
}

/// `name:key=value,…` with every option of `opt`, keys in alphabetical order.
fn canonical_text<T: IntegratorOptions>(name: &str, opt: &T) -> String {
    let mut pairs: Vec<String> = T::keys().iter().zip(opt.values()).map(|((k, _), v)| format!("{k}={v}")).collect();
    pairs.sort();
    format!("{name}:{}", pairs.join(","))
}

impl Integrator {
    /// The integrator as one line, `name:key=value,…`, with every option (defaults
    /// included) in alphabetical order and every value as written in a spec: two integrators
    /// that compute the same samples have the same text. Checkpoints store and compare it.
    pub fn canonical(&self) -> String {
        match self {
            Integrator::Irradiance(i) => canonical_text("irradiance", &i.opt),
            Integrator::Direct(i) => canonical_text("direct", &i.opt),
            Integrator::Distribution(i) => canonical_text("distribution", &i.opt),
            Integrator::Path(i) => canonical_text("path", &i.opt),
        }
    }
}

impl IntegratorSpec {
    /// The spec as given, on one line: `path:max_depth=8,rr=off` (options in alphabetical
    /// order; the name alone without options).
    pub fn text(&self) -> String {
        let mut opts: Vec<String> = self
            .options
            .iter()
            .map(|(k, v)| match v {
                Value::String(s) => format!("{k}={s}"),
                other => format!("{k}={other}"),
            })
            .collect();
        opts.sort();
        if opts.is_empty() {
            self.name.clone()
        } else {
            format!("{}:{}", self.name, opts.join(","))
        }
    }

    /// The options as an integrator's options struct, checked key by key against its list
    /// first, so that a message names the option and what it allows.
    pub fn options_as<T: IntegratorOptions>(&self) -> Result<T, Error> {
        let keys = T::keys();
        for (k, v) in &self.options {
            let Some((_, kind)) = keys.iter().find(|(name, _)| name == k) else {
                let all: Vec<String> = keys.iter().map(|(name, _)| format!("`{name}`")).collect();
                return Err(self.invalid(k, format!("unknown field `{}`, expected one of {}", k.escape_debug(), all.join(", "))));
            };
            if let Some(why) = kind.check(v) {
                return Err(self.invalid(k, why));
            }
        }
        Value::Table(self.options.clone()).try_into::<T>().map_err(|e| self.invalid(&self.name, e.message().trim().replace('\n', " ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(name: &str, options: &str) -> IntegratorSpec {
        IntegratorSpec { name: name.into(), options: toml::from_str(options).unwrap(), origin: "test".into(), option_origins: Vec::new() }
    }

    #[test]
    fn canonical_text_lists_every_option_and_reads_back_to_itself() {
        for (name, opts) in [
            ("path", "lighting = \"nee\"\nbeta = 3"),
            ("direct", "strategy = \"light\""),
            ("irradiance", ""),
            ("distribution", "branching = 2"),
        ] {
            let i = Integrator::from_spec(&spec(name, opts)).unwrap();
            let text = i.canonical();
            let (n, rest) = text.split_once(':').unwrap();
            assert_eq!(n, name);
            let keys: Vec<&str> = rest.split(',').map(|kv| kv.split_once('=').unwrap().0).collect();
            let mut want = match &i {
                Integrator::Path(_) => PathOptions::keys(),
                Integrator::Direct(_) => DirectOptions::keys(),
                Integrator::Irradiance(_) => IrradianceOptions::keys(),
                Integrator::Distribution(_) => DistributionOptions::keys(),
            }
            .into_iter()
            .map(|(k, _)| k)
            .collect::<Vec<_>>();
            want.sort();
            assert_eq!(keys, want, "{text}");
            // the same options given in full, as TOML values, build the same text
            let table: String = rest
                .split(',')
                .map(|kv| {
                    let (k, v) = kv.split_once('=').unwrap();
                    let quoted = v.parse::<f64>().is_err() && v != "true" && v != "false";
                    if quoted {
                        format!("{k} = \"{v}\"\n")
                    } else {
                        format!("{k} = {v}\n")
                    }
                })
                .collect();
            assert_eq!(Integrator::from_spec(&spec(name, &table)).unwrap().canonical(), text);
        }
        let p = Integrator::from_spec(&spec("path", "lighting = \"nee\"\nbeta = 3")).unwrap().canonical();
        assert_eq!(
            p,
            "path:beta=3.0,heuristic=power,hide_emitters=false,light_candidates=1,light_selection=uniform,lighting=nee,max_depth=-1,rr=throughput,\
             rr_depth=5"
        );
        assert!(!p.contains('('), "not the Debug form: {p}");
    }

    #[test]
    fn messages_name_the_option_and_what_it_allows() {
        let e = |name: &str, opts: &str| Integrator::from_spec(&spec(name, opts)).unwrap_err().to_string();
        assert_eq!(
            e("path", "foo = 1"),
            "test: foo: unknown field `foo`, expected one of `max_depth`, `rr_depth`, `lighting`, `rr`, `heuristic`, `beta`, \
             `light_selection`, `light_candidates`, `hide_emitters`"
        );
        assert_eq!(e("path", "lighting = \"bogus\""), "test: lighting: unknown value `bogus`; allowed: implicit, nee, mis");
        assert_eq!(
            e("direct", "strategy = 1"),
            "test: strategy: expected a name (a string), got `1`; allowed: uniform, cosine, bsdf, light, mis"
        );
        assert_eq!(e("path", "max_depth = 1.5"), "test: max_depth: expected a whole number, got `1.5`");
        assert_eq!(e("irradiance", "samples = -1"), "test: samples: must be a whole number in 0..=4294967295, got -1");
        assert_eq!(e("path", "hide_emitters = 1"), "test: hide_emitters: expected true or false, got `1`");
        assert_eq!(e("path", "beta = \"x\""), "test: beta: expected a number, got `x`");
    }
}
