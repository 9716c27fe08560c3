//! Reading and writing image files.

use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Output format, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    Exr,
    Png,
    Pfm,
}

impl ImageFormat {
    pub fn from_path(path: &Path) -> Result<Self, Error> {
        match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
            Some("exr") => Ok(ImageFormat::Exr),
            Some("png") => Ok(ImageFormat::Png),
            Some("pfm") => Ok(ImageFormat::Pfm),
            _ => Err(Error::Invalid(format!("{}: output: unknown image extension; allowed: .exr, .png, .pfm", path.display()))),
        }
    }
}

/// An RGB image with optional extra layers (written to EXR only).
pub struct ImageLayers<'a> {
    pub width: u32,
    pub height: u32,
    /// Interleaved linear RGB.
    pub rgb: &'a [f32],
    /// Extra named layers: (layer name, interleaved RGB).
    pub extra: Vec<(&'a str, &'a [f32])>,
    /// Exposure in stops applied before sRGB encoding (PNG only).
    pub exposure: f32,
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io { path: path.display().to_string(), reason: e.to_string() }
}

/// Writes `img` to `path` (format by extension) through a temporary file and a rename.
pub fn write_image(path: &Path, img: &ImageLayers) -> Result<(), Error> {
    let fmt = ImageFormat::from_path(path)?;
    let tmp = temp_path(path);
    let res = match fmt {
        ImageFormat::Exr => write_exr(&tmp, img),
        ImageFormat::Png => write_png(&tmp, img),
        ImageFormat::Pfm => write_pfm(&tmp, img),
    };
    if let Err(e) = res {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(path, e)
    })
}

/// One EXR part: channels `R, G, B` and, for each extra layer, `NAME.R, NAME.G, NAME.B`.
fn write_exr(path: &Path, img: &ImageLayers) -> Result<(), String> {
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
    let layer = Layer::new((w, h), LayerAttributes::default(), Encoding::FAST_LOSSLESS, AnyChannels::sort(channels.into()));
    Image::from_layer(layer).write().to_file(path).map_err(|e| e.to_string())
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

/// Reads the first RGB layer of an EXR file: `(width, height, interleaved RGB)`.
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<f32>), Error> {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |res, _| {
            let (w, h) = (res.width(), res.height());
            (w, h, vec![0f32; 3 * w * h])
        },
        |(w, _h, data), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            let i = 3 * (pos.y() * *w + pos.x());
            data[i] = r;
            data[i + 1] = g;
            data[i + 2] = b;
        },
    )
    .map_err(|e| io_err(path, e))?;
    let (w, h, data) = img.layer_data.channel_data.pixels;
    Ok((w as u32, h as u32, data))
}
