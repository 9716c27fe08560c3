//! The `bitmap` texture: an image file looked up with a filter and a wrap mode.
//!
//! Texel `(x, y)` covers `[x, x + 1] × [y, y + 1]` of the scaled coordinates
//! `(u · width, v · height)`, row 0 at the top of the image (Mitsuba's convention, which is
//! why mesh loaders flip `v` by default). `nearest` reads the texel the point lies in;
//! `bilinear` weights the four texel centres around it, each texel index wrapped on its own
//! (so a repeating texture blends across its border). The wrap modes map a texel index `i`
//! outside `0..n`: `repeat` to `i mod n`, `mirror` to its reflection with period `2n`, `clamp`
//! to the nearest edge. All of it was measured against Mitsuba 3.9.1's `bitmap`.

use super::UvTransform;
use crate::math::{Rgb, Vec2};
use crate::names::name_table;
use std::path::Path;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TexelFilter {
    Nearest,
    #[default]
    Bilinear,
}

name_table!(TexelFilter { Nearest => "nearest", Bilinear => "bilinear" });

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrap {
    #[default]
    Repeat,
    Mirror,
    Clamp,
}

name_table!(Wrap { Repeat => "repeat", Mirror => "mirror", Clamp => "clamp" });

impl Wrap {
    /// The texel index `i` mapped into `0..n` (`n > 0`).
    #[inline]
    pub fn index(self, i: i64, n: i64) -> usize {
        (match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::Clamp => i.clamp(0, n - 1),
            Wrap::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m >= n {
                    2 * n - 1 - m
                } else {
                    m
                }
            }
        }) as usize
    }
}

/// Where the texel values are kept.
#[derive(Debug, PartialEq)]
enum Store {
    /// 8-bit channels, decoded through a table (sRGB to linear, or `v / 255` when raw): a
    /// quarter of the memory of floats, and the same values as decoding up front.
    U8 {
        data: Vec<u8>,
        table: Box<[f32; 256]>,
    },
    F32(Vec<f32>),
}

/// The decoded pixels of an image file: 1 (grey) or 3 (RGB) channels per texel, row-major
/// from the top row; an alpha channel is dropped.
#[derive(Debug, PartialEq)]
pub struct Texels {
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    store: Store,
    /// Per channel of RGB, the least and the greatest value, and the luminance's bounds.
    lo: Rgb,
    hi: Rgb,
    lum: (f32, f32),
}

impl Texels {
    /// Texels from linear values (`channels` 1 or 3 per texel).
    pub fn from_f32(width: usize, height: usize, channels: usize, data: Vec<f32>) -> Texels {
        Texels::with_store(width, height, channels, Store::F32(data))
    }

    /// Texels from 8-bit values, decoded from sRGB unless `raw`.
    pub fn from_u8(width: usize, height: usize, channels: usize, data: Vec<u8>, raw: bool) -> Texels {
        let table = Box::new(std::array::from_fn(|i| if raw { i as f32 / 255.0 } else { srgb_to_linear(i as f32 / 255.0) }));
        Texels::with_store(width, height, channels, Store::U8 { data, table })
    }

    fn with_store(width: usize, height: usize, channels: usize, store: Store) -> Texels {
        assert!(channels == 1 || channels == 3, "texels have 1 or 3 channels");
        let mut t = Texels {
            width,
            height,
            channels,
            store,
            lo: Rgb::splat(f32::INFINITY),
            hi: Rgb::splat(f32::NEG_INFINITY),
            lum: (f32::INFINITY, f32::NEG_INFINITY),
        };
        let (mut lo, mut hi, mut lum) = (t.lo, t.hi, t.lum);
        for i in 0..width * height {
            let c = t.texel(i);
            lo = Rgb::new(lo.r.min(c.r), lo.g.min(c.g), lo.b.min(c.b));
            hi = Rgb::new(hi.r.max(c.r), hi.g.max(c.g), hi.b.max(c.b));
            let l = c.luminance();
            lum = (lum.0.min(l), lum.1.max(l));
        }
        (t.lo, t.hi, t.lum) = (lo, hi, lum);
        t
    }

    /// Texel `i` (row-major) as linear RGB; a grey texel is its value in every channel.
    #[inline]
    pub fn texel(&self, i: usize) -> Rgb {
        let k = i * self.channels;
        let get = |j: usize| match &self.store {
            Store::U8 { data, table } => table[data[k + j] as usize],
            Store::F32(d) => d[k + j],
        };
        if self.channels == 1 {
            Rgb::splat(get(0))
        } else {
            Rgb::new(get(0), get(1), get(2))
        }
    }

    /// The least and greatest value of any channel.
    pub fn range(&self) -> (f32, f32) {
        (self.lo.r.min(self.lo.g).min(self.lo.b), self.hi.max_component())
    }

    pub fn max_rgb(&self) -> Rgb {
        self.hi
    }

    /// The mean of the texels.
    pub fn mean(&self) -> Rgb {
        let n = self.width * self.height;
        let sum = (0..n).fold([0f64; 3], |s, i| {
            let c = self.texel(i);
            [s[0] + c.r as f64, s[1] + c.g as f64, s[2] + c.b as f64]
        });
        Rgb::new((sum[0] / n as f64) as f32, (sum[1] / n as f64) as f32, (sum[2] / n as f64) as f32)
    }

    pub fn range_1(&self) -> (f32, f32) {
        self.lum
    }

    pub fn bytes(&self) -> usize {
        match &self.store {
            Store::U8 { data, .. } => data.len() + 256 * 4,
            Store::F32(d) => d.len() * 4,
        }
    }

    /// The first texel that is not finite and non-negative: `(x, y, value)`.
    pub fn first_invalid(&self) -> Option<(usize, usize, f32)> {
        let Store::F32(d) = &self.store else { return None };
        let i = d.iter().position(|v| !(v.is_finite() && *v >= 0.0))?;
        let px = i / self.channels;
        Some((px % self.width, px / self.width, d[i]))
    }
}

/// The sRGB transfer function inverted: encoded `[0, 1]` to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A bitmap texture: shared texels (a file used twice is decoded once), how they are
/// filtered and wrapped, and the map of texture coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Bitmap {
    pub texels: Arc<Texels>,
    pub filter: TexelFilter,
    pub wrap: Wrap,
    pub to_uv: UvTransform,
}

impl Bitmap {
    #[inline]
    fn at(&self, x: i64, y: i64) -> Rgb {
        let t = &*self.texels;
        let (xi, yi) = (self.wrap.index(x, t.width as i64), self.wrap.index(y, t.height as i64));
        t.texel(yi * t.width + xi)
    }

    #[inline]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let uv = self.to_uv.apply(uv);
        let (w, h) = (self.texels.width as f32, self.texels.height as f32);
        match self.filter {
            TexelFilter::Nearest => self.at((uv.x * w).floor() as i64, (uv.y * h).floor() as i64),
            TexelFilter::Bilinear => {
                let (px, py) = (uv.x * w - 0.5, uv.y * h - 0.5);
                let (fx, fy) = (px.floor(), py.floor());
                let (tx, ty) = (px - fx, py - fy);
                let (x0, y0) = (fx as i64, fy as i64);
                let top = self.at(x0, y0) * (1.0 - tx) + self.at(x0 + 1, y0) * tx;
                let bottom = self.at(x0, y0 + 1) * (1.0 - tx) + self.at(x0 + 1, y0 + 1) * tx;
                top * (1.0 - ty) + bottom * ty
            }
        }
    }
}

impl Bitmap {
    /// The gradient of the luminance in texture coordinates (see [`super::Texture::grad_1`]).
    pub fn grad_1(&self, uv: Vec2) -> Vec2 {
        if self.filter == TexelFilter::Nearest {
            return Vec2::ZERO;
        }
        let q = self.to_uv.apply(uv);
        let (w, h) = (self.texels.width as f32, self.texels.height as f32);
        let (px, py) = (q.x * w - 0.5, q.y * h - 0.5);
        let (fx, fy) = (px.floor(), py.floor());
        let (tx, ty) = (px - fx, py - fy);
        let (x0, y0) = (fx as i64, fy as i64);
        let f = |x, y| self.at(x, y).luminance();
        let (f00, f10, f01, f11) = (f(x0, y0), f(x0 + 1, y0), f(x0, y0 + 1), f(x0 + 1, y0 + 1));
        // per unit of the transformed coordinates, then through to_uv's linear part
        let dx = ((1.0 - ty) * (f10 - f00) + ty * (f11 - f01)) * w;
        let dy = ((1.0 - tx) * (f01 - f00) + tx * (f11 - f10)) * h;
        let [[m00, m01, _], [m10, m11, _]] = self.to_uv.rows;
        Vec2::new(dx * m00 + dy * m10, dx * m01 + dy * m11)
    }
}

/// The width and height of an image file, read from its header alone (to hold the decoded
/// size against the limits before decoding).
pub fn image_size(path: &Path) -> Result<(u32, u32), String> {
    if is_exr(path) {
        return crate::image::exr_size(path).map_err(|e| e.to_string());
    }
    let r = image::ImageReader::open(path).map_err(|e| e.to_string())?.with_guessed_format().map_err(|e| e.to_string())?;
    r.into_dimensions().map_err(|e| e.to_string())
}

fn is_exr(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr"))
}

/// Decodes an image file into texels: 8-bit files through the sRGB table (or raw), 16-bit
/// ones to floats the same way, HDR and EXR files as the linear values they hold.
pub fn decode_image(path: &Path, raw: bool) -> Result<Texels, String> {
    use image::DynamicImage as D;
    if is_exr(path) {
        let (w, h, rgb) = crate::image::read_exr(path).map_err(|e| e.to_string())?;
        return Ok(Texels::from_f32(w as usize, h as usize, 3, rgb));
    }
    let r = image::ImageReader::open(path).map_err(|e| e.to_string())?.with_guessed_format().map_err(|e| e.to_string())?;
    let img = r.decode().map_err(|e| e.to_string())?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let decode16 = |v: u16| if raw { v as f32 / 65535.0 } else { srgb_to_linear(v as f32 / 65535.0) };
    Ok(match img {
        D::ImageLuma8(b) => Texels::from_u8(w, h, 1, b.into_raw(), raw),
        D::ImageLumaA8(b) => Texels::from_u8(w, h, 1, b.into_raw().chunks_exact(2).map(|p| p[0]).collect(), raw),
        D::ImageRgb8(b) => Texels::from_u8(w, h, 3, b.into_raw(), raw),
        D::ImageRgba8(b) => Texels::from_u8(w, h, 3, b.into_raw().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(), raw),
        D::ImageLuma16(b) => Texels::from_f32(w, h, 1, b.into_raw().into_iter().map(decode16).collect()),
        D::ImageLumaA16(b) => Texels::from_f32(w, h, 1, b.into_raw().chunks_exact(2).map(|p| decode16(p[0])).collect()),
        D::ImageRgb16(b) => Texels::from_f32(w, h, 3, b.into_raw().into_iter().map(decode16).collect()),
        D::ImageRgba16(b) => {
            Texels::from_f32(w, h, 3, b.into_raw().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]].map(decode16)).collect())
        }
        D::ImageRgb32F(b) => Texels::from_f32(w, h, 3, b.into_raw()),
        D::ImageRgba32F(b) => Texels::from_f32(w, h, 3, b.into_raw().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()),
        other => Texels::from_f32(w, h, 3, other.to_rgb32f().into_raw()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 4x2 image of the Mitsuba measurements: texel (x, y) = (40x + 10, 100y + 20, 200),
    /// 8-bit sRGB.
    fn probe(filter: TexelFilter, wrap: Wrap) -> Bitmap {
        let mut data = Vec::new();
        for y in 0..2u8 {
            for x in 0..4u8 {
                data.extend([40 * x + 10, 100 * y + 20, 200]);
            }
        }
        Bitmap { texels: Arc::new(Texels::from_u8(4, 2, 3, data, false)), filter, wrap, to_uv: UvTransform::IDENTITY }
    }

    fn close(a: Rgb, b: [f32; 3]) -> bool {
        a.to_array().iter().zip(b).all(|(x, y)| (x - y).abs() < 2e-5)
    }

    // Expected values: Mitsuba 3.9.1 `bitmap` (scalar_rgb) evaluated on the same image.
    #[test]
    fn nearest_reads_the_texel_under_the_point_with_row_0_on_top() {
        let b = probe(TexelFilter::Nearest, Wrap::Repeat);
        assert!(close(b.eval(Vec2::new(0.125, 0.25)), [0.00304, 0.007, 0.57758]));
        assert!(close(b.eval(Vec2::new(0.375, 0.25)), [0.0319, 0.007, 0.57758]));
        assert!(close(b.eval(Vec2::new(0.125, 0.75)), [0.00304, 0.18782, 0.57758]));
    }

    #[test]
    fn bilinear_blends_texel_centres_across_a_repeating_border() {
        let b = probe(TexelFilter::Bilinear, Wrap::Repeat);
        assert!(close(b.eval(Vec2::new(0.0, 0.0)), [0.11313, 0.09741, 0.57758]));
        assert!(close(b.eval(Vec2::new(0.25, 0.25)), [0.01747, 0.007, 0.57758]));
        assert!(close(b.eval(Vec2::new(0.25, 0.5)), [0.01747, 0.09741, 0.57758]));
        assert!(close(b.eval(Vec2::new(-0.01, 0.25)), [0.12194, 0.007, 0.57758]));
    }

    #[test]
    fn mirror_and_clamp_wrap_as_mitsuba() {
        let m = probe(TexelFilter::Nearest, Wrap::Mirror);
        assert!(close(m.eval(Vec2::new(1.125, 0.25)), [0.22323, 0.007, 0.57758]));
        assert!(close(m.eval(Vec2::new(-0.125, 0.25)), [0.00304, 0.007, 0.57758]));
        assert!(close(m.eval(Vec2::new(2.125, 0.25)), [0.00304, 0.007, 0.57758]));
        let c = probe(TexelFilter::Bilinear, Wrap::Clamp);
        assert!(close(c.eval(Vec2::new(1.5, 0.25)), [0.22323, 0.007, 0.57758]));
        assert!(close(c.eval(Vec2::new(-3.0, 0.75)), [0.00304, 0.18782, 0.57758]));
        assert!(close(c.eval(Vec2::new(0.0, 0.0)), [0.00304, 0.007, 0.57758]));
    }

    #[test]
    fn raw_texels_are_the_bytes_over_255_and_the_range_is_kept() {
        let t = Texels::from_u8(1, 1, 3, vec![10, 20, 200], true);
        assert!(close(t.texel(0), [10.0 / 255.0, 20.0 / 255.0, 200.0 / 255.0]));
        assert_eq!(t.range(), (10.0 / 255.0, 200.0 / 255.0));
        assert_eq!(t.max_rgb(), Rgb::new(10.0 / 255.0, 20.0 / 255.0, 200.0 / 255.0));
    }

    #[test]
    fn wrap_indices_stay_in_range_for_any_index() {
        for w in [Wrap::Repeat, Wrap::Mirror, Wrap::Clamp] {
            for n in 1..5i64 {
                for i in -20..20 {
                    assert!(w.index(i, n) < n as usize);
                }
                assert!(w.index(i64::MIN + 1, n) < n as usize && w.index(i64::MAX, n) < n as usize);
            }
        }
    }

    // Expected values: Mitsuba 3.9.1 `eval_1` and `eval_1_grad` of the probe image, bilinear,
    // without and with `to_uv` = scale (2, 3).
    #[test]
    fn the_gradient_of_the_scalar_is_mitsubas() {
        let mut b = probe(TexelFilter::Bilinear, Wrap::Repeat);
        let cases = [
            ((0.3, 0.4), 0.090_423_98, (0.024_551_3, 0.258_638)),
            ((0.55, 0.8), 0.180_329_13, (0.059_842_1, -0.258_638)),
            ((0.1, 0.1), 0.090_810_35, (-0.187_314, -0.258_638)),
        ];
        let scaled = [
            ((0.3, 0.4), 0.079_865_96, (0.119_684, -0.775_914)),
            ((0.55, 0.8), 0.090_810_37, (-0.374_629, 0.775_914)),
            ((0.1, 0.1), 0.062_105_03, (0.049_102_7, 0.775_914)),
        ];
        for (set, to_uv) in [(cases, UvTransform::IDENTITY), (scaled, UvTransform { rows: [[2.0, 0.0, 0.0], [0.0, 3.0, 0.0]] })] {
            b.to_uv = to_uv;
            let t = super::super::Texture::Bitmap(b.clone());
            for ((u, v), value, (gu, gv)) in set {
                let uv = Vec2::new(u, v);
                assert!((t.eval_1(uv) - value).abs() < 2e-5, "eval_1 at {uv}: {}", t.eval_1(uv));
                let g = t.grad_1(uv);
                assert!((g.x - gu).abs() < 2e-4 && (g.y - gv).abs() < 2e-4, "gradient at {uv}: {g} against ({gu}, {gv})");
            }
        }
        assert_eq!(super::super::Texture::Bitmap(probe(TexelFilter::Nearest, Wrap::Repeat)).grad_1(Vec2::new(0.3, 0.4)), Vec2::ZERO);
    }
}
