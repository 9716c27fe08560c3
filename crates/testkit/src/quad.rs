//! Adaptive quadrature of a function over a rectangle, for the expected counts of chi-square
//! cells.
//!
//! A rectangle is integrated with the 3 x 3 Gauss–Legendre product rule (exact for polynomials
//! of degree 5 in each variable, with no node on the rectangle's edges) and compared with the
//! same rule applied to its two halves, once cut across x and once across y. Where both
//! agree with the whole within the tolerance, the rectangle is done; else it is cut along the
//! axis whose halves disagree more (or, when that does not tell, the axis cut less often so
//! far), and each half is refined with half the tolerance.
//! Cutting one axis at a time follows a jump that runs parallel to an axis (the rim of a cone
//! or the horizon in `(cos θ, φ)`) with two halves per level instead of four quarters, so
//! such a jump is resolved to `2^-max_depth` of the rectangle's side at little cost, and a
//! curved one (the rim of a disk) to about `2^-max_depth/2`.
//!
//! Agreement of Gauss rules can be an accident when a jump clips a corner or an edge of the
//! rectangle between their nodes (all nodes then see the same value). So a rectangle is only
//! accepted when Simpson's 3 x 3 rule, whose nodes are its corners, edge midpoints and centre,
//! also agrees with the Gauss rule to a relative [`Quadrature::probe`] (or the absolute
//! tolerance): a jump that the Gauss nodes miss but that reaches a corner or an edge midpoint
//! changes Simpson's sum by at least 1/36 of the jump times the area. What can still go
//! unseen is a sliver along an edge between two of those points, of area below `h³/96` for
//! side `h` and a jump of curvature radius at least 1.
//!
//! Refinement is breadth first and stops after [`MAX_EVALS`] evaluations of the integrand per
//! call, so that an integrand that never looks smooth (noise of `f32` arithmetic above the
//! relative tolerance) costs a bounded time; the pieces left are then taken at their current
//! estimate.
//!
//! The first `min_depth` cuts are always made, so that a feature covering at least
//! `2^-min_depth` of the rectangle is seen by some node; smaller features must be resolved by
//! the choice of the grid of cells (see `SphereGrid` and `PlaneGrid`).

use std::collections::VecDeque;

/// Gauss–Legendre nodes on `[-1, 1]` and their weights.
const NODES: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
const WEIGHTS: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];

/// Settings of [`integrate_2d`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadrature {
    /// Absolute tolerance over the whole rectangle.
    pub tol: f64,
    /// Relative tolerance of each piece. It should lie above the integrand's own noise: a pdf
    /// evaluated in `f32` is smooth only to about `1e-7` relative, or much less where it
    /// cancels (a microfacet distribution near its peak), and a tighter tolerance refines every
    /// rectangle until the budget runs out. The estimate returned is the finer of the two
    /// compared, whose error on smooth integrands is far below this tolerance.
    pub rel: f64,
    /// Cuts always made, and the most made along any path of the refinement.
    pub min_depth: u32,
    pub max_depth: u32,
    /// Relative agreement of the Simpson and Gauss rules required to accept a rectangle.
    pub probe: f64,
}

/// Evaluations of the integrand per call of [`integrate_2d`] after which refinement stops (see
/// the module docs); [`integrate_2d_with_budget`] takes another.
pub const MAX_EVALS: usize = 200_000;

impl Default for Quadrature {
    fn default() -> Self {
        Quadrature { tol: 1e-12, rel: 1e-5, min_depth: 2, max_depth: 24, probe: 1e-4 }
    }
}

#[derive(Clone, Copy)]
struct Rect {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Rect {
    fn halves_x(&self) -> [Rect; 2] {
        let m = 0.5 * (self.x0 + self.x1);
        [Rect { x1: m, ..*self }, Rect { x0: m, ..*self }]
    }

    fn halves_y(&self) -> [Rect; 2] {
        let m = 0.5 * (self.y0 + self.y1);
        [Rect { y1: m, ..*self }, Rect { y0: m, ..*self }]
    }
}

fn gauss3(f: &dyn Fn(f64, f64) -> f64, r: &Rect) -> f64 {
    let (cx, hx) = (0.5 * (r.x0 + r.x1), 0.5 * (r.x1 - r.x0));
    let (cy, hy) = (0.5 * (r.y0 + r.y1), 0.5 * (r.y1 - r.y0));
    let mut s = 0.0;
    for (i, xi) in NODES.iter().enumerate() {
        for (j, yj) in NODES.iter().enumerate() {
            s += WEIGHTS[i] * WEIGHTS[j] * f(cx + hx * xi, cy + hy * yj);
        }
    }
    s * hx * hy
}

fn simpson3(f: &dyn Fn(f64, f64) -> f64, r: &Rect) -> f64 {
    const W: [f64; 3] = [1.0, 4.0, 1.0];
    let xs = [r.x0, 0.5 * (r.x0 + r.x1), r.x1];
    let ys = [r.y0, 0.5 * (r.y0 + r.y1), r.y1];
    let mut s = 0.0;
    for (i, x) in xs.iter().enumerate() {
        for (j, y) in ys.iter().enumerate() {
            s += W[i] * W[j] * f(*x, *y);
        }
    }
    s * (r.x1 - r.x0) * (r.y1 - r.y0) / 36.0
}

/// A rectangle waiting to be refined: its Gauss estimate, its share of the tolerance, and the
/// cuts that made it.
struct Piece {
    r: Rect,
    whole: f64,
    tol: f64,
    depth: u32,
    cuts_x: u32,
}

/// `∫_{x0}^{x1} ∫_{y0}^{y1} f(x, y) dy dx`, adaptively (see the module docs).
pub fn integrate_2d(f: &dyn Fn(f64, f64) -> f64, x0: f64, x1: f64, y0: f64, y1: f64, q: &Quadrature) -> f64 {
    integrate_2d_with_budget(f, [x0, x1, y0, y1], q, MAX_EVALS)
}

/// [`integrate_2d`] over `[x0, x1, y0, y1]` with a budget of `max_evals` evaluations.
pub fn integrate_2d_with_budget(f: &dyn Fn(f64, f64) -> f64, rect: [f64; 4], q: &Quadrature, max_evals: usize) -> f64 {
    let [x0, x1, y0, y1] = rect;
    if x1 <= x0 || y1 <= y0 {
        return 0.0;
    }
    let r = Rect { x0, x1, y0, y1 };
    let whole = gauss3(f, &r);
    // breadth first, so that a budget cut short leaves every part refined about as far
    let mut queue = VecDeque::from([Piece { r, whole, tol: q.tol, depth: 0, cuts_x: 0 }]);
    let mut evals = 9usize;
    let mut total = 0.0;
    while let Some(p) = queue.pop_front() {
        if evals >= max_evals {
            total += p.whole;
            continue;
        }
        let hx = p.r.halves_x();
        let hy = p.r.halves_y();
        let px = hx.map(|h| gauss3(f, &h));
        let py = hy.map(|h| gauss3(f, &h));
        evals += 36;
        let (sx, sy) = (px[0] + px[1], py[0] + py[1]);
        let (ex, ey) = ((sx - p.whole).abs(), (sy - p.whole).abs());
        let tol = p.tol.max(q.rel * p.whole.abs());
        if p.depth >= q.max_depth {
            total += 0.5 * (sx + sy);
            continue;
        }
        if p.depth >= q.min_depth && ex <= tol && ey <= tol {
            evals += 9;
            if (simpson3(f, &p.r) - p.whole).abs() <= tol.max(q.probe * p.whole.abs()) {
                total += 0.5 * (sx + sy);
                continue;
            }
        }
        // the halves' disagreement points at the axis the integrand varies along, unless both
        // are within the tolerance (Simpson's probe asked for the cut) or tie: then alternate
        let cut_x = if (ex <= tol && ey <= tol) || ex == ey { 2 * p.cuts_x <= p.depth } else { ex > ey };
        let (halves, parts, cuts_x) = if cut_x { (hx, px, p.cuts_x + 1) } else { (hy, py, p.cuts_x) };
        for (h, w) in halves.into_iter().zip(parts) {
            queue.push_back(Piece { r: h, whole: w, tol: tol / 2.0, depth: p.depth + 1, cuts_x });
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_are_exact() {
        let f = |x: f64, y: f64| 3.0 * x.powi(5) * y * y - x * y + 2.0;
        // ∫0^2 ∫-1^1: 3 (2^6/6)(2/3) - 0 + 2*4
        let got = integrate_2d(&f, 0.0, 2.0, -1.0, 1.0, &Quadrature::default());
        assert!((got - (3.0 * 64.0 / 6.0 * 2.0 / 3.0 + 8.0)).abs() < 1e-12, "{got}");
    }

    #[test]
    fn smooth_peak() {
        // ∫0^1 ∫0^1 (n+1) x^n dx dy = 1 for a steep power, to the relative tolerance
        let f = |x: f64, _y: f64| 101.0 * x.powi(100);
        let q = Quadrature::default();
        let got = integrate_2d(&f, 0.0, 1.0, 0.0, 1.0, &q);
        assert!((got - 1.0).abs() < q.rel, "{got}");
    }

    #[test]
    fn axis_aligned_jump() {
        // a step at y = 0.3 + 1/3 · 0.1, which no dyadic cut hits: the error bound is the
        // jump times a strip 2^-24 of the side high
        let y_step = 0.3 + 0.1 / 3.0;
        let f = |_x: f64, y: f64| if y >= y_step { 7.0 } else { 0.0 };
        let got = integrate_2d(&f, 0.0, 2.0, 0.0, 1.0, &Quadrature::default());
        let want = 7.0 * 2.0 * (1.0 - y_step);
        assert!((got - want).abs() < 7.0 * 2.0 * 2f64.powi(-24), "{got} vs {want}");
    }

    #[test]
    fn disk_indicator() {
        // the area of the unit disk from its indicator over [-1, 1]^2: the error is at most the
        // jump (1) times the rim length (2π) times the width to which it is resolved (2 · 2^-12)
        let f = |x: f64, y: f64| if x * x + y * y <= 1.0 { 1.0 } else { 0.0 };
        // the whole rim in one call: a budget large enough to reach max_depth along it
        let got = integrate_2d_with_budget(&f, [-1.0, 1.0, -1.0, 1.0], &Quadrature::default(), 10_000_000);
        let bound = 2.0 * std::f64::consts::PI * 2.0 * 2f64.powi(-12);
        assert!((got - std::f64::consts::PI).abs() < bound, "{got}");
    }

    #[test]
    fn noise_costs_at_most_the_budget() {
        // an integrand that is never smooth: rounded to a coarse grid of values
        let count = std::cell::Cell::new(0usize);
        let f = |x: f64, y: f64| {
            count.set(count.get() + 1);
            ((1.0 + x * y) * 1e3).round() / 1e3
        };
        let q = Quadrature { rel: 1e-12, ..Quadrature::default() };
        let got = integrate_2d_with_budget(&f, [0.0, 1.0, 0.0, 1.0], &q, 50_000);
        assert!(count.get() <= 50_000 + 45, "{} evaluations", count.get());
        // ∫∫ 1 + xy = 1.25, up to the rounding of the integrand (5e-4)
        assert!((got - 1.25).abs() < 1e-3, "{got}");
    }
}
