//! An environment map: radiance from every direction that escapes the scene, read from a
//! latitude–longitude EXR image (y up), and importance-sampled by luminance.
//!
//! **Mapping.** A direction `d` (world space) has `θ = acos(d_y)` and `φ = atan2(d_x, −d_z)`;
//! it looks up pixel `(u W, v H)` with `u = 1/2 + φ/(2π)`, `v = θ/π` (the top row is straight
//! up, the centre column looks along −z). Pixels are piecewise constant.
//!
//! **Sampling.** A pixel is chosen with probability proportional to its luminance times
//! `sin θ` of its row (the solid angle a row covers), a point uniform inside it, so the
//! density in `(u, v)` is `p_uv = P(pixel) W H` and per unit solid angle
//! `p(ω) = p_uv / (2π² sin θ)`.
//!
//! ```toml
//! background = { type = "envmap", file = "sky.exr", scale = 1.0 }
//! ```

use super::LightSample;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::distrib::Distribution2D;
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct EnvMap {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
    dist: Option<Distribution2D>,
    mean_radiance: f32,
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
        EnvMap { width, height, texels, dist, mean_radiance: (mean / solid.max(1e-30)) as f32 }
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
        let (x, y) = self.texel_of(Self::to_uv(d));
        self.texels[y * self.width + x]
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
        let wi = Vec3::new(st * sp, ct, -st * cp);
        let pdf = p * (self.width * self.height) as f32 / (2.0 * PI * PI * st);
        Some(LightSample {
            wi,
            dist: f32::INFINITY,
            p: Vec3::ZERO,
            n: Vec3::ZERO,
            li: self.texels[y * self.width + x],
            pdf,
            is_delta: false,
        })
    }

    #[inline]
    pub fn pdf_li(&self, wi: Vec3) -> f32 {
        let Some(dist) = &self.dist else { return 0.0 };
        let uv = Self::to_uv(wi);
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
