//! A bounding volume hierarchy: binned SAH build ([`build`]), collapsed into 8-wide nodes
//! ([`wide`]), traversed with SIMD box tests.
//!
//! **Traversal.** The ray is tested against the eight child boxes of a node, four at a time
//! (`glam::Vec4`, SSE); the children it enters are pushed on a stack farthest first with their
//! entry distances, so the nearest is visited next, and an entry is skipped when popped if it
//! starts beyond the closest hit found so far. Leaves are stack entries too, so their
//! primitives are tested in distance order. `occluded` stops at the first hit.
//!
//! **Leaves.** A leaf of triangles holds them in packets of four ([`tri4`]), tested at once;
//! those packets are the only copy of the triangles the BVH keeps. A leaf of two packets in
//! a node with a lane to spare is split in two, one packet per lane, each with its own box.
//! Other primitives (and the triangles of a leaf shared with them) are kept whole and tested
//! one by one.
//!
//! A wide node is 256 bytes and a packet 176; `mcrt raybench` reports bytes per triangle and
//! what a traversal visits per ray ([`Bvh::trace_counted`]).

pub mod build;
pub mod tri4;
pub mod wide;

use super::{Accel, Hit};
use crate::geometry::{Mesh, PrimHit, Primitive, RayPre, Triangle};
use crate::math::{Aabb, Ray};
use build::{build_tree, BuildRef};
use glam::Vec4;
use tri4::Tri4;
use wide::{WideNode, WIDTH};

/// The bit of a leaf's count that says it holds triangle packets: the child field is then
/// the first packet in [`Bvh::packets`] and the rest of the count the number of packets.
const PACKETS: u32 = 1 << 31;
/// The bit of [`Hit::prim`] that says the hit is on a triangle of a packet: the rest is
/// `4 × packet + lane`. Without it, `prim` indexes the primitives kept whole.
const PACKED_HIT: u32 = 1 << 31;

/// A primitive of a BVH, as [`Bvh::primitive`] gives it back: a triangle rebuilt from its
/// packet, or a reference to a primitive kept whole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PrimRef<'a, P> {
    Triangle(Triangle),
    Other(&'a P),
}

impl<P: Primitive> PrimRef<'_, P> {
    /// The primitive as a triangle, whether from a packet or kept whole.
    #[inline(always)]
    pub fn triangle(&self) -> Option<Triangle> {
        match self {
            PrimRef::Triangle(t) => Some(*t),
            PrimRef::Other(p) => p.triangle().copied(),
        }
    }
}

/// `1 + 2 γ(3)`: the far slab distance is scaled up by this so rounding cannot make a ray
/// miss a box it touches (Ize 2013).
const ROBUST_SCALE: f32 = 1.0 + 2.0 * crate::math::aabb::gamma(3);
/// Traversal stack size: WIDTH - 1 entries per level of at most MAX_SAH_DEPTH + log2(n) levels.
const STACK: usize = (WIDTH - 1) * 160;

/// Size and shape of a built hierarchy.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BvhStats {
    /// Wide nodes.
    pub nodes: usize,
    pub leaves: usize,
    pub max_depth: usize,
    pub primitives: usize,
    /// Bytes of the node array.
    pub node_bytes: usize,
    /// Bytes of the (reordered) primitive array.
    pub prim_bytes: usize,
    /// Packets of four triangles in the leaves, and their bytes.
    pub packets: usize,
    pub packet_bytes: usize,
}

/// What one traversal visited ([`Bvh::trace_counted`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraversalCounts {
    /// Wide nodes whose boxes were tested.
    pub nodes: u64,
    /// Leaves entered.
    pub leaves: u64,
    /// Packets of four triangles tested.
    pub packets: u64,
    /// Primitives tested one at a time.
    pub prims: u64,
}

impl std::ops::AddAssign for TraversalCounts {
    fn add_assign(&mut self, o: Self) {
        self.nodes += o.nodes;
        self.leaves += o.leaves;
        self.packets += o.packets;
        self.prims += o.prims;
    }
}

/// A BVH over primitives of type `P`, which it owns in traversal order.
pub struct Bvh<P> {
    nodes: Vec<WideNode>,
    /// The primitives of the leaves that are not all triangles, in traversal order.
    prims: Vec<P>,
    /// The triangles of the leaves that hold only triangles, four to a packet: the BVH keeps
    /// nothing else of them.
    packets: Vec<Tri4>,
    bounds: Aabb,
}

impl<P: Primitive> Bvh<P> {
    /// Builds the hierarchy over `prims`: triangles go into packets (see [`PrimRef`]), the
    /// others are kept whole, in a new order.
    pub fn build(prims: Vec<P>) -> Self {
        Self::build_from(prims)
    }

    /// Builds the hierarchy over the primitives of `parts`, in order, as [`Bvh::build`] does
    /// over them made into one array (the same tree and the same primitive names): the
    /// triangles of a mesh are read from the mesh where the build needs them, never made
    /// into an array of whole triangles.
    pub fn build_parts(parts: Vec<Part<'_, P>>) -> Self
    where
        P: Clone + From<Triangle>,
    {
        Self::build_from(Parts::new(parts))
    }

    fn build_from<I: Input<P>>(input: I) -> Self {
        if input.len() == 0 {
            return Bvh { nodes: Vec::new(), prims: Vec::new(), packets: Vec::new(), bounds: Aabb::EMPTY };
        }
        use rayon::prelude::*;
        let mut refs = input.refs();
        let binary = build_tree(&mut refs);
        // position i of the final order holds primitive order[i]
        let order: Vec<u32> = refs.par_iter().map(|r| r.index()).collect();
        // and whether it is a triangle (read here in order, not from the primitives at random)
        let tri: Vec<bool> = refs.par_iter().map(BuildRef::packable).collect();
        drop(refs);
        let bounds = binary.nodes[0].aabb();
        let (mut nodes, depth) = wide::collapse(&binary.nodes, binary.interior);
        drop(binary);
        // (with the build's arrays gone, the packets and the primitives take less than the
        // build did)
        let (prims, packets) = pack_leaves(&mut nodes, input, &order, &tri);
        // the traversal stack holds at most WIDTH - 1 pending entries per level, plus one
        assert!(depth * (WIDTH - 1) < STACK, "BVH deeper than the traversal stack allows");
        Bvh { nodes, prims, packets, bounds }
    }

    /// The primitive [`Hit::prim`] names.
    #[inline(always)]
    pub fn primitive(&self, prim: u32) -> PrimRef<'_, P> {
        if prim & PACKED_HIT != 0 {
            let i = prim & !PACKED_HIT;
            PrimRef::Triangle(self.packets[(i / 4) as usize].triangle((i % 4) as usize))
        } else {
            PrimRef::Other(&self.prims[prim as usize])
        }
    }

    /// Every primitive, each once: the triangles of the packets, then the others.
    pub fn primitives(&self) -> impl Iterator<Item = PrimRef<'_, P>> + '_ {
        let tris = self.packets.iter().flat_map(|p| (0..p.len()).map(|lane| PrimRef::Triangle(p.triangle(lane))));
        tris.chain(self.prims.iter().map(PrimRef::Other))
    }

    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    pub fn stats(&self) -> BvhStats {
        let packed: usize = self.packets.iter().map(Tri4::len).sum();
        let mut s = BvhStats { nodes: self.nodes.len(), primitives: self.prims.len() + packed, ..Default::default() };
        s.node_bytes = self.nodes.len() * std::mem::size_of::<WideNode>();
        s.prim_bytes = self.prims.len() * std::mem::size_of::<P>();
        s.packets = self.packets.len();
        s.packet_bytes = self.packets.len() * std::mem::size_of::<Tri4>();
        if self.nodes.is_empty() {
            return s;
        }
        let mut stack = vec![(0usize, 1usize)];
        while let Some((i, d)) = stack.pop() {
            s.max_depth = s.max_depth.max(d);
            let n = &self.nodes[i];
            for k in 0..WIDTH {
                if !n.used(k) {
                    continue;
                }
                if n.count[k] > 0 {
                    s.leaves += 1;
                } else {
                    stack.push((n.child[k] as usize, d + 1));
                }
            }
        }
        s
    }

    /// The closest hit (or with `any`, the first hit found), and what the traversal did to
    /// find it: for measuring a tree, not for rendering.
    pub fn trace_counted(&self, ray: &Ray, any: bool) -> (Option<Hit>, TraversalCounts) {
        let mut c = TraversalCounts::default();
        let h = if any { self.traverse::<true, true>(ray, &mut c) } else { self.traverse::<false, true>(ray, &mut c) };
        (h, c)
    }

    /// The traversal; with `COUNT`, it counts what it visits into `counts` (without, the
    /// counting compiles away).
    #[inline(always)]
    fn traverse<const ANY: bool, const COUNT: bool>(&self, ray: &Ray, counts: &mut TraversalCounts) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let r = RayPre::new(ray);
        let t_min = ray.t_min;
        let mut t_max = ray.t_max;
        let (ox, oy, oz) = (Vec4::splat(r.o.x), Vec4::splat(r.o.y), Vec4::splat(r.o.z));
        let (ix, iy, iz) = (Vec4::splat(r.inv_d.x), Vec4::splat(r.inv_d.y), Vec4::splat(r.inv_d.z));
        let vt_min = Vec4::splat(t_min);
        // rows of the slab the ray enters first on each axis, chosen by the sign of its
        // direction, and of the slab it leaves by. (The sign bit of d is that of 1/d, -0
        // included, and is known without waiting for the division.)
        let neg = |x: f32| x.is_sign_negative() as usize * 3;
        let near = [neg(r.d.x), 1 + neg(r.d.y), 2 + neg(r.d.z)];
        let far = [3 - near[0], 5 - near[1], 7 - near[2]];
        let mut best: Option<Hit> = None;
        // entries: (child or first primitive, primitive count (0 = node), entry distance)
        let mut stack = Stack::new();
        let mut sp = 0usize;
        // the entry to visit next when it need not go through the stack: the root, then a
        // node's only entered child
        let mut next = Some((0u32, 0u32, t_min));
        loop {
            let (child, count, t_enter) = match next.take() {
                Some(e) => e,
                None if sp > 0 => {
                    sp -= 1;
                    stack.get(sp)
                }
                None => break,
            };
            if t_enter > t_max {
                continue;
            }
            if count & PACKETS != 0 {
                let first = child as usize;
                let n = (count & !PACKETS) as usize;
                if COUNT {
                    counts.leaves += 1;
                    counts.packets += n as u64;
                }
                debug_assert!(first + n <= self.packets.len());
                // SAFETY: packet ranges are made by `pack_leaves` from the packet array
                let leaf = unsafe { self.packets.get_unchecked(first..first + n) };
                for (i, p) in leaf.iter().enumerate() {
                    if let Some((lane, h)) = p.intersect(&r, t_min, t_max) {
                        t_max = h.t;
                        best = Some(Hit { prim: PACKED_HIT | (4 * (first + i) + lane) as u32, hit: h });
                        if ANY {
                            return best;
                        }
                    }
                }
                continue;
            }
            if count > 0 {
                let first = child as usize;
                if COUNT {
                    counts.leaves += 1;
                    counts.prims += count as u64;
                }
                debug_assert!(first + count as usize <= self.prims.len());
                // SAFETY: leaf ranges are built from the primitive array and always lie in it
                let leaf = unsafe { self.prims.get_unchecked(first..first + count as usize) };
                for (i, p) in leaf.iter().enumerate() {
                    if ANY {
                        if p.occluded(&r, t_min, t_max) {
                            return Some(Hit { prim: (first + i) as u32, hit: PrimHit { t: t_max, u: 0.0, v: 0.0, inner: 0 } });
                        }
                    } else if let Some(h) = p.intersect(&r, t_min, t_max) {
                        t_max = h.t;
                        best = Some(Hit { prim: (first + i) as u32, hit: h });
                    }
                }
                continue;
            }
            debug_assert!((child as usize) < self.nodes.len());
            // SAFETY: child indices are written by the collapse and always name a node
            let n = unsafe { self.nodes.get_unchecked(child as usize) };
            if COUNT {
                counts.nodes += 1;
            }
            // SAFETY (all `row` reads): `near` and `far` hold row indices below 6
            let row = |i: usize, h: usize| unsafe { *n.bounds.get_unchecked(i).get_unchecked(h) };
            let mut mask = 0u32;
            let mut t_near = [0f32; WIDTH];
            let vt_max = Vec4::splat(t_max);
            for h in 0..WIDTH / 4 {
                // lanes fill from the front: an empty first lane means this half is unused
                if h > 0 && !n.used(4 * h) {
                    break;
                }
                // (paired, so that each is two operations deep rather than three)
                let tn = ((row(near[0], h) - ox) * ix).max((row(near[1], h) - oy) * iy).max(((row(near[2], h) - oz) * iz).max(vt_min));
                let tf = ((row(far[0], h) - ox) * ix).min((row(far[1], h) - oy) * iy).min(((row(far[2], h) - oz) * iz).min(vt_max));
                mask |= tn.cmple(tf * ROBUST_SCALE).bitmask() << (4 * h);
                t_near[4 * h..4 * h + 4].copy_from_slice(&tn.to_array());
            }
            if mask == 0 {
                continue;
            }
            if mask & (mask - 1) == 0 {
                let k = mask.trailing_zeros() as usize;
                next = Some((n.child[k], n.count[k], t_near[k]));
                continue;
            }
            let tn = t_near;
            // push the entered children, farthest first (insertion into the stack top)
            let base = sp;
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let e = (n.child[k], n.count[k], tn[k]);
                // start loading every entered child now: its latency then overlaps the work
                // on the nearer ones
                // (prefetching computes an address only: any index is harmless). A select, not
                // a branch, picks the array: nodes and leaves come in no predictable order
                let node = self.nodes.as_ptr().wrapping_add(e.0 as usize) as *const u8;
                let leaf = self.prims.as_ptr().wrapping_add(e.0 as usize) as *const u8;
                let packet = self.packets.as_ptr().wrapping_add(e.0 as usize) as *const u8;
                let at = if e.1 == 0 {
                    node
                } else if e.1 & PACKETS != 0 {
                    packet
                } else {
                    leaf
                };
                prefetch(at as *const WideNode);
                let mut j = sp;
                // any-hit queries need no order
                while !ANY && j > base && stack.get(j - 1).2 < e.2 {
                    stack.set(j, stack.get(j - 1));
                    j -= 1;
                }
                stack.set(j, e);
                sp += 1;
            }
        }
        best
    }
}

/// Moves the triangles of every leaf that holds only triangles into packets of four, and
/// keeps the primitives of the other leaves whole in a new array, and points the leaves at
/// them. Leaf ranges count in the build's order: position `j` is primitive `order[j]`, a
/// triangle when `tri[j]`.
///
/// A leaf of two packets whose node has a lane to spare becomes two leaves of one packet,
/// the leaf's triangles split in two by the plane that gives the two boxes the least area,
/// each packet in its own lane with the box of its triangles. A ray then tests the packets
/// whose own box it enters, nearest first, rather than both whenever it enters their union:
/// the lanes were free, so the node costs what it did.
fn pack_leaves<P, I: Input<P>>(nodes: &mut [WideNode], input: I, order: &[u32], tri: &[bool]) -> (Vec<P>, Vec<Tri4>) {
    use rayon::prelude::*;
    // the leaves in node order, as (node, lane)
    let leaves: Vec<(usize, usize)> =
        nodes.iter().enumerate().flat_map(|(i, n)| (0..WIDTH).filter(move |&k| n.used(k) && n.count[k] > 0).map(move |k| (i, k))).collect();
    let span = |&(i, k): &(usize, usize)| {
        let (first, count) = (nodes[i].child[k] as usize, nodes[i].count[k] as usize);
        first..first + count
    };
    let range = |l: &(usize, usize)| &order[span(l)];
    let packed: Vec<bool> = leaves.iter().map(|l| tri[span(l)].iter().all(|&t| t)).collect();
    // which leaves of two packets take a spare lane of their node: the largest boxes first
    // (the leaves come node by node)
    let mut split = vec![false; leaves.len()];
    let mut j = 0;
    while j < leaves.len() {
        let node = leaves[j].0;
        let end = j + leaves[j..].iter().take_while(|l| l.0 == node).count();
        let mut spare = WIDTH - nodes[node].lanes();
        let mut two: [(f32, usize); WIDTH] = [(0.0, 0); WIDTH];
        let mut count = 0;
        for i in j..end {
            if packed[i] && range(&leaves[i]).len() > 4 {
                two[count] = (nodes[node].lane_box(leaves[i].1).surface_area(), i);
                count += 1;
            }
        }
        two[..count].sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(_, i) in &two[..count] {
            if spare == 0 {
                break;
            }
            spare -= 1;
            split[i] = true;
        }
        j = end;
    }
    // where each leaf's packets, or its primitives kept whole, start
    let mut starts = Vec::with_capacity(leaves.len());
    let (mut n_packets, mut n_kept) = (0usize, 0usize);
    for (l, &p) in leaves.iter().zip(&packed) {
        let n = range(l).len();
        if p {
            starts.push(n_packets);
            n_packets += n.div_ceil(4);
        } else {
            starts.push(n_kept);
            n_kept += n;
        }
    }
    let mut packets: Vec<Tri4> = Vec::with_capacity(n_packets);
    // traversal reads the packets at random, as it does the nodes
    advise_huge_pages(&packets);
    let out = SlotPtr(packets.as_mut_ptr());
    // the boxes of the two packets of each leaf that is split
    let halves: Vec<Option<[Aabb; 2]>> = (leaves.par_iter().zip(&packed).zip(&starts).zip(&split))
        .map(|(((l, &p), &start), &split)| {
            if !p {
                return None;
            }
            let r = range(l);
            // (at most MAX_LEAF triangles: no allocation per leaf)
            let mut buf = [input.triangle(r[0]); build::MAX_LEAF];
            for (t, &o) in buf.iter_mut().zip(r).skip(1) {
                *t = input.triangle(o);
            }
            let tris = &mut buf[..r.len()];
            let write = |j: usize, group: &[Triangle]| {
                // SAFETY: the leaves' packet ranges `start..start + ⌈n/4⌉` are disjoint and
                // together make up `0..n_packets`, within the capacity: each slot is written once
                unsafe { out.at(start + j).write(Tri4::new(group)) };
            };
            if !split {
                for (j, chunk) in tris.chunks(4).enumerate() {
                    write(j, chunk);
                }
                return None;
            }
            let (at, boxes) = split_in_two(tris);
            write(0, &tris[..at]);
            write(1, &tris[at..]);
            Some(boxes)
        })
        .collect();
    // SAFETY: every one of the n_packets slots was written above
    unsafe { packets.set_len(n_packets) };
    let mut kept_order = Vec::with_capacity(n_kept);
    for (j, &(i, k)) in leaves.iter().enumerate() {
        let n = &mut nodes[i];
        if !packed[j] {
            kept_order.extend_from_slice(&order[n.child[k] as usize..(n.child[k] + n.count[k]) as usize]);
            n.child[k] = starts[j] as u32;
            continue;
        }
        n.child[k] = starts[j] as u32;
        match halves[j] {
            None => n.count[k] = PACKETS | n.count[k].div_ceil(4),
            Some([a, b]) => {
                let lane = n.lanes();
                n.set_box(k, &a);
                n.count[k] = PACKETS | 1;
                n.set_box(lane, &b);
                n.child[lane] = starts[j] as u32 + 1;
                n.count[lane] = PACKETS | 1;
            }
        }
    }
    (input.pick(&kept_order), packets)
}

/// Puts five to eight triangles in two groups of at most four, split where the two groups'
/// boxes have the least total area (of the splits along each axis's order of centres):
/// the triangles in that order, and where the second group starts and the groups' boxes.
fn split_in_two(tris: &mut [Triangle]) -> (usize, [Aabb; 2]) {
    let n = tris.len();
    debug_assert!((5..=build::MAX_LEAF).contains(&n));
    let mut boxes = [Aabb::EMPTY; build::MAX_LEAF];
    // the centres' coordinates, axis by axis
    let mut centres = [[0f32; build::MAX_LEAF]; 3];
    for (k, t) in tris.iter().enumerate() {
        boxes[k] = t.bounds();
        let c = boxes[k].center();
        for (axis, key) in centres.iter_mut().enumerate() {
            key[k] = c[axis];
        }
    }
    // (area, order of the triangles, where the second group starts, the groups' boxes)
    let mut best = (f32::INFINITY, [0u8; build::MAX_LEAF], 0usize, [Aabb::EMPTY; 2]);
    for key in &centres {
        // insertion sort of the (at most eight) triangles by centre
        let mut ord = [0u8; build::MAX_LEAF];
        for k in 0..n {
            let c = key[k];
            let mut i = k;
            while i > 0 && key[ord[i - 1] as usize] > c {
                ord[i] = ord[i - 1];
                i -= 1;
            }
            ord[i] = k as u8;
        }
        // the boxes of every prefix and suffix in that order
        let mut prefix = [Aabb::EMPTY; build::MAX_LEAF + 1];
        let mut suffix = [Aabb::EMPTY; build::MAX_LEAF + 1];
        for k in 0..n {
            prefix[k + 1] = prefix[k].union(&boxes[ord[k] as usize]);
            suffix[n - 1 - k] = suffix[n - k].union(&boxes[ord[n - 1 - k] as usize]);
        }
        for at in n - 4..=4 {
            let area = prefix[at].surface_area() + suffix[at].surface_area();
            if area < best.0 {
                best = (area, ord, at, [prefix[at], suffix[at]]);
            }
        }
    }
    let (_, ord, at, groups) = best;
    let mut sorted = [tris[0]; build::MAX_LEAF];
    for (s, &o) in sorted.iter_mut().zip(&ord[..n]) {
        *s = tris[o as usize];
    }
    tris.copy_from_slice(&sorted[..n]);
    (at, groups)
}

/// A part of the input of [`Bvh::build_parts`].
pub enum Part<'a, P> {
    /// Primitives given whole.
    Prims(Vec<P>),
    /// The triangles of a mesh: its triangle `i` is the primitive `mesh.triangle(i, shape)`.
    Mesh { mesh: &'a Mesh, shape: u32 },
}

/// What a build reads of its input, whose primitives it names by their place in it.
trait Input<P>: Sync {
    fn len(&self) -> usize;
    /// The reference of every primitive, in order.
    fn refs(&self) -> Vec<BuildRef>;
    /// Primitive `i`, which is a triangle.
    fn triangle(&self, i: u32) -> Triangle;
    /// The primitives `pick` names, in its order (distinct indices); the others are dropped.
    fn pick(self, pick: &[u32]) -> Vec<P>;
}

impl<P: Primitive> Input<P> for Vec<P> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }

    fn refs(&self) -> Vec<BuildRef> {
        use rayon::prelude::*;
        self.par_iter().enumerate().map(|(i, p)| BuildRef::new(&p.bounds(), i as u32, p.triangle().is_some())).collect()
    }

    #[inline(always)]
    fn triangle(&self, i: u32) -> Triangle {
        *self[i as usize].triangle().expect("a packed leaf holds only triangles")
    }

    fn pick(self, pick: &[u32]) -> Vec<P> {
        gather(self, pick)
    }
}

/// The parts of an input, with where each starts in it (the empty parts left out).
struct Parts<'a, P> {
    parts: Vec<Part<'a, P>>,
    starts: Vec<u32>,
    len: usize,
}

impl<'a, P: Primitive> Parts<'a, P> {
    fn new(parts: Vec<Part<'a, P>>) -> Self {
        let count = |p: &Part<'a, P>| match p {
            Part::Prims(v) => v.len(),
            Part::Mesh { mesh, .. } => mesh.indices.len(),
        };
        let parts: Vec<_> = parts.into_iter().filter(|p| count(p) > 0).collect();
        let mut starts = Vec::with_capacity(parts.len());
        let mut len = 0usize;
        for p in &parts {
            starts.push(len as u32);
            len += count(p);
            assert!(len <= build::MAX_INDEX as usize, "more primitives than a BVH holds");
        }
        Parts { parts, starts, len }
    }

    /// The part of primitive `i`, and its index in that part.
    #[inline(always)]
    fn locate(&self, i: u32) -> (&Part<'a, P>, usize) {
        let k = self.starts.partition_point(|&s| s <= i) - 1;
        (&self.parts[k], (i - self.starts[k]) as usize)
    }
}

impl<P: Primitive + Clone + From<Triangle>> Input<P> for Parts<'_, P> {
    fn len(&self) -> usize {
        self.len
    }

    fn refs(&self) -> Vec<BuildRef> {
        use rayon::prelude::*;
        let mut refs = Vec::with_capacity(self.len);
        for (p, &start) in self.parts.iter().zip(&self.starts) {
            match p {
                Part::Prims(v) => refs.par_extend(
                    v.par_iter().enumerate().map(|(i, p)| BuildRef::new(&p.bounds(), start + i as u32, p.triangle().is_some())),
                ),
                // the box of `mesh.triangle(i, shape)`, as `Triangle::bounds` makes it
                Part::Mesh { mesh, .. } => refs.par_extend(mesh.indices.par_iter().enumerate().map(|(i, ix)| {
                    let [a, b, c] = ix.map(|k| mesh.position(k));
                    BuildRef::new(&Aabb { min: a.min(b).min(c), max: a.max(b).max(c) }, start + i as u32, true)
                })),
            }
        }
        refs
    }

    #[inline(always)]
    fn triangle(&self, i: u32) -> Triangle {
        match self.locate(i) {
            (Part::Mesh { mesh, shape }, j) => mesh.triangle(j, *shape),
            (Part::Prims(v), j) => *v[j].triangle().expect("a packed leaf holds only triangles"),
        }
    }

    fn pick(self, pick: &[u32]) -> Vec<P> {
        pick.iter()
            .map(|&i| match self.locate(i) {
                (Part::Mesh { mesh, shape }, j) => P::from(mesh.triangle(j, *shape)),
                (Part::Prims(v), j) => v[j].clone(),
            })
            .collect()
    }
}

/// A pointer into the spare capacity of a vector, shared by the tasks that fill it.
struct SlotPtr(*mut Tri4);

// SAFETY: the tasks write disjoint slots (see `pack_leaves`)
unsafe impl Sync for SlotPtr {}

impl SlotPtr {
    /// The slot `i` (a method, so that closures capture the whole `SlotPtr`).
    fn at(&self, i: usize) -> *mut Tri4 {
        self.0.wrapping_add(i)
    }
}

/// Keeps the elements `pick` names, in its order (`v_new[i] = v_old[pick[i]]`), and drops
/// the others: a gather into a new array, in parallel (sequential writes; the reads are
/// independent, so their cache misses overlap). Panics unless the indices of `pick` are
/// distinct and below `v.len()`.
fn gather<T: Send>(v: Vec<T>, pick: &[u32]) -> Vec<T> {
    use rayon::prelude::*;
    let n = v.len();
    let mut seen = vec![0u64; n.div_ceil(64)];
    for &i in pick {
        assert!(i < n as u32, "an index out of range");
        let (w, bit) = (i as usize / 64, 1u64 << (i % 64));
        assert!(seen[w] & bit == 0, "an index picked twice");
        seen[w] |= bit;
    }
    // the elements move out of `v`, which then frees its buffer without dropping them
    let mut v = std::mem::ManuallyDrop::new(v);
    let src = v.as_ptr() as usize;
    let mut out: Vec<T> = Vec::with_capacity(pick.len());
    // traversal reads the primitives at random, as it does the nodes
    advise_huge_pages(&out);
    out.spare_capacity_mut()[..pick.len()].par_iter_mut().zip(pick.par_iter()).for_each(|(slot, &i)| {
        // SAFETY: the indices of `pick` are distinct and in bounds (checked above): each
        // element picked is read exactly once, so it is moved once and never dropped twice
        slot.write(unsafe { std::ptr::read((src as *const T).add(i as usize)) });
    });
    // SAFETY: the first pick.len() slots were all written above
    unsafe { out.set_len(pick.len()) };
    // SAFETY: the elements not picked are still in `v`, each dropped here once; then, with
    // its length 0, dropping `v` frees its buffer and drops nothing
    unsafe {
        for i in (0..n).filter(|&i| seen[i / 64] & (1u64 << (i % 64)) == 0) {
            std::ptr::drop_in_place((src as *mut T).add(i));
        }
        v.set_len(0);
        std::mem::ManuallyDrop::drop(&mut v);
    }
    out
}

/// Hints the processor to fetch the cache lines of `v` (a no-op elsewhere).
#[inline(always)]
fn prefetch<T>(v: *const T) {
    #[cfg(target_arch = "x86_64")]
    {
        let p = v as *const i8;
        let lines = std::mem::size_of::<T>().div_ceil(64).min(4);
        for i in 0..lines {
            // SAFETY: a prefetch is a hint that never faults, whatever the address.
            unsafe { std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p.wrapping_add(64 * i)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

/// Asks the kernel to back a large array with transparent huge pages before it is filled.
/// Traversal touches nodes and primitives at random; with 4 KiB pages nearly every access of
/// a large scene also misses the TLB, which costs as much as the access itself.
pub(crate) fn advise_huge_pages<T>(v: &Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let bytes = v.capacity() * std::mem::size_of::<T>();
        if bytes < 2 * HUGE {
            return;
        }
        let start = v.as_ptr() as usize;
        let aligned = start.next_multiple_of(HUGE);
        let end = (start + bytes) & !(HUGE - 1);
        if end > aligned {
            // SAFETY: the range lies inside the vector's own allocation; MADV_HUGEPAGE only
            // changes how the kernel backs it and never its contents.
            unsafe {
                libc::madvise(aligned as *mut libc::c_void, end - aligned, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}

/// The traversal stack: left uninitialised (zeroing it would cost more than a short
/// traversal), with every read preceded by a write to the same slot.
struct Stack {
    items: [std::mem::MaybeUninit<(u32, u32, f32)>; STACK],
}

impl Stack {
    #[inline(always)]
    fn new() -> Self {
        Stack { items: [const { std::mem::MaybeUninit::uninit() }; STACK] }
    }

    #[inline(always)]
    fn set(&mut self, i: usize, v: (u32, u32, f32)) {
        // the tree's depth bounds the stack (see STACK); an overflow would be a build bug
        debug_assert!(i < STACK);
        // SAFETY: i < STACK, as above
        unsafe { *self.items.get_unchecked_mut(i) = std::mem::MaybeUninit::new(v) };
    }

    /// Reads slot `i`, which must have been written by `set` during this traversal.
    #[inline(always)]
    fn get(&self, i: usize) -> (u32, u32, f32) {
        // SAFETY: i < STACK, and the traversal only reads slots below the stack pointer, all
        // of which it wrote first (pushes write slot `sp` before incrementing it).
        unsafe { self.items.get_unchecked(i).assume_init() }
    }
}

impl<P: Primitive> Accel for Bvh<P> {
    #[inline(always)]
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.traverse::<false, false>(ray, &mut TraversalCounts::default())
    }

    #[inline(always)]
    fn occluded(&self, ray: &Ray) -> bool {
        self.traverse::<true, false>(ray, &mut TraversalCounts::default()).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Prim;
    use crate::math::Vec3;

    fn lcg(s: &mut u64) -> f32 {
        *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*s >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Small triangles about `c`.
    fn cluster(s: &mut u64, c: Vec3, n: usize, first: u32) -> Vec<Triangle> {
        let mut v = || c + Vec3::new(lcg(s), lcg(s), lcg(s)) * 0.1;
        (0..n).map(|i| Triangle::new(v(), v(), v(), 0, first + i as u32)).collect()
    }

    /// Two clusters far apart are split apart, whatever the order they come in; the groups
    /// hold at most four, are a permutation of the input, and their boxes are exact.
    #[test]
    fn a_leaf_splits_between_its_clusters() {
        let mut s = 3u64;
        for (na, nb) in [(4, 4), (1, 4), (3, 2), (4, 3), (2, 4)] {
            let mut tris = cluster(&mut s, Vec3::new(0.0, 0.0, 0.0), na, 0);
            tris.extend(cluster(&mut s, Vec3::new(0.0, 5.0, 0.0), nb, 100));
            // interleave the clusters
            tris.sort_by_key(|t| (t.index * 7919) % 13);
            let mut ids: Vec<u32> = tris.iter().map(|t| t.index).collect();
            let (at, [a, b]) = split_in_two(&mut tris);
            assert!(at <= 4 && tris.len() - at <= 4, "groups of at most four: {at} and {}", tris.len() - at);
            let mut got: Vec<u32> = tris.iter().map(|t| t.index).collect();
            ids.sort();
            got.sort();
            assert_eq!(got, ids, "the same triangles");
            let (ga, gb) = tris.split_at(at);
            assert!(ga.iter().all(|t| t.index < 100) || ga.iter().all(|t| t.index >= 100), "{na}+{nb}: a group mixes the clusters");
            assert!(gb.iter().all(|t| t.index < 100) || gb.iter().all(|t| t.index >= 100), "{na}+{nb}: a group mixes the clusters");
            let exact = |g: &[Triangle]| g.iter().fold(Aabb::EMPTY, |b, t| b.union(&t.bounds()));
            assert_eq!((a, b), (exact(ga), exact(gb)));
        }
    }

    /// In a built tree of many small leaves, every lane that holds packets has a box that
    /// holds every triangle of them, leaves of two packets were split where their node had a
    /// lane to spare, and the tree keeps every triangle once. (Clusters of 5 to 8 triangles
    /// make leaves of two packets in nodes with spare lanes: without the split, the spare-lane
    /// assertion fails.)
    #[test]
    fn packet_lanes_bound_their_triangles() {
        let mut s = 11u64;
        let mut tris = Vec::new();
        for k in 0..300 {
            let c = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 20.0;
            tris.extend(cluster(&mut s, c, 1 + k % 8, tris.len() as u32));
        }
        let n = tris.len();
        let bvh = Bvh::build(tris.into_iter().map(Prim::Triangle).collect::<Vec<_>>());
        let mut seen = vec![0u32; n];
        for node in &bvh.nodes {
            let spare = node.lanes() < WIDTH;
            for k in 0..node.lanes() {
                if node.count[k] & PACKETS == 0 {
                    continue;
                }
                let b = node.lane_box(k);
                let first = node.child[k] as usize;
                let count = (node.count[k] & !PACKETS) as usize;
                assert!(count == 1 || !spare, "a leaf of {count} packets in a node with a lane to spare");
                for p in &bvh.packets[first..first + count] {
                    for lane in 0..p.len() {
                        let t = p.triangle(lane);
                        seen[t.index as usize] += 1;
                        let tb = t.bounds();
                        assert!(b.min.cmple(tb.min).all() && tb.max.cmple(b.max).all(), "lane box {b:?} misses {t:?}");
                    }
                }
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "every triangle once");
    }

    use super::gather;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;

    /// Counts its drops, to see that every element is moved once and dropped once.
    struct Counted(u32, Arc<AtomicUsize>);
    impl Drop for Counted {
        fn drop(&mut self) {
            self.1.fetch_add(1, Ordering::Relaxed);
        }
    }

    #[test]
    fn gather_moves_every_element_once() {
        let drops = Arc::new(AtomicUsize::new(0));
        let n = 1000u32;
        let v: Vec<Counted> = (0..n).map(|i| Counted(i, drops.clone())).collect();
        // a permutation with long cycles: i -> 7i + 3 mod n (7 is prime to 1000)
        let order: Vec<u32> = (0..n).map(|i| (7 * i + 3) % n).collect();
        let out = gather(v, &order);
        assert_eq!(drops.load(Ordering::Relaxed), 0, "nothing dropped while moving");
        assert!(out.iter().zip(&order).all(|(c, &o)| c.0 == o));
        drop(out);
        assert_eq!(drops.load(Ordering::Relaxed), n as usize, "each dropped once");
    }

    #[test]
    fn gather_of_a_subset_drops_the_rest_once() {
        let drops = Arc::new(AtomicUsize::new(0));
        let v: Vec<Counted> = (0..10).map(|i| Counted(i, drops.clone())).collect();
        let out = gather(v, &[7, 2, 5]);
        assert_eq!(drops.load(Ordering::Relaxed), 7, "the 7 not picked are dropped, once each");
        assert_eq!(out.iter().map(|c| c.0).collect::<Vec<_>>(), [7, 2, 5]);
        drop(out);
        assert_eq!(drops.load(Ordering::Relaxed), 10);
    }

    #[test]
    #[should_panic(expected = "an index picked twice")]
    fn gather_refuses_a_repeated_index() {
        let _ = gather(vec![1, 2, 3], &[0, 2, 2]);
    }

    #[test]
    #[should_panic(expected = "an index out of range")]
    fn gather_refuses_an_index_out_of_range() {
        let _ = gather(vec![1, 2, 3], &[0, 1, 3]);
    }
}
