//! The Mitsuba 3 front end: a scene in Mitsuba's XML format (versions 2.x and 3.x, and the
//! 0.5 / 0.6 files Mitsuba 3 upgrades as it reads them) into the same
//! [`SceneDesc`](crate::scene::desc::SceneDesc) the TOML format fills, so that the one
//! builder checks and builds it and every estimator renders it.
//!
//! Three stages, each its own module:
//! 1. [`tree`]: the XML text into elements, with versions upgraded, `$name` substituted
//!    (`-D name=value` and `<default>`), `<include>` and `<path>` resolved;
//! 2. [`props`]: each object's child elements into typed properties (numbers, colours,
//!    spectra through [`spectrum`], points, transforms, nested objects, references);
//! 3. [`plugins`]: Mitsuba's plugins onto mcrt's kinds and parameters, with Mitsuba's
//!    defaults; what mcrt cannot render is an error naming file, line, element and what is
//!    accepted (or, leniently, a warning).

pub mod plugins;
pub mod props;
pub mod spectrum;
pub mod tree;

use crate::error::Error;
use crate::scene::desc::SceneDesc;
use std::path::Path;
use std::sync::Arc;

/// How a Mitsuba scene is read.
#[derive(Clone, Debug, Default)]
pub struct XmlOptions {
    /// `-D name=value`: values of `$name`, before any `<default>`.
    pub defines: Vec<(String, String)>,
    /// Render what can be rendered: unsupported BSDFs as grey diffuse, unsupported emitters
    /// left out, unread properties ignored, each with a warning.
    pub lenient: bool,
}

/// The scene in `text` (read from `file`, relative paths resolved from `dir`).
pub fn parse(text: &str, file: &str, dir: &Path, opt: &XmlOptions) -> Result<SceneDesc, Error> {
    let mut reader = tree::Reader::new(&opt.defines, dir);
    let root = reader.read_scene(text, file)?;
    let name: Arc<str> = Arc::from(file);
    let (mut desc, warnings) = plugins::Mapper::new(&reader, opt.lenient, &name).scene(&root)?;
    desc.files = reader.files.clone();
    desc.warnings = warnings.into_iter().collect();
    Ok(desc)
}

/// Whether `text` (of a file called `name`) is XML rather than TOML.
pub fn is_xml(name: &str, text: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    lower.ends_with(".xml") || text.trim_start_matches('\u{feff}').trim_start().starts_with('<')
}
