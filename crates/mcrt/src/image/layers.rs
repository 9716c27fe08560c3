//! What an image file holds: its format, its colour and the layers beside it.

use crate::error::Error;
use std::path::Path;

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
    /// Extra named layers: (layer name, interleaved RGB), written as `NAME.R, NAME.G, NAME.B`.
    pub extra: Vec<(&'a str, &'a [f32])>,
    /// Extra single channels: (channel name, one value per pixel), e.g. `count`.
    pub mono: Vec<(&'a str, &'a [f32])>,
    /// Exposure in stops applied before sRGB encoding (PNG only).
    pub exposure: f32,
}

impl<'a> ImageLayers<'a> {
    /// A render's layers ([`RenderLayers`]) from borrowed data, leaving out the variance or the
    /// count where it is not known (an image made elsewhere, say).
    pub fn render(width: u32, height: u32, rgb: &'a [f32], variance: Option<&'a [f32]>, count: Option<&'a [f32]>) -> Self {
        ImageLayers {
            width,
            height,
            rgb,
            extra: variance.map(|v| vec![("variance", v)]).unwrap_or_default(),
            mono: count.map(|c| vec![("count", c)]).unwrap_or_default(),
            exposure: 0.0,
        }
    }
}

/// The layers every render writes, owned: colour, the variance of each pixel mean (written
/// as `variance.R/G/B`) and the samples per pixel (`count`, exact in `f32` up to 2^24, the
/// largest spp; `mcrt merge` pools renders by it).
pub struct RenderLayers {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<f32>,
    pub variance: Vec<f32>,
    pub count: Vec<f32>,
}

impl RenderLayers {
    pub fn from_film(film: &crate::film::Film) -> Self {
        RenderLayers {
            width: film.width,
            height: film.height,
            rgb: film.mean_rgb(),
            variance: film.variance_rgb(),
            count: film.count_f32(),
        }
    }

    /// The layers to write, with `exposure` for PNG output.
    pub fn layers(&self, exposure: f32) -> ImageLayers<'_> {
        ImageLayers { exposure, ..ImageLayers::render(self.width, self.height, &self.rgb, Some(&self.variance), Some(&self.count)) }
    }
}

/// A layer of an EXR file beside the colour: its name and its channels in component order
/// (`("albedo", &["albedo.R", "albedo.G", "albedo.B"])`). Whoever makes such layers lists
/// them, and readers such as [`merge`](super::merge) read the layers of a list.
pub type ExrLayer = (&'static str, &'static [&'static str]);

/// Channels beside the colour, owned and ready for an EXR writer: RGB layers (written as
/// `LAYER.R, .G, .B`) and single channels by their full name (`depth.Z`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExtraChannels {
    pub rgb: Vec<(&'static str, Vec<f32>)>,
    pub mono: Vec<(&'static str, Vec<f32>)>,
}

impl ExtraChannels {
    /// Adds the channels to the layers `img` writes.
    pub fn add_to<'a>(&'a self, img: &mut ImageLayers<'a>) {
        img.extra.extend(self.rgb.iter().map(|(n, v)| (*n, v.as_slice())));
        img.mono.extend(self.mono.iter().map(|(n, v)| (*n, v.as_slice())));
    }
}
