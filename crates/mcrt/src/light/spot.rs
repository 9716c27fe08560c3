//! Spot lights: a point light whose intensity `I` (W/sr on the axis) falls off away from its
//! axis, as Mitsuba's `spot`: full within the angle `beam_width` of the axis, none beyond
//! `cutoff_angle`, and linear in the angle between,
//!
//! ```text
//! I(θ) = I                                       θ ≤ beam
//!      = I (cutoff - θ) / (cutoff - beam)        beam < θ < cutoff
//!      = 0                                       θ ≥ cutoff
//! ```
//!
//! so the radiance arriving at `x` is a delta of `I(θ) / r²`.
//!
//! ```toml
//! [[lights]]
//! type = "spot"
//! position = [0, 3, 0]
//! direction = [0, -1, 0]
//! intensity = 20
//! cutoff_angle = 25      # degrees; beam_width defaults to 3/4 of it
//! # or placed by to_world (the light at its origin, shining along its +z), with a texture:
//! # to_world = [{ translate = [0, 3, 0] }, { rotate = { axis = [1, 0, 0], angle = 90 } }]
//! # texture = { type = "bitmap", file = "slide.png" }
//! ```

use super::point::point_sample;
use super::LightSample;
use crate::math::{Frame, Rgb, Vec2, Vec3};
use crate::texture::Texture;

#[derive(Clone, Debug)]
pub struct SpotLight {
    pub position: Vec3,
    /// The beam's frame: `n` is its axis; `s` and `t` orient a texture.
    pub frame: Frame,
    pub intensity: Rgb,
    /// A texture projected by the beam (Mitsuba's `texture`): the intensity towards the
    /// local direction `d` is multiplied by its colour at
    /// `(½ + ½ d.x / (d.z tan cutoff), ½ + ½ d.y / (d.z tan cutoff))`, the square inscribed
    /// in the cutoff cone.
    pub texture: Option<Texture>,
    /// The cutoff and beam angles in radians (`beam ≤ cutoff`), and their cosines.
    pub cutoff: f32,
    pub beam: f32,
    cos_cutoff: f32,
    cos_beam: f32,
}

impl SpotLight {
    pub fn new(position: Vec3, direction: Vec3, intensity: Rgb, cutoff_deg: f32, beam_deg: f32) -> SpotLight {
        SpotLight::oriented(position, Frame::from_normal(direction.normalize()), intensity, cutoff_deg, beam_deg)
    }

    /// A spot at `position` shining along `frame.n`, a texture (if one is set) oriented by
    /// `frame.s` and `frame.t`.
    pub fn oriented(position: Vec3, frame: Frame, intensity: Rgb, cutoff_deg: f32, beam_deg: f32) -> SpotLight {
        let (cutoff, beam) = (cutoff_deg.to_radians(), beam_deg.to_radians());
        SpotLight { position, frame, intensity, texture: None, cutoff, beam, cos_cutoff: cutoff.cos(), cos_beam: beam.cos() }
    }

    /// The fraction of the axis intensity sent along the unit direction `d` (world).
    #[inline]
    pub fn falloff(&self, d: Vec3) -> f32 {
        let cos = d.dot(self.frame.n);
        if cos >= self.cos_beam {
            1.0
        } else if cos <= self.cos_cutoff {
            0.0
        } else {
            ((self.cutoff - cos.clamp(-1.0, 1.0).acos()) / (self.cutoff - self.beam)).clamp(0.0, 1.0)
        }
    }

    /// The point light's sample, its intensity times the falloff towards `x`.
    #[inline]
    pub fn sample_li(&self, x: Vec3) -> Option<LightSample> {
        let mut ls = point_sample(self.position, self.intensity, x)?;
        let falloff = self.falloff(-ls.wi);
        if falloff <= 0.0 {
            return None;
        }
        ls.li *= falloff;
        if let Some(t) = &self.texture {
            let d = self.frame.to_local(-ls.wi);
            let k = 0.5 / (d.z * self.cutoff.tan());
            ls.li *= t.eval(Vec2::new(0.5 + d.x * k, 0.5 + d.y * k));
        }
        Some(ls)
    }

    /// Flux `∫ I(θ) dω = 2π I (1 - cos beam + ∫_beam^cutoff ramp(θ) sin θ dθ)` (with a
    /// texture, times its mean: an estimate, which only the choice of lights by power uses).
    pub fn power(&self) -> f32 {
        let texture = self.texture.as_ref().map_or(1.0, |t| t.mean().mean());
        2.0 * std::f32::consts::PI * self.intensity.mean() * texture * ((1.0 - self.beam.cos()) + ramp_part(self.beam, self.cutoff))
    }
}

/// `∫_b^c (c - θ)/(c - b) sin θ dθ = cos b - (sin c - sin b)/(c - b)`, by parts.
fn ramp_part(b: f32, c: f32) -> f32 {
    if c <= b {
        return 0.0;
    }
    // ∫ (c - θ) sin θ dθ = [-(c - θ) cos θ - sin θ]; from b to c: (c - b) cos b + sin b - sin c
    ((c - b) * b.cos() + b.sin() - c.sin()) / (c - b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mitsuba 3.9.1's default spot (intensity 1, cutoff 20°, beam 15°) seen from 2 units
    /// away at angle θ off its axis: 0.25 within the beam, then linear in θ to 0 at 20°.
    #[test]
    fn falloff_matches_mitsuba() {
        let s = SpotLight::new(Vec3::ZERO, Vec3::Z, Rgb::WHITE, 20.0, 15.0);
        for (deg, want) in [(0.0f32, 0.25f32), (14.0, 0.25), (16.0, 0.2), (17.5, 0.125), (19.9, 0.005), (20.5, 0.0), (90.0, 0.0)] {
            let t = deg.to_radians();
            let x = Vec3::new(t.sin(), 0.0, t.cos()) * 2.0;
            let li = s.sample_li(x).map_or(0.0, |ls| ls.li.r);
            assert!((li - want).abs() < 2e-4, "{deg}°: {li} against {want}");
        }
    }

    #[test]
    fn power_is_the_integral_of_the_intensity() {
        let s = SpotLight::new(Vec3::ZERO, Vec3::new(0.3, -1.0, 0.2), Rgb::splat(2.0), 35.0, 10.0);
        let n = 200_000;
        let sum: f64 = (0..n)
            .map(|i| {
                let t = (i as f64 + 0.5) / n as f64 * std::f64::consts::PI;
                let d = s.frame.to_world(Vec3::new(t.sin() as f32, 0.0, t.cos() as f32));
                2.0 * std::f64::consts::PI * 2.0 * s.falloff(d) as f64 * t.sin() * std::f64::consts::PI / n as f64
            })
            .sum();
        assert!((s.power() as f64 - sum).abs() < 1e-4 * sum, "{} against {sum}", s.power());
    }
}
