//! `mcrt render --part K/P`: one of `P` disjoint slices of the sample indices of a render,
//! for array jobs (Slurm, Kubernetes Indexed Jobs, HTCondor, GNU parallel); `mcrt merge`
//! puts the parts together into the image of the whole render (`mcrt::image::part`).

use mcrt::checkpoint::RenderIdentity;
use mcrt::image::part::PartInfo;
use mcrt::render::Resume;
use mcrt::Error;
use std::ops::Range;
use std::path::Path;

/// `--part K/P`: part `K` (from 0) of `P`.
pub fn parse_part(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("expected K/P, part K (0 ≤ K < P) of P parts, such as 0/4, got `{s}`");
    let (k, p) = s.split_once('/').ok_or_else(bad)?;
    let (k, p): (u32, u32) = (k.trim().parse().map_err(|_| bad())?, p.trim().parse().map_err(|_| bad())?);
    if p == 0 || k >= p {
        return Err(bad());
    }
    Ok((k, p))
}

/// The sample range of part `(k, p)` of a render of `spp` samples per pixel; refuses more
/// parts than samples (a part of no samples).
pub fn range(part: (u32, u32), spp: u32) -> Result<Range<u32>, Error> {
    let (k, p) = part;
    if p > spp {
        return Err(Error::Invalid(format!(
            "--part: {k}/{p}: {p} parts of {spp} samples per pixel; at most {spp} parts (one sample each)"
        )));
    }
    Ok(PartInfo::range(k, p, spp))
}

/// What a part's file says of the render it belongs to: every field of the identity that
/// decides the samples.
pub fn identity_fields(id: &RenderIdentity) -> Vec<(String, String)> {
    vec![
        ("mcrt".into(), id.mcrt_version.clone()),
        ("scene".into(), id.scene_name.clone()),
        ("scene_hash".into(), format!("{:016x}", id.scene_hash)),
        ("size".into(), format!("{}x{}", id.width, id.height)),
        ("seed".into(), id.seed.to_string()),
        ("sampler".into(), id.sampler.name().to_string()),
        ("integrator".into(), id.integrator.clone()),
    ]
}

/// Checks that a checkpoint resumed by part `range` may be one of this part: it is at a
/// sample count inside the part's range. (Its film is then read as holding samples
/// `range.start..state.spp`, and every pixel's count must say so.)
pub fn check_resumed(path: &Path, range: &Range<u32>, state: &Resume) -> Result<(), Error> {
    if state.spp < range.start || state.spp > range.end {
        return Err(Error::Invalid(format!(
            "--resume: {}: at sample {} of every pixel, outside this part's samples {}..{}: the checkpoint of another part or render",
            path.display(),
            state.spp,
            range.start,
            range.end
        )));
    }
    Ok(())
}
