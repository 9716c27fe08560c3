//! Images on disk: EXR (linear `f32`), PNG (8-bit sRGB after exposure), PFM.
//! Every write goes to a temporary file beside the target and is renamed into place, so a
//! failed or interrupted write never leaves a partial image.

mod io;

pub use io::{read_exr, write_image, ImageFormat, ImageLayers};
