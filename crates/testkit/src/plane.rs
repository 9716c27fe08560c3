//! Chi-square tests of point samplers over a rectangular grid in the plane.
//!
//! Points are binned on an `nx x ny` grid over `[x0, x1] x [y0, y1]`, whose cells' probabilities
//! are the integrals of the pdf (per unit area) over them. The grid should cover the support
//! of the pdf: points outside it, and failed samples, share one more cell of probability
//! `1 - ∫_grid pdf`. For a shape with straight or curved edges (triangle, disk) the pdf is
//! its indicator over its area; cells cut by an edge are integrated by the adaptive rule.

use crate::chi2::{chi2_test, Cell, Chi2Result};
use crate::quad::{integrate_2d, Quadrature};

/// A grid of `nx x ny` cells over `[x0, x1] x [y0, y1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneGrid {
    pub nx: usize,
    pub ny: usize,
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    pub quad: Quadrature,
}

impl PlaneGrid {
    /// 21 x 21 cells over `[x0, x1] x [y0, y1]`.
    pub fn new(x0: f64, x1: f64, y0: f64, y1: f64) -> Self {
        assert!(x0 < x1 && y0 < y1, "empty domain");
        PlaneGrid { nx: 21, ny: 21, x0, x1, y0, y1, quad: Quadrature::default() }
    }

    /// 21 x 21 cells over the unit square.
    pub fn unit_square() -> Self {
        Self::new(0.0, 1.0, 0.0, 1.0)
    }

    /// The same domain with another (odd) resolution.
    pub fn with_resolution(mut self, nx: usize, ny: usize) -> Self {
        assert!(nx % 2 == 1 && ny % 2 == 1, "grid sizes must be odd, got {nx} x {ny}");
        self.nx = nx;
        self.ny = ny;
        self
    }

    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }

    fn x_edge(&self, i: usize) -> f64 {
        self.x0 + (self.x1 - self.x0) * i as f64 / self.nx as f64
    }

    fn y_edge(&self, j: usize) -> f64 {
        self.y0 + (self.y1 - self.y0) * j as f64 / self.ny as f64
    }

    /// The cell of a point, `None` outside the grid.
    pub fn bin(&self, p: [f64; 2]) -> Option<usize> {
        let [x, y] = p;
        if !(x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1) {
            return None;
        }
        let i = (((x - self.x0) / (self.x1 - self.x0) * self.nx as f64) as usize).min(self.nx - 1);
        let j = (((y - self.y0) / (self.y1 - self.y0) * self.ny as f64) as usize).min(self.ny - 1);
        Some(j * self.nx + i)
    }

    /// Probabilities of the cells under `pdf` (per unit area).
    pub fn probabilities(&self, pdf: &dyn Fn([f64; 2]) -> f64) -> Vec<f64> {
        let f = |x: f64, y: f64| pdf([x, y]);
        let mut p = Vec::with_capacity(self.cells());
        for j in 0..self.ny {
            for i in 0..self.nx {
                p.push(integrate_2d(&f, self.x_edge(i), self.x_edge(i + 1), self.y_edge(j), self.y_edge(j + 1), &self.quad));
            }
        }
        p
    }

    /// `∫ pdf dA` over the grid.
    pub fn integrate(&self, pdf: &dyn Fn([f64; 2]) -> f64) -> f64 {
        self.probabilities(pdf).iter().sum()
    }

    /// Draws `n` points and tests them against `pdf` (per unit area).
    pub fn chi2(&self, name: &str, n: u64, mut sample: impl FnMut() -> Option<[f64; 2]>, pdf: impl Fn([f64; 2]) -> f64) -> Chi2Result {
        let mut counts = vec![0u64; self.cells()];
        let (mut other, mut invalid) = (0u64, 0u64);
        for _ in 0..n {
            match sample() {
                Some(p) if !(p[0].is_finite() && p[1].is_finite()) => invalid += 1,
                Some(p) => match self.bin(p) {
                    Some(c) => counts[c] += 1,
                    None => other += 1,
                },
                None => other += 1,
            }
        }
        let p = self.probabilities(&pdf);
        let inside: f64 = p.iter().sum();
        let nf = n as f64;
        let mut cells: Vec<Cell> = (0..self.cells())
            .map(|c| {
                let (i, j) = (c % self.nx, c / self.nx);
                Cell {
                    label: format!(
                        "x [{:.4}, {:.4}) y [{:.4}, {:.4})",
                        self.x_edge(i),
                        self.x_edge(i + 1),
                        self.y_edge(j),
                        self.y_edge(j + 1)
                    ),
                    observed: counts[c] as f64,
                    expected: nf * p[c],
                }
            })
            .collect();
        cells.push(Cell { label: "outside the grid or failed".into(), observed: other as f64, expected: nf * (1.0 - inside).max(0.0) });
        chi2_test(name, cells, n, invalid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use std::f64::consts::PI;

    fn disk_pdf(p: [f64; 2]) -> f64 {
        if p[0] * p[0] + p[1] * p[1] <= 1.0 {
            1.0 / PI
        } else {
            0.0
        }
    }

    // Correct samplers must pass at alpha = 0.01 for the fixed seeds; wrong ones must fail with
    // p < 1e-12, far below anything a correct sampler reaches.

    #[test]
    fn uniform_square_passes() {
        let mut r = SplitMix64::new(11);
        let res = PlaneGrid::unit_square().chi2("square", 200_000, || Some([r.next_f64(), r.next_f64()]), |_| 1.0);
        assert_eq!(res.dof, 21 * 21 - 1);
        res.assert_passes(0.01, 1);
    }

    #[test]
    fn disk_by_rejection_passes() {
        let mut r = SplitMix64::new(12);
        let mut sample = || loop {
            let p = [2.0 * r.next_f64() - 1.0, 2.0 * r.next_f64() - 1.0];
            if p[0] * p[0] + p[1] * p[1] <= 1.0 {
                return Some(p);
            }
        };
        PlaneGrid::new(-1.0, 1.0, -1.0, 1.0).chi2("disk", 400_000, &mut sample, disk_pdf).assert_passes(0.01, 1);
    }

    #[test]
    fn disk_with_linear_radius_fails() {
        // r = u instead of sqrt(u): too many points near the centre
        let mut r = SplitMix64::new(13);
        let res = PlaneGrid::new(-1.0, 1.0, -1.0, 1.0).chi2(
            "bad disk",
            200_000,
            || {
                let (rad, phi) = (r.next_f64(), 2.0 * PI * r.next_f64());
                Some([rad * phi.cos(), rad * phi.sin()])
            },
            disk_pdf,
        );
        assert!(res.p_value < 1e-12, "{res}");
    }

    #[test]
    fn points_off_the_support_fail() {
        // the square's points against the disk: corners have zero expected count
        let mut r = SplitMix64::new(14);
        let res = PlaneGrid::new(-1.0, 1.0, -1.0, 1.0).chi2(
            "corners",
            10_000,
            || Some([2.0 * r.next_f64() - 1.0, 2.0 * r.next_f64() - 1.0]),
            disk_pdf,
        );
        assert_eq!(res.p_value, 0.0);
        // points outside the grid, which the pdf says cannot happen
        let mut r = SplitMix64::new(15);
        let res = PlaneGrid::unit_square().chi2("outside", 10_000, || Some([1.5 * r.next_f64(), r.next_f64()]), |_| 1.0);
        assert!(res.p_value < 1e-12, "{res}");
    }

    #[test]
    fn triangle_area() {
        // the indicator of a triangle whose edges cross the cells obliquely integrates to its area
        let (a, b, c) = ([0.1, 0.05], [0.93, 0.2], [0.3, 0.97]);
        let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
        let inside = |p: [f64; 2]| {
            let e = |u: [f64; 2], v: [f64; 2]| (v[0] - u[0]) * (p[1] - u[1]) - (v[1] - u[1]) * (p[0] - u[0]);
            if e(a, b) >= 0.0 && e(b, c) >= 0.0 && e(c, a) >= 0.0 {
                1.0
            } else {
                0.0
            }
        };
        let got = PlaneGrid::unit_square().integrate(&inside);
        // perimeter (< 3) times the resolved width (2^-12 of a cell side of 1/21)
        assert!((got - area).abs() < 3.0 * 2f64.powi(-12) / 21.0, "{got} vs {area}");
    }
}
