//! The integrator a scene asks for, kept as data: a name, its options and where each was
//! written. The scene layer does not know the integrators; it records the table, and
//! `integrator::Integrator::from_spec` checks it when the integrator is built, naming the
//! line of the option at fault.
//!
//! ```toml
//! [integrator]
//! type = "path"
//! max_depth = 8
//! ```

use crate::error::Error;
use toml::{Table, Value};

/// An integrator by name with its options, before validation.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegratorSpec {
    pub name: String,
    pub options: Table,
    /// Where the spec came from, for messages: `FILE:LINE` (of the table) or `-i SPEC`.
    pub origin: String,
    /// Where each entry was written (`type` included), `FILE:LINE`, in the order written;
    /// empty when the entries have no place of their own (the command line, a merge).
    pub option_origins: Vec<(String, String)>,
}

impl IntegratorSpec {
    pub const NAMES: &'static [&'static str] = &["irradiance", "direct", "distribution", "path"];

    /// From a scene's `[integrator]` table (its `type` is the name). `origin` is the table's
    /// place, `option_origins` each entry's; a `type` that is not a string is reported at
    /// its own line.
    pub fn from_table(mut t: Table, origin: String, option_origins: Vec<(String, String)>) -> Result<Self, Error> {
        let allowed = Self::NAMES.join(", ");
        let name = match t.remove("type") {
            Some(Value::String(s)) => s,
            Some(_) => {
                let at = option_origins.iter().find(|(k, _)| k == "type").map_or(origin.as_str(), |(_, o)| o.as_str());
                return Err(Error::Invalid(format!("{at}: type: must be a string; allowed: {allowed}")));
            }
            None => return Err(Error::Invalid(format!("{origin}: type: missing; allowed: {allowed}"))),
        };
        Ok(IntegratorSpec { name, options: t, origin, option_origins })
    }

    /// Where the entry `key` was written, if known.
    pub fn origin_of(&self, key: &str) -> Option<&str> {
        self.option_origins.iter().find(|(k, _)| k == key).map(|(_, o)| o.as_str())
    }

    /// The spec with only the options in `keys`, said to come from `origin`: a part of a
    /// table that failed, tried alone to find the entry at fault.
    pub fn part(&self, keys: &[&str], origin: &str) -> IntegratorSpec {
        let options = self.options.iter().filter(|(k, _)| keys.contains(&k.as_str())).map(|(k, v)| (k.clone(), v.clone())).collect();
        IntegratorSpec { name: self.name.clone(), options, origin: origin.to_string(), option_origins: Vec::new() }
    }

    /// `self` overridden by `o`: options merge when the names agree, else `o` replaces it.
    /// A merged spec names both origins and no entry's own (its values come from both).
    pub fn overridden_by(&self, o: &IntegratorSpec) -> IntegratorSpec {
        if o.name != self.name {
            return o.clone();
        }
        let mut options = self.options.clone();
        for (k, v) in &o.options {
            options.insert(k.clone(), v.clone());
        }
        IntegratorSpec { name: self.name.clone(), options, origin: format!("{} + {}", self.origin, o.origin), option_origins: Vec::new() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Table {
        toml::from_str(text).expect("a table")
    }

    #[test]
    fn type_errors_name_the_line_of_type_when_known() {
        let origins = vec![("type".to_string(), "f.toml:7".to_string())];
        let e = IntegratorSpec::from_table(table("type = 3"), "f.toml:5".into(), origins).unwrap_err().to_string();
        assert!(e.starts_with("f.toml:7: type: must be a string; allowed: irradiance"), "{e}");
        let e = IntegratorSpec::from_table(table("max_depth = 3"), "f.toml:5".into(), Vec::new()).unwrap_err().to_string();
        assert!(e.starts_with("f.toml:5: type: missing"), "{e}");
    }

    #[test]
    fn a_part_keeps_only_the_options_asked_for() {
        let s = IntegratorSpec::from_table(table("type = \"path\"\nmax_depth = 3\nrr_depth = 2"), "f:1".into(), Vec::new()).unwrap();
        let p = s.part(&["rr_depth"], "f:4");
        assert_eq!((p.name.as_str(), p.origin.as_str(), p.options.len()), ("path", "f:4", 1));
        assert_eq!(p.options.get("rr_depth"), Some(&Value::Integer(2)));
    }

    #[test]
    fn a_merge_takes_the_later_options_and_no_entry_origins() {
        let origins = vec![("type".to_string(), "f:2".to_string()), ("max_depth".to_string(), "f:3".to_string())];
        let file = IntegratorSpec::from_table(table("type = \"path\"\nmax_depth = 3"), "f:1".into(), origins).unwrap();
        let cli = IntegratorSpec { name: "path".into(), options: table("max_depth = 5"), origin: "-i x".into(), option_origins: vec![] };
        let m = file.overridden_by(&cli);
        assert_eq!((m.options.get("max_depth"), m.origin.as_str()), (Some(&Value::Integer(5)), "f:1 + -i x"));
        assert!(m.option_origins.is_empty());
        let other = IntegratorSpec { name: "direct".into(), ..cli };
        assert_eq!(file.overridden_by(&other), other);
    }
}
