//! Piecewise-constant discrete distributions: choose an item with probability proportional to
//! a non-negative weight (triangles by area, lights by power).

/// A discrete distribution over `n` items by their weights, sampled by inverting the CDF.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    cdf: Vec<f64>,
    pmf: Vec<f32>,
    total: f64,
}

impl Distribution1D {
    /// `None` if no weight is positive or some weight is negative / not finite.
    pub fn new(weights: &[f32]) -> Option<Self> {
        if weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
            return None;
        }
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        let mut acc = 0.0f64;
        cdf.push(0.0);
        for &w in weights {
            acc += w as f64;
            cdf.push(acc);
        }
        if acc <= 0.0 {
            return None;
        }
        let pmf = weights.iter().map(|&w| (w as f64 / acc) as f32).collect();
        Some(Distribution1D { cdf, pmf, total: acc })
    }

    pub fn len(&self) -> usize {
        self.pmf.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pmf.is_empty()
    }

    /// Sum of the weights.
    pub fn total(&self) -> f64 {
        self.total
    }

    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        self.pmf[i]
    }

    /// Picks an index for `u` in `[0,1)`; returns it, its probability, and `u` rescaled to
    /// `[0,1)` within the chosen item's interval (so one number can be reused).
    #[inline]
    pub fn sample(&self, u: f32) -> (usize, f32, f32) {
        let target = u as f64 * self.total;
        // first index i with cdf[i+1] > target, skipping zero-weight items
        let mut lo = 0usize;
        let mut hi = self.pmf.len();
        while lo + 1 < hi {
            let mid = (lo + hi) / 2;
            if self.cdf[mid] <= target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        while self.pmf[lo] == 0.0 && lo + 1 < self.pmf.len() {
            lo += 1;
        }
        let w = self.cdf[lo + 1] - self.cdf[lo];
        let ur = if w > 0.0 { (((target - self.cdf[lo]) / w) as f32).clamp(0.0, crate::math::ONE_BELOW) } else { 0.0 };
        (lo, self.pmf[lo], ur)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_follow_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 4.0]).unwrap();
        assert_eq!(d.pmf(1), 0.0);
        let n = 80_000;
        let mut c = [0u32; 4];
        for i in 0..n {
            let (k, p, ur) = d.sample((i as f32 + 0.5) / n as f32);
            assert!((0.0..1.0).contains(&ur));
            assert_eq!(p, d.pmf(k));
            c[k] += 1;
        }
        assert_eq!(c[1], 0);
        assert!((c[0] as f32 / n as f32 - 0.125).abs() < 1e-3);
        assert!((c[3] as f32 / n as f32 - 0.5).abs() < 1e-3);
        assert!(Distribution1D::new(&[0.0, 0.0]).is_none());
        assert!(Distribution1D::new(&[1.0, f32::NAN]).is_none());
    }
}

/// A piecewise-constant distribution over the cells of a `width × height` grid, sampled as a
/// marginal over rows and a conditional over the columns of the chosen row.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    width: usize,
    rows: Distribution1D,
    cols: Vec<Option<Distribution1D>>,
}

impl Distribution2D {
    /// `weights` row-major, `width × height`; `None` when no weight is positive.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Option<Self> {
        if width == 0 || height == 0 || weights.len() != width * height {
            return None;
        }
        let cols: Vec<Option<Distribution1D>> = weights.chunks_exact(width).map(Distribution1D::new).collect();
        let row_weights: Vec<f32> = cols.iter().map(|c| c.as_ref().map_or(0.0, |d| d.total() as f32)).collect();
        let rows = Distribution1D::new(&row_weights)?;
        Some(Distribution2D { width, rows, cols })
    }

    /// A cell `(x, y)`, its probability, and `u` rescaled within the cell (so the position
    /// inside the cell can be drawn from it).
    #[inline]
    pub fn sample(&self, u: glam::Vec2) -> ((usize, usize), f32, glam::Vec2) {
        let (y, py, uy) = self.rows.sample(u.y);
        let col = self.cols[y].as_ref().expect("rows of zero weight are never chosen");
        let (x, px, ux) = col.sample(u.x);
        ((x, y), py * px, glam::Vec2::new(ux, uy))
    }

    /// Probability of cell `(x, y)`.
    #[inline]
    pub fn pmf(&self, x: usize, y: usize) -> f32 {
        match &self.cols[y] {
            Some(c) => self.rows.pmf(y) * c.pmf(x),
            None => 0.0,
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }
}
