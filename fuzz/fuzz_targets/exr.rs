//! Arbitrary bytes as an EXR file, through both EXR readers and what their callers do with
//! the result: an environment map (`background = { type = "envmap" }`), a render to merge
//! (`mcrt merge`) and a reference image (`--reference`, `mcrt compare`).

#![no_main]

use libfuzzer_sys::fuzz_target;
use mcrt::image::merge::Moments;
use mcrt::image::{read_exr_bytes, read_exr_channels_bytes};
use mcrt::light::EnvMap;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    match read_exr_bytes(data, "fuzz.exr") {
        Ok((w, h, rgb)) => {
            assert_eq!(rgb.len(), 3 * w as usize * h as usize);
            // the envmap builder's checks, then the map itself
            if w >= 1 && h >= 1 && w <= 16384 && h <= 16384 && rgb.iter().all(|v| v.is_finite() && *v >= 0.0) {
                let _ = EnvMap::new(w as usize, h as usize, &rgb);
            }
        }
        Err(e) => mcrt_fuzz::check_error(&e),
    }
    let path = Path::new("fuzz.exr");
    match read_exr_channels_bytes(data, "fuzz.exr") {
        Ok(ch) => {
            let pixels = ch.width as usize * ch.height as usize;
            assert!(ch.channels.iter().all(|(_, v)| v.len() == pixels));
            match ch.interleaved_rgb(path, "") {
                Ok(rgb) => assert_eq!(rgb.len(), 3 * pixels),
                Err(e) => mcrt_fuzz::check_error(&e),
            }
            let var = ch.interleaved_rgb(path, "variance.");
            let count = ch.require(path, "count");
            if let (Ok(mean), Ok(var), Ok(count)) = (ch.interleaved_rgb(path, ""), var, count) {
                if let Err(e) = Moments::from_layers(ch.width, ch.height, &mean, &var, count) {
                    assert!(!e.contains('\n'), "merge error spans lines: {e:?}");
                }
            }
        }
        Err(e) => mcrt_fuzz::check_error(&e),
    }
});
