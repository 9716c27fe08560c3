//! Textures: one entry of [`TEXTURES`] per kind, written where a colour or scalar parameter
//! of a material takes a value (see [`crate::texture`]).
//!
//! ```toml
//! [materials.floor]
//! type = "diffuse"
//! reflectance = { type = "bitmap", file = "tiles.png", filter = "nearest", wrap = "mirror", raw = false, to_uv = [{ scale = [4, 4, 1] }] }
//!
//! [materials.painted]
//! type = "diffuse"
//! reflectance = { type = "mesh_attribute", name = "vertex_color", scale = 1.0 }
//! ```
//!
//! A `mesh_attribute` texture reads an attribute of the mesh of the shape its material is
//! on (a PLY or serialized file's): such a material is built again for each shape that uses
//! it, against that shape's attributes.
//!
//! An image file is decoded once however many parameters name it (with the same `raw`). Its
//! size is read from its header and its decoded size held against the memory limit before it
//! is decoded.

use super::param::{build_one, Args, Default::*, KindDef, Param, Ty, NON_NEGATIVE};
use super::MAX_TEXTURE_SIDE;
use crate::error::Error;
use crate::geometry::{MeshAttribute, MeshAttributes};
use crate::memory::human_bytes;
use crate::scene::desc::Object;
use crate::scene::load::budget;
use crate::texture::{decode_image, image_size, AttributeTexture, Bitmap, Checkerboard, TexelFilter, Texels, Texture, UvTransform, Wrap};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

/// What a `mesh_attribute` texture reads where a texture is being built.
#[derive(Clone, Debug)]
pub enum AttributeSource {
    /// Nothing: the parameter being read is not a material's (an emitter's radiance).
    Refused,
    /// A material built before the shapes: a `mesh_attribute` texture is a placeholder
    /// (`used` is then set), and the material is built again for each shape that uses it.
    Deferred { used: bool },
    /// The attributes of the mesh of the shape the material is built for (`None` for a
    /// mesh without any, or a shape that is no mesh), and how that shape is shown.
    Mesh { attributes: Option<Arc<MeshAttributes>>, shown: String },
}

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
    /// What `mesh_attribute` textures read.
    pub attributes: AttributeSource,
}

impl TexCx {
    pub fn new(dir: PathBuf, max_memory: Option<u64>, files: Vec<PathBuf>) -> TexCx {
        TexCx { dir, max_memory, files, cache: HashMap::new(), held: 0, attributes: AttributeSource::Refused }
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
    KindDef {
        name: "mesh_attribute",
        params: &[Param::new("name", Ty::Str, Required), Param::new("scale", Ty::Float(NON_NEGATIVE), Num(1.0))],
        build: mesh_attribute,
    },
];

/// A `mesh_attribute` texture: the named attribute of the mesh [`TexCx::attributes`] gives.
fn mesh_attribute(a: &Args, cx: &mut TexCx) -> Result<Texture, Error> {
    let name = a.str("name").unwrap_or_default();
    if !(name.starts_with("vertex_") || name.starts_with("face_")) {
        return a.err("name", format!("`{name}`: an attribute's name starts with `vertex_` or `face_`"));
    }
    let scale = a.float("scale");
    let (attributes, shown) = match &mut cx.attributes {
        AttributeSource::Refused => return a.err("type", "a mesh_attribute texture is read by a material's parameters only"),
        AttributeSource::Deferred { used } => {
            *used = true;
            // a stand-in until the material is built for its shapes: one element of value 1
            let one = MeshAttribute { name: name.to_string(), dim: 1, values: vec![1.0] };
            return Ok(Texture::Attribute(AttributeTexture::new(Arc::new(MeshAttributes { list: vec![one] }), 0, scale)));
        }
        AttributeSource::Mesh { attributes, shown } => (attributes.clone(), shown.clone()),
    };
    let have = attributes.as_ref().map(|l| l.list.iter().map(|x| x.name.as_str()).collect::<Vec<_>>().join(", "));
    let Some((attributes, index)) = attributes.and_then(|l| l.list.iter().position(|x| x.name == name).map(|i| (l.clone(), i))) else {
        let have = have.filter(|h| !h.is_empty()).map_or("none".to_string(), |h| format!("only {h}"));
        return a.err("name", format!("{shown} has no attribute `{name}` (it has {have})"));
    };
    let dim = attributes.list[index].dim;
    if dim != 1 && dim != 3 {
        return a.err(
            "name",
            format!("{shown}: attribute `{name}` has {dim} components; a texture reads 1 (a grey or a scalar) or 3 (a colour)"),
        );
    }
    Ok(Texture::Attribute(AttributeTexture::new(attributes, index, scale)))
}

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
