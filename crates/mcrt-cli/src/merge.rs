//! `mcrt merge`: pools independent renders of one scene (different seeds, or runs on several
//! machines) into the EXR the film would have produced for all of their samples together:
//! the count-weighted mean, the pooled variance of the mean and the total count. AOV layers
//! that every input has are pooled as count-weighted means too. The formulas are in
//! `mcrt::image::merge` and `docs/study-tools.md`.

use crate::render::check_outputs_raw;
use anyhow::Result;
use clap::Args;
use mcrt::aov::{Aovs, EXR_LAYERS};
use mcrt::image::merge::{merge_files, write_render};
use mcrt::Error;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Two or more EXR files written by `mcrt render` (they carry the variance.R/G/B and count
    /// layers), all of the same size.
    #[arg(required = true, num_args = 2.., value_name = "IN.exr")]
    pub inputs: Vec<PathBuf>,
    /// The merged EXR file.
    #[arg(short = 'o', long = "output", value_name = "OUT.exr", required = true)]
    pub output: PathBuf,
    /// No summary line.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

pub fn run(a: MergeArgs) -> Result<()> {
    let is_exr = a.output.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if !is_exr {
        return Err(Error::Invalid(format!(
            "-o: {}: must be an .exr file (only EXR holds the variance and count layers)",
            a.output.display()
        ))
        .into());
    }
    check_outputs_raw(&a.output)?;
    let inputs: Vec<&Path> = a.inputs.iter().map(PathBuf::as_path).collect();
    let (pooled, dropped) = merge_files(&inputs, &EXR_LAYERS)?;
    let aovs = Aovs::from_pooled(&pooled).map(|a| a.exr_channels()).unwrap_or_default();
    write_render(&a.output, &pooled, &aovs)?;
    if !a.quiet {
        let min = pooled.count.iter().copied().fold(f64::INFINITY, f64::min);
        let max = pooled.max_count();
        let spp = if min == max { format!("{max} spp") } else { format!("{min}..{max} spp") };
        let names: Vec<&str> = pooled.layers.iter().map(|l| l.name).collect();
        let kept = if names.is_empty() { String::new() } else { format!(", AOV layers {}", names.join(", ")) };
        let left = if dropped.is_empty() { String::new() } else { format!(" (left out, not in every input: {})", dropped.join(", ")) };
        println!("merged {} renders: {}x{}, {spp}{kept}{left} -> {}", inputs.len(), pooled.width, pooled.height, a.output.display());
    }
    Ok(())
}
