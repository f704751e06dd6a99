//! A bounding volume hierarchy over triangles, built with the binned surface
//! area heuristic (Wald 2007, "On fast construction of SAH-based bounding
//! volume hierarchies") and flattened into one array of 32-byte nodes.
//! Both backends traverse it collapsed to four children per node
//! ([`crate::wide_bvh`], `shaders/bvh.wgsl`).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::geometry::Triangle;
use crate::ray::{Hit, Ray};
use crate::wide_bvh::WideBvh;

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

#[derive(Clone, Debug)]
pub struct Bvh {
    /// The binary tree as built, before [`Bvh::wide`] collapses it.
    pub nodes: Vec<BvhNode>,
    /// The same tree collapsed to four children per node, as both
    /// backends traverse it.
    pub wide: WideBvh,
}

/// Depth the builder keeps trees below (the scenes and real assets here
/// reach depth 17 with 45k triangles); a traversal's stack is sized from
/// the tree's depth ([`crate::wide_bvh::stack_for`]).
pub const BVH_STACK: usize = 32;
const MAX_LEAF: usize = 4;
const BINS: usize = 16;

#[derive(Clone, Copy)]
struct Aabb {
    min: Vec3,
    max: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };
    fn grow(&mut self, p: Vec3) {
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

impl Bvh {
    /// Builds the tree; returns it and the triangle order it expects.
    pub fn build(tris: &[Triangle]) -> (Bvh, Vec<u32>) {
        let boxes: Vec<Aabb> = tris
            .iter()
            .map(|t| {
                let mut b = Aabb::EMPTY;
                t.vertices().iter().for_each(|&p| b.grow(p));
                b
            })
            .collect();
        let centroids: Vec<Vec3> = boxes.iter().map(|b| 0.5 * (b.min + b.max)).collect();
        let mut order: Vec<u32> = (0..tris.len() as u32).collect();
        let mut nodes = vec![BvhNode::default()];
        let mut stack = vec![(0usize, 0usize, tris.len(), 0usize)];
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
                    &boxes,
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
        let wide = WideBvh::collapse(&nodes, tris, &order);
        (Bvh { nodes, wide }, order)
    }

    /// The nearest triangle hit in (t_min, t_max), among the triangles
    /// the tree was built over (in the order `build` returned).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        self.wide.intersect(ray, t_min, t_max)
    }

    /// Whether any of its triangles lies along the ray in (t_min, t_max).
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.wide.occluded(ray, t_min, t_max)
    }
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

#[cfg(test)]
mod tests {
    use crate::file::{LoadOptions, load_scene};
    use crate::ray::Ray;
    use crate::rng::SampleStream;
    use glam::vec3;

    /// The BVH finds exactly the nearest triangle brute force finds, for rays
    /// through the bunny and teapot scene from everywhere.
    #[test]
    fn bvh_matches_brute_force() {
        let scene = load_scene("mirrors-meshes", &LoadOptions::default()).unwrap();
        let bvh = scene.bvh.as_ref().unwrap();
        let mut hits = 0;
        for i in 0..20_000u32 {
            let mut r = SampleStream::new(9, i, 0);
            let o = vec3(
                r.next_f32() * 1.8 - 0.9,
                r.next_f32() * 1.8 - 0.9,
                r.next_f32() * 1.8 - 0.9,
            );
            let target = vec3(
                r.next_f32() * 0.8 - 0.4,
                r.next_f32() * 0.3 - 0.4,
                r.next_f32() * 0.5 - 0.35,
            );
            let ray = Ray {
                origin: o,
                dir: (target - o).normalize(),
            };
            let brute = scene
                .triangles
                .iter()
                .enumerate()
                .filter_map(|(k, t)| {
                    crate::ray::intersect_triangle(&ray, t, 0.0, f32::INFINITY).map(|h| (h.0, k))
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let fast = bvh.intersect(&ray, 0.0, f32::INFINITY);
            match (brute, fast) {
                (Some((t, _)), Some(h)) => {
                    assert!(
                        (t - h.t).abs() <= 1e-6 * t.max(1.0),
                        "ray {i}: brute t {t} vs bvh t {}",
                        h.t
                    );
                    hits += 1;
                }
                (None, None) => {}
                (b, f) => panic!("ray {i}: brute {b:?} vs bvh {:?}", f.map(|h| h.t)),
            }
            assert_eq!(bvh.occluded(&ray, 0.0, f32::INFINITY), brute.is_some());
        }
        assert!(hits > 10_000);
    }
}
