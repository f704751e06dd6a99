//! The binary tree over triangles, built with the binned surface area
//! heuristic (Wald 2007, "On fast construction of SAH-based bounding
//! volume hierarchies") and flattened into one array of 32-byte nodes.
//! Both backends traverse it collapsed to four children per node
//! ([`super::wide`], `shaders/bvh.wgsl`).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::geometry::Triangle;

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

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };
    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn merge(&mut self, o: &Aabb) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }
    fn area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }
}

/// Builds the tree over `tris`; returns its nodes and the triangle order
/// they expect.
pub fn build(tris: &[Triangle]) -> (Vec<BvhNode>, Vec<u32>) {
    let boxes: Vec<Aabb> = tris
        .iter()
        .map(|t| {
            let mut b = Aabb::EMPTY;
            t.vertices().iter().for_each(|&p| b.grow(p));
            b
        })
        .collect();
    build_over_boxes(&boxes)
}

/// [`build`] over any boxes (the instances' world boxes): its nodes and
/// the order of the boxes they expect.
pub fn build_over_boxes(boxes: &[Aabb]) -> (Vec<BvhNode>, Vec<u32>) {
    let centroids: Vec<Vec3> = boxes.iter().map(|b| 0.5 * (b.min + b.max)).collect();
    let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
    let mut nodes = vec![BvhNode::default()];
    let mut stack = vec![(0usize, 0usize, boxes.len(), 0usize)];
    while let Some((node, first, count, depth)) = stack.pop() {
        let mut bounds = Aabb::EMPTY;
        let mut cbounds = Aabb::EMPTY;
        for &i in &order[first..first + count] {
            bounds.merge(&boxes[i as usize]);
            cbounds.grow(centroids[i as usize]);
        }
        nodes[node].min = bounds.min.into();
        nodes[node].max = bounds.max.into();
        let split = if count <= MAX_LEAF || depth + 2 >= BVH_STACK {
            None
        } else {
            best_split(
                &order[first..first + count],
                boxes,
                &centroids,
                &cbounds,
                &bounds,
                count,
            )
        };
        match split {
            None => {
                nodes[node].left_first = first as u32;
                nodes[node].count = count as u32;
            }
            Some((axis, pos)) => {
                let slice = &mut order[first..first + count];
                let mut mid = 0;
                for k in 0..slice.len() {
                    if centroids[slice[k] as usize][axis] < pos {
                        slice.swap(k, mid);
                        mid += 1;
                    }
                }
                if mid == 0 || mid == count {
                    mid = count / 2;
                }
                let left = nodes.len();
                nodes.push(BvhNode::default());
                nodes.push(BvhNode::default());
                nodes[node].left_first = left as u32;
                nodes[node].count = 0;
                stack.push((left, first, mid, depth + 1));
                stack.push((left + 1, first + mid, count - mid, depth + 1));
            }
        }
    }
    (nodes, order)
}

fn best_split(
    idx: &[u32],
    boxes: &[Aabb],
    centroids: &[Vec3],
    cbounds: &Aabb,
    bounds: &Aabb,
    count: usize,
) -> Option<(usize, f32)> {
    let mut best = (f32::INFINITY, 0usize, 0.0f32);
    // `axis` indexes the bounds and every centroid's coordinates.
    #[allow(clippy::needless_range_loop)]
    for axis in 0..3 {
        let (lo, hi) = (cbounds.min[axis], cbounds.max[axis]);
        if hi - lo <= 0.0 {
            continue;
        }
        let mut bins = [(Aabb::EMPTY, 0usize); BINS];
        let scale = BINS as f32 / (hi - lo);
        for &i in idx {
            let b = (((centroids[i as usize][axis] - lo) * scale) as usize).min(BINS - 1);
            bins[b].0.merge(&boxes[i as usize]);
            bins[b].1 += 1;
        }
        let mut right_area = [0.0f32; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for k in (1..BINS).rev() {
            acc.merge(&bins[k].0);
            n += bins[k].1;
            right_area[k] = acc.area();
            right_count[k] = n;
        }
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for k in 1..BINS {
            acc.merge(&bins[k - 1].0);
            n += bins[k - 1].1;
            if n == 0 || right_count[k] == 0 {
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
