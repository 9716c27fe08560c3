//! Reading and writing image files.

use super::layers::{ImageFormat, ImageLayers};
use crate::atomic::write_through_temp;
use crate::error::Error;
use std::io::Write;
use std::path::Path;

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io { path: path.display().to_string(), reason: e.to_string() }
}

/// Writes `img` to `path` (format by extension) through a temporary file and a rename.
pub fn write_image(path: &Path, img: &ImageLayers) -> Result<(), Error> {
    write_image_tagged(path, img, &[])
}

/// A value of an EXR header attribute.
#[derive(Clone, Debug, PartialEq)]
pub enum ExrTag {
    Int(i32),
    Text(String),
}

/// [`write_image`], with extra header attributes in an EXR file (`(name, value)`; other
/// formats have no place for them and ignore them).
pub fn write_image_tagged(path: &Path, img: &ImageLayers, tags: &[(&str, ExrTag)]) -> Result<(), Error> {
    let fmt = ImageFormat::from_path(path)?;
    write_through_temp(path, |tmp| match fmt {
        ImageFormat::Exr => write_exr(tmp, img, tags, &ExrExtras::default()),
        ImageFormat::Png => write_png(tmp, img),
        ImageFormat::Pfm => write_pfm(tmp, img),
    })
}

/// Writes an 8-bit RGB picture (display values, no transfer function applied) to a PNG file
/// through a temporary file and a rename; used for false-colour error maps.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb8: Vec<u8>) -> Result<(), Error> {
    write_through_temp(path, |tmp| {
        let buf = image::RgbImage::from_raw(width, height, rgb8).ok_or("image size mismatch")?;
        buf.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| e.to_string())
    })
}

/// What an EXR file may hold beside an image's layers: channels of raw `u32` values (bit
/// patterns that must survive exactly) and one text attribute of the image.
#[derive(Clone, Debug, Default)]
pub(crate) struct ExrExtras {
    pub raw: Vec<(String, Vec<u32>)>,
    pub note: Option<(&'static str, String)>,
}

/// Writes `img` to the EXR file `path` with `tags` and `extras`, through a temporary file and
/// a rename.
pub(crate) fn write_exr_with(path: &Path, img: &ImageLayers, tags: &[(&str, ExrTag)], extras: &ExrExtras) -> Result<(), Error> {
    write_through_temp(path, |tmp| write_exr(tmp, img, tags, extras))
}

/// One EXR part: channels `R, G, B`, for each extra layer `NAME.R, NAME.G, NAME.B`, and each
/// single channel under its own name.
fn write_exr(path: &Path, img: &ImageLayers, tags: &[(&str, ExrTag)], extras: &ExrExtras) -> Result<(), String> {
    use exr::prelude::*;
    let (w, h) = (img.width as usize, img.height as usize);
    let chan = |name: String, data: &[f32], c: usize| {
        AnyChannel::new(name.as_str(), FlatSamples::F32(data.iter().skip(c).step_by(3).copied().collect()))
    };
    let mut channels = Vec::new();
    for (c, n) in ["R", "G", "B"].iter().enumerate() {
        channels.push(chan(n.to_string(), img.rgb, c));
        for (layer, data) in &img.extra {
            channels.push(chan(format!("{layer}.{n}"), data, c));
        }
    }
    for (name, data) in &img.mono {
        channels.push(AnyChannel::new(*name, FlatSamples::F32(data.to_vec())));
    }
    for (name, data) in &extras.raw {
        channels.push(AnyChannel::new(name.as_str(), FlatSamples::U32(data.clone())));
    }
    let mut attributes = LayerAttributes::default();
    for (name, value) in tags {
        let value = match value {
            ExrTag::Int(i) => AttributeValue::I32(*i),
            ExrTag::Text(t) => AttributeValue::Text(Text::new_or_none(t).ok_or_else(|| format!("attribute `{name}`: not EXR text"))?),
        };
        attributes.other.insert(Text::new_or_none(name).ok_or_else(|| format!("attribute `{name}`: not an EXR name"))?, value);
    }
    // RLE in 64x64 tiles, compressed in parallel; the increasing line order makes the writer
    // put the tiles in order whatever thread finishes first, so the same image is the same bytes
    let encoding = Encoding { line_order: LineOrder::Increasing, ..Encoding::FAST_LOSSLESS };
    let layer = Layer::new((w, h), attributes, encoding, AnyChannels::sort(channels.into()));
    let mut image = Image::from_layer(layer);
    // the note is the image's one attribute (the layer's map holds the tags): a map of one
    // entry is written in the same order every time
    if let Some((name, text)) = &extras.note {
        let value = AttributeValue::Text(Text::new_or_none(text).ok_or_else(|| format!("attribute `{name}`: not EXR text"))?);
        image.attributes.other.insert(Text::new_or_none(*name).ok_or_else(|| format!("attribute `{name}`: not an EXR name"))?, value);
    }
    image.write().to_file(path).map_err(|e| e.to_string())
}

/// Linear to sRGB transfer function.
fn srgb_encode(v: f32) -> f32 {
    if v <= 0.0031308 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

fn write_png(path: &Path, img: &ImageLayers) -> Result<(), String> {
    let scale = 2f32.powf(img.exposure);
    let bytes: Vec<u8> = img.rgb.iter().map(|&v| (srgb_encode((v * scale).clamp(0.0, 1.0)) * 255.0 + 0.5) as u8).collect();
    let buf = image::RgbImage::from_raw(img.width, img.height, bytes).ok_or("image size mismatch")?;
    buf.save_with_format(path, image::ImageFormat::Png).map_err(|e| e.to_string())
}

fn write_pfm(path: &Path, img: &ImageLayers) -> Result<(), String> {
    let (w, h) = (img.width as usize, img.height as usize);
    let mut out = Vec::with_capacity(32 + 12 * w * h);
    // negative scale = little endian; rows bottom to top
    write!(out, "PF\n{w} {h}\n-1.0\n").map_err(|e| e.to_string())?;
    for y in (0..h).rev() {
        for v in &img.rgb[3 * y * w..3 * (y + 1) * w] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(path, out).map_err(|e| e.to_string())
}

/// Largest EXR file read (environment maps, images to compare or merge).
pub const MAX_EXR_INPUT_BYTES: u64 = 4 << 30;
/// Largest side of an EXR image read.
pub const MAX_EXR_INPUT_SIDE: usize = 16384;
/// Largest decoded size of an EXR image read (every channel as `f32`).
pub const MAX_EXR_DECODED_BYTES: u64 = 4 << 30;

/// An EXR file holds at most this many samples per byte of file. Lossless compression of
/// a constant image comes closest (deflate packs about 500 half-float samples into a byte),
/// so no real file is near the bound; a header announcing more is refused before anything
/// is allocated for its pixels.
pub const MAX_EXR_SAMPLES_PER_BYTE: u64 = 1024;

/// Samples of one block that the header check accepts whatever the file's size (64 MiB of
/// `f32`): a block may be larger than the image (a tile, or rows compressed together in a
/// short image), so small files with large blocks are real.
const EXR_BLOCK_SAMPLES_ALWAYS_ALLOWED: u64 = 16 << 20;

fn shown_err(shown: &str, e: impl std::fmt::Display) -> Error {
    Error::Io { path: shown.to_string(), reason: e.to_string() }
}

/// An `exr` error: input/output problems as they are, anything else as an unreadable file.
fn exr_err(shown: &str, e: exr::error::Error) -> Error {
    match e {
        exr::error::Error::Io(e) => shown_err(shown, e),
        other => shown_err(shown, format!("not a readable EXR file ({other})")),
    }
}

/// Checks an EXR file's size (`len` bytes) and its header's image sizes against the limits
/// above before anything is decoded, so that a file announcing a huge image is refused
/// instead of exhausting memory. `read` is at the start of the file. Returns the headers and
/// their length in bytes: the offset tables start there.
fn check_exr_header(read: impl std::io::Read, len: u64, shown: &str) -> Result<(exr::meta::MetaData, u64), Error> {
    if len > MAX_EXR_INPUT_BYTES {
        return Err(shown_err(shown, format!("EXR file of {len} bytes; the limit is {MAX_EXR_INPUT_BYTES}")));
    }
    // the headers end with a zero byte that the parser consumes when it has peeked at it, so
    // the bytes it has taken are the headers, no more
    let mut counted = CountingRead { inner: read, bytes: 0 };
    let meta = exr::meta::MetaData::read_from_buffered(&mut counted, false).map_err(|e| exr_err(shown, e))?;
    let header_len = counted.bytes;
    for h in meta.headers.iter() {
        let (w, ht) = (h.layer_size.width(), h.layer_size.height());
        if w > MAX_EXR_INPUT_SIDE || ht > MAX_EXR_INPUT_SIDE {
            return Err(shown_err(shown, format!("EXR image of {w}x{ht} pixels; each side must be at most {MAX_EXR_INPUT_SIDE}")));
        }
        let n = h.channels.list.len() as u64;
        let samples = (w as u64) * (ht as u64) * n;
        let decoded = samples * 4;
        if decoded > MAX_EXR_DECODED_BYTES {
            return Err(shown_err(
                shown,
                format!("EXR image of {w}x{ht} pixels in {n} channels is {decoded} bytes decoded; the limit is {MAX_EXR_DECODED_BYTES}"),
            ));
        }
        if samples > len.saturating_mul(MAX_EXR_SAMPLES_PER_BYTE) {
            return Err(shown_err(
                shown,
                format!("EXR header announces {w}x{ht} pixels in {n} channels, more than a file of {len} bytes can hold"),
            ));
        }
        if h.deep {
            return Err(shown_err(shown, "deep EXR data is not supported"));
        }
        // the decoder sets aside a whole block (a tile, or the rows compressed together)
        // for each block it reads, as large as the header says, whatever the file holds
        let block_pixels = match h.blocks {
            exr::meta::BlockDescription::Tiles(t) => {
                let (tw, th) = (t.tile_size.width(), t.tile_size.height());
                if tw > MAX_EXR_INPUT_SIDE || th > MAX_EXR_INPUT_SIDE {
                    return Err(shown_err(shown, format!("EXR tiles of {tw}x{th} pixels; each side must be at most {MAX_EXR_INPUT_SIDE}")));
                }
                (tw as u64) * (th as u64)
            }
            exr::meta::BlockDescription::ScanLines => h.compression.scan_lines_per_block() as u64 * w as u64,
        };
        let block_samples = block_pixels * n;
        if block_samples > len.saturating_mul(MAX_EXR_SAMPLES_PER_BYTE).max(EXR_BLOCK_SAMPLES_ALWAYS_ALLOWED) {
            return Err(shown_err(
                shown,
                format!("EXR header announces blocks of {block_pixels} pixels in {n} channels, more than a file of {len} bytes can hold"),
            ));
        }
    }
    Ok((meta, header_len))
}

/// A reader that counts the bytes taken from it.
struct CountingRead<R> {
    inner: R,
    bytes: u64,
}

impl<R: std::io::Read> std::io::Read for CountingRead<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
}

/// Checks that every entry of the offset tables points, inside the file, at a chunk that
/// names the block the entry stands for: its part and its tile and resolution level, or its
/// first scan line. `read` is the whole file, `len` bytes; the tables start at `header_len`.
///
/// The decoder picks the chunks it wants (the first layer that has the channels asked for,
/// its largest resolution level) by their place in the offset table, then decodes each with
/// the part and coordinates the chunk itself names, and it assumes that the two agree. A
/// chunk that names another block breaks that assumption: `exr` 1.74 stops at a
/// `debug_assert!` ("line should have been filtered", "block should have been filtered
/// out") in a build with debug assertions, and without them writes the block where it does
/// not belong. No file an EXR writer makes has such a chunk, so it is refused here.
///
/// Why a check rather than `std::panic::catch_unwind` around the decoder: a panic prints its
/// message before it can be caught (a second line on the terminal), the fuzz targets abort
/// on any panic whether caught or not, and the decoder's own state is unknown afterwards. The
/// check needs the headers, the tables and at most 20 bytes of each chunk.
fn check_exr_chunks(
    read: &mut (impl std::io::Read + std::io::Seek),
    meta: &exr::meta::MetaData,
    header_len: u64,
    len: u64,
    shown: &str,
) -> Result<(), Error> {
    use exr::meta::BlockDescription;
    use std::io::SeekFrom;
    let io = |e: std::io::Error| shown_err(shown, e);
    // the decoder validates the headers before it reads the tables; the table lengths below
    // rely on that
    exr::meta::MetaData::validate(&meta.headers, false).map_err(|e| exr_err(shown, e))?;
    let entries: u64 = meta.headers.iter().map(|h| h.chunk_count as u64).sum();
    let chunks_start = header_len.saturating_add(entries.saturating_mul(8));
    if chunks_start > len {
        return Err(shown_err(shown, format!("EXR offset tables of {entries} entries do not fit in a file of {len} bytes")));
    }
    let multipart = meta.requirements.is_multilayer();
    let mut table_at = header_len;
    for (part, h) in meta.headers.iter().enumerate() {
        let mut table = vec![0u8; h.chunk_count * 8];
        read.seek(SeekFrom::Start(table_at)).map_err(io)?;
        read.read_exact(&mut table).map_err(io)?;
        table_at += table.len() as u64;
        let tiled = matches!(h.blocks, BlockDescription::Tiles(_));
        let need = if multipart { 4 } else { 0 } + if tiled { 16 } else { 4 };
        // the order of the decoder: entry i of a part's table stands for its block i
        let blocks = h.blocks_increasing_y_order();
        if blocks.len() != h.chunk_count {
            return Err(shown_err(shown, format!("EXR part {part} has {} blocks but {} chunks", blocks.len(), h.chunk_count)));
        }
        for ((i, block), entry) in blocks.enumerate().zip(table.chunks_exact(8)) {
            let at = u64::from_le_bytes(entry.try_into().expect("8 bytes"));
            if at < chunks_start || at.saturating_add(need as u64) > len {
                return Err(shown_err(
                    shown,
                    format!("EXR offset table: chunk {i} of part {part} at byte {at}, outside the chunks (bytes {chunks_start}..{len})"),
                ));
            }
            let mut head = [0u8; 20];
            read.seek(SeekFrom::Start(at)).map_err(io)?;
            read.read_exact(&mut head[..need]).map_err(io)?;
            let int = |k: usize| i32::from_le_bytes(head[4 * k..4 * k + 4].try_into().expect("4 bytes")) as i64;
            let first = if multipart { 1 } else { 0 };
            if multipart && int(0) != part as i64 {
                return Err(shown_err(
                    shown,
                    format!(
                        "EXR chunk {i} of part {part} (at byte {at}) names part {}; a chunk must be where its part's table places it",
                        int(0)
                    ),
                ));
            }
            let (t, l) = (block.location.tile_index, block.location.level_index);
            if tiled {
                let got = [int(first), int(first + 1), int(first + 2), int(first + 3)];
                let want = [t.x() as i64, t.y() as i64, l.x() as i64, l.y() as i64];
                if got != want {
                    return Err(shown_err(
                        shown,
                        format!(
                            "EXR chunk {i} of part {part} (at byte {at}) holds tile ({}, {}) of level ({}, {}), not tile ({}, {}) of \
                             level ({}, {}) where the offset table places it",
                            got[0], got[1], got[2], got[3], want[0], want[1], want[2], want[3]
                        ),
                    ));
                }
            } else {
                // the decoder's block of a chunk: (y - the window's top) / rows per block
                let y = int(first);
                let lines = h.compression.scan_lines_per_block() as i64;
                let from_top = y - h.own_attributes.layer_position.y() as i64;
                if from_top < 0 || from_top / lines != t.y() as i64 {
                    return Err(shown_err(
                        shown,
                        format!(
                            "EXR chunk {i} of part {part} (at byte {at}) starts at row {y}, not in the block of {lines} rows where the \
                             offset table places it"
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Checks the header ([`check_exr_header`]) and the chunks ([`check_exr_chunks`]) of a whole
/// EXR file of `len` bytes; `read` may be anywhere in it.
fn check_exr(read: &mut (impl std::io::Read + std::io::Seek), len: u64, shown: &str) -> Result<(), Error> {
    read.seek(std::io::SeekFrom::Start(0)).map_err(|e| shown_err(shown, e))?;
    let (meta, header_len) = check_exr_header(std::io::BufReader::new(&mut *read), len, shown)?;
    check_exr_chunks(read, &meta, header_len, len, shown)
}

/// Opens an EXR file and checks it ([`check_exr`]); returns the file, buffered and back at
/// its start.
fn open_checked_exr(path: &Path) -> Result<std::io::BufReader<std::fs::File>, Error> {
    use std::io::{Seek, SeekFrom};
    let shown = path.display().to_string();
    let mut file = std::fs::File::open(path).map_err(|e| io_err(path, e))?;
    let len = file.metadata().map_err(|e| io_err(path, e))?.len();
    // the file itself, unbuffered: the chunk check reads a few bytes here and there
    check_exr(&mut file, len, &shown)?;
    file.seek(SeekFrom::Start(0)).map_err(|e| io_err(path, e))?;
    Ok(std::io::BufReader::new(file))
}

/// Decodes the first RGB layer of a checked EXR file.
fn decode_exr_rgb(input: impl std::io::Read + std::io::Seek, shown: &str) -> Result<(u32, u32, Vec<f32>), Error> {
    use exr::prelude::*;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| {
                let (w, h) = (res.width(), res.height());
                (w, h, vec![0f32; 3 * w * h])
            },
            |(w, _h, data): &mut (usize, usize, Vec<f32>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                let i = 3 * (pos.y() * *w + pos.x());
                data[i] = r;
                data[i + 1] = g;
                data[i + 2] = b;
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(input)
        .map_err(|e| shown_err(shown, e))?;
    let (w, h, data) = img.layer_data.channel_data.pixels;
    Ok((w as u32, h as u32, data))
}

/// Reads the first RGB layer of an EXR file: `(width, height, interleaved RGB)`.
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<f32>), Error> {
    let read = open_checked_exr(path)?;
    decode_exr_rgb(read, &path.display().to_string())
}

/// The size of the first layer of an EXR file, from its headers alone.
pub fn exr_size(path: &Path) -> Result<(u32, u32), Error> {
    let shown = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| io_err(path, e))?;
    let len = file.metadata().map_err(|e| io_err(path, e))?.len();
    let (meta, _) = check_exr_header(std::io::BufReader::new(file), len, &shown)?;
    let h = meta.headers.first().ok_or_else(|| shown_err(&shown, "an EXR file without a layer"))?;
    Ok((h.layer_size.width() as u32, h.layer_size.height() as u32))
}

/// [`read_exr`] of a whole EXR file held in memory; `shown` names it in messages.
pub fn read_exr_bytes(bytes: &[u8], shown: &str) -> Result<(u32, u32, Vec<f32>), Error> {
    check_exr(&mut std::io::Cursor::new(bytes), bytes.len() as u64, shown)?;
    decode_exr_rgb(std::io::Cursor::new(bytes), shown)
}

/// Every channel of the first layer of an EXR file, converted to `f32`, one value per pixel
/// in row-major order (top row first).
#[derive(Clone, Debug)]
pub struct ExrChannels {
    pub width: u32,
    pub height: u32,
    /// (channel name, values), in the file's (alphabetical) channel order.
    pub channels: Vec<(String, Vec<f32>)>,
    /// The channels of `u32` samples again, as they are (their bits exact).
    pub raw: Vec<(String, Vec<u32>)>,
    /// The text attributes of the header, (name, text).
    pub texts: Vec<(String, String)>,
}

impl ExrChannels {
    /// The values of channel `name`, if the file has it.
    pub fn get(&self, name: &str) -> Option<&[f32]> {
        self.channels.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }

    /// The channel names, comma-separated, for error messages.
    pub fn names(&self) -> String {
        let names: Vec<&str> = self.channels.iter().map(|(n, _)| n.as_str()).collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }

    /// Channel `name`, or an error naming the file, the channel and what the file has.
    pub fn require(&self, path: &Path, name: &str) -> Result<&[f32], Error> {
        self.get(name).ok_or_else(|| io_err(path, format!("channel `{name}`: missing (the file has: {})", self.names())))
    }

    /// The three channels `PREFIXR, PREFIXG, PREFIXB` interleaved (`prefix` is `""` for the
    /// colour itself, `"variance."` for its variance layer).
    pub fn interleaved_rgb(&self, path: &Path, prefix: &str) -> Result<Vec<f32>, Error> {
        let r = self.require(path, &format!("{prefix}R"))?;
        let g = self.require(path, &format!("{prefix}G"))?;
        let b = self.require(path, &format!("{prefix}B"))?;
        Ok(r.iter().zip(g).zip(b).flat_map(|((&r, &g), &b)| [r, g, b]).collect())
    }
}

/// Decodes every channel of the first layer of a checked EXR file.
fn decode_exr_channels(input: impl std::io::Read + std::io::Seek, shown: &str) -> Result<ExrChannels, Error> {
    use exr::prelude::*;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(input)
        .map_err(|e| exr_err(shown, e))?;
    let layer = img.layer_data;
    let (w, h) = (layer.size.width(), layer.size.height());
    let mut texts = Vec::new();
    for (name, value) in layer.attributes.other.iter().chain(img.attributes.other.iter()) {
        if let AttributeValue::Text(t) = value {
            texts.push((name.to_string(), t.to_string()));
        }
    }
    let mut raw = Vec::new();
    let mut channels = Vec::new();
    for ch in layer.channel_data.list.iter() {
        let values: Vec<f32> = ch.sample_data.values_as_f32().collect();
        if values.len() != w * h {
            // subsampled channels (chroma) are not something a renderer writes
            return Err(shown_err(shown, format!("channel `{}`: subsampled channels are not supported", ch.name)));
        }
        if let FlatSamples::U32(v) = &ch.sample_data {
            raw.push((ch.name.to_string(), v.clone()));
        }
        channels.push((ch.name.to_string(), values));
    }
    Ok(ExrChannels { width: w as u32, height: h as u32, channels, raw, texts })
}

/// Reads every channel of the first layer of an EXR file (any sample type, as `f32`).
pub fn read_exr_channels(path: &Path) -> Result<ExrChannels, Error> {
    let read = open_checked_exr(path)?;
    decode_exr_channels(read, &path.display().to_string())
}

/// [`read_exr_channels`] of a whole EXR file held in memory; `shown` names it in messages.
pub fn read_exr_channels_bytes(bytes: &[u8], shown: &str) -> Result<ExrChannels, Error> {
    check_exr(&mut std::io::Cursor::new(bytes), bytes.len() as u64, shown)?;
    decode_exr_channels(std::io::Cursor::new(bytes), shown)
}

/// Reads a PFM file (`PF` colour or `Pf` grey, either byte order) as interleaved RGB with the
/// top row first; a grey image is copied into all three channels.
pub fn read_pfm(path: &Path) -> Result<(u32, u32, Vec<f32>), Error> {
    let bytes = std::fs::read(path).map_err(|e| io_err(path, e))?;
    parse_pfm(&bytes).map_err(|e| io_err(path, e))
}

/// The header is three whitespace-separated tokens (`PF`/`Pf`, `W H`, scale) followed by a
/// single whitespace byte, then `W·H·channels` floats, bottom row first.
fn parse_pfm(bytes: &[u8]) -> Result<(u32, u32, Vec<f32>), String> {
    let mut pos = 0;
    let mut token = || -> Result<String, String> {
        while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if start == pos {
            return Err("PFM header: ended early".into());
        }
        let t = String::from_utf8_lossy(&bytes[start..pos]).into_owned();
        // the single whitespace byte that ends this token
        pos += 1;
        Ok(t)
    };
    let channels = match token()?.as_str() {
        "PF" => 3,
        "Pf" => 1,
        other => return Err(format!("PFM header: expected `PF` or `Pf`, got `{}`", other.escape_debug())),
    };
    let dim = |t: String, what: &str| -> Result<usize, String> {
        t.parse::<usize>().ok().filter(|&v| v > 0).ok_or_else(|| format!("PFM header: {what}: expected a positive whole number, got `{t}`"))
    };
    let w = dim(token()?, "width")?;
    let h = dim(token()?, "height")?;
    let scale_text = token()?;
    let scale: f32 = scale_text
        .parse()
        .ok()
        .filter(|s: &f32| s.is_finite() && *s != 0.0)
        .ok_or_else(|| format!("PFM header: scale: expected a non-zero number, got `{scale_text}`"))?;
    let little = scale < 0.0;
    let data = &bytes[pos.min(bytes.len())..];
    let need = w.checked_mul(h).and_then(|n| n.checked_mul(4 * channels)).ok_or("PFM header: image too large")?;
    if data.len() < need {
        return Err(format!("PFM data: {w}x{h} needs {need} bytes, the file has {}", data.len()));
    }
    let mut rgb = vec![0f32; 3 * w * h];
    for (k, chunk) in data[..need].chunks_exact(4).enumerate() {
        let b = [chunk[0], chunk[1], chunk[2], chunk[3]];
        let v = if little { f32::from_le_bytes(b) } else { f32::from_be_bytes(b) };
        let (pixel, c) = (k / channels, k % channels);
        let (x, y_up) = (pixel % w, pixel / w);
        let i = 3 * ((h - 1 - y_up) * w + x);
        if channels == 3 {
            rgb[i + c] = v;
        } else {
            rgb[i..i + 3].fill(v);
        }
    }
    Ok((w as u32, h as u32, rgb))
}

/// Reads the colour of an image for comparison: `R, G, B` of an EXR file (other channels are
/// ignored) or a PFM file. `(width, height, interleaved RGB)`.
pub fn read_rgb(path: &Path) -> Result<(u32, u32, Vec<f32>), Error> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("exr") => {
            let ch = read_exr_channels(path)?;
            let rgb = ch.interleaved_rgb(path, "")?;
            Ok((ch.width, ch.height, rgb))
        }
        Some("pfm") => read_pfm(path),
        _ => Err(io_err(path, "unknown image extension; can read .exr and .pfm")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layers<'a>(w: u32, h: u32, rgb: &'a [f32], var: &'a [f32], count: &'a [f32]) -> ImageLayers<'a> {
        ImageLayers { width: w, height: h, rgb, extra: vec![("variance", var)], mono: vec![("count", count)], exposure: 0.0 }
    }

    #[test]
    fn exr_round_trip_keeps_every_layer() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.exr");
        // 3x2, distinct values everywhere so a transposition or channel swap shows
        let rgb: Vec<f32> = (0..18).map(|i| i as f32 * 0.5).collect();
        let var: Vec<f32> = (0..18).map(|i| i as f32 * 0.01).collect();
        let count: Vec<f32> = (0..6).map(|i| (i * 10) as f32).collect();
        write_image(&p, &layers(3, 2, &rgb, &var, &count)).unwrap();
        let ch = read_exr_channels(&p).unwrap();
        assert_eq!((ch.width, ch.height), (3, 2));
        assert_eq!(ch.interleaved_rgb(&p, "").unwrap(), rgb);
        assert_eq!(ch.interleaved_rgb(&p, "variance.").unwrap(), var);
        assert_eq!(ch.get("count").unwrap(), count.as_slice());
        let names: Vec<&str> = ch.channels.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["B", "G", "R", "count", "variance.B", "variance.G", "variance.R"]);
        // the older reader sees the same colour
        assert_eq!(read_exr(&p).unwrap().2, rgb);
        let err = ch.require(&p, "alpha").unwrap_err().to_string();
        assert!(err.contains("a.exr: channel `alpha`: missing"), "{err}");
    }

    #[test]
    fn pfm_round_trip_and_grey_and_big_endian() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.pfm");
        let rgb: Vec<f32> = (0..18).map(|i| i as f32 - 4.25).collect();
        write_image(&p, &ImageLayers { width: 3, height: 2, rgb: &rgb, extra: vec![], mono: vec![], exposure: 0.0 }).unwrap();
        assert_eq!(read_rgb(&p).unwrap(), (3, 2, rgb));

        // a 2x1 grey image, big-endian (positive scale); rows are bottom-up but there is one
        let mut bytes = b"Pf\n2 1\n1.0\n".to_vec();
        bytes.extend_from_slice(&1.5f32.to_be_bytes());
        bytes.extend_from_slice(&(-2.0f32).to_be_bytes());
        assert_eq!(parse_pfm(&bytes).unwrap(), (2, 1, vec![1.5, 1.5, 1.5, -2.0, -2.0, -2.0]));

        // a 1x2 grey image: the first value in the file is the bottom row
        let mut bytes = b"Pf 1 2 -1\n".to_vec();
        bytes.extend_from_slice(&1.0f32.to_le_bytes());
        bytes.extend_from_slice(&2.0f32.to_le_bytes());
        assert_eq!(parse_pfm(&bytes).unwrap(), (1, 2, vec![2.0, 2.0, 2.0, 1.0, 1.0, 1.0]));

        assert!(parse_pfm(b"P6\n1 1\n255\n").unwrap_err().contains("expected `PF` or `Pf`"));
        assert!(parse_pfm(b"PF\n2 2\n-1\n\0\0\0\0").unwrap_err().contains("needs 48 bytes"));
        assert!(parse_pfm(b"PF\n0 2\n-1\n").unwrap_err().contains("width"));
    }
}
