//! The binary SAH build: centroids binned into [`BINS`] bins along each axis, the split of
//! least surface-area-heuristic cost `C = C_trav + (N_l A_l + N_r A_r) / A` (cost of one
//! primitive test = 1), a leaf when no split is cheaper than testing the node's primitives
//! (at most [`MAX_LEAF`]). The top levels are built in parallel (rayon), the subtrees serially,
//! into a depth-first array (first child of node `i` at `i + 1`), which
//! [`super::wide`] then collapses into 4-wide nodes.

use crate::math::{Aabb, Vec3};

/// Number of centroid bins per axis in the SAH build.
pub const BINS: usize = 16;
/// Largest number of primitives in a leaf.
pub const MAX_LEAF: usize = 8;
/// Cost of visiting a node relative to one primitive test. Low, because a child of a wide
/// node costs a quarter of a 4-lane SIMD box test: it is cheaper to give a primitive its own
/// lane than to test it in a shared leaf (measured on `cornell` and `sphere-1m`).
const TRAVERSAL_COST: f32 = 0.5;
/// Depth after which splits are taken at the median, so the traversal stack cannot overflow.
pub const MAX_SAH_DEPTH: usize = 96;
/// Below this many primitives a subtree is built on the current thread.
const PARALLEL_MIN: usize = 32 * 1024;

/// A node: the box corners as two 16-byte rows, each with one `u32` in its fourth lane
/// (`min` carries the offset, `max` the count), so a box loads as two SIMD vectors.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
pub struct Node {
    /// `min.xyz`, then the offset: leaf = first primitive, interior = second child.
    lo: [f32; 4],
    /// `max.xyz`, then the primitive count of a leaf (0 = interior).
    hi: [f32; 4],
}

impl Node {
    #[inline(always)]
    pub fn offset(&self) -> u32 {
        self.lo[3].to_bits()
    }

    #[inline(always)]
    pub fn count(&self) -> u32 {
        self.hi[3].to_bits()
    }

    fn set_leaf(&mut self, first: usize, count: usize) {
        self.lo[3] = f32::from_bits(first as u32);
        self.hi[3] = f32::from_bits(count as u32);
    }

    fn set_interior(&mut self, second: usize) {
        self.lo[3] = f32::from_bits(second as u32);
        self.hi[3] = f32::from_bits(0);
    }

    pub fn aabb(&self) -> Aabb {
        Aabb { min: Vec3::new(self.lo[0], self.lo[1], self.lo[2]), max: Vec3::new(self.hi[0], self.hi[1], self.hi[2]) }
    }

    fn set_bounds(&mut self, b: &Aabb) {
        self.lo[..3].copy_from_slice(&b.min.to_array());
        self.hi[..3].copy_from_slice(&b.max.to_array());
    }
}

/// A primitive as the build sees it.
#[derive(Clone, Copy)]
pub struct BuildRef {
    pub bounds: Aabb,
    pub centroid: Vec3,
    pub index: u32,
}

fn bounds_of(refs: &[BuildRef]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut c = Aabb::EMPTY;
    for r in refs {
        b = b.union(&r.bounds);
        c.grow(r.centroid);
    }
    (b, c)
}

enum Split {
    Leaf,
    /// Partition point within the node's references.
    At(usize),
}

/// Decides how to split `refs` (and partitions them in place).
fn split(refs: &mut [BuildRef], bounds: &Aabb, cbounds: &Aabb, depth: usize) -> Split {
    let n = refs.len();
    if n == 1 {
        return Split::Leaf;
    }
    let ext = cbounds.extent();
    let median = |refs: &mut [BuildRef]| {
        let axis = cbounds.max_axis();
        let mid = n / 2;
        refs.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
        Split::At(mid)
    };
    if ext.max_element() <= 0.0 {
        // all centroids coincide: no plane separates them
        return if n <= MAX_LEAF { Split::Leaf } else { Split::At(n / 2) };
    }
    if depth >= MAX_SAH_DEPTH {
        return median(refs);
    }
    // binned SAH over the three axes
    let mut best = (f32::INFINITY, 0usize, 0usize); // (cost, axis, first bin of the right side)
    for axis in 0..3 {
        if ext[axis] <= 0.0 {
            continue;
        }
        let lo = cbounds.min[axis];
        let scale = BINS as f32 / ext[axis];
        let mut counts = [0u32; BINS];
        let mut boxes = [Aabb::EMPTY; BINS];
        for r in refs.iter() {
            let b = (((r.centroid[axis] - lo) * scale) as usize).min(BINS - 1);
            counts[b] += 1;
            boxes[b] = boxes[b].union(&r.bounds);
        }
        // right-to-left sweep of the costs of the right sides
        let mut right_cost = [0f32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for i in (1..BINS).rev() {
            acc = acc.union(&boxes[i]);
            cnt += counts[i];
            right_cost[i] = cnt as f32 * acc.surface_area();
        }
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for i in 1..BINS {
            acc = acc.union(&boxes[i - 1]);
            cnt += counts[i - 1];
            if cnt == 0 || cnt as usize == n {
                continue;
            }
            let c = cnt as f32 * acc.surface_area() + right_cost[i];
            if c < best.0 {
                best = (c, axis, i);
            }
        }
    }
    let area = bounds.surface_area();
    let split_cost = TRAVERSAL_COST + if area > 0.0 { best.0 / area } else { 0.0 };
    if !best.0.is_finite() {
        return if n <= MAX_LEAF { Split::Leaf } else { median(refs) };
    }
    if n <= MAX_LEAF && n as f32 <= split_cost {
        return Split::Leaf;
    }
    let (_, axis, bin) = best;
    let lo = cbounds.min[axis];
    let scale = BINS as f32 / ext[axis];
    let goes_left = |r: &BuildRef| ((((r.centroid[axis] - lo) * scale) as usize).min(BINS - 1)) < bin;
    let (mut i, mut j) = (0usize, n);
    while i < j {
        if goes_left(&refs[i]) {
            i += 1;
        } else {
            j -= 1;
            refs.swap(i, j);
        }
    }
    if i == 0 || i == n {
        return median(refs);
    }
    Split::At(i)
}

/// Builds the subtree over `refs` (which start at primitive `first`) serially, appending its
/// nodes to `nodes`; interior offsets are indices into `nodes`.
fn build_into(nodes: &mut Vec<Node>, refs: &mut [BuildRef], first: usize, depth: usize) {
    let (bounds, cbounds) = bounds_of(refs);
    let me = nodes.len();
    let mut node = Node::default();
    node.set_bounds(&bounds);
    nodes.push(node);
    match split(refs, &bounds, &cbounds, depth) {
        Split::Leaf => nodes[me].set_leaf(first, refs.len()),
        Split::At(mid) => {
            let (l, r) = refs.split_at_mut(mid);
            build_into(nodes, l, first, depth + 1);
            let second = nodes.len();
            nodes[me].set_interior(second);
            build_into(nodes, r, first + mid, depth + 1);
        }
    }
}

/// Builds the subtree over `refs` with the two halves of large nodes in parallel; returns
/// its nodes with interior offsets relative to the returned vector.
pub fn build_par(refs: &mut [BuildRef], first: usize, depth: usize) -> Vec<Node> {
    if refs.len() < PARALLEL_MIN {
        let mut nodes = Vec::with_capacity(2 * refs.len() / 2 + 1);
        build_into(&mut nodes, refs, first, depth);
        return nodes;
    }
    let (bounds, cbounds) = bounds_of(refs);
    let mut node = Node::default();
    node.set_bounds(&bounds);
    match split(refs, &bounds, &cbounds, depth) {
        Split::Leaf => {
            node.set_leaf(first, refs.len());
            vec![node]
        }
        Split::At(mid) => {
            let (l, r) = refs.split_at_mut(mid);
            let (left, right) = rayon::join(|| build_par(l, first, depth + 1), || build_par(r, first + mid, depth + 1));
            let mut nodes = Vec::with_capacity(1 + left.len() + right.len());
            node.set_interior(1 + left.len());
            nodes.push(node);
            let shift = |base: usize, v: Vec<Node>, out: &mut Vec<Node>| {
                out.extend(v.into_iter().map(|mut n| {
                    if n.count() == 0 {
                        n.set_interior(n.offset() as usize + base);
                    }
                    n
                }));
            };
            shift(1, left, &mut nodes);
            let base = nodes.len();
            shift(base, right, &mut nodes);
            nodes
        }
    }
}
