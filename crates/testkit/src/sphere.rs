//! Chi-square tests of direction samplers over a grid in `(cos θ, φ)`.
//!
//! The map `(cos θ, φ) → ω` preserves area (`dω = d cos θ dφ`), so the probability of a cell is
//! the integral of the pdf over the cell's rectangle in those coordinates, which
//! [`crate::quad::integrate_2d`] computes. The grid spans `cos θ ∈ [cos_lo, cos_hi]` (the
//! whole sphere by default; a narrower band resolves peaked or cone-shaped densities) and all
//! of `φ`; directions outside the band fall into one more cell, whose probability is the
//! integral of the pdf over the rest of the sphere. Samplers may fail (`None`); failures count
//! in a cell of probability `1 - ∫ pdf`.
//!
//! The grid sizes are odd so that the lines where samplers change branch (`φ` a multiple of
//! `π/4` for the concentric map, the equator `cos θ = 0`) run through the middle of cells
//! rather than along their edges, where an error on one side would be hidden by the other.

use crate::chi2::{chi2_test, Cell, Chi2Result};
use crate::quad::{integrate_2d, Quadrature};
use std::f64::consts::PI;

/// A grid of `n_cos x n_phi` cells over `cos θ ∈ [cos_lo, cos_hi]`, `φ ∈ [0, 2π)`.
#[derive(Clone, Debug, PartialEq)]
pub struct SphereGrid {
    pub n_cos: usize,
    pub n_phi: usize,
    pub cos_lo: f64,
    pub cos_hi: f64,
    pub quad: Quadrature,
}

/// The unit direction with the given `cos θ` and `φ`.
pub fn direction(cos_theta: f64, phi: f64) -> [f64; 3] {
    let s = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    [s * phi.cos(), s * phi.sin(), cos_theta]
}

/// Where a sample goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SphereBin {
    Cell(usize),
    /// Outside the grid's band of `cos θ`.
    Outside,
    /// Zero, infinite or NaN.
    Invalid,
}

impl SphereGrid {
    /// 11 x 21 cells over the whole sphere.
    pub fn sphere() -> Self {
        Self::band(-1.0, 1.0)
    }

    /// 11 x 21 cells over the cap `cos θ ∈ [cos_lo, 1]`.
    pub fn cap(cos_lo: f64) -> Self {
        Self::band(cos_lo, 1.0)
    }

    /// 11 x 21 cells over `cos θ ∈ [cos_lo, cos_hi]`.
    pub fn band(cos_lo: f64, cos_hi: f64) -> Self {
        assert!((-1.0..1.0).contains(&cos_lo) && cos_lo < cos_hi && cos_hi <= 1.0, "bad band [{cos_lo}, {cos_hi}]");
        SphereGrid { n_cos: 11, n_phi: 21, cos_lo, cos_hi, quad: Quadrature::default() }
    }

    /// The same band with another (odd) resolution.
    pub fn with_resolution(mut self, n_cos: usize, n_phi: usize) -> Self {
        assert!(n_cos % 2 == 1 && n_phi % 2 == 1, "grid sizes must be odd, got {n_cos} x {n_phi}");
        self.n_cos = n_cos;
        self.n_phi = n_phi;
        self
    }

    pub fn cells(&self) -> usize {
        self.n_cos * self.n_phi
    }

    fn cos_edge(&self, i: usize) -> f64 {
        self.cos_lo + (self.cos_hi - self.cos_lo) * i as f64 / self.n_cos as f64
    }

    fn phi_edge(&self, j: usize) -> f64 {
        2.0 * PI * j as f64 / self.n_phi as f64
    }

    /// The cell of a direction (need not be normalised).
    pub fn bin(&self, w: [f64; 3]) -> SphereBin {
        let len = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        if !(len.is_finite() && len > 0.0) {
            return SphereBin::Invalid;
        }
        let z = (w[2] / len).clamp(-1.0, 1.0);
        if z < self.cos_lo || z > self.cos_hi {
            return SphereBin::Outside;
        }
        let i = (((z - self.cos_lo) / (self.cos_hi - self.cos_lo) * self.n_cos as f64) as usize).min(self.n_cos - 1);
        let mut phi = w[1].atan2(w[0]);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let j = ((phi / (2.0 * PI) * self.n_phi as f64) as usize).min(self.n_phi - 1);
        SphereBin::Cell(i * self.n_phi + j)
    }

    /// Probabilities of the cells under `pdf` (per unit solid angle), and of the rest of the
    /// sphere outside the band.
    pub fn probabilities(&self, pdf: &dyn Fn([f64; 3]) -> f64) -> (Vec<f64>, f64) {
        let f = |z: f64, phi: f64| pdf(direction(z, phi));
        let mut p = Vec::with_capacity(self.cells());
        for i in 0..self.n_cos {
            for j in 0..self.n_phi {
                p.push(integrate_2d(&f, self.cos_edge(i), self.cos_edge(i + 1), self.phi_edge(j), self.phi_edge(j + 1), &self.quad));
            }
        }
        // the rest of the sphere, in strips as tall as the grid's rows, or in `2 n_cos` strips
        // for a narrow band (the adaptive rule refines them where the pdf varies)
        let dz = (self.cos_hi - self.cos_lo) / self.n_cos as f64;
        let mut outside = 0.0;
        for (a, b) in [(-1.0, self.cos_lo), (self.cos_hi, 1.0)] {
            if b <= a {
                continue;
            }
            let strips = ((b - a) / dz).ceil().clamp(1.0, 2.0 * self.n_cos as f64) as usize;
            for s in 0..strips {
                let (za, zb) = (a + (b - a) * s as f64 / strips as f64, a + (b - a) * (s + 1) as f64 / strips as f64);
                for j in 0..self.n_phi {
                    outside += integrate_2d(&f, za, zb, self.phi_edge(j), self.phi_edge(j + 1), &self.quad);
                }
            }
        }
        (p, outside)
    }

    /// `∫ pdf dω` over the whole sphere (which should be 1 for a sampler that never fails).
    pub fn integrate(&self, pdf: &dyn Fn([f64; 3]) -> f64) -> f64 {
        let (p, outside) = self.probabilities(pdf);
        p.iter().sum::<f64>() + outside
    }

    /// Draws `n` samples and tests them against `pdf` (per unit solid angle).
    pub fn chi2(&self, name: &str, n: u64, mut sample: impl FnMut() -> Option<[f64; 3]>, pdf: impl Fn([f64; 3]) -> f64) -> Chi2Result {
        let mut counts = vec![0u64; self.cells()];
        let (mut outside, mut failed, mut invalid) = (0u64, 0u64, 0u64);
        for _ in 0..n {
            match sample() {
                None => failed += 1,
                Some(w) => match self.bin(w) {
                    SphereBin::Cell(c) => counts[c] += 1,
                    SphereBin::Outside => outside += 1,
                    SphereBin::Invalid => invalid += 1,
                },
            }
        }
        let (p, p_out) = self.probabilities(&pdf);
        let total: f64 = p.iter().sum::<f64>() + p_out;
        let nf = n as f64;
        let mut cells: Vec<Cell> = (0..self.cells())
            .map(|c| {
                let (i, j) = (c / self.n_phi, c % self.n_phi);
                Cell {
                    label: format!(
                        "cos [{:.4}, {:.4}) phi [{:.3}, {:.3})",
                        self.cos_edge(i),
                        self.cos_edge(i + 1),
                        self.phi_edge(j),
                        self.phi_edge(j + 1)
                    ),
                    observed: counts[c] as f64,
                    expected: nf * p[c],
                }
            })
            .collect();
        if self.cos_lo > -1.0 || self.cos_hi < 1.0 {
            cells.push(Cell { label: "outside the band".into(), observed: outside as f64, expected: nf * p_out });
        }
        cells.push(Cell { label: "failed samples".into(), observed: failed as f64, expected: nf * (1.0 - total).max(0.0) });
        chi2_test(name, cells, n, invalid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn uniform_sphere(r: &mut SplitMix64) -> [f64; 3] {
        direction(1.0 - 2.0 * r.next_f64(), 2.0 * PI * r.next_f64())
    }

    fn cosine_hemisphere(r: &mut SplitMix64) -> [f64; 3] {
        // Malley: uniform on the disk, lifted; cos θ = sqrt(1 - ρ²) with ρ² uniform
        direction((1.0 - r.next_f64()).sqrt(), 2.0 * PI * r.next_f64())
    }

    fn cos_pdf(w: [f64; 3]) -> f64 {
        w[2].max(0.0) / PI
    }

    // Correct samplers must pass at alpha = 0.01 (fixed seeds: this holds for the seeds used;
    // over random seeds it would fail 1% of the time); wrong ones must fail at a level far below
    // anything a correct sampler reaches (p < 1e-12).

    #[test]
    fn uniform_sphere_passes() {
        let mut r = SplitMix64::new(1);
        let res = SphereGrid::sphere().chi2("uniform sphere", 200_000, || Some(uniform_sphere(&mut r)), |_| 0.25 / PI);
        assert_eq!(res.dof, 11 * 21 - 1);
        res.assert_passes(0.01, 1);
    }

    #[test]
    fn cosine_hemisphere_passes_on_sphere_and_cap_grids() {
        let mut r = SplitMix64::new(2);
        SphereGrid::sphere().chi2("cosine", 200_000, || Some(cosine_hemisphere(&mut r)), cos_pdf).assert_passes(0.01, 2);
        let mut r = SplitMix64::new(3);
        let res = SphereGrid::cap(0.5).with_resolution(7, 13).chi2("cosine cap", 200_000, || Some(cosine_hemisphere(&mut r)), cos_pdf);
        assert_eq!(res.cells, 7 * 13 + 2);
        res.assert_passes(0.01, 2);
    }

    #[test]
    fn wrong_pdf_fails() {
        // uniform hemisphere samples against the cosine density
        let mut r = SplitMix64::new(4);
        let res = SphereGrid::sphere().chi2("wrong", 200_000, || Some(direction(r.next_f64(), 2.0 * PI * r.next_f64())), cos_pdf);
        assert!(res.p_value < 1e-12, "{res}");
        assert!(!res.passes(0.01, 1));
    }

    #[test]
    fn slightly_wrong_pdf_fails() {
        // cos^1.1 lobe samples against the cos^1 density: a small error, well within reach of
        // 10^6 samples: the non-centrality n ∫ (p - q)² / q of the statistic is about 2300, against
        // 230 degrees of freedom
        let mut r = SplitMix64::new(5);
        let res = SphereGrid::sphere().chi2(
            "cos^1.1",
            1_000_000,
            || Some(direction(r.next_f64().powf(1.0 / 2.1), 2.0 * PI * r.next_f64())),
            cos_pdf,
        );
        assert!(res.p_value < 1e-12, "{res}");
    }

    #[test]
    fn samples_where_the_pdf_vanishes_fail() {
        // uniform sphere samples against the (normalised) cosine density on the upper half
        let mut r = SplitMix64::new(6);
        let res = SphereGrid::sphere().chi2("leak", 10_000, || Some(uniform_sphere(&mut r)), cos_pdf);
        assert!(res.impossible > 0.0);
        assert_eq!(res.p_value, 0.0);
    }

    #[test]
    fn failures_and_invalid_samples_count() {
        // half the samples fail, as a pdf of total 1/2 says
        let mut r = SplitMix64::new(7);
        let half = |w: [f64; 3]| 0.5 * cos_pdf(w);
        SphereGrid::sphere()
            .chi2("half", 200_000, || if r.next_f64() < 0.5 { None } else { Some(cosine_hemisphere(&mut r)) }, half)
            .assert_passes(0.01, 1);
        // failures the pdf does not allow
        let mut r = SplitMix64::new(8);
        let res = SphereGrid::sphere().chi2(
            "fails",
            200_000,
            || if r.next_f64() < 0.01 { None } else { Some(cosine_hemisphere(&mut r)) },
            cos_pdf,
        );
        assert_eq!(res.p_value, 0.0, "{res}");
        let res = SphereGrid::sphere().chi2("nan", 10, || Some([f64::NAN, 0.0, 1.0]), cos_pdf);
        assert_eq!((res.invalid, res.p_value), (10, 0.0));
    }

    #[test]
    fn integrals() {
        let g = SphereGrid::sphere();
        assert!((g.integrate(&|_| 0.25 / PI) - 1.0).abs() < 1e-12);
        assert!((g.integrate(&cos_pdf) - 1.0).abs() < 1e-9);
        // a cone pdf on a band that does not contain it: the rest of the sphere holds it all
        let cone = |w: [f64; 3]| if w[2] >= 0.9 { 1.0 / (2.0 * PI * 0.1) } else { 0.0 };
        let (p, out) = SphereGrid::band(-0.5, 0.5).probabilities(&cone);
        assert_eq!(p.iter().sum::<f64>(), 0.0);
        assert!((out - 1.0).abs() < 1e-6, "{out}");
    }

    #[test]
    fn binning() {
        let g = SphereGrid::sphere();
        assert_eq!(g.bin([0.0, 0.0, 1.0]), SphereBin::Cell(10 * 21));
        assert_eq!(g.bin([0.0, 0.0, -2.0]), SphereBin::Cell(0));
        assert_eq!(g.bin([1.0, -1e-9, 0.0]), SphereBin::Cell(5 * 21 + 20));
        assert_eq!(g.bin([0.0, 0.0, 0.0]), SphereBin::Invalid);
        assert_eq!(SphereGrid::cap(0.5).bin([1.0, 0.0, 0.0]), SphereBin::Outside);
    }
}
