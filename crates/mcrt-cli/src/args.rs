//! What `render`, `converge` and `study` read from the command line alike: the scene (a file
//! or a built-in name, at the scene's film size or `--size`), the integrator spec (`-i` over
//! the scene's `[integrator]`) and the sampler. One reading, so that one flag means the same
//! in every command.

use mcrt::integrator::{Integrator, IntegratorSpec};
use mcrt::sampling::SamplerKind;
use mcrt::scene::build::MAX_RESOLUTION;
use mcrt::scene::{load_scene_with, LoadOptions, SceneSource};
use mcrt::{Error, Scene};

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

/// Loads the scene named on the command line, at `size` when `--size` was given.
pub fn open_scene(arg: &str, size: Option<(u32, u32)>) -> Result<Scene, Error> {
    load_scene_with(&SceneSource::resolve(arg)?, &LoadOptions { film_size: size, ..LoadOptions::default() })
}

/// The integrator spec of a run: `-i` overrides the scene's `[integrator]` when the names
/// agree; with neither, `path`. The scene's own table is checked first, alone, so that a bad
/// file fails (naming its line) even where `-i` would replace the value at fault.
pub fn resolve_spec(scene: &Scene, cli: Option<&str>) -> Result<IntegratorSpec, Error> {
    if let Some(own) = &scene.integrator {
        Integrator::from_spec(own)?;
    }
    Ok(match (&scene.integrator, cli) {
        (Some(s), Some(c)) => s.overridden_by(&IntegratorSpec::parse_cli(c)?),
        (None, Some(c)) => IntegratorSpec::parse_cli(c)?,
        (Some(s), None) => s.clone(),
        (None, None) => IntegratorSpec::parse_cli("path")?,
    })
}

/// A spec written out in full as `name:key=value,…`, the options in alphabetical order.
pub fn spec_text(spec: &IntegratorSpec) -> String {
    let opts: Vec<String> = spec
        .options
        .iter()
        .map(|(k, v)| match v.as_str() {
            Some(s) => format!("{k}={s}"),
            None => format!("{k}={v}"),
        })
        .collect();
    if opts.is_empty() {
        spec.name.clone()
    } else {
        format!("{}:{}", spec.name, opts.join(","))
    }
}

/// `--sampler`, or the scene's sampler.
pub fn parse_sampler(scene_default: SamplerKind, arg: Option<&str>) -> Result<SamplerKind, Error> {
    match arg {
        None => Ok(scene_default),
        Some("independent") => Ok(SamplerKind::Independent),
        Some("stratified") => Ok(SamplerKind::Stratified),
        Some(other) => Err(Error::Invalid(format!("--sampler: unknown sampler `{other}`; allowed: {}", SamplerKind::NAMES.join(", ")))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
