//! Reading a checkpoint: every byte checked before any is used.

use super::{
    io_err, Checksum, RenderIdentity, BAD_SAMPLES_KEPT, HEADER_BYTES, IO_BUFFER, MAGIC, MAX_STRING, PIXEL_BYTES, TRAILER_BYTES, VERSION,
};
use crate::error::Error;
use crate::film::{Film, PixelSums};
use crate::render::{BadSample, Resume};
use crate::sampling::SamplerKind;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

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
    let code = f.u32()?;
    let Some(sampler) = <SamplerKind as crate::names::Named>::all().find(|&s| super::sampler_code(s) == code) else {
        return Err(format!("damaged: unknown sampler code {code}"));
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
    read_film_inner(path, info, 0).map_err(|e| io_err(path, e))
}

/// [`read_film`] of the checkpoint of a part of a render (`mcrt render --part`), whose film
/// holds samples `first..spp`: every pixel must hold `spp − first`.
pub fn read_film_from(path: &Path, info: &CheckpointInfo, first: u32) -> Result<Film, Error> {
    read_film_inner(path, info, first).map_err(|e| io_err(path, e))
}

fn read_film_inner(path: &Path, info: &CheckpointInfo, first: u32) -> Result<Film, String> {
    let file = File::open(path).map_err(|e| e.to_string())?;
    let mut r = BufReader::with_capacity(IO_BUFFER, file);
    let mut sum = Checksum::new();
    let mut start = vec![0u8; info.pixels_at as usize];
    take(&mut r, &mut start, &mut sum)?;
    let (w, h) = (info.identity.width, info.identity.height);
    let mut film = Film::new(w, h);
    let per_chunk = IO_BUFFER / PIXEL_BYTES as usize;
    let mut buf = vec![0u8; per_chunk * PIXEL_BYTES as usize];
    let spp = info.state.spp.saturating_sub(first) as u64;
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
            let f = |i: usize| f64::from_bits(word(i));
            let mut px = PixelSums { count: word(6), weight: f(7), weight_sq: f(8), alpha: f(12), ..Default::default() };
            for c in 0..3 {
                px.sum[c] = f(c);
                px.sum_sq[c] = f(3 + c);
                px.sum_w2[c] = f(9 + c);
            }
            let finite = px
                .sum
                .iter()
                .chain(&px.sum_sq)
                .chain(&px.sum_w2)
                .chain(&[px.weight, px.weight_sq, px.alpha])
                .all(|v| v.is_finite() && *v >= 0.0);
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
