//! Wide nodes: the binary tree collapsed so that each node holds the boxes of up to
//! [`WIDTH`] children in structure-of-arrays form, tested against a ray together with SIMD.
//! Traversal is bound by the latency of loading nodes, so a wide node, whose cache lines load
//! in parallel, and a tree with a third of the binary depth pay off.
//!
//! Collapse: a node adopts its two children, then repeatedly replaces the interior child of
//! largest surface area by that child's two children, until it has `WIDTH` or only leaves.

use super::build::Node;
use crate::math::{Aabb, Vec3};
use glam::Vec4;

/// Children per node.
pub const WIDTH: usize = 8;

/// `WIDTH` child boxes (SoA) and, per child, either a node index (`count == 0`) or a leaf's
/// first primitive and primitive count. 256 bytes, four cache lines.
///
/// Lane `k` of `bounds[a]` (four lanes per `Vec4`) is the lower bound of child `k` on axis
/// `a` (0..3) and lane `k` of `bounds[3 + a]` its upper bound, so a traversal can pick the near and far slab of each axis once per ray
/// (by the sign of the direction) as a row index. Unused lanes hold the empty box
/// `[+inf, -inf]`: its near distance is `+inf` and its far distance `-inf` for every finite
/// origin and every direction, so no ray enters it and no lane mask is needed. Lanes fill
/// from the front.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct WideNode {
    pub bounds: [[Vec4; WIDTH / 4]; 6],
    pub child: [u32; WIDTH],
    pub count: [u32; WIDTH],
}

impl WideNode {
    const EMPTY: WideNode = WideNode {
        bounds: [
            [Vec4::INFINITY; WIDTH / 4],
            [Vec4::INFINITY; WIDTH / 4],
            [Vec4::INFINITY; WIDTH / 4],
            [Vec4::NEG_INFINITY; WIDTH / 4],
            [Vec4::NEG_INFINITY; WIDTH / 4],
            [Vec4::NEG_INFINITY; WIDTH / 4],
        ],
        child: [0; WIDTH],
        count: [0; WIDTH],
    };

    pub fn set_box(&mut self, k: usize, b: &Aabb) {
        for a in 0..3 {
            self.bounds[a][k / 4][k % 4] = b.min[a];
            self.bounds[3 + a][k / 4][k % 4] = b.max[a];
        }
    }

    /// Whether lane `k` holds a child.
    #[inline]
    pub fn used(&self, k: usize) -> bool {
        self.bounds[0][k / 4][k % 4] <= self.bounds[3][k / 4][k % 4]
    }

    /// The box of lane `k`.
    pub fn lane_box(&self, k: usize) -> Aabb {
        let row = |a: usize| Vec3::new(self.bounds[a][k / 4][k % 4], self.bounds[a + 1][k / 4][k % 4], self.bounds[a + 2][k / 4][k % 4]);
        Aabb { min: row(0), max: row(3) }
    }

    /// The lanes that hold a child (they fill from the front).
    pub fn lanes(&self) -> usize {
        (0..WIDTH).take_while(|&k| self.used(k)).count()
    }
}

/// Collapses a depth-first binary tree ([`super::build::BinaryTree`]: node 0 the root, with
/// `interior` interior nodes) into wide nodes; with the depth of the wide tree (its levels
/// of nodes).
pub fn collapse(bin: &[Node], interior: usize) -> (Vec<WideNode>, usize) {
    // each wide node takes at least one interior node of its own (one node for a tree that
    // is a single leaf), so `out` never reallocates after the advice
    let mut out = Vec::with_capacity(interior.max(1));
    super::advise_huge_pages(&out);
    if bin.is_empty() {
        return (out, 0);
    }
    if bin[0].count() > 0 {
        // the whole tree is one leaf
        let mut n = WideNode::EMPTY;
        n.set_box(0, &bin[0].aabb());
        n.child[0] = bin[0].offset();
        n.count[0] = bin[0].count();
        out.push(n);
        return (out, 1);
    }
    let mut depth = 0;
    collapse_node(bin, 0, &mut out, 1, &mut depth);
    debug_assert!(out.len() <= interior, "more wide nodes than binary interior ones");
    (out, depth)
}

/// Collapses the subtree of binary node `i` into `out`, a node at level `level` (the root's
/// is 1), raising `depth` to the deepest level reached; the index of its wide node.
fn collapse_node(bin: &[Node], i: usize, out: &mut Vec<WideNode>, level: usize, depth: &mut usize) -> u32 {
    *depth = (*depth).max(level);
    let children_of = |i: usize| [i + 1, bin[i].offset() as usize];
    // the children in a fixed array (no allocation per node), with the area of each interior
    // one (a leaf's is -1: never chosen to open)
    let mut kids = [(0usize, 0f32); WIDTH];
    let entry = |c: usize| (c, if bin[c].count() == 0 { bin[c].aabb().surface_area() } else { -1.0 });
    let [a, b] = children_of(i);
    kids[0] = entry(a);
    kids[1] = entry(b);
    let mut len = 2;
    while len < WIDTH {
        // the interior child of largest area (the last of equal ones), if any
        let mut best: Option<usize> = None;
        for k in 0..len {
            if kids[k].1 >= 0.0 && best.is_none_or(|b| kids[k].1 >= kids[b].1) {
                best = Some(k);
            }
        }
        let Some(k) = best else { break };
        let [a, b] = children_of(kids[k].0);
        // as `swap_remove` then two pushes: the last child takes the opened one's place
        kids[k] = kids[len - 1];
        kids[len - 1] = entry(a);
        kids[len] = entry(b);
        len += 1;
    }
    let me = out.len();
    out.push(WideNode::EMPTY);
    for (k, &(c, _)) in kids[..len].iter().enumerate() {
        out[me].set_box(k, &bin[c].aabb());
        if bin[c].count() > 0 {
            out[me].child[k] = bin[c].offset();
            out[me].count[k] = bin[c].count();
        } else {
            let idx = collapse_node(bin, c, out, level + 1, depth);
            out[me].child[k] = idx;
            out[me].count[k] = 0;
        }
    }
    me as u32
}
