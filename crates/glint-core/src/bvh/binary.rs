//! The binary tree over triangles, built with the binned surface area
//! heuristic (Wald 2007, "On fast construction of SAH-based bounding
//! volume hierarchies") and flattened into one array of 32-byte nodes.
//! Both backends traverse it collapsed to four children per node
//! ([`super::wide`], `shaders/bvh.wgsl`).

use bytemuck::{Pod, Zeroable};
use glam::Vec3A;
use rayon::prelude::*;

use crate::geometry::Geometry;

/// A flattened node. Interior (`count == 0`): children at `left_first` and
/// `left_first + 1`. Leaf: triangles `left_first .. left_first + count`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BvhNode {
    pub min: [f32; 3],
    pub left_first: u32,
    pub max: [f32; 3],
    pub count: u32,
}

impl BvhNode {
    /// Its box's surface area (what the collapse to four children ranks
    /// children by).
    pub(crate) fn surface_area(&self) -> f32 {
        Aabb {
            min: self.min.into(),
            max: self.max.into(),
        }
        .area()
    }
}

/// Depth the builder keeps trees below (the scenes and real assets here
/// reach depth 17 with 45k triangles); a traversal's stack is sized from
/// the tree's depth ([`super::wide::stack_for`]).
pub const BVH_STACK: usize = 32;
const MAX_LEAF: usize = 4;
const BINS: usize = 16;

/// An axis-aligned box (in 16-byte vectors: the builder's unions are one
/// SSE min and max each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3A,
    pub max: Vec3A,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: Vec3A::splat(f32::INFINITY),
        max: Vec3A::splat(f32::NEG_INFINITY),
    };
    pub fn grow(&mut self, p: impl Into<Vec3A>) {
        let p = p.into();
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn merge(&mut self, o: &Aabb) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }
    fn area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }
}

/// Builds the tree over `tris`; returns its nodes and the triangle order
/// they expect.
pub fn build(tris: &Geometry) -> (Vec<BvhNode>, Vec<u32>) {
    let mut boxes = crate::huge_pages::with_capacity(tris.len());
    (0..tris.len())
        .into_par_iter()
        .map(|i| {
            let mut b = Aabb::EMPTY;
            tris.positions(i).iter().for_each(|&p| b.grow(p));
            b
        })
        .collect_into_vec(&mut boxes);
    build_owned(boxes)
}

/// [`build`] over any boxes (the instances' world boxes): its nodes and
/// the order of the boxes they expect.
pub fn build_over_boxes(boxes: &[Aabb]) -> (Vec<BvhNode>, Vec<u32>) {
    build_owned(boxes.to_vec())
}

/// Nodes over at least this many boxes are binned in parallel chunks and
/// their two children built on two threads; smaller ones are built on one
/// ([`build_serial`]). Binning and bounds are unions and counts, which
/// any grouping gives exactly, so the tree does not depend on the thread
/// count: it is the serial builder's, node for node.
const PARALLEL_BOXES: usize = 16 * 1024;
const CHUNK: usize = 4096;

fn build_owned(mut boxes: Vec<Aabb>) -> (Vec<BvhNode>, Vec<u32>) {
    let mut order = crate::huge_pages::with_capacity(boxes.len());
    order.extend(0..boxes.len() as u32);
    let bounds = boxes
        .par_chunks(CHUNK)
        .map(bounds_of)
        .reduce(|| (Aabb::EMPTY, Aabb::EMPTY), merge_bounds);
    let tree = build_subtree(&mut boxes, &mut order, 0, 0, bounds);
    drop(boxes);
    let len = tree.len();
    let mut nodes = crate::huge_pages::with_capacity(len);
    nodes.push(BvhNode::default());
    tree.flatten_into(&mut nodes, 0);
    debug_assert_eq!(nodes.len(), len);
    (nodes, order)
}

fn centroid(b: &Aabb) -> Vec3A {
    0.5 * (b.min + b.max)
}

/// A tree as the parallel builder returns it: the nodes above the
/// subtrees that one thread built, and those subtrees, each flattened
/// already; copied once into one array at the end.
enum Subtree {
    /// Root first, children's indices relative to the root's place.
    Flat(Vec<BvhNode>),
    Split {
        root: BvhNode,
        children: Box<[Subtree; 2]>,
        len: usize,
    },
}

impl Subtree {
    fn len(&self) -> usize {
        match self {
            Subtree::Flat(nodes) => nodes.len(),
            Subtree::Split { len, .. } => *len,
        }
    }

    /// Writes its root at `out[slot]` and its other nodes after `out`'s
    /// end, each node's two children side by side.
    fn flatten_into(self, out: &mut Vec<BvhNode>, slot: usize) {
        match self {
            Subtree::Flat(nodes) => {
                // Local index i ≥ 1 lands at base + i − 1.
                let by = out.len() as u32 - 1;
                let relocate = |mut n: BvhNode| {
                    if n.count == 0 {
                        n.left_first += by;
                    }
                    n
                };
                out[slot] = relocate(nodes[0]);
                out.extend(nodes[1..].iter().map(|&n| relocate(n)));
            }
            Subtree::Split {
                mut root, children, ..
            } => {
                let left = out.len();
                out.extend([BvhNode::default(); 2]);
                root.left_first = left as u32;
                out[slot] = root;
                let [l, r] = *children;
                l.flatten_into(out, left);
                r.flatten_into(out, left + 1);
            }
        }
    }
}

/// The tree over `boxes` (their `order` permuted along with them), whose
/// [`bounds_of`] are `(bounds, cbounds)`; leaves name boxes from `first`,
/// the slice's place in the whole.
fn build_subtree(
    boxes: &mut [Aabb],
    order: &mut [u32],
    first: usize,
    depth: usize,
    (bounds, cbounds): (Aabb, Aabb),
) -> Subtree {
    let count = boxes.len();
    if count < PARALLEL_BOXES {
        return Subtree::Flat(build_serial(boxes, order, first, depth, (bounds, cbounds)));
    }
    let split = if depth + 2 >= BVH_STACK {
        None
    } else {
        let bins = boxes
            .par_chunks(CHUNK)
            .map(|c| bin(c, &cbounds))
            .reduce(|| [[(Aabb::EMPTY, 0); BINS]; 3], merge_bins);
        best_split(&bins, &cbounds, &bounds, count)
    };
    let mut root = node_box(&bounds);
    let Some((axis, pos)) = split else {
        root.left_first = first as u32;
        root.count = count as u32;
        return Subtree::Flat(vec![root]);
    };
    let (mid, lb, rb) = partition(boxes, order, axis, pos);
    let (left_boxes, right_boxes) = boxes.split_at_mut(mid);
    let (left_order, right_order) = order.split_at_mut(mid);
    let (left, right) = rayon::join(
        || build_subtree(left_boxes, left_order, first, depth + 1, lb),
        || build_subtree(right_boxes, right_order, first + mid, depth + 1, rb),
    );
    Subtree::Split {
        root,
        len: 1 + left.len() + right.len(),
        children: Box::new([left, right]),
    }
}

/// [`build_subtree`] on one thread, depth first from a stack, each
/// node's two children side by side.
fn build_serial(
    boxes: &mut [Aabb],
    order: &mut [u32],
    base: usize,
    depth0: usize,
    bounds: (Aabb, Aabb),
) -> Vec<BvhNode> {
    let mut nodes = Vec::with_capacity(boxes.len());
    nodes.push(BvhNode::default());
    let mut stack = vec![(0usize, 0usize, boxes.len(), depth0, bounds)];
    while let Some((node, first, count, depth, (bounds, cbounds))) = stack.pop() {
        let range = first..first + count;
        nodes[node] = node_box(&bounds);
        let split = if count <= MAX_LEAF || depth + 2 >= BVH_STACK {
            None
        } else {
            best_split(
                &bin(&boxes[range.clone()], &cbounds),
                &cbounds,
                &bounds,
                count,
            )
        };
        match split {
            None => {
                nodes[node].left_first = (base + first) as u32;
                nodes[node].count = count as u32;
            }
            Some((axis, pos)) => {
                let (mid, lb, rb) =
                    partition(&mut boxes[range.clone()], &mut order[range], axis, pos);
                let left = nodes.len();
                nodes.push(BvhNode::default());
                nodes.push(BvhNode::default());
                nodes[node].left_first = left as u32;
                stack.push((left, first, mid, depth + 1, lb));
                stack.push((left + 1, first + mid, count - mid, depth + 1, rb));
            }
        }
    }
    nodes
}

fn node_box(bounds: &Aabb) -> BvhNode {
    BvhNode {
        min: bounds.min.into(),
        max: bounds.max.into(),
        left_first: 0,
        count: 0,
    }
}

/// The union of the boxes, and the box around their centroids.
fn bounds_of(boxes: &[Aabb]) -> (Aabb, Aabb) {
    let mut bounds = Aabb::EMPTY;
    let mut cbounds = Aabb::EMPTY;
    for b in boxes {
        bounds.merge(b);
        cbounds.grow(centroid(b));
    }
    (bounds, cbounds)
}

fn merge_bounds(mut a: (Aabb, Aabb), b: (Aabb, Aabb)) -> (Aabb, Aabb) {
    a.0.merge(&b.0);
    a.1.merge(&b.1);
    a
}

/// Moves the boxes whose centroid lies below `pos` on `axis` to the front
/// (their order with them); returns how many, or half the count where
/// that puts every box on one side, and each side's [`bounds_of`],
/// gathered as the boxes are moved (unions, which any order gives
/// exactly): a node's bounds come from its parent's partition, not from
/// a pass of its own.
fn partition(
    boxes: &mut [Aabb],
    order: &mut [u32],
    axis: usize,
    pos: f32,
) -> (usize, (Aabb, Aabb), (Aabb, Aabb)) {
    let (mut left, mut right) = ((Aabb::EMPTY, Aabb::EMPTY), (Aabb::EMPTY, Aabb::EMPTY));
    let mut mid = 0;
    for k in 0..boxes.len() {
        let b = boxes[k];
        let c = centroid(&b);
        if c[axis] < pos {
            boxes.swap(k, mid);
            order.swap(k, mid);
            mid += 1;
            left.0.merge(&b);
            left.1.grow(c);
        } else {
            right.0.merge(&b);
            right.1.grow(c);
        }
    }
    if mid == 0 || mid == boxes.len() {
        mid = boxes.len() / 2;
        return (mid, bounds_of(&boxes[..mid]), bounds_of(&boxes[mid..]));
    }
    (mid, left, right)
}

/// Per axis, each bin's union of boxes and count: `BINS` equal slabs of
/// the centroids' box (an axis where it is flat gets no boxes).
type Bins = [[(Aabb, usize); BINS]; 3];

fn bin(boxes: &[Aabb], cbounds: &Aabb) -> Bins {
    let mut bins = [[(Aabb::EMPTY, 0usize); BINS]; 3];
    let scale = Vec3A::splat(BINS as f32) / (cbounds.max - cbounds.min);
    for b in boxes {
        // A flat axis (scale ∞) puts every box in bin 0 (0·∞ is NaN, which
        // casts to 0); `best_split` passes over that axis.
        let k = ((centroid(b) - cbounds.min) * scale).to_array();
        for (bins, k) in bins.iter_mut().zip(k) {
            let bin = &mut bins[(k as usize).min(BINS - 1)];
            bin.0.merge(b);
            bin.1 += 1;
        }
    }
    bins
}

fn merge_bins(mut a: Bins, b: Bins) -> Bins {
    for (a, b) in a.iter_mut().flatten().zip(b.iter().flatten()) {
        a.0.merge(&b.0);
        a.1 += b.1;
    }
    a
}

fn best_split(bins: &Bins, cbounds: &Aabb, bounds: &Aabb, count: usize) -> Option<(usize, f32)> {
    let mut best = (f32::INFINITY, 0usize, 0.0f32);
    for (axis, bins) in bins.iter().enumerate() {
        let (lo, hi) = (cbounds.min[axis], cbounds.max[axis]);
        if hi - lo <= 0.0 {
            continue;
        }
        let scale = BINS as f32 / (hi - lo);
        // An empty bin (its box is EMPTY) changes neither side: the sweeps
        // pass over it, and the split after it is the split before it,
        // whose equal cost the strict `<` below keeps.
        let mut right_area = [0.0f32; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut n, mut area) = (Aabb::EMPTY, 0, 0.0);
        for k in (1..BINS).rev() {
            if bins[k].1 > 0 {
                acc.merge(&bins[k].0);
                n += bins[k].1;
                area = acc.area();
            }
            right_area[k] = area;
            right_count[k] = n;
        }
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for k in 1..BINS {
            if bins[k - 1].1 == 0 {
                continue;
            }
            acc.merge(&bins[k - 1].0);
            n += bins[k - 1].1;
            if right_count[k] == 0 {
                continue;
            }
            let cost = acc.area() * n as f32 + right_area[k] * right_count[k] as f32;
            if cost < best.0 {
                best = (cost, axis, lo + k as f32 / scale);
            }
        }
    }
    // Split only when the SAH says it beats a leaf (intersection cost 1,
    // traversal cost 1, both relative to the parent's area).
    let leaf_cost = count as f32;
    let split_cost = 1.0 + best.0 / bounds.area().max(1e-30);
    (best.0.is_finite() && split_cost < leaf_cost).then_some((best.1, best.2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SampleStream;

    /// Whether the trees under `a[i]` and `b[j]` are one tree (boxes,
    /// leaf ranges, shape), whatever their nodes' places; returns how
    /// many nodes it has.
    fn same_tree(a: &[BvhNode], i: usize, b: &[BvhNode], j: usize) -> usize {
        let (x, y) = (a[i], b[j]);
        assert_eq!(
            (x.min, x.max, x.count),
            (y.min, y.max, y.count),
            "nodes {i} and {j}"
        );
        if x.count > 0 {
            assert_eq!(x.left_first, y.left_first, "leaf ranges of {i} and {j}");
            return 1;
        }
        let (l, r) = (x.left_first as usize, y.left_first as usize);
        1 + same_tree(a, l, b, r) + same_tree(a, l + 1, b, r + 1)
    }

    /// The parallel builder (several threads above `PARALLEL_BOXES`) makes
    /// the one-thread builder's tree and order exactly: 100 000 random
    /// boxes of mixed sizes, and 20 000 coincident ones (a node the SAH
    /// cannot split, so a leaf above the parallel threshold); and each
    /// node's box is the union of its boxes, neither looser nor tighter
    /// (a side's bounds gathered from the wrong boxes fail).
    #[test]
    fn the_parallel_build_is_the_serial_tree() {
        let mut boxes: Vec<Aabb> = (0..100_000u32)
            .map(|i| {
                let mut r = SampleStream::new(5, i, 0);
                let c = 10.0 * Vec3A::new(r.next_f32(), r.next_f32(), r.next_f32());
                let h = Vec3A::splat(0.001 + 0.2 * r.next_f32().powi(4));
                Aabb {
                    min: c - h,
                    max: c + h,
                }
            })
            .collect();
        let coincident = Aabb {
            min: Vec3A::splat(20.0),
            max: Vec3A::splat(20.5),
        };
        boxes.extend(std::iter::repeat_n(coincident, 20_000));
        let (nodes, order) = build_over_boxes(&boxes);
        let mut serial_boxes = boxes.clone();
        let mut serial_order: Vec<u32> = (0..boxes.len() as u32).collect();
        let bounds = bounds_of(&serial_boxes);
        let serial = build_serial(&mut serial_boxes, &mut serial_order, 0, 0, bounds);
        assert_eq!(order, serial_order);
        assert_eq!(nodes.len(), serial.len());
        assert_eq!(same_tree(&nodes, 0, &serial, 0), nodes.len());
        assert!(nodes.iter().any(|n| n.count == 20_000));
        // Every node's box is exactly the union of the boxes under it:
        // the bounds a partition gathers for its children are theirs.
        fn union_under(nodes: &[BvhNode], i: usize, boxes: &[Aabb], order: &[u32]) -> Aabb {
            let n = nodes[i];
            let mut u = Aabb::EMPTY;
            if n.count > 0 {
                let range = n.left_first as usize..(n.left_first + n.count) as usize;
                order[range]
                    .iter()
                    .for_each(|&k| u.merge(&boxes[k as usize]));
            } else {
                let l = n.left_first as usize;
                u.merge(&union_under(nodes, l, boxes, order));
                u.merge(&union_under(nodes, l + 1, boxes, order));
            }
            assert_eq!((n.min, n.max), (u.min.into(), u.max.into()), "node {i}");
            u
        }
        union_under(&serial, 0, &boxes, &serial_order);
    }
}
