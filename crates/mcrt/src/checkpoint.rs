//! Checkpoints: the state of a render on disk, so that a long render can stop (a signal, a
//! crash, a reboot) and go on later with the same result, bit for bit.
//!
//! A checkpoint holds the film (every pixel's sums, sums of squares and count), the samples
//! per pixel done, the bad samples found so far, and everything that decides the samples:
//! the scene (a hash of its text and of every file it names), the resolution, the seed, the
//! sampler and its plan, and the integrator with all its options. A render resumed from it
//! draws samples `spp, spp + 1, …` of every pixel from the same streams and adds them in the
//! same order, so it ends with the film an uninterrupted render would have.
//!
//! # Format (version 2; all numbers little-endian)
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `MCRTCKPT` |
//! | 4 | format version (`u32`, 2) |
//! | 4 | flags (`u32`, 0) |
//! | 8 | length `B` of the body (`u64`) |
//! | `B` | body: fields, then pixels |
//! | 8 | checksum of every byte before it ([`Checksum`]) |
//!
//! Body fields, in order: width, height (`u32`); seed (`u64`); sampler (`u32`: 0
//! independent, 1 stratified); sample plan (`u32`: the stratified sampler's planned spp, 0
//! otherwise); spp done (`u32`); number `N` of bad samples listed (`u32`, at most 8); scene
//! hash (`u64`); bad samples in total (`u64`); `N` × (x, y, sample index) (`u32` each); four
//! strings, each a `u32` length and UTF-8 bytes: the mcrt version, the scene's name, the
//! integrator as given (`name:key=value,…`) and the integrator as built
//! ([`Integrator::canonical`]: every option, defaults included, in alphabetical order). Then `width × height` pixels, row-major from the top-left: the sums
//! of R, G, B (`f64`, weighted by the filter: `Σ w L`), the sums of their squares (`f64`,
//! `Σ w² L²`), the count (`u64`), the sum of the weights and of their squares (`f64`), the
//! sums `Σ w² L` of R, G, B (`f64`) and the weighted sum of alpha (`f64`) (see `film`).
//!
//! A file is written to a temporary name beside its target (`.NAME.tmp-PID`), flushed to
//! disk, renamed over the target, and the folder is flushed, so a checkpoint on disk is
//! always a whole one: the previous one until the rename, the new one after.

use crate::error::{Error, Setting, Text};
use crate::film::Film;
use crate::integrator::{Integrator, IntegratorSpec};
use crate::render::{Resume, BAD_SAMPLES_KEPT};
use crate::sampling::SamplerKind;
use crate::scene::{Scene, SceneSource};
use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::Path;

mod checksum;
mod read;

pub use checksum::Checksum;
pub use read::{read_film, read_film_from, verify, CheckpointInfo};

/// The first eight bytes of every checkpoint.
pub const MAGIC: [u8; 8] = *b"MCRTCKPT";
/// The format version this mcrt writes and reads.
/// Version 2 stores the integrator as built in its canonical text
/// ([`Integrator::canonical`]); version 1 stored a debug dump of it and is not read.
/// Version 3 adds the filter's weight sums and alpha to every pixel (104 bytes instead of
/// 56); version 2 is not read.
pub const VERSION: u32 = 3;
const HEADER_BYTES: u64 = 24;
const TRAILER_BYTES: u64 = 8;
const PIXEL_BYTES: u64 = 104;
/// Longest string field accepted when reading.
const MAX_STRING: usize = 1 << 16;
/// Size of the buffers files are read and written through.
const IO_BUFFER: usize = 1 << 20;

/// Everything besides the film that decides a render's samples: a checkpoint is resumed only
/// by a render with the same identity.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RenderIdentity {
    pub mcrt_version: String,
    /// Shown in messages; not compared (the hash is).
    pub scene_name: String,
    /// [`scene_fingerprint`]: the scene text and every file it names.
    pub scene_hash: u64,
    pub width: u32,
    pub height: u32,
    pub seed: u64,
    pub sampler: SamplerKind,
    /// The stratified sampler's planned spp (its strata depend on it); 0 for the others.
    pub sample_plan: u32,
    /// The integrator as given, `name:key=value,…` (for messages).
    pub integrator_spec: String,
    /// The integrator as built, every option included (compared).
    pub integrator: String,
}

impl RenderIdentity {
    /// The identity of a render of `scene` (with `scene_hash` from [`scene_fingerprint`]).
    pub fn new(
        scene: &Scene,
        scene_hash: u64,
        spec: &IntegratorSpec,
        integrator: &Integrator,
        settings: &crate::render::RenderSettings,
    ) -> Self {
        let sample_plan = match settings.sampler {
            SamplerKind::Stratified => crate::render::planned_spp(settings.budget),
            SamplerKind::Independent | SamplerKind::Sobol | SamplerKind::Pmj => 0,
        };
        RenderIdentity {
            mcrt_version: env!("CARGO_PKG_VERSION").to_string(),
            scene_name: scene.name.clone(),
            scene_hash,
            width: scene.width,
            height: scene.height,
            seed: settings.seed,
            sampler: settings.sampler,
            sample_plan,
            integrator_spec: spec.text(),
            integrator: integrator.canonical(),
        }
    }

    /// The first setting in which a render with identity `now` differs from the one that
    /// wrote this checkpoint, said in a sentence; `None` when it may resume it.
    pub fn difference(&self, now: &RenderIdentity) -> Option<Text> {
        if self.mcrt_version != now.mcrt_version {
            return Some(Text::new(format!(
                "mcrt version differs: the checkpoint was written by mcrt {}, this is mcrt {}",
                self.mcrt_version, now.mcrt_version
            )));
        }
        if (self.width, self.height) != (now.width, now.height) {
            return Some(Text::new(format!(
                "resolution differs: the checkpoint is {}x{}, this render is {}x{}",
                self.width, self.height, now.width, now.height
            )));
        }
        if self.scene_hash != now.scene_hash {
            return Some(Text::new(format!(
                "scene differs: the checkpoint is of `{}` (scene hash {:016x}), this render is of `{}` (scene hash {:016x}); \
                 the scene text and the files it names must not change",
                self.scene_name, self.scene_hash, now.scene_name, now.scene_hash
            )));
        }
        if self.seed != now.seed {
            let t = Text::new("seed differs: the checkpoint has ").setting(Setting::Seed, self.seed).then(", this render has ");
            return Some(t.setting(Setting::Seed, now.seed));
        }
        if self.sampler != now.sampler {
            return Some(Text::new(format!(
                "sampler differs: the checkpoint used the {} sampler, this render the {} sampler",
                self.sampler.name(),
                now.sampler.name()
            )));
        }
        if self.sample_plan != now.sample_plan {
            let t = Text::new(format!(
                "sample plan differs: the checkpoint's stratified sampler plans {} samples per pixel, this render {} \
                 (with the stratified sampler ",
                self.sample_plan, now.sample_plan
            ));
            return Some(t.setting(Setting::Spp, "").then(" must stay the same)"));
        }
        if self.integrator != now.integrator {
            return Some(Text::new(format!(
                "integrator differs: the checkpoint used `{}`, this render uses `{}`",
                self.integrator_spec, now.integrator_spec
            )));
        }
        None
    }
}

/// A hash of a scene's text and of the bytes of every file it names (meshes, environment
/// maps), so that a checkpoint is not resumed after any of them changed.
pub fn scene_fingerprint(src: &SceneSource, scene: &Scene) -> Result<u64, Error> {
    let source = src.source()?;
    let mut h = Checksum::new();
    h.update(&scene.source_hash.to_le_bytes());
    h.update(&(source.text.len() as u64).to_le_bytes());
    h.update(source.text.as_bytes());
    let mut buf = vec![0u8; IO_BUFFER];
    for path in &scene.files {
        let mut file = File::open(path).map_err(|e| io_err(path, e))?;
        let mut fh = Checksum::new();
        loop {
            let n = file.read(&mut buf).map_err(|e| io_err(path, e))?;
            if n == 0 {
                break;
            }
            fh.update(&buf[..n]);
        }
        // the name as the scene wrote it, so that the hash does not depend on where mcrt runs
        h.update(path.strip_prefix(&source.dir).unwrap_or(path).as_os_str().as_encoded_bytes());
        h.update(&fh.finish().to_le_bytes());
    }
    Ok(h.finish())
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io { path: path.display().to_string(), reason: e.to_string() }
}

pub use crate::atomic::temp_path;

/// Removes temporary files of `path` (see [`temp_path`]) left by processes that no longer
/// run (killed while writing). Returns how many were removed. Does nothing where running
/// processes cannot be looked up (no `/proc`).
pub fn remove_stale_temps(path: &Path) -> usize {
    if !Path::new("/proc/self").exists() {
        return 0;
    }
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else { return 0 };
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let prefix = format!(".{name}.tmp-");
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let mut removed = 0;
    for e in entries.flatten() {
        let fname = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = fname.strip_prefix(&prefix).and_then(|p| p.parse::<u32>().ok()) else { continue };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() && std::fs::remove_file(e.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// Writes bytes through a buffer into a file while folding them into a checksum.
struct HashWriter {
    out: BufWriter<File>,
    sum: Checksum,
}

impl HashWriter {
    fn put(&mut self, b: &[u8]) -> std::io::Result<()> {
        self.sum.update(b);
        self.out.write_all(b)
    }
}

fn put_str(w: &mut HashWriter, s: &str) -> std::io::Result<()> {
    w.put(&(s.len() as u32).to_le_bytes())?;
    w.put(s.as_bytes())
}

/// The sampler's code in a checkpoint.
pub(crate) fn sampler_code(k: SamplerKind) -> u32 {
    match k {
        SamplerKind::Independent => 0,
        SamplerKind::Stratified => 1,
        SamplerKind::Sobol => 2,
        SamplerKind::Pmj => 3,
    }
}

/// The body's fields (everything before the pixels), encoded.
fn encode_fields(id: &RenderIdentity, state: &Resume) -> Vec<u8> {
    let mut f = Vec::with_capacity(256);
    f.extend_from_slice(&id.width.to_le_bytes());
    f.extend_from_slice(&id.height.to_le_bytes());
    f.extend_from_slice(&id.seed.to_le_bytes());
    f.extend_from_slice(&sampler_code(id.sampler).to_le_bytes());
    f.extend_from_slice(&id.sample_plan.to_le_bytes());
    f.extend_from_slice(&state.spp.to_le_bytes());
    let listed = &state.first_bad[..state.first_bad.len().min(BAD_SAMPLES_KEPT)];
    f.extend_from_slice(&(listed.len() as u32).to_le_bytes());
    f.extend_from_slice(&id.scene_hash.to_le_bytes());
    f.extend_from_slice(&state.bad_samples.to_le_bytes());
    for b in listed {
        for v in [b.x, b.y, b.index] {
            f.extend_from_slice(&v.to_le_bytes());
        }
    }
    f
}

/// Writes a checkpoint of `film` (which holds `state.spp` samples in every pixel) to `path`,
/// atomically (see the module docs). Returns the file's size in bytes.
pub fn write(path: &Path, id: &RenderIdentity, state: &Resume, film: &Film) -> Result<u64, Error> {
    let tmp = temp_path(path);
    let res = write_to(&tmp, id, state, film);
    let res = res.and_then(|n| {
        std::fs::rename(&tmp, path)?;
        // the rename itself is on disk only once the folder is
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(n)
    });
    res.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(path, format!("cannot write the checkpoint: {e}"))
    })
}

fn write_to(tmp: &Path, id: &RenderIdentity, state: &Resume, film: &Film) -> std::io::Result<u64> {
    let fields = encode_fields(id, state);
    let strings = [&id.mcrt_version, &id.scene_name, &id.integrator_spec, &id.integrator];
    let strings_len: u64 = strings.iter().map(|s| 4 + s.len() as u64).sum();
    let body = fields.len() as u64 + strings_len + film.pixels.len() as u64 * PIXEL_BYTES;
    let file = File::create(tmp)?;
    let mut w = HashWriter { out: BufWriter::with_capacity(IO_BUFFER, file), sum: Checksum::new() };
    w.put(&MAGIC)?;
    w.put(&VERSION.to_le_bytes())?;
    w.put(&0u32.to_le_bytes())?;
    w.put(&body.to_le_bytes())?;
    w.put(&fields)?;
    for s in strings {
        put_str(&mut w, s)?;
    }
    // pixels in chunks: one buffer copy and one checksum call per chunk
    let mut chunk = Vec::with_capacity(IO_BUFFER);
    for px in film.pixels.chunks(IO_BUFFER / PIXEL_BYTES as usize) {
        chunk.clear();
        for p in px {
            for v in p.sum.iter().chain(&p.sum_sq) {
                chunk.extend_from_slice(&v.to_le_bytes());
            }
            chunk.extend_from_slice(&p.count.to_le_bytes());
            for v in [p.weight, p.weight_sq].iter().chain(&p.sum_w2).chain([&p.alpha]) {
                chunk.extend_from_slice(&v.to_le_bytes());
            }
        }
        w.put(&chunk)?;
    }
    let sum = w.sum.clone().finish();
    w.out.write_all(&sum.to_le_bytes())?;
    let file = w.out.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()?;
    Ok(HEADER_BYTES + body + TRAILER_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::names::Named;
    use crate::render::BadSample;

    fn identity() -> RenderIdentity {
        RenderIdentity {
            mcrt_version: "0.1.0".into(),
            scene_name: "test".into(),
            scene_hash: 0x1234_5678_9abc_def0,
            width: 3,
            height: 2,
            seed: 7,
            sampler: SamplerKind::Independent,
            sample_plan: 0,
            integrator_spec: "path:max_depth=8".into(),
            integrator: "path:max_depth=8".into(),
        }
    }

    fn film(spp: u64) -> Film {
        let mut f = Film::new(3, 2);
        for (i, p) in f.pixels.iter_mut().enumerate() {
            for s in 0..spp {
                p.add(crate::math::Rgb::new(i as f32 * 0.25, s as f32, 1.0 / (1 + i + s as usize) as f32));
            }
        }
        f
    }

    #[test]
    fn round_trip_and_damage() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.ckpt");
        let state = Resume { spp: 4, bad_samples: 2, first_bad: vec![BadSample { x: 1, y: 0, index: 2 }] };
        let f = film(4);
        let n = write(&p, &identity(), &state, &f).unwrap();
        assert_eq!(std::fs::metadata(&p).unwrap().len(), n);
        assert!(!temp_path(&p).exists());
        let info = verify(&p).unwrap();
        assert_eq!(info.identity, identity());
        assert_eq!(info.state, state);
        assert_eq!(read_film(&p, &info).unwrap(), f);

        let bytes = std::fs::read(&p).unwrap();
        let check = |b: &[u8], needle: &str| {
            std::fs::write(&p, b).unwrap();
            let e = verify(&p).unwrap_err().to_string();
            assert!(e.contains(needle), "`{e}` should say `{needle}`");
        };
        check(&bytes[..bytes.len() - 1], "truncated");
        check(&bytes[..10], "truncated");
        for at in [30, 100, bytes.len() - 20, bytes.len() - 3] {
            let mut b = bytes.clone();
            b[at] ^= 0x40;
            check(&b, "checksum");
        }
        let mut b = bytes.clone();
        b[8] = 9;
        check(&b, "version 9");
        check(b"hello, world, this is not a checkpoint at all", "not an mcrt checkpoint");
    }

    #[test]
    fn identities_name_what_differs() {
        let a = identity();
        assert_eq!(a.difference(&a.clone()), None);
        let mut b = a.clone();
        b.seed = 8;
        let d = a.difference(&b).unwrap();
        assert_eq!(d.to_string(), "seed differs: the checkpoint has seed 7, this render has seed 8");
        assert_eq!(d.render(&|s| format!("<{}>", s.name())), "seed differs: the checkpoint has <seed> 7, this render has <seed> 8");
        let mut b = a.clone();
        b.scene_name = "other".into();
        assert_eq!(a.difference(&b), None, "the name alone is not compared");
        b.scene_hash ^= 1;
        assert!(a.difference(&b).unwrap().to_string().starts_with("scene differs"));
        let mut b = a.clone();
        b.integrator = "path:max_depth=9".into();
        assert!(a.difference(&b).unwrap().to_string().contains("integrator differs"));
    }

    #[test]
    fn stale_temps_of_dead_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.ckpt");
        // no process has the largest pid; our own pid is alive
        let dead = dir.path().join(".a.ckpt.tmp-4294967295");
        let ours = temp_path(&p);
        let other = dir.path().join(".b.ckpt.tmp-4294967295");
        for f in [&dead, &ours, &other] {
            std::fs::write(f, b"x").unwrap();
        }
        assert_eq!(remove_stale_temps(&p), 1);
        assert!(!dead.exists() && ours.exists() && other.exists());
    }
}
