//! The scene's bounding volume hierarchy over triangles: the binary tree
//! the SAH builder makes ([`binary`]) and the same tree collapsed to four
//! children per node ([`wide`]), which both backends traverse
//! (`shaders/bvh.wgsl` on the GPU).

pub mod binary;
pub mod instances;
pub mod wide;

pub use binary::{BVH_STACK, BvhNode};

use rayon::prelude::*;

use crate::geometry::Geometry;
use crate::ray::{Hit, Ray};
use wide::WideBvh;

#[derive(Clone, Debug)]
pub struct Bvh {
    /// The tree collapsed to four children per node, as both backends
    /// traverse it.
    pub wide: WideBvh,
    /// How many nodes the binary tree had before the collapse (which
    /// frees it).
    pub binary_nodes: usize,
}

impl Bvh {
    /// Builds the tree over `tris` and puts them in the order its leaves
    /// name them (so that the collapse packs each leaf's triangles from
    /// consecutive memory).
    pub fn build_in_order(tris: &mut Geometry) -> Bvh {
        let (nodes, order) = binary::build(tris);
        tris.faces = in_order(&tris.faces, &order);
        drop(order);
        let wide = WideBvh::collapse(&nodes, tris);
        Bvh {
            wide,
            binary_nodes: nodes.len(),
        }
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

/// `items` in the tree's `order` (`items'[k] = items[order[k]]`), gathered
/// on all cores. Each read is independent of the others, where following
/// the permutation's cycles in place chained one cache miss to the next
/// (16% of a 1 M-triangle load, on one core); the copy is one array of
/// 32-byte faces, made after the build has freed its boxes (as large).
pub fn in_order<T: Copy + Send + Sync>(items: &[T], order: &[u32]) -> Vec<T> {
    let mut out = crate::huge_pages::with_capacity(items.len());
    order
        .par_iter()
        .map(|&i| items[i as usize])
        .collect_into_vec(&mut out);
    out
}

#[cfg(test)]
mod tests {
    use crate::io::{LoadOptions, load_scene};
    use crate::ray::Ray;
    use crate::rng::SampleStream;
    use glam::vec3;

    /// The BVH finds exactly the nearest triangle brute force finds, for rays
    /// through the bunny and teapot scene from everywhere.
    #[test]
    fn bvh_matches_brute_force() {
        let scene = load_scene("mirrors-meshes", &LoadOptions::default()).unwrap();
        let bvh = scene.bvh().unwrap();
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
                .triangles()
                .triangles()
                .enumerate()
                .filter_map(|(k, t)| {
                    crate::ray::intersect_triangle(&ray, &t, 0.0, f32::INFINITY).map(|h| (h.0, k))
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
