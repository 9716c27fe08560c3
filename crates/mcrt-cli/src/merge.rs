//! `mcrt merge`: pools independent renders of one scene (different seeds, or runs on several
//! machines) into the EXR the film would have produced for all of their samples together:
//! the count-weighted mean, the pooled variance of the mean and the total count. AOV layers
//! that every input has are pooled as count-weighted means too. The formulas are in
//! `mcrt::image::merge` and `docs/study-tools.md`.
//!
//! Parts of one render (`mcrt render --part K/P`) are recognised by what their files record:
//! they merge into the image of the whole render, bit for bit (`mcrt::image::part`), and
//! only with parts of the same render, each once, none missing unless `--partial`.

use crate::render::check_outputs_raw;
use anyhow::Result;
use clap::Args;
use mcrt::aov::{Aovs, EXR_LAYERS};
use mcrt::image::merge::{merge_files, write_render};
use mcrt::image::part::{merge_parts, read_part, PartFile};
use mcrt::image::{write_image_tagged, ExrTag, RenderLayers};
use mcrt::Error;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Two or more EXR files written by `mcrt render` (they carry the variance.R/G/B and count
    /// layers), all of the same size; or the parts of one render (`mcrt render --part K/P`),
    /// one or more.
    #[arg(required = true, num_args = 1.., value_name = "IN.exr")]
    pub inputs: Vec<PathBuf>,
    /// Merge the parts there are even if some are missing (a preview with fewer samples).
    #[arg(long)]
    pub partial: bool,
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
    if let Some(parts) = read_parts(&inputs)? {
        return merge_the_parts(&a, parts);
    }
    if inputs.len() < 2 {
        return Err(Error::Invalid(format!(
            "{}: one render alone; merge pools two or more renders, or the parts of one render (mcrt render --part K/P)",
            inputs[0].display()
        ))
        .into());
    }
    if a.partial {
        return Err(Error::Invalid("--partial: only for parts of one render (mcrt render --part K/P)".into()).into());
    }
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

/// The inputs as parts, `None` when none is one; refuses a mix of parts and whole renders.
fn read_parts<'a>(inputs: &[&'a Path]) -> Result<Option<Vec<PartFile<'a>>>> {
    let mut parts = Vec::new();
    let mut whole = None;
    for p in inputs {
        let is_exr = p.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        if !is_exr {
            // not a part: the pooling of whole renders says what is wrong with it
            whole = whole.or(Some(*p));
            continue;
        }
        match read_part(p)? {
            Some((info, film)) => parts.push((*p, info, film)),
            None => whole = whole.or(Some(*p)),
        }
    }
    match (parts.first(), whole) {
        (None, _) => Ok(None),
        (Some((part, info, _)), Some(w)) => Err(Error::Invalid(format!(
            "{} is {} of a render, {} is a whole render: parts merge with the other parts of their render only",
            part.display(),
            info.label(),
            w.display()
        ))
        .into()),
        (Some(_), None) => Ok(Some(parts)),
    }
}

/// Merges parts of one render and writes the image the whole render would have written.
fn merge_the_parts(a: &MergeArgs, parts: Vec<PartFile<'_>>) -> Result<()> {
    let m = merge_parts(&parts, a.partial)?;
    let layers = RenderLayers::from_film(&m.film);
    // the tag a render writes, so that the merge of all parts is the whole render's file
    write_image_tagged(&a.output, &layers.layers(0.0), &[("spp", ExrTag::Int(m.held as i32))])?;
    if !a.quiet {
        let p0 = &parts[0].1;
        let what = if m.missing.is_empty() {
            format!("all {} parts: {} spp", parts.len(), m.spp)
        } else {
            format!("{} parts: {} of {} spp (a preview; missing {})", parts.len(), m.held, m.spp, m.missing.join(", "))
        };
        let scene = p0.identity.iter().find(|(k, _)| k == "scene").map_or("", |(_, v)| v.as_str());
        println!("merged {what} of {scene}, {}x{} -> {}", m.film.width, m.film.height, a.output.display());
    }
    Ok(())
}
