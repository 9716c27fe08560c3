//! An environment map: radiance from every direction that escapes the scene, read from a
//! latitude–longitude EXR image (y up), and importance-sampled by luminance.
//!
//! **Mapping.** A direction `d` (world space) has `θ = acos(d_y)` and `φ = atan2(d_x, −d_z)`;
//! it looks up pixel `(u W, v H)` with `u = 1/2 + φ/(2π)`, `v = θ/π` (the top row is straight
//! up, the centre column looks along −z). Pixels are piecewise constant.
//!
//! **Orientation and filtering.** `to_world` (a rotation) turns the map: a world direction
//! is looked up at `to_worldᵀ d`. Pixels are piecewise constant (`filter = "nearest"`), or
//! interpolated bilinearly as Mitsuba's `envmap` does (`"bilinear"`): along `u` between
//! pixel centres `(i + ½)/W`, wrapping around, along `v` between rows placed at `j/(H − 1)`
//! (the first row at the top pole, the last at the bottom). Sampling follows the pixels
//! either way; its density is what the estimators divide by, so both are unbiased.
//!
//! **Sampling.** A pixel is chosen with probability proportional to its luminance times
//! `sin θ` of its row (the solid angle a row covers), a point uniform inside it, so the
//! density in `(u, v)` is `p_uv = P(pixel) W H` and per unit solid angle
//! `p(ω) = p_uv / (2π² sin θ)`.
//!
//! ```toml
//! background = { type = "envmap", file = "sky.exr", scale = 1.0, filter = "nearest", to_world = [{ rotate = { axis = [0, 1, 0], angle = 90 } }] }
//! ```

use super::LightSample;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::distrib::Distribution2D;
use glam::Mat3;
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct EnvMap {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
    dist: Option<Distribution2D>,
    mean_radiance: f32,
    /// World to map directions and back (`None`: the map is not turned).
    rotation: Option<(Mat3, Mat3)>,
    bilinear: bool,
}

impl EnvMap {
    /// From interleaved linear RGB, already scaled; values must be finite and non-negative.
    pub fn new(width: usize, height: usize, rgb: &[f32]) -> Self {
        let texels: Vec<Rgb> = rgb.chunks_exact(3).map(|c| Rgb::new(c[0], c[1], c[2])).collect();
        let mut weights = Vec::with_capacity(width * height);
        let mut mean = 0.0f64;
        let mut solid = 0.0f64;
        for y in 0..height {
            let s = (PI * (y as f32 + 0.5) / height as f32).sin();
            for x in 0..width {
                let t = texels[y * width + x];
                weights.push(t.luminance().max(0.0) * s);
                mean += (t.mean() * s) as f64;
                solid += s as f64;
            }
        }
        let dist = Distribution2D::new(&weights, width, height);
        EnvMap { width, height, texels, dist, mean_radiance: (mean / solid.max(1e-30)) as f32, rotation: None, bilinear: false }
    }

    /// The map turned by the rotation `to_world` (orthonormal, determinant 1).
    /// The map's width and height in texels.
    pub fn resolution(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Bytes of the map's texels (the decoded image the light keeps).
    pub fn texel_bytes(&self) -> usize {
        self.texels.len() * std::mem::size_of::<Rgb>()
    }

    pub fn rotated(mut self, to_world: Mat3) -> Self {
        self.rotation = Some((to_world.transpose(), to_world));
        self
    }

    /// The map interpolated bilinearly between pixels, as Mitsuba's `envmap`.
    pub fn bilinear(mut self) -> Self {
        self.bilinear = true;
        self
    }

    #[inline]
    fn local(&self, d: Vec3) -> Vec3 {
        match &self.rotation {
            Some((to_local, _)) => *to_local * d,
            None => d,
        }
    }

    #[inline]
    fn texel(&self, x: usize, y: usize) -> Rgb {
        self.texels[y * self.width + x]
    }

    /// Mitsuba's bilinear lookup at `uv`.
    fn interpolated(&self, uv: Vec2) -> Rgb {
        let (w, h) = (self.width, self.height);
        let x = uv.x * w as f32 - 0.5;
        let x0 = x.floor();
        let tx = x - x0;
        let i0 = (x0 as i64).rem_euclid(w as i64) as usize;
        let i1 = (i0 + 1) % w;
        let y = (uv.y * (h - 1) as f32).clamp(0.0, (h - 1) as f32);
        let j0 = (y.floor() as usize).min(h - 1);
        let ty = y - j0 as f32;
        let j1 = (j0 + 1).min(h - 1);
        let row = |j: usize| self.texel(i0, j) * (1.0 - tx) + self.texel(i1, j) * tx;
        row(j0) * (1.0 - ty) + row(j1) * ty
    }

    #[inline]
    fn to_uv(d: Vec3) -> Vec2 {
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let phi = d.x.atan2(-d.z);
        Vec2::new(0.5 + phi / (2.0 * PI), theta / PI)
    }

    #[inline]
    fn texel_of(&self, uv: Vec2) -> (usize, usize) {
        let x = ((uv.x * self.width as f32) as usize).min(self.width - 1);
        let y = ((uv.y * self.height as f32) as usize).min(self.height - 1);
        (x, y)
    }

    /// Radiance arriving from direction `d` (unit, pointing away from the scene).
    #[inline]
    pub fn le(&self, d: Vec3) -> Rgb {
        let uv = Self::to_uv(self.local(d));
        if self.bilinear {
            return self.interpolated(uv);
        }
        let (x, y) = self.texel_of(uv);
        self.texel(x, y)
    }

    #[inline(never)]
    pub fn sample_li(&self, u: Vec2) -> Option<LightSample> {
        let dist = self.dist.as_ref()?;
        let ((x, y), p, ur) = dist.sample(u);
        let uv = Vec2::new((x as f32 + ur.x) / self.width as f32, (y as f32 + ur.y) / self.height as f32);
        let (theta, phi) = (PI * uv.y, 2.0 * PI * (uv.x - 0.5));
        let (st, ct) = theta.sin_cos();
        if st <= 0.0 {
            return None;
        }
        let (sp, cp) = phi.sin_cos();
        let local = Vec3::new(st * sp, ct, -st * cp);
        let wi = match &self.rotation {
            Some((_, to_world)) => *to_world * local,
            None => local,
        };
        let pdf = p * (self.width * self.height) as f32 / (2.0 * PI * PI * st);
        let li = if self.bilinear { self.interpolated(uv) } else { self.texel(x, y) };
        Some(LightSample { wi, dist: f32::INFINITY, p: Vec3::ZERO, n: Vec3::ZERO, li, pdf, is_delta: false })
    }

    #[inline]
    pub fn pdf_li(&self, wi: Vec3) -> f32 {
        let Some(dist) = &self.dist else { return 0.0 };
        let uv = Self::to_uv(self.local(wi));
        let st = (PI * uv.y).sin();
        if st <= 0.0 {
            return 0.0;
        }
        let (x, y) = self.texel_of(uv);
        dist.pmf(x, y) * (self.width * self.height) as f32 / (2.0 * PI * PI * st)
    }

    /// Flux into a sphere of radius `r` around the scene: `π · 4π r² · mean(L)`.
    pub fn power(&self, r: f32) -> f32 {
        PI * 4.0 * PI * r * r * self.mean_radiance
    }
}
