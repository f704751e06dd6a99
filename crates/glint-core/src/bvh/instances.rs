//! The two-level BVH of instanced meshes: each mesh's triangles are stored
//! once, in its own frame, under its own [`Bvh`] (the bottom level), and a
//! tree over the instances' world boxes (the top level) finds the instances
//! a ray may meet. A ray is taken into an instance's frame
//! ([`Instance::ray_to_object`]) and traverses its mesh's tree there, so
//! memory grows with the unique triangles, not with the instances (the
//! layout of pbrt-v4's `BVHAggregate` over `Transform`ed primitives, and of
//! every GPU ray-tracing API's TLAS/BLAS).
//!
//! The GPU traverses the same trees (`shaders/bvh_instances.wgsl`'s
//! `instances_intersect`), from one node array that [`pack`] lays out.

use super::Bvh;
use super::binary::{Aabb, build_over_boxes};
use super::wide::{GpuWideNode, LEAF, WideBvh, stack_for};
use crate::geometry::Geometry;
use crate::instance::{Instance, affine_apply};
use crate::ray::{Hit, HitKind, Ray};

/// A mesh that instances draw: its triangles are
/// `Scene::triangles()[first .. first + count]`, in its tree's order.
#[derive(Clone, Debug)]
pub struct InstancedMesh {
    pub first: u32,
    pub count: u32,
    pub bvh: Bvh,
}

/// The instanced meshes, their instances (in the top tree's order) and the
/// top tree.
#[derive(Clone, Debug)]
pub struct Instances {
    pub meshes: Vec<InstancedMesh>,
    pub instances: Vec<Instance>,
    pub top: WideBvh,
    /// Each instance's world box: its mesh's vertices where the instance
    /// places them.
    pub boxes: Vec<Aabb>,
}

/// The stack of the top tree's traversal; its depth is that of any tree
/// the builder makes (`BVH_STACK`).
const TOP_STACK: usize = stack_for(super::BVH_STACK);

impl Instances {
    /// The top tree over `instances` of `meshes` (whose triangles are
    /// `triangles[first ..]` each); the instances are reordered as the tree
    /// expects. `None` without an instance.
    pub fn build(
        meshes: Vec<InstancedMesh>,
        instances: Vec<Instance>,
        triangles: &Geometry,
    ) -> Option<Self> {
        if instances.is_empty() {
            return None;
        }
        let points: Vec<Vec<glam::Vec3>> = meshes
            .iter()
            .map(|m| triangles.referenced_positions(m.first as usize..(m.first + m.count) as usize))
            .collect();
        let boxes: Vec<Aabb> = instances
            .iter()
            .map(|i| world_box(i, &points[i.mesh as usize]))
            .collect();
        let (nodes, order) = build_over_boxes(&boxes);
        let top = WideBvh::collapse_boxes(&nodes);
        let instances = order.iter().map(|&k| instances[k as usize]).collect();
        let boxes = order.iter().map(|&k| boxes[k as usize]).collect();
        Some(Self {
            meshes,
            instances,
            top,
            boxes,
        })
    }

    /// The nearest hit in (t_min, t_max) on an instance: the triangle as
    /// its index in the scene's triangles, and the instance.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        self.top
            .nearest_with::<TOP_STACK>(ray, t_min, t_max, |leaf, _, t_max| {
                let [first, count] = self.top.leaf_triangles()[leaf];
                let (mut best, mut t_best) = (None, t_max);
                for k in first..first + count {
                    let inst = &self.instances[k as usize];
                    let mesh = &self.meshes[inst.mesh as usize];
                    if let Some(h) = mesh.bvh.intersect(&inst.ray_to_object(ray), t_min, t_best) {
                        let HitKind::Triangle(local) = h.kind else {
                            unreachable!("a mesh's tree holds triangles")
                        };
                        t_best = h.t;
                        best = Some(Hit {
                            kind: HitKind::Triangle(mesh.first + local),
                            instance: k,
                            ..h
                        });
                    }
                }
                best
            })
    }

    /// Whether some instance blocks the ray in (t_min, t_max).
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.top
            .any_with::<TOP_STACK>(ray, t_min, t_max, |leaf, _| {
                let [first, count] = self.top.leaf_triangles()[leaf];
                (first..first + count).any(|k| {
                    let inst = &self.instances[k as usize];
                    self.meshes[inst.mesh as usize].bvh.occluded(
                        &inst.ray_to_object(ray),
                        t_min,
                        t_max,
                    )
                })
            })
    }

    /// Triangles drawn, counting each instance's mesh once per instance.
    pub fn drawn_triangles(&self) -> u64 {
        self.instances
            .iter()
            .map(|i| u64::from(self.meshes[i.mesh as usize].count))
            .sum()
    }
}

/// The world box of an instance: its mesh's vertices (`points`, each
/// once) through the instance transform (tighter than the transformed
/// corners of the mesh's box).
fn world_box(inst: &Instance, points: &[glam::Vec3]) -> Aabb {
    let mut b = Aabb::EMPTY;
    for &p in points {
        b.grow(affine_apply(&inst.world_from_object, p, 1.0));
    }
    b
}

/// The trees as the GPU reads them, in one node array and one leaf array:
/// the scene's own tree first (so its root is node 0, as without
/// instances), then each mesh's, then the top tree, whose root is
/// `top_root`. Child and leaf indices are moved by each tree's offsets, a
/// mesh's leaves name the scene's triangles (its `first` added), and each
/// instance's `root` is its mesh's root node.
pub struct PackedBvh {
    pub nodes: Vec<GpuWideNode>,
    pub leaves: Vec<[u32; 2]>,
    pub top_root: u32,
    pub instances: Vec<Instance>,
}

/// The depth of the deepest tree a traversal meets: the scene's own, an
/// instanced mesh's or the top tree (what sizes the GPU's stacks).
pub fn deepest_tree(world: Option<&Bvh>, instances: Option<&Instances>) -> usize {
    let own = world.map_or(0, |b| b.wide.depth());
    instances.map_or(own, |i| {
        i.meshes
            .iter()
            .map(|m| m.bvh.wide.depth())
            .fold(own.max(i.top.depth()), usize::max)
    })
}

/// The top tree's root in [`pack`]'s node array: after the scene's own
/// tree and every mesh's.
pub fn top_root(world: Option<&Bvh>, instances: Option<&Instances>) -> u32 {
    let own = world.map_or(0, |b| b.wide.node_count());
    let meshes: usize = instances.map_or(0, |i| {
        i.meshes.iter().map(|m| m.bvh.wide.node_count()).sum()
    });
    (own + meshes) as u32
}

/// Lays out the scene's own tree (`world`) and the instances' trees for
/// the GPU ([`PackedBvh`]).
pub fn pack(world: Option<&Bvh>, instances: Option<&Instances>) -> PackedBvh {
    let mut out = PackedBvh {
        nodes: Vec::new(),
        leaves: Vec::new(),
        top_root: 0,
        instances: Vec::new(),
    };
    let mut append = |tree: &WideBvh, first_triangle: u32| -> u32 {
        let (node0, leaf0) = (out.nodes.len() as u32, out.leaves.len() as u32);
        for mut n in tree.gpu_nodes() {
            for c in &mut n.child {
                if *c == super::wide::EMPTY_CHILD {
                    continue;
                }
                *c = if *c & LEAF != 0 {
                    LEAF | ((*c & !LEAF) + leaf0)
                } else {
                    *c + node0
                };
            }
            out.nodes.push(n);
        }
        out.leaves.extend(
            tree.leaf_triangles()
                .iter()
                .map(|&[first, count]| [first + first_triangle, count]),
        );
        node0
    };
    if let Some(bvh) = world {
        append(&bvh.wide, 0);
    }
    if let Some(inst) = instances {
        let roots: Vec<u32> = inst
            .meshes
            .iter()
            .map(|m| append(&m.bvh.wide, m.first))
            .collect();
        out.top_root = append(&inst.top, 0);
        debug_assert_eq!(out.top_root, top_root(world, instances));
        out.instances = inst
            .instances
            .iter()
            .map(|i| Instance {
                root: roots[i.mesh as usize],
                ..*i
            })
            .collect();
    }
    out
}
