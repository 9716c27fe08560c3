//! The binary SAH build: centroids binned into [`BINS`] bins along each axis, the split of
//! least surface-area-heuristic cost `C = C_trav + (N_l A_l + N_r A_r) / A` (cost of one
//! primitive test = 1; in a node of triangles only, `N` counts packets of four, each at
//! `PACKET_COST`), a leaf when no split is cheaper than testing the node's primitives (at
//! most [`MAX_LEAF`]). The top levels are built in parallel (rayon), the subtrees serially,
//! into a depth-first array (first child of node `i` at `i + 1`), each subtree straight into
//! its own range of it, which [`super::wide`] then collapses into 8-wide nodes.
//!
//! Per node, one pass over its references bins all three axes at once (SIMD boxes, two sets
//! of bins taking every other reference), the sweep skips empty bins, and the partition
//! measures both sides' bounds as it goes, so a child never makes a pass of its own to find
//! them. The tree is the same as that of the plain three-pass build, bit for bit.

use crate::math::{Aabb, Vec3};
use glam::Vec4;

/// Number of centroid bins per axis in the SAH build.
pub const BINS: usize = 16;
/// Largest number of primitives in a leaf.
pub const MAX_LEAF: usize = 8;
/// Cost of testing a packet of four triangles at once, relative to one primitive test.
const PACKET_COST: f32 = 0.5;
/// Cost of visiting a node relative to one primitive test. Low, because a child of a wide
/// node costs a quarter of a 4-lane SIMD box test: it is cheaper to give a primitive its own
/// lane than to test it in a shared leaf (measured on `cornell` and `sphere-1m`).
const TRAVERSAL_COST: f32 = 0.5;
/// Depth after which splits are taken at the median, so the traversal stack cannot overflow.
pub const MAX_SAH_DEPTH: usize = 96;
/// Below this many primitives a subtree is built on the current thread.
const PARALLEL_MIN: usize = 32 * 1024;

/// A node: the box corners as two 16-byte rows, each with one `u32` in its fourth lane
/// (`min` carries the offset, `max` the count), so a box loads as two SIMD vectors. Aligned
/// to 16 bytes, no more, so that a zeroed node array comes from `calloc` (see
/// [`zeroed_nodes`]).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(16))]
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

/// A primitive as the build sees it: its box as two SIMD rows, the primitive's index in the
/// `w` lanes (32 bytes), with [`PACKABLE`] set for a triangle (which leaves hold in packets of
/// four). The index is stored as the bits of a normal float (bit 30 set, so
/// the exponent is not 0, and the index below `MAX_INDEX`, so it is not all ones), `+` in
/// `lo` and `-` in `hi`: the centroid's `w` is then an exact 0, and no lane ever holds a
/// denormal, which would slow the arithmetic down (the index's bits read as a float would be
/// one).
#[derive(Clone, Copy)]
#[repr(C, align(16))]
pub struct BuildRef {
    lo: Vec4,
    hi: Vec4,
}

/// The bit that makes an index's bits a normal float.
const INDEX_TAG: u32 = 1 << 30;
/// The bit of a primitive that leaves hold in packets of four (a triangle).
const PACKABLE: u32 = 1 << 29;
/// Indices from here on would reach the packable bit.
pub const MAX_INDEX: u32 = PACKABLE;

impl BuildRef {
    pub fn new(b: &Aabb, index: u32, packable: bool) -> Self {
        assert!(index < MAX_INDEX, "more primitives than a BVH holds");
        let w = f32::from_bits(index | INDEX_TAG | if packable { PACKABLE } else { 0 });
        BuildRef { lo: b.min.extend(w), hi: b.max.extend(-w) }
    }

    #[inline(always)]
    pub fn index(&self) -> u32 {
        self.lo.w.to_bits() & !(INDEX_TAG | PACKABLE)
    }

    /// Whether the primitive goes into a packet of four (a triangle).
    #[inline(always)]
    pub fn packable(&self) -> bool {
        self.lo.w.to_bits() & PACKABLE != 0
    }

    /// The box's centre (`w` is 0).
    #[inline(always)]
    fn centroid(&self) -> Vec4 {
        0.5 * (self.lo + self.hi)
    }
}

/// Bounds of boxes and of their centroids, accumulated in SIMD rows.
#[derive(Clone, Copy)]
struct Bounds {
    lo: Vec4,
    hi: Vec4,
    c_lo: Vec4,
    c_hi: Vec4,
    /// References that are not packable.
    others: u32,
}

impl Bounds {
    const EMPTY: Bounds = Bounds { lo: Vec4::INFINITY, hi: Vec4::NEG_INFINITY, c_lo: Vec4::INFINITY, c_hi: Vec4::NEG_INFINITY, others: 0 };

    #[inline(always)]
    fn add(&mut self, r: &BuildRef) {
        let c = r.centroid();
        self.lo = self.lo.min(r.lo);
        self.hi = self.hi.max(r.hi);
        self.c_lo = self.c_lo.min(c);
        self.c_hi = self.c_hi.max(c);
        self.others += !r.packable() as u32;
    }

    fn of(refs: &[BuildRef]) -> Bounds {
        let mut b = Bounds::EMPTY;
        for r in refs {
            b.add(r);
        }
        b
    }

    fn boxes(&self) -> Aabb {
        Aabb { min: Vec3::from_vec4(self.lo), max: Vec3::from_vec4(self.hi) }
    }

    fn centroids(&self) -> Aabb {
        Aabb { min: Vec3::from_vec4(self.c_lo), max: Vec3::from_vec4(self.c_hi) }
    }
}

enum Split {
    Leaf,
    /// Partition point within the node's references, and the bounds of the two sides.
    At(usize, [Bounds; 2]),
}

/// The bins of a centroid `c` on the three axes, for bins starting at `lo` with `scale` bins
/// per unit: `min(max((c - lo) scale, 0), BINS - 1)` truncated, so the last bin takes the
/// upper end and a NaN (a degenerate scale) gives bin 0.
#[inline(always)]
fn bins_of(c: Vec4, lo: Vec4, scale: Vec4) -> [usize; 3] {
    let x = ((c - lo) * scale).max(Vec4::ZERO).min(Vec4::splat((BINS - 1) as f32));
    #[cfg(target_arch = "x86_64")]
    let k: [i32; 4] = {
        use std::arch::x86_64::{__m128, __m128i, _mm_cvttps_epi32};
        // SAFETY: SSE2 is part of x86-64; the conversion is defined for every input
        let v: __m128i = unsafe { _mm_cvttps_epi32(__m128::from(x)) };
        // SAFETY: __m128i and [i32; 4] have the same size, and every bit pattern is an i32
        unsafe { std::mem::transmute::<__m128i, [i32; 4]>(v) }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let k = [x.x as i32, x.y as i32, x.z as i32, 0];
    // the mask keeps any index in range (the clamp already has: BINS is a power of two)
    [k[0] as usize & (BINS - 1), k[1] as usize & (BINS - 1), k[2] as usize & (BINS - 1)]
}

/// Counts and boxes of the references in each bin of each axis.
struct Bins {
    counts: [[u32; BINS]; 3],
    lo: [[Vec4; BINS]; 3],
    hi: [[Vec4; BINS]; 3],
}

impl Bins {
    const EMPTY: Bins = Bins { counts: [[0; BINS]; 3], lo: [[Vec4::INFINITY; BINS]; 3], hi: [[Vec4::NEG_INFINITY; BINS]; 3] };

    #[inline(always)]
    fn add(&mut self, r: &BuildRef, k: [usize; 3]) {
        for (axis, &k) in k.iter().enumerate() {
            self.counts[axis][k] += 1;
            self.lo[axis][k] = self.lo[axis][k].min(r.lo);
            self.hi[axis][k] = self.hi[axis][k].max(r.hi);
        }
    }

    fn merge(&mut self, o: &Bins) {
        for axis in 0..3 {
            for k in 0..BINS {
                self.counts[axis][k] += o.counts[axis][k];
                self.lo[axis][k] = self.lo[axis][k].min(o.lo[axis][k]);
                self.hi[axis][k] = self.hi[axis][k].max(o.hi[axis][k]);
            }
        }
    }

    /// Bins `refs`. References next to each other often fall into the same bins; two sets
    /// of bins, taking every other reference, keep one bin's updates from waiting on the
    /// last (min and max are exact, so the merged bins are the same either way).
    fn of(refs: &[BuildRef], lo: Vec4, scale: Vec4) -> Bins {
        let mut a = Bins::EMPTY;
        // a small node clears one set of bins only: the second set's 1.7 kB would cost more
        // than the stalls it saves on a few references
        if refs.len() < 64 {
            for r in refs {
                a.add(r, bins_of(r.centroid(), lo, scale));
            }
            return a;
        }
        let mut b = Bins::EMPTY;
        let pairs = refs.chunks_exact(2);
        if let [r] = pairs.remainder() {
            a.add(r, bins_of(r.centroid(), lo, scale));
        }
        for p in pairs {
            a.add(&p[0], bins_of(p[0].centroid(), lo, scale));
            b.add(&p[1], bins_of(p[1].centroid(), lo, scale));
        }
        a.merge(&b);
        a
    }

    fn bin_box(&self, axis: usize, k: usize) -> Aabb {
        Aabb { min: Vec3::from_vec4(self.lo[axis][k]), max: Vec3::from_vec4(self.hi[axis][k]) }
    }
}

/// Decides how to split the references of a node with bounds `b` (and partitions them in
/// place, measuring the two sides on the way).
fn split(refs: &mut [BuildRef], b: &Bounds, depth: usize) -> Split {
    let n = refs.len();
    if n == 1 {
        return Split::Leaf;
    }
    let (bounds, cbounds) = (b.boxes(), b.centroids());
    // the cost of testing `k` primitives: packets of four when they are all triangles
    let packed = b.others == 0;
    let cost = |k: u32| if packed { k.div_ceil(4) as f32 * PACKET_COST } else { k as f32 };
    let ext = cbounds.extent();
    let median = |refs: &mut [BuildRef]| {
        let axis = cbounds.max_axis();
        let mid = n / 2;
        refs.select_nth_unstable_by(mid, |a, b| a.centroid()[axis].total_cmp(&b.centroid()[axis]));
        let (l, r) = refs.split_at(mid);
        Split::At(mid, [Bounds::of(l), Bounds::of(r)])
    };
    if ext.max_element() <= 0.0 {
        // all centroids coincide: no plane separates them
        return if n <= MAX_LEAF { Split::Leaf } else { median(refs) };
    }
    if depth >= MAX_SAH_DEPTH {
        return median(refs);
    }
    // binned SAH over the three axes, all binned in one pass over the references
    let lo = cbounds.min.extend(0.0);
    let scale = Vec4::new(BINS as f32 / ext.x, BINS as f32 / ext.y, BINS as f32 / ext.z, 0.0);
    let bins = Bins::of(refs, lo, scale);
    let mut best = (f32::INFINITY, 0usize, 0usize); // (cost, axis, first bin of the right side)
    for axis in 0..3 {
        if ext[axis] <= 0.0 {
            continue;
        }
        let counts = &bins.counts[axis];
        // right-to-left sweep of the costs of the right sides. An empty bin changes neither
        // side, so its cost is that of its neighbour, bit for bit, and is copied
        let mut right_cost = [0f32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for i in (1..BINS).rev() {
            if counts[i] == 0 {
                right_cost[i] = if i + 1 < BINS { right_cost[i + 1] } else { 0.0 };
                continue;
            }
            acc = acc.union(&bins.bin_box(axis, i));
            cnt += counts[i];
            right_cost[i] = cost(cnt) * acc.surface_area();
        }
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for i in 1..BINS {
            // a split after an empty bin costs what the split before it did, and the first
            // of equal costs is kept
            if counts[i - 1] == 0 {
                continue;
            }
            acc = acc.union(&bins.bin_box(axis, i - 1));
            cnt += counts[i - 1];
            if cnt as usize == n {
                continue;
            }
            let c = cost(cnt) * acc.surface_area() + right_cost[i];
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
    if n <= MAX_LEAF && cost(n as u32) <= split_cost {
        return Split::Leaf;
    }
    let (_, axis, bin) = best;
    let mut sides = [Bounds::EMPTY; 2];
    let (mut i, mut j) = (0usize, n);
    while i < j {
        let r = refs[i];
        if bins_of(r.centroid(), lo, scale)[axis] < bin {
            sides[0].add(&r);
            i += 1;
        } else {
            sides[1].add(&r);
            j -= 1;
            refs.swap(i, j);
        }
    }
    if i == 0 || i == n {
        return median(refs);
    }
    Split::At(i, sides)
}

/// The nodes a serial build writes, in depth-first order, into a range of the node array.
struct Out<'a> {
    /// The range (of as many nodes as a subtree over its references can take).
    nodes: &'a mut [Node],
    /// Nodes written so far.
    len: usize,
    /// The index of `nodes[0]` in the whole array.
    base: usize,
    /// Interior nodes written so far.
    interior: usize,
}

/// Builds the subtree over `refs` (which start at primitive `first`, with bounds `b`)
/// serially, appending its nodes to `out`; interior offsets are indices into the whole
/// array.
fn build_into(out: &mut Out, refs: &mut [BuildRef], b: &Bounds, first: usize, depth: usize) {
    let me = out.len;
    let mut node = Node::default();
    node.set_bounds(&b.boxes());
    out.nodes[me] = node;
    out.len += 1;
    match split(refs, b, depth) {
        Split::Leaf => out.nodes[me].set_leaf(first, refs.len()),
        Split::At(mid, sides) => {
            let (l, r) = refs.split_at_mut(mid);
            build_into(out, l, &sides[0], first, depth + 1);
            let second = out.base + out.len;
            out.nodes[me].set_interior(second);
            out.interior += 1;
            build_into(out, r, &sides[1], first + mid, depth + 1);
        }
    }
}

/// A binary tree in a depth-first node array: node 0 is the root, the first child of an
/// interior node follows it and the second is at its offset. A subtree over `m` references
/// has a range of `2m - 1` nodes (as many as it can take: every leaf holds one reference or
/// more), and the subtrees built on different threads leave the ends of their ranges
/// unused: nodes that nothing points to, zeroed, whose pages are never touched.
pub struct BinaryTree {
    pub nodes: Vec<Node>,
    /// Interior nodes, a bound on the wide nodes of the collapsed tree.
    pub interior: usize,
}

/// `len` zeroed nodes. With the alignment of a node no more than `malloc`'s, the global
/// allocator asks `calloc` for them, which takes a large block fresh from the system,
/// already zero, without writing it: its pages take memory only once a node is written
/// there. (A stricter alignment would make the allocator clear the block itself, touching
/// every page of it.)
fn zeroed_nodes(len: usize) -> Vec<Node> {
    const { assert!(std::mem::align_of::<Node>() <= 16) };
    let layout = std::alloc::Layout::array::<Node>(len).expect("a node array within the address space");
    if layout.size() == 0 {
        return Vec::new();
    }
    // SAFETY: the layout is not empty; the allocation has the size and alignment of `len`
    // nodes, as `Vec` itself would allocate them, and all-zero bits are a valid `Node`
    // (its default: zero floats), so every one of the `len` elements is initialised
    unsafe {
        let p = std::alloc::alloc_zeroed(layout) as *mut Node;
        if p.is_null() {
            std::alloc::handle_alloc_error(layout);
        }
        Vec::from_raw_parts(p, len, len)
    }
}

/// Builds the tree over `refs` (the whole primitive array, in any order, which it
/// reorders). Every subtree, those built in parallel too, writes its nodes straight into its
/// range of the one node array, so no node is copied.
pub fn build_tree(refs: &mut [BuildRef]) -> BinaryTree {
    if refs.is_empty() {
        return BinaryTree { nodes: Vec::new(), interior: 0 };
    }
    let b = Bounds::of(refs);
    let mut nodes = zeroed_nodes(2 * refs.len() - 1);
    let interior = build_par(refs, &b, 0, 0, &mut nodes, 0);
    BinaryTree { nodes, interior }
}

/// Builds the subtree over `refs` (bounds `b`, starting at primitive `first`) into `nodes`,
/// its range of `2 refs.len() - 1` nodes, which starts at index `base` of the whole array;
/// the two halves of large nodes in parallel. Returns the number of interior nodes.
fn build_par(refs: &mut [BuildRef], b: &Bounds, first: usize, depth: usize, nodes: &mut [Node], base: usize) -> usize {
    debug_assert_eq!(nodes.len(), 2 * refs.len() - 1);
    if refs.len() < PARALLEL_MIN {
        let mut out = Out { nodes, len: 0, base, interior: 0 };
        build_into(&mut out, refs, b, first, depth);
        return out.interior;
    }
    let mut node = Node::default();
    node.set_bounds(&b.boxes());
    match split(refs, b, depth) {
        Split::Leaf => {
            node.set_leaf(first, refs.len());
            nodes[0] = node;
            0
        }
        Split::At(mid, sides) => {
            let (l, r) = refs.split_at_mut(mid);
            // the left subtree right after this node, the right one after the left's range
            let (top, rest) = nodes.split_at_mut(1);
            let (left, right) = rest.split_at_mut(2 * mid - 1);
            let second = base + 2 * mid;
            node.set_interior(second);
            top[0] = node;
            let (a, c) = rayon::join(
                || build_par(l, &sides[0], first, depth + 1, left, base + 1),
                || build_par(r, &sides[1], first + mid, depth + 1, right, second),
            );
            1 + a + c
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_keep_their_index_and_centre() {
        let b = Aabb { min: Vec3::new(-1.0, 2.0, 0.5), max: Vec3::new(3.0, 2.0, 4.5) };
        for i in [0, 1, 7, 1 << 23, (1 << 23) + 5, 64 << 20, MAX_INDEX - 1] {
            let r = BuildRef::new(&b, i, i % 2 == 0);
            assert_eq!(r.index(), i);
            assert_eq!(r.packable(), i % 2 == 0);
            let c = r.centroid();
            assert_eq!(Vec3::from_vec4(c), b.center());
            // the index lanes cancel: no denormal or NaN reaches the box arithmetic
            assert_eq!(c.w, 0.0);
            assert!(r.lo.w.is_normal() && r.hi.w.is_normal());
        }
    }

    /// The tree over many references (the top levels built in parallel) in its one array:
    /// every node reached from the root once, the leaves covering the primitives in order,
    /// the interior count right, and the nodes nothing reaches still zero.
    #[test]
    fn subtrees_fill_their_ranges_of_one_array() {
        let n = 5 * PARALLEL_MIN + 17;
        let mut s = 1u64;
        let mut f = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut refs: Vec<BuildRef> = (0..n as u32)
            .map(|i| {
                let c = Vec3::new(f(), f(), f()) * 100.0;
                let h = Vec3::new(f(), f(), f());
                BuildRef::new(&Aabb { min: c - h, max: c + h }, i, i % 5 != 0)
            })
            .collect();
        let tree = build_tree(&mut refs);
        assert_eq!(tree.nodes.len(), 2 * n - 1);
        let mut seen = vec![false; tree.nodes.len()];
        let (mut next_first, mut interior) = (0usize, 0usize);
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            assert!(!seen[i], "node {i} reached twice");
            seen[i] = true;
            let node = &tree.nodes[i];
            if node.count() > 0 {
                assert_eq!(node.offset() as usize, next_first, "leaves in depth-first order of their primitives");
                next_first += node.count() as usize;
            } else {
                interior += 1;
                assert!(node.offset() as usize > i + 1);
                // the first child is visited first
                stack.push(node.offset() as usize);
                stack.push(i + 1);
            }
        }
        assert_eq!(next_first, n, "every primitive in a leaf");
        assert_eq!(interior, tree.interior);
        let unused = tree.nodes.iter().zip(&seen).filter(|(_, &s)| !s);
        assert!(unused.clone().count() > 0);
        assert!(unused.map(|(n, _)| n).all(|n| n.lo == [0.0; 4] && n.hi == [0.0; 4]), "unreached nodes stay zero");
        let (wide, depth) = super::super::wide::collapse(&tree.nodes, tree.interior);
        assert!(wide.len() <= tree.interior, "no more wide nodes than the capacity reserved for them");
        // the depth the collapse reports is that of its wide tree, walked here
        let mut deepest = 0;
        let mut stack = vec![(0usize, 1usize)];
        while let Some((i, d)) = stack.pop() {
            deepest = deepest.max(d);
            let n = &wide[i];
            stack.extend((0..super::super::wide::WIDTH).filter(|&k| n.used(k) && n.count[k] == 0).map(|k| (n.child[k] as usize, d + 1)));
        }
        assert!(depth == deepest && depth > 2, "collapse says depth {depth}, the tree has {deepest}");
    }

    #[test]
    fn bins_clamp_to_the_range_and_send_nan_to_the_first() {
        let lo = Vec4::ZERO;
        let scale = Vec4::new(BINS as f32, BINS as f32, f32::INFINITY, 0.0);
        // x: inside; y: the upper end goes to the last bin; z: 0 · ∞ = NaN goes to bin 0
        assert_eq!(bins_of(Vec4::new(0.3, 1.0, 0.0, 0.0), lo, scale), [4, BINS - 1, 0]);
        assert_eq!(bins_of(Vec4::new(-0.5, 7.0, 1.0, 0.0), lo, scale), [0, BINS - 1, BINS - 1]);
    }
}
