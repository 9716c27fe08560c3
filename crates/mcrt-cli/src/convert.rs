//! `mcrt convert SCENE -o OUT.toml`: a scene (a Mitsuba XML file, or TOML) written as mcrt's
//! TOML format. The scene is built first, so that only a scene that loads is written; the
//! written file renders bit for bit as the original does.

use crate::args::{self, XmlArgs};
use anyhow::Result;
use clap::Args;
use mcrt::scene::build::build;
use mcrt::scene::convert::to_toml;
use mcrt::scene::{LoadOptions, SceneSource};
use mcrt::Error;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// The scene: a Mitsuba .xml file, a .toml file or a built-in name.
    pub scene: String,
    /// The TOML file to write.
    #[arg(short = 'o', long = "output", value_name = "OUT.toml", required = true)]
    pub output: PathBuf,
    #[command(flatten)]
    pub xml: XmlArgs,
}

pub fn run(a: ConvertArgs) -> Result<()> {
    crate::render::check_outputs_raw(&a.output)?;
    let src = SceneSource::resolve(&a.scene)?.source()?;
    let opt = LoadOptions { xml: a.xml.options(), ..LoadOptions::default() };
    let desc = src.parse_with(&opt.xml)?;
    let scene = build(desc.clone(), &src, &opt)?;
    args::print_warnings(&scene);
    let dir = a.output.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let dir = std::fs::canonicalize(dir).map_err(|e| Error::Io { path: dir.display().to_string(), reason: e.to_string() })?;
    let text = to_toml(&desc, &dir);
    std::fs::write(&a.output, text).map_err(|e| Error::Io { path: a.output.display().to_string(), reason: e.to_string() })?;
    Ok(())
}
