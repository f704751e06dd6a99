//! A bounding volume hierarchy over triangles, built with the binned surface
//! area heuristic (Wald 2007, "On fast construction of SAH-based bounding
//! volume hierarchies") and flattened into one array of 32-byte nodes that
//! the GPU traverses as it is (`shaders/bvh.wgsl`).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::geometry::Triangle;
use crate::ray::{Hit, HitKind, Ray};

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

#[derive(Clone, Debug)]
pub struct Bvh {
    pub nodes: Vec<BvhNode>,
}

/// Traversal stack depth; the builder keeps trees shallower than this
/// (the scenes and real assets here reach depth 17 with 45k triangles).
/// 32 rather than 64: WGSL zero-initialises the private stack on every
/// traversal, and the deeper one measured 10–38% lower throughput on
/// lavapipe.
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
        (Bvh { nodes }, order)
    }

    pub fn intersect(&self, tris: &[Triangle], ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let inv = ray.dir.recip();
        let mut best = None;
        let mut t_best = t_max;
        // Each pushed node with the distance at which the ray enters its
        // box: a node whose entry lies beyond the nearest hit found since
        // is skipped without testing its box again (the same decision the
        // box test would make, since the entry was before the box's exit).
        let mut stack = [0u32; BVH_STACK];
        let mut stack_t = [0f32; BVH_STACK];
        let Some(t_root) = slab(&self.nodes[0], ray.origin, inv, t_min, t_best) else {
            return None;
        };
        stack_t[0] = t_root;
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            if stack_t[sp] > t_best {
                continue;
            }
            let node = &self.nodes[stack[sp] as usize];
            if node.count > 0 {
                for i in node.left_first..node.left_first + node.count {
                    if let Some((t, b1, b2)) =
                        crate::ray::intersect_triangle(ray, &tris[i as usize], t_min, t_best)
                    {
                        t_best = t;
                        best = Some(Hit {
                            t,
                            kind: HitKind::Triangle(i),
                            b1,
                            b2,
                        });
                    }
                }
            } else {
                let (a, b) = (node.left_first, node.left_first + 1);
                let ta = slab(&self.nodes[a as usize], ray.origin, inv, t_min, t_best);
                let tb = slab(&self.nodes[b as usize], ray.origin, inv, t_min, t_best);
                // Push the farther child first so the nearer is visited first.
                match (ta, tb) {
                    (Some(x), Some(y)) => {
                        let ((near, tn), (far, tf)) = if x <= y {
                            ((a, x), (b, y))
                        } else {
                            ((b, y), (a, x))
                        };
                        stack[sp] = far;
                        stack_t[sp] = tf;
                        stack[sp + 1] = near;
                        stack_t[sp + 1] = tn;
                        sp += 2;
                    }
                    (Some(x), None) => {
                        stack[sp] = a;
                        stack_t[sp] = x;
                        sp += 1;
                    }
                    (None, Some(y)) => {
                        stack[sp] = b;
                        stack_t[sp] = y;
                        sp += 1;
                    }
                    (None, None) => {}
                }
            }
        }
        best
    }

    pub fn occluded(&self, tris: &[Triangle], ray: &Ray, t_min: f32, t_max: f32) -> bool {
        let inv = ray.dir.recip();
        let mut stack = [0u32; BVH_STACK];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let node = &self.nodes[stack[sp] as usize];
            if slab(node, ray.origin, inv, t_min, t_max).is_none() {
                continue;
            }
            if node.count > 0 {
                for i in node.left_first..node.left_first + node.count {
                    if crate::ray::intersect_triangle(ray, &tris[i as usize], t_min, t_max)
                        .is_some()
                    {
                        return true;
                    }
                }
            } else {
                stack[sp] = node.left_first;
                stack[sp + 1] = node.left_first + 1;
                sp += 2;
            }
        }
        false
    }
}

/// Entry distance of the ray into the node's box, if it enters before t_max.
fn slab(node: &BvhNode, o: Vec3, inv: Vec3, t_min: f32, t_max: f32) -> Option<f32> {
    let t0 = (Vec3::from(node.min) - o) * inv;
    let t1 = (Vec3::from(node.max) - o) * inv;
    let near = t0.min(t1).max_element().max(t_min);
    let far = t0.max(t1).min_element().min(t_max);
    if near <= far { Some(near) } else { None }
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
            let fast = bvh.intersect(&scene.triangles, &ray, 0.0, f32::INFINITY);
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
            assert_eq!(
                bvh.occluded(&scene.triangles, &ray, 0.0, f32::INFINITY),
                brute.is_some()
            );
        }
        assert!(hits > 10_000);
    }
}
