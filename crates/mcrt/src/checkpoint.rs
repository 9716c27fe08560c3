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
//! # Format (version 1; all numbers little-endian)
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `MCRTCKPT` |
//! | 4 | format version (`u32`, 1) |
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
//! integrator as given (`name:key=value,…`) and the integrator as built (all options,
//! defaults included). Then `width × height` pixels, row-major from the top-left: the sums
//! of R, G, B (`f64`), the sums of their squares (`f64`), the count (`u64`).
//!
//! A file is written to a temporary name beside its target (`.NAME.tmp-PID`), flushed to
//! disk, renamed over the target, and the folder is flushed, so a checkpoint on disk is
//! always a whole one: the previous one until the rename, the new one after.

use crate::error::Error;
use crate::film::{Film, PixelSums};
use crate::integrator::{Integrator, IntegratorSpec};
use crate::render::{BadSample, Resume, BAD_SAMPLES_KEPT};
use crate::sampling::SamplerKind;
use crate::scene::{Scene, SceneSource};
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

/// The first eight bytes of every checkpoint.
pub const MAGIC: [u8; 8] = *b"MCRTCKPT";
/// The format version this mcrt writes and reads.
pub const VERSION: u32 = 1;
const HEADER_BYTES: u64 = 24;
const TRAILER_BYTES: u64 = 8;
const PIXEL_BYTES: u64 = 56;
/// Longest string field accepted when reading.
const MAX_STRING: usize = 1 << 16;
/// Size of the buffers files are read and written through.
const IO_BUFFER: usize = 1 << 20;

/// The checksum of the format: four lanes over 8-byte little-endian words, 32 bytes a step,
/// `lane = rotl(lane ^ word · K1, 31) · K2`; the last partial block is padded with zeros;
/// the lanes and the byte length are folded with a 64-bit finaliser. Every step is a
/// bijection of the lane for a fixed word and of the word for a fixed lane, so any change
/// confined to one word is always detected, and a truncation changes the length.
#[derive(Clone, Debug)]
pub struct Checksum {
    lanes: [u64; 4],
    block: [u8; 32],
    fill: usize,
    len: u64,
}

const K1: u64 = 0x9e37_79b9_7f4a_7c15;
const K2: u64 = 0xc2b2_ae3d_27d4_eb4f;

impl Default for Checksum {
    fn default() -> Self {
        Self::new()
    }
}

impl Checksum {
    pub fn new() -> Self {
        Checksum { lanes: [K1, K2, !K1, !K2], block: [0; 32], fill: 0, len: 0 }
    }

    #[inline]
    fn step(lanes: &mut [u64; 4], b: &[u8]) {
        for (i, lane) in lanes.iter_mut().enumerate() {
            let mut w = [0u8; 8];
            w.copy_from_slice(&b[8 * i..8 * i + 8]);
            *lane = (*lane ^ u64::from_le_bytes(w).wrapping_mul(K1)).rotate_left(31).wrapping_mul(K2);
        }
    }

    pub fn update(&mut self, mut data: &[u8]) {
        self.len += data.len() as u64;
        if self.fill > 0 {
            let take = (32 - self.fill).min(data.len());
            self.block[self.fill..self.fill + take].copy_from_slice(&data[..take]);
            self.fill += take;
            data = &data[take..];
            if self.fill < 32 {
                return;
            }
            let b = self.block;
            Self::step(&mut self.lanes, &b);
            self.fill = 0;
        }
        let mut blocks = data.chunks_exact(32);
        for b in &mut blocks {
            Self::step(&mut self.lanes, b);
        }
        let rest = blocks.remainder();
        self.block[..rest.len()].copy_from_slice(rest);
        self.fill = rest.len();
    }

    pub fn finish(mut self) -> u64 {
        if self.fill > 0 {
            self.block[self.fill..].fill(0);
            let b = self.block;
            Self::step(&mut self.lanes, &b);
        }
        let mut h = self.len;
        for lane in self.lanes {
            h = crate::sampling::rng::mix64(h ^ lane).wrapping_mul(K1);
        }
        crate::sampling::rng::mix64(h)
    }
}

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
            SamplerKind::Independent => 0,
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
            integrator_spec: spec_text(spec),
            integrator: format!("{integrator:?}"),
        }
    }

    /// The first setting in which a render with identity `now` differs from the one that
    /// wrote this checkpoint, said in a sentence; `None` when it may resume it.
    pub fn difference(&self, now: &RenderIdentity) -> Option<String> {
        let name = |k: SamplerKind| if k == SamplerKind::Stratified { "stratified" } else { "independent" };
        if self.mcrt_version != now.mcrt_version {
            return Some(format!(
                "mcrt version differs: the checkpoint was written by mcrt {}, this is mcrt {}",
                self.mcrt_version, now.mcrt_version
            ));
        }
        if (self.width, self.height) != (now.width, now.height) {
            return Some(format!(
                "resolution differs: the checkpoint is {}x{}, this render is {}x{}",
                self.width, self.height, now.width, now.height
            ));
        }
        if self.scene_hash != now.scene_hash {
            return Some(format!(
                "scene differs: the checkpoint is of `{}` (scene hash {:016x}), this render is of `{}` (scene hash {:016x}); \
                 the scene text and the files it names must not change",
                self.scene_name, self.scene_hash, now.scene_name, now.scene_hash
            ));
        }
        if self.seed != now.seed {
            return Some(format!("seed differs: the checkpoint has --seed {}, this render has --seed {}", self.seed, now.seed));
        }
        if self.sampler != now.sampler {
            return Some(format!(
                "sampler differs: the checkpoint used the {} sampler, this render the {} sampler",
                name(self.sampler),
                name(now.sampler)
            ));
        }
        if self.sample_plan != now.sample_plan {
            return Some(format!(
                "sample plan differs: the checkpoint's stratified sampler plans {} samples per pixel, this render {} \
                 (with the stratified sampler --spp must stay the same)",
                self.sample_plan, now.sample_plan
            ));
        }
        if self.integrator != now.integrator {
            return Some(format!(
                "integrator differs: the checkpoint used `{}`, this render uses `{}`",
                self.integrator_spec, now.integrator_spec
            ));
        }
        None
    }
}

/// An integrator spec as one line, options sorted: `path:max_depth=8,rr=off`.
pub fn spec_text(spec: &IntegratorSpec) -> String {
    let mut opts: Vec<String> = spec
        .options
        .iter()
        .map(|(k, v)| match v {
            toml::Value::String(s) => format!("{k}={s}"),
            other => format!("{k}={other}"),
        })
        .collect();
    opts.sort();
    if opts.is_empty() {
        spec.name.clone()
    } else {
        format!("{}:{}", spec.name, opts.join(","))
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

/// The body's fields (everything before the pixels), encoded.
fn encode_fields(id: &RenderIdentity, state: &Resume) -> Vec<u8> {
    let mut f = Vec::with_capacity(256);
    f.extend_from_slice(&id.width.to_le_bytes());
    f.extend_from_slice(&id.height.to_le_bytes());
    f.extend_from_slice(&id.seed.to_le_bytes());
    f.extend_from_slice(&u32::from(id.sampler == SamplerKind::Stratified).to_le_bytes());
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
        }
        w.put(&chunk)?;
    }
    let sum = w.sum.clone().finish();
    w.out.write_all(&sum.to_le_bytes())?;
    let file = w.out.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()?;
    Ok(HEADER_BYTES + body + TRAILER_BYTES)
}

/// What a checkpoint says besides its pixels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckpointInfo {
    pub identity: RenderIdentity,
    pub state: Resume,
    /// Byte offset of the first pixel.
    pixels_at: u64,
}

/// Reads exactly `buf.len()` bytes, folding them into `sum`; a short file is reported as
/// truncated.
fn take(r: &mut impl Read, buf: &mut [u8], sum: &mut Checksum) -> Result<(), String> {
    r.read_exact(buf).map_err(|e| match e.kind() {
        std::io::ErrorKind::UnexpectedEof => "truncated: the file ends early".to_string(),
        _ => e.to_string(),
    })?;
    sum.update(buf);
    Ok(())
}

/// Field reader over the decoded body prefix.
struct Fields<'a> {
    b: &'a [u8],
    at: usize,
}

impl Fields<'_> {
    fn bytes(&mut self, n: usize) -> Result<&[u8], String> {
        if self.at + n > self.b.len() {
            return Err("damaged: the fields run past the end of the body".into());
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, String> {
        let mut w = [0u8; 4];
        w.copy_from_slice(self.bytes(4)?);
        Ok(u32::from_le_bytes(w))
    }
    fn u64(&mut self) -> Result<u64, String> {
        let mut w = [0u8; 8];
        w.copy_from_slice(self.bytes(8)?);
        Ok(u64::from_le_bytes(w))
    }
    fn string(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        if n > MAX_STRING {
            return Err(format!("damaged: a text field of {n} bytes (at most {MAX_STRING})"));
        }
        String::from_utf8(self.bytes(n)?.to_vec()).map_err(|_| "damaged: a text field is not UTF-8".to_string())
    }
}

/// Checks that `path` is a whole, undamaged checkpoint of this format (magic, version,
/// length, checksum over every byte) and returns what it says besides its pixels. Reads the
/// whole file through a small buffer.
pub fn verify(path: &Path) -> Result<CheckpointInfo, Error> {
    verify_inner(path).map_err(|e| io_err(path, e))
}

fn verify_inner(path: &Path) -> Result<CheckpointInfo, String> {
    let file = File::open(path).map_err(|e| e.to_string())?;
    let file_len = file.metadata().map_err(|e| e.to_string())?.len();
    if file.metadata().map_err(|e| e.to_string())?.is_dir() {
        return Err("is a folder, not a checkpoint".into());
    }
    let mut r = BufReader::with_capacity(IO_BUFFER, file);
    let mut sum = Checksum::new();
    let mut head = [0u8; HEADER_BYTES as usize];
    if file_len < HEADER_BYTES + TRAILER_BYTES {
        let mut start = vec![0u8; file_len as usize];
        r.read_exact(&mut start).map_err(|e| e.to_string())?;
        if start.len() < 8 || start[..8] != MAGIC {
            return Err("not an mcrt checkpoint (no MCRTCKPT magic)".into());
        }
        return Err(format!("truncated: {file_len} bytes, shorter than a checkpoint's header"));
    }
    take(&mut r, &mut head, &mut sum)?;
    if head[..8] != MAGIC {
        return Err("not an mcrt checkpoint (no MCRTCKPT magic)".into());
    }
    let word = |i: usize| u32::from_le_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
    let version = word(8);
    if version != VERSION {
        return Err(format!("checkpoint format version {version}; this mcrt reads version {VERSION}"));
    }
    let mut b8 = [0u8; 8];
    b8.copy_from_slice(&head[16..24]);
    let body = u64::from_le_bytes(b8);
    let expected = HEADER_BYTES.checked_add(body).and_then(|v| v.checked_add(TRAILER_BYTES));
    match expected {
        Some(n) if n == file_len => {}
        Some(n) if n > file_len => return Err(format!("truncated: the header announces {n} bytes, the file has {file_len}")),
        _ => return Err(format!("damaged: the header announces a body of {body} bytes, the file has {file_len} bytes in all")),
    }
    // the fields come first and are small: keep the start of the body to decode them
    let keep = body.min(48 + 12 * BAD_SAMPLES_KEPT as u64 + 4 * (4 + MAX_STRING as u64)) as usize;
    let mut prefix = vec![0u8; keep];
    take(&mut r, &mut prefix, &mut sum)?;
    let mut left = body - keep as u64;
    let mut buf = vec![0u8; IO_BUFFER];
    while left > 0 {
        let n = left.min(IO_BUFFER as u64) as usize;
        take(&mut r, &mut buf[..n], &mut sum)?;
        left -= n as u64;
    }
    let mut trailer = [0u8; 8];
    r.read_exact(&mut trailer).map_err(|e| e.to_string())?;
    if sum.finish() != u64::from_le_bytes(trailer) {
        return Err("damaged: checksum mismatch (the file was changed or corrupted after it was written)".into());
    }
    let mut f = Fields { b: &prefix, at: 0 };
    let width = f.u32()?;
    let height = f.u32()?;
    let seed = f.u64()?;
    let sampler = match f.u32()? {
        0 => SamplerKind::Independent,
        1 => SamplerKind::Stratified,
        k => return Err(format!("damaged: unknown sampler code {k}")),
    };
    let sample_plan = f.u32()?;
    let spp = f.u32()?;
    let listed = f.u32()? as usize;
    if listed > BAD_SAMPLES_KEPT {
        return Err(format!("damaged: {listed} bad samples listed (at most {BAD_SAMPLES_KEPT})"));
    }
    let scene_hash = f.u64()?;
    let bad_samples = f.u64()?;
    let mut first_bad = Vec::with_capacity(listed);
    for _ in 0..listed {
        first_bad.push(BadSample { x: f.u32()?, y: f.u32()?, index: f.u32()? });
    }
    let mcrt_version = f.string()?;
    let scene_name = f.string()?;
    let integrator_spec = f.string()?;
    let integrator = f.string()?;
    let pixels_at = HEADER_BYTES + f.at as u64;
    let pixel_bytes = width as u64 * height as u64 * PIXEL_BYTES;
    if f.at as u64 + pixel_bytes != body {
        return Err(format!(
            "damaged: {width}x{height} pixels need {} bytes of body, the header announces {body}",
            f.at as u64 + pixel_bytes
        ));
    }
    let identity =
        RenderIdentity { mcrt_version, scene_name, scene_hash, width, height, seed, sampler, sample_plan, integrator_spec, integrator };
    Ok(CheckpointInfo { identity, state: Resume { spp, bad_samples, first_bad }, pixels_at })
}

/// Reads the film of a checkpoint that [`verify`] accepted as `info`. The checksum is
/// computed again (the file may have changed since), and every pixel must hold `spp`
/// finite, non-negative sums.
pub fn read_film(path: &Path, info: &CheckpointInfo) -> Result<Film, Error> {
    read_film_inner(path, info).map_err(|e| io_err(path, e))
}

fn read_film_inner(path: &Path, info: &CheckpointInfo) -> Result<Film, String> {
    let file = File::open(path).map_err(|e| e.to_string())?;
    let mut r = BufReader::with_capacity(IO_BUFFER, file);
    let mut sum = Checksum::new();
    let mut start = vec![0u8; info.pixels_at as usize];
    take(&mut r, &mut start, &mut sum)?;
    let (w, h) = (info.identity.width, info.identity.height);
    let mut film = Film::new(w, h);
    let per_chunk = IO_BUFFER / PIXEL_BYTES as usize;
    let mut buf = vec![0u8; per_chunk * PIXEL_BYTES as usize];
    let spp = info.state.spp as u64;
    let mut index = 0usize;
    for pixels in film.pixels.chunks_mut(per_chunk) {
        let bytes = &mut buf[..pixels.len() * PIXEL_BYTES as usize];
        take(&mut r, bytes, &mut sum)?;
        for (p, b) in pixels.iter_mut().zip(bytes.chunks_exact(PIXEL_BYTES as usize)) {
            let word = |i: usize| {
                let mut v = [0u8; 8];
                v.copy_from_slice(&b[8 * i..8 * i + 8]);
                u64::from_le_bytes(v)
            };
            let mut px = PixelSums { count: word(6), ..Default::default() };
            for c in 0..3 {
                px.sum[c] = f64::from_bits(word(c));
                px.sum_sq[c] = f64::from_bits(word(3 + c));
            }
            let finite = px.sum.iter().chain(&px.sum_sq).all(|v| v.is_finite() && *v >= 0.0);
            if px.count != spp || !finite {
                let (x, y) = (index % w as usize, index / w as usize);
                return Err(format!("damaged: pixel ({x}, {y}) does not hold {spp} samples of finite, non-negative values"));
            }
            *p = px;
            index += 1;
        }
    }
    let mut trailer = [0u8; 8];
    r.read_exact(&mut trailer).map_err(|e| e.to_string())?;
    if sum.finish() != u64::from_le_bytes(trailer) {
        return Err("damaged: checksum mismatch (the file changed while it was read)".into());
    }
    Ok(film)
}

#[cfg(test)]
mod tests {
    use super::*;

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
            integrator: "Path(max_depth: 8)".into(),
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
    fn checksum_does_not_depend_on_how_the_bytes_are_split() {
        let data: Vec<u8> = (0..1000u32).map(|i| (i * 7 + i / 13) as u8).collect();
        let mut whole = Checksum::new();
        whole.update(&data);
        let whole = whole.finish();
        for step in [1, 5, 31, 32, 33, 100] {
            let mut c = Checksum::new();
            for part in data.chunks(step) {
                c.update(part);
            }
            assert_eq!(c.finish(), whole, "split every {step} bytes");
        }
        // a changed byte, an appended zero and a dropped byte all change it
        let mut other = data.clone();
        other[500] ^= 1;
        let sum = |d: &[u8]| {
            let mut c = Checksum::new();
            c.update(d);
            c.finish()
        };
        assert_ne!(sum(&other), whole);
        let mut longer = data.clone();
        longer.push(0);
        assert_ne!(sum(&longer), whole);
        assert_ne!(sum(&data[..999]), whole);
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
        assert!(a.difference(&b).unwrap().starts_with("seed differs"));
        let mut b = a.clone();
        b.scene_name = "other".into();
        assert_eq!(a.difference(&b), None, "the name alone is not compared");
        b.scene_hash ^= 1;
        assert!(a.difference(&b).unwrap().starts_with("scene differs"));
        let mut b = a.clone();
        b.integrator = "Path(max_depth: 9)".into();
        assert!(a.difference(&b).unwrap().contains("integrator differs"));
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
