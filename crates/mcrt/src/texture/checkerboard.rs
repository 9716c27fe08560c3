//! The `checkerboard` texture: two colours in alternate squares of the unit square of
//! texture coordinates (after `to_uv`), two by two: `color0` where the fractional parts of
//! `u` and `v` are both above ½ or both at most ½, `color1` elsewhere. Mitsuba's defaults:
//! `color0` 0.4, `color1` 0.2.

use super::UvTransform;
use crate::math::{Rgb, Vec2};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checkerboard {
    pub color0: Rgb,
    pub color1: Rgb,
    pub to_uv: UvTransform,
}

impl Checkerboard {
    #[inline]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        let uv = self.to_uv.apply(uv);
        let (a, b) = (uv.x - uv.x.floor() > 0.5, uv.y - uv.y.floor() > 0.5);
        if a == b {
            self.color0
        } else {
            self.color1
        }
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
}
