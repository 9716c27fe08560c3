//! Images on disk: EXR (linear `f32`), PNG (8-bit sRGB after exposure), PFM.
//! Every write goes to a temporary file beside the target and is renamed into place, so a
//! failed or interrupted write never leaves a partial image.
//!
//! Besides reading and writing ([`io`]), this module holds the study tools behind
//! `mcrt compare` and `mcrt merge`: error metrics against a reference ([`metrics`]),
//! false-colour error maps ([`diff`]), the exact pooling of independent renders ([`merge`]) and
//! the parts of one render with their merge into the whole render's image ([`part`]).
//! `docs/study-tools.md` gives the formulas.

pub mod diff;
mod io;
mod layers;
pub mod merge;
pub mod metrics;
pub mod part;

pub use io::{
    exr_size, read_exr, read_exr_bytes, read_exr_channels, read_exr_channels_bytes, read_pfm, read_rgb, write_image, write_image_tagged,
    write_png_rgb8, ExrChannels, ExrTag, MAX_EXR_DECODED_BYTES, MAX_EXR_INPUT_BYTES, MAX_EXR_INPUT_SIDE, MAX_EXR_SAMPLES_PER_BYTE,
};
pub use layers::{ExrLayer, ExtraChannels, ImageFormat, ImageLayers, RenderLayers};
