//! Wide nodes: the binary tree collapsed so that each node holds the boxes of up to
//! [`WIDTH`] children in structure-of-arrays form, tested against a ray together with SIMD.
//! Traversal is bound by the latency of loading nodes, so a wide node, whose cache lines load
//! in parallel, and a tree with a third of the binary depth pay off.
//!
//! Collapse: a node adopts its two children, then repeatedly replaces the interior child of
//! largest surface area by that child's two children, until it has `WIDTH` or only leaves.

use super::build::Node;
use crate::math::Aabb;

/// Children per node.
pub const WIDTH: usize = 8;

/// `WIDTH` child boxes (SoA) and, per child, either a node index (`count == 0`) or a leaf's
/// first primitive and primitive count. Unused lanes have NaN boxes. 256 bytes, four cache
/// lines.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct WideNode {
    pub min_x: [f32; WIDTH],
    pub min_y: [f32; WIDTH],
    pub min_z: [f32; WIDTH],
    pub max_x: [f32; WIDTH],
    pub max_y: [f32; WIDTH],
    pub max_z: [f32; WIDTH],
    pub child: [u32; WIDTH],
    pub count: [u32; WIDTH],
}

impl WideNode {
    const EMPTY: WideNode = WideNode {
        // an unused lane has a box no ray can enter: NaN corners fail every comparison
        min_x: [f32::NAN; WIDTH],
        min_y: [f32::NAN; WIDTH],
        min_z: [f32::NAN; WIDTH],
        max_x: [f32::NAN; WIDTH],
        max_y: [f32::NAN; WIDTH],
        max_z: [f32::NAN; WIDTH],
        child: [0; WIDTH],
        count: [0; WIDTH],
    };

    fn set_box(&mut self, k: usize, b: &Aabb) {
        self.min_x[k] = b.min.x;
        self.min_y[k] = b.min.y;
        self.min_z[k] = b.min.z;
        self.max_x[k] = b.max.x;
        self.max_y[k] = b.max.y;
        self.max_z[k] = b.max.z;
    }
}

/// Collapses a depth-first binary tree into 4-wide nodes; node 0 is the root.
pub fn collapse(bin: &[Node]) -> Vec<WideNode> {
    // a binary tree of n nodes has (n - 1) / 2 interior nodes, an upper bound of the 4-wide
    // count, so `out` never reallocates after the advice
    let mut out = Vec::with_capacity(bin.len() / 2 + 1);
    super::advise_huge_pages(&out);
    if bin.is_empty() {
        return out;
    }
    if bin[0].count() > 0 {
        // the whole tree is one leaf
        let mut n = WideNode::EMPTY;
        n.set_box(0, &bin[0].aabb());
        n.child[0] = bin[0].offset();
        n.count[0] = bin[0].count();
        out.push(n);
        return out;
    }
    collapse_node(bin, 0, &mut out);
    out
}

fn collapse_node(bin: &[Node], i: usize, out: &mut Vec<WideNode>) -> u32 {
    let children_of = |i: usize| [i + 1, bin[i].offset() as usize];
    let mut kids: Vec<usize> = children_of(i).to_vec();
    while kids.len() < WIDTH {
        let best = kids
            .iter()
            .enumerate()
            .filter(|(_, &c)| bin[c].count() == 0)
            .max_by(|a, b| bin[*a.1].aabb().surface_area().total_cmp(&bin[*b.1].aabb().surface_area()));
        let Some((k, &c)) = best else { break };
        kids.swap_remove(k);
        kids.extend(children_of(c));
    }
    let me = out.len();
    out.push(WideNode::EMPTY);
    for (k, &c) in kids.iter().enumerate() {
        let mut n = out[me];
        n.set_box(k, &bin[c].aabb());
        if bin[c].count() > 0 {
            n.child[k] = bin[c].offset();
            n.count[k] = bin[c].count();
            out[me] = n;
        } else {
            out[me] = n;
            let idx = collapse_node(bin, c, out);
            out[me].child[k] = idx;
            out[me].count[k] = 0;
        }
    }
    me as u32
}
