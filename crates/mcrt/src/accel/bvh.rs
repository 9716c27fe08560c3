//! A bounding volume hierarchy: binned SAH build, flat depth-first node array, ordered
//! traversal.
//!
//! **Build.** Each node's primitives are binned by centroid into [`BINS`] bins along each of
//! the three axes; the split plane minimises the surface area heuristic
//! `C = C_trav + (N_l A_l + N_r A_r) / A` (cost of one primitive test = 1). A node becomes a
//! leaf when no split is cheaper than testing its `N` primitives, up to [`MAX_LEAF`]. The top
//! levels are built in parallel (rayon), the subtrees serially; nodes are laid out depth
//! first, so the first child of node `i` is `i + 1` and only the second child's index is stored.
//!
//! **Traversal.** Closest hit: both children's boxes are tested, the nearer is visited first
//! and the farther pushed with its entry distance, which is re-checked when popped (so boxes
//! beyond the closest hit so far are skipped). Any hit (`occluded`) stops at the first hit.
//!
//! A node is 32 bytes; the benchmark `mcrt raybench` reports bytes per triangle.

use super::{Accel, Hit};
use crate::geometry::{Primitive, RayPre};
use crate::math::{Aabb, Ray, Vec3};

/// Number of centroid bins per axis in the SAH build.
pub const BINS: usize = 16;
/// Largest number of primitives in a leaf.
pub const MAX_LEAF: usize = 8;
/// Cost of visiting a node relative to one primitive test.
const TRAVERSAL_COST: f32 = 1.0;
/// Depth after which splits are taken at the median, so the traversal stack cannot overflow.
const MAX_SAH_DEPTH: usize = 96;
const STACK: usize = 128;
/// Below this many primitives a subtree is built on the current thread.
const PARALLEL_MIN: usize = 32 * 1024;

#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
struct Node {
    min: [f32; 3],
    /// Leaf: first primitive. Interior: index of the second child.
    offset: u32,
    max: [f32; 3],
    /// Number of primitives of a leaf; 0 for an interior node.
    count: u32,
}

impl Node {
    #[inline]
    fn hit(&self, r: &RayPre, t_min: f32, t_max: f32) -> Option<f32> {
        let b = Aabb { min: Vec3::from_array(self.min), max: Vec3::from_array(self.max) };
        b.hit(r.o, r.inv_d, t_min, t_max)
    }

    fn set_bounds(&mut self, b: &Aabb) {
        self.min = b.min.to_array();
        self.max = b.max.to_array();
    }
}

#[derive(Clone, Copy)]
struct BuildRef {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

/// Size and shape of a built hierarchy.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BvhStats {
    pub nodes: usize,
    pub leaves: usize,
    pub max_depth: usize,
    pub primitives: usize,
    /// Bytes of the node array.
    pub node_bytes: usize,
    /// Bytes of the (reordered) primitive array.
    pub prim_bytes: usize,
}

/// A BVH over primitives of type `P`, which it owns in traversal order.
pub struct Bvh<P> {
    nodes: Vec<Node>,
    prims: Vec<P>,
}

impl<P: Primitive> Bvh<P> {
    /// Builds the hierarchy; the primitives are reordered (see [`Bvh::prims`]).
    pub fn build(prims: Vec<P>) -> Self {
        use rayon::prelude::*;
        if prims.is_empty() {
            return Bvh { nodes: Vec::new(), prims };
        }
        let mut refs: Vec<BuildRef> = prims
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let b = p.bounds();
                BuildRef { bounds: b, centroid: b.center(), index: i as u32 }
            })
            .collect();
        let nodes = build_par(&mut refs, 0, 0);
        let mut slots: Vec<Option<P>> = prims.into_iter().map(Some).collect();
        let prims = refs.iter().map(|r| slots[r.index as usize].take().expect("each primitive is referenced once")).collect();
        Bvh { nodes, prims }
    }

    /// The primitives in traversal order; [`Hit::prim`] indexes this slice.
    pub fn prims(&self) -> &[P] {
        &self.prims
    }

    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map(|n| Aabb { min: Vec3::from_array(n.min), max: Vec3::from_array(n.max) }).unwrap_or(Aabb::EMPTY)
    }

    pub fn stats(&self) -> BvhStats {
        let mut s = BvhStats { nodes: self.nodes.len(), primitives: self.prims.len(), ..Default::default() };
        s.node_bytes = self.nodes.len() * std::mem::size_of::<Node>();
        s.prim_bytes = self.prims.len() * std::mem::size_of::<P>();
        if self.nodes.is_empty() {
            return s;
        }
        let mut stack = vec![(0usize, 1usize)];
        while let Some((i, d)) = stack.pop() {
            s.max_depth = s.max_depth.max(d);
            let n = &self.nodes[i];
            if n.count > 0 {
                s.leaves += 1;
            } else {
                stack.push((i + 1, d + 1));
                stack.push((n.offset as usize, d + 1));
            }
        }
        s
    }

    #[inline]
    fn traverse<const ANY: bool>(&self, ray: &Ray) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let r = RayPre::new(ray);
        let t_min = ray.t_min;
        let mut t_max = ray.t_max;
        self.nodes[0].hit(&r, t_min, t_max)?;
        let mut best: Option<Hit> = None;
        let mut stack = [(0u32, 0f32); STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            if n.count > 0 {
                let first = n.offset as usize;
                for (i, p) in self.prims[first..first + n.count as usize].iter().enumerate() {
                    if let Some(h) = p.intersect(&r, t_min, t_max) {
                        t_max = h.t;
                        best = Some(Hit { prim: (first + i) as u32, hit: h });
                        if ANY {
                            return best;
                        }
                    }
                }
            } else {
                let (a, b) = (node + 1, n.offset as usize);
                let ta = self.nodes[a].hit(&r, t_min, t_max);
                let tb = self.nodes[b].hit(&r, t_min, t_max);
                match (ta, tb) {
                    (Some(x), Some(y)) => {
                        let (near, far, tfar) = if x <= y { (a, b, y) } else { (b, a, x) };
                        stack[sp] = (far as u32, tfar);
                        sp += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            loop {
                if sp == 0 {
                    return best;
                }
                sp -= 1;
                let (nn, tn) = stack[sp];
                if tn <= t_max {
                    node = nn as usize;
                    break;
                }
            }
        }
    }
}

impl<P: Primitive> Accel for Bvh<P> {
    #[inline]
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.traverse::<false>(ray)
    }

    #[inline]
    fn occluded(&self, ray: &Ray) -> bool {
        self.traverse::<true>(ray).is_some()
    }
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
        Split::Leaf => {
            nodes[me].offset = first as u32;
            nodes[me].count = refs.len() as u32;
        }
        Split::At(mid) => {
            let (l, r) = refs.split_at_mut(mid);
            build_into(nodes, l, first, depth + 1);
            nodes[me].offset = nodes.len() as u32;
            build_into(nodes, r, first + mid, depth + 1);
        }
    }
}

/// Builds the subtree over `refs` with the two halves of large nodes in parallel; returns
/// its nodes with interior offsets relative to the returned vector.
fn build_par(refs: &mut [BuildRef], first: usize, depth: usize) -> Vec<Node> {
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
            node.offset = first as u32;
            node.count = refs.len() as u32;
            vec![node]
        }
        Split::At(mid) => {
            let (l, r) = refs.split_at_mut(mid);
            let (left, right) = rayon::join(|| build_par(l, first, depth + 1), || build_par(r, first + mid, depth + 1));
            let mut nodes = Vec::with_capacity(1 + left.len() + right.len());
            node.offset = (1 + left.len()) as u32;
            nodes.push(node);
            let shift = |base: usize, v: Vec<Node>, out: &mut Vec<Node>| {
                out.extend(v.into_iter().map(|mut n| {
                    if n.count == 0 {
                        n.offset += base as u32;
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
