//! What `render`, `converge` and `study` read from the command line alike: the scene (a file
//! or a built-in name, at the scene's film size or `--size`), the integrator spec (`-i` over
//! the scene's `[integrator]`) and the sampler. One reading, so that one flag means the same
//! in every command.

use mcrt::integrator::{DirectStrategy, Integrator, IntegratorSpec, IrradianceStrategy, Lighting, MisModel, RrMode};
use mcrt::light::LightSelection;
use mcrt::names::Named;
use mcrt::sampling::mis::Heuristic;
use mcrt::sampling::SamplerKind;
use mcrt::scene::build::MAX_RESOLUTION;
use mcrt::scene::load::xml::XmlOptions;
use mcrt::scene::{load_scene_with, LoadOptions, SceneSource};
use mcrt::{Error, Scene, Setting};
use toml::{Table, Value};

/// The help of `--size`, the same for every command.
pub const SIZE_HELP: &str =
    "Film size WIDTHxHEIGHT instead of the scene's `[film]` (e.g. 128x128 for a quick look); the field of view stays on the camera's `fov_axis`";

/// `WIDTHxHEIGHT`, each side in 1..=16384 (`--size`).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("expected WIDTHxHEIGHT with each side in 1..={MAX_RESOLUTION}, e.g. 256x256; got `{s}`");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |t: &str| t.trim().parse::<u32>().ok().filter(|&v| (1..=MAX_RESOLUTION).contains(&(v as i64)));
    match (side(w), side(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(bad()),
    }
}

/// How a Mitsuba XML scene is read: the same flags in every command that loads a scene.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct XmlArgs {
    /// Set the value of `$NAME` in a Mitsuba XML scene (before its `<default>`s), as
    /// Mitsuba's own -D. Repeatable.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    pub defines: Vec<(String, String)>,
    /// Render a Mitsuba scene even where mcrt lacks a plugin: an unsupported BSDF becomes grey
    /// diffuse, an unsupported emitter is left out, an unknown property is ignored; one
    /// warning line each.
    #[arg(long)]
    pub lenient: bool,
}

impl XmlArgs {
    pub fn options(&self) -> XmlOptions {
        XmlOptions { defines: self.defines.clone(), lenient: self.lenient }
    }
}

/// `NAME=VALUE` (`-D`).
pub fn parse_define(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.to_string())),
        _ => Err(format!("expected NAME=VALUE, got `{s}`")),
    }
}

/// Loads the scene named on the command line, at `size` when `--size` was given, and prints
/// the warnings of a lenient read.
pub fn open_scene(arg: &str, size: Option<(u32, u32)>, xml: &XmlArgs) -> Result<Scene, Error> {
    let opt = LoadOptions { film_size: size, xml: xml.options(), ..LoadOptions::default() };
    let scene = load_scene_with(&SceneSource::resolve(arg)?, &opt)?;
    print_warnings(&scene);
    Ok(scene)
}

/// One `warning:` line on stderr per thing a lenient read left out.
pub fn print_warnings(scene: &Scene) {
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
}

/// The integrator spec of a run: `-i` overrides the scene's `[integrator]` when the names
/// agree; with neither, `path`. The scene's own table is checked first, alone, so that a bad
/// file fails (naming its line) even where `-i` would replace the value at fault.
pub fn resolve_spec(scene: &Scene, cli: Option<&str>) -> Result<IntegratorSpec, Error> {
    if let Some(own) = &scene.integrator {
        Integrator::from_spec(own)?;
    }
    Ok(match (&scene.integrator, cli) {
        (Some(s), Some(c)) => s.overridden_by(&parse_integrator(c)?),
        (None, Some(c)) => parse_integrator(c)?,
        (Some(s), None) => s.clone(),
        (None, None) => parse_integrator("path")?,
    })
}

/// `-i name` or `-i name:key=value,key=value`: the integrator spec it gives (its origin, for
/// messages, is `-i SPEC`). Values are read as TOML values (numbers, booleans), else taken as
/// strings.
pub fn parse_integrator(s: &str) -> Result<IntegratorSpec, Error> {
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

/// `--sampler`, or the scene's sampler.
pub fn parse_sampler(scene_default: SamplerKind, arg: Option<&str>) -> Result<SamplerKind, Error> {
    match arg {
        None => Ok(scene_default),
        Some(s) => SamplerKind::from_name(s)
            .ok_or_else(|| Error::Invalid(format!("--sampler: unknown sampler `{s}`; allowed: {}", SamplerKind::allowed()))),
    }
}

/// The help of `--adaptive`, which `render`, `converge` and `study` take alike.
pub const ADAPTIVE_HELP: &str = "Adaptive sampling: after a uniform pilot of PILOT samples per pixel (even; default 32), \
each pixel's share of the rest follows the error its neighbours showed in the pilot; unbiased, box filter only, a film \
that cannot be continued (docs/study-tools.md). The `count` layer of an EXR output shows where the samples went";

/// The flag that gives a setting the library names in its errors.
pub fn flag(s: Setting) -> &'static str {
    match s {
        Setting::Threads => "--threads",
        Setting::Spp => "--spp",
        Setting::Time => "--time",
        Setting::Seed => "--seed",
        Setting::Sampler => "--sampler",
        Setting::Integrator => "-i",
        Setting::Aov => "--aov",
        Setting::DebugSample => "--debug-sample",
        Setting::Adaptive => "--adaptive",
    }
}

/// A library error as the command line says it: every setting spelled as its flag.
pub fn say(e: &Error) -> String {
    e.render(&|s| flag(s).to_string())
}

/// The values of a named option as `a|b|c`.
fn choices<T: Named>() -> String {
    T::names().join("|")
}

/// The help of `--sampler`, its names from the sampler's name table, then `more`.
pub fn sampler_help(more: &str) -> String {
    format!("Sampler: {} {more}", SamplerKind::names().join(" or "))
}

/// The help of `-i`, the values of every named option from its name table.
pub fn integrator_help() -> String {
    format!(
        "Integrator and options, `name:key=value,…` (overrides the scene's `[integrator]` when the names agree; \
         docs/estimators.md explains each). \
         `path`: lighting={}, rr={}, rr_depth=K, max_depth=D (path segments including the camera ray: 1 = emitters only, \
         2 = direct light, -1 = unlimited), heuristic={}, beta=B, light_selection={}, light_candidates=M (0 = one on each light, up to 64), hide_emitters=true|false. \
         `direct`: strategy={}, light_samples=N, bsdf_samples=M, heuristic=…, beta=B, mis={}, light_selection=…, light_candidates=M, hide_emitters=…. \
         `irradiance`: strategy={}, samples=N, light_selection=…. \
         `distribution`: branching=N, max_depth=D, min_contribution=C, light_selection=…",
        choices::<Lighting>(),
        choices::<RrMode>(),
        choices::<Heuristic>(),
        choices::<LightSelection>(),
        choices::<DirectStrategy>(),
        choices::<MisModel>(),
        choices::<IrradianceStrategy>(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_setting_has_a_flag_of_its_own() {
        let flags: Vec<&str> = Setting::all().map(flag).collect();
        assert_eq!(flags.len(), Setting::TABLE.len());
        for (i, f) in flags.iter().enumerate() {
            assert!(f.starts_with('-') && !flags[..i].contains(f), "{f}");
        }
        let e = Error::setting(Setting::Aov, mcrt::Text::new("mis: needs ").setting(Setting::Integrator, "direct:strategy=mis"));
        assert_eq!(e.to_string(), "aov: mis: needs integrator direct:strategy=mis");
        assert_eq!(say(&e), "--aov: mis: needs -i direct:strategy=mis");
        assert_eq!(say(&Error::Invalid("x: y".into())), "x: y");
    }

    #[test]
    fn integrator_specs_are_read_as_toml_values() {
        let s = parse_integrator("path: max_depth=8, rr=off ,beta=2.5,hide_emitters=true").unwrap();
        assert_eq!(s.name, "path");
        assert_eq!(s.origin, "-i path: max_depth=8, rr=off ,beta=2.5,hide_emitters=true");
        assert_eq!(s.options["max_depth"], Value::Integer(8));
        assert_eq!(s.options["rr"], Value::String("off".into()));
        assert_eq!(s.options["beta"], Value::Float(2.5));
        assert_eq!(s.options["hide_emitters"], Value::Boolean(true));
        assert_eq!(s.text(), "path:beta=2.5,hide_emitters=true,max_depth=8,rr=off");
        assert!(parse_integrator("direct").unwrap().options.is_empty());
        assert_eq!(parse_integrator("path:max_depth").unwrap_err().to_string(), "-i path:max_depth: max_depth: expected key=value");
        assert_eq!(parse_integrator("path:rr=off,rr=weight").unwrap_err().to_string(), "-i path:rr=off,rr=weight: rr: given twice");
    }

    #[test]
    fn sizes_are_read_and_range_checked() {
        assert_eq!(parse_size("128x64"), Ok((128, 64)));
        assert_eq!(parse_size("16384X1"), Ok((16384, 1)));
        for bad in ["0x8", "8x0", "16385x8", "8", "x8", "8x", "-8x8", "8.5x8", ""] {
            let e = parse_size(bad).unwrap_err();
            assert!(e.contains("WIDTHxHEIGHT") && e.contains(&format!("`{bad}`")), "{bad}: {e}");
        }
    }
}
