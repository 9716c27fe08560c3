//! Textures: one entry of [`TEXTURES`] per kind, written where a colour or scalar parameter
//! of a material takes a value (see [`crate::texture`]).
//!
//! ```toml
//! [materials.floor]
//! type = "diffuse"
//! reflectance = { type = "bitmap", file = "tiles.png", filter = "nearest", wrap = "mirror", raw = false, to_uv = [{ scale = [4, 4, 1] }] }
//! ```
//!
//! An image file is decoded once however many parameters name it (with the same `raw`). Its
//! size is read from its header and its decoded size held against the memory limit before it
//! is decoded.

use super::param::{build_one, Args, Default::*, KindDef, Param, Ty};
use super::MAX_TEXTURE_SIDE;
use crate::error::Error;
use crate::memory::human_bytes;
use crate::scene::desc::Object;
use crate::scene::load::budget;
use crate::texture::{decode_image, image_size, Bitmap, Checkerboard, TexelFilter, Texels, Texture, UvTransform, Wrap};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

/// Where textures find their files, and the images decoded so far.
pub struct TexCx {
    pub dir: PathBuf,
    pub max_memory: Option<u64>,
    /// The files read, in order.
    pub files: Vec<PathBuf>,
    /// Decoded images by (path as opened, raw).
    cache: HashMap<(PathBuf, bool), Arc<Texels>>,
    /// Bytes of the images decoded so far.
    held: u64,
}

impl TexCx {
    pub fn new(dir: PathBuf, max_memory: Option<u64>, files: Vec<PathBuf>) -> TexCx {
        TexCx { dir, max_memory, files, cache: HashMap::new(), held: 0 }
    }

    /// The distinct images decoded.
    pub fn images(&self) -> usize {
        self.cache.len()
    }
}

const TO_UV: Param = Param::new("to_uv", Ty::Transform, Absent);

/// Every kind of texture.
pub const TEXTURES: &[KindDef<Texture, TexCx>] = &[
    KindDef {
        name: "bitmap",
        params: &[
            Param::new("file", Ty::Str, Required),
            Param::new("filter", Ty::Name(TexelFilter::NAMES, "filter"), Name("bilinear")),
            Param::new("wrap", Ty::Name(Wrap::NAMES, "wrap mode"), Name("repeat")),
            Param::new("raw", Ty::Bool, Bool(false)),
            TO_UV,
        ],
        build: bitmap,
    },
    KindDef {
        name: "checkerboard",
        params: &[Param::new("color0", Ty::Rgb(None), Num(0.4)), Param::new("color1", Ty::Rgb(None), Num(0.2)), TO_UV],
        build: |a, _| Ok(Texture::Checkerboard(Checkerboard { color0: a.rgb("color0"), color1: a.rgb("color1"), to_uv: to_uv(a) })),
    },
];

fn to_uv(a: &Args) -> UvTransform {
    UvTransform::from_mat4(&a.transform("to_uv").m)
}

fn bitmap(a: &Args, cx: &mut TexCx) -> Result<Texture, Error> {
    let path = cx.dir.join(a.str("file").unwrap_or_default());
    let shown = path.display().to_string();
    if !path.is_file() {
        return a.err("file", format!("cannot read `{shown}`: no such file"));
    }
    let raw = a.flag("raw");
    let texels = match cx.cache.get(&(path.clone(), raw)) {
        Some(t) => t.clone(),
        None => {
            let (w, h) = image_size(&path).map_err(|e| a.origin("file").error(format!("{shown}: {e}")))?;
            if w == 0 || h == 0 || w as i64 > MAX_TEXTURE_SIDE || h as i64 > MAX_TEXTURE_SIDE {
                return a.err("file", format!("{shown}: {w}x{h} pixels; each side must be in 1..={MAX_TEXTURE_SIDE}"));
            }
            // decoding holds the file's own pixels and ours (at most 4 bytes a channel each)
            let need = cx.held + 2 * 4 * 4 * w as u64 * h as u64;
            if let Some((limit, what)) = budget::limit(cx.max_memory).filter(|(l, _)| need > *l) {
                return a.err(
                    "file",
                    format!(
                        "{shown}: an image of {w}x{h} pixels needs about {} to decode, more than the {} {what}",
                        human_bytes(need),
                        human_bytes(limit)
                    ),
                );
            }
            let t = decode_image(&path, raw).map_err(|e| a.origin("file").error(format!("{shown}: {e}")))?;
            if let Some((x, y, v)) = t.first_invalid() {
                return a.err("file", format!("{shown}: pixel ({x}, {y}) is {v} (must be finite and non-negative)"));
            }
            cx.held += t.bytes() as u64;
            cx.files.push(path.clone());
            let t = Arc::new(t);
            cx.cache.insert((path, raw), t.clone());
            t
        }
    };
    let filter = if a.name("filter") == "nearest" { TexelFilter::Nearest } else { TexelFilter::Bilinear };
    let wrap = match a.name("wrap") {
        "mirror" => Wrap::Mirror,
        "clamp" => Wrap::Clamp,
        _ => Wrap::Repeat,
    };
    Ok(Texture::Bitmap(Bitmap { texels, filter, wrap, to_uv: to_uv(a) }))
}

/// The texture `obj` describes.
pub fn texture(obj: &Object, cx: &mut TexCx) -> Result<Texture, Error> {
    build_one(TEXTURES, obj, ("texture", None, ""), cx)
}
