//! The `checkerboard` texture: two colours in alternate squares of the unit square of
//! texture coordinates (after `to_uv`), two by two: `color0` where the fractional parts of
//! `u` and `v` are both above ½ or both at most ½, `color1` elsewhere. Mitsuba's defaults:
//! `color0` 0.4, `color1` 0.2.
//!
//! **As a scalar** (a roughness, an opacity, a blend weight) the checkerboard is what
//! Mitsuba 3.9.1's `eval_1` returns, which differs from its colour in two ways, both checked
//! with Mitsuba's Python API: the squares are swapped (`color1` where the colour is
//! `color0`, and the other way round), and a colour counts as the mean of its channels.

use super::UvTransform;
use crate::math::{Rgb, Vec2};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checkerboard {
    pub color0: Rgb,
    pub color1: Rgb,
    pub to_uv: UvTransform,
}

impl Checkerboard {
    /// The scalar at `uv`, as Mitsuba's `eval_1` (module docs).
    #[inline]
    pub fn eval_1(&self, uv: Vec2) -> f32 {
        if self.in_color0(uv) {
            self.color1.mean()
        } else {
            self.color0.mean()
        }
    }

    /// The two values [`eval_1`](Self::eval_1) takes.
    pub fn scalars(&self) -> (f32, f32) {
        (self.color0.mean(), self.color1.mean())
    }

    #[inline]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        if self.in_color0(uv) {
            self.color0
        } else {
            self.color1
        }
    }

    /// Whether `uv` is in a square of `color0`.
    #[inline]
    fn in_color0(&self, uv: Vec2) -> bool {
        let uv = self.to_uv.apply(uv);
        (uv.x - uv.x.floor() > 0.5) == (uv.y - uv.y.floor() > 0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected colours: Mitsuba 3.9.1 `checkerboard` with its defaults.
    #[test]
    fn squares_alternate_as_mitsuba() {
        let c = Checkerboard { color0: Rgb::splat(0.4), color1: Rgb::splat(0.2), to_uv: UvTransform::IDENTITY };
        for (u, v, want) in [
            (0.1, 0.1, 0.4),
            (0.6, 0.1, 0.2),
            (0.1, 0.6, 0.2),
            (0.6, 0.6, 0.4),
            (0.5, 0.1, 0.4),
            (1.1, 0.1, 0.4),
            (-0.1, 0.1, 0.2),
            (0.49999, 0.5, 0.4),
        ] {
            assert_eq!(c.eval(Vec2::new(u, v)), Rgb::splat(want), "at ({u}, {v})");
        }
    }

    // Expected scalars: Mitsuba 3.9.1 `eval_1` of a checkerboard with color0 0.15 and
    // color1 rgb (0.9, 0.5, 0.1), at points where `eval` gives color0 and color1.
    #[test]
    fn scalars_are_mitsubas_swapped_means() {
        let c = Checkerboard { color0: Rgb::splat(0.15), color1: Rgb::new(0.9, 0.5, 0.1), to_uv: UvTransform::IDENTITY };
        assert_eq!(c.eval(Vec2::new(0.1, 0.1)), Rgb::splat(0.15));
        assert!((c.eval_1(Vec2::new(0.1, 0.1)) - 0.5).abs() < 1e-6);
        assert_eq!(c.eval(Vec2::new(0.6, 0.1)), Rgb::new(0.9, 0.5, 0.1));
        assert!((c.eval_1(Vec2::new(0.6, 0.1)) - 0.15).abs() < 1e-6);
        assert_eq!(c.scalars(), (0.15, 0.5));
    }
}
