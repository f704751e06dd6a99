//! The CPU's form of the scene's BVH: the same binary tree ([`super::binary`])
//! collapsed to four children per node,
//! and each leaf's triangles packed four to a [`TrianglePacket`], so that
//! one SSE instruction tests a ray against four boxes or four triangles
//! (the layout of Embree's BVH4 and triangle4, Wald et al. 2014, "Embree:
//! a kernel framework for efficient CPU ray tracing").
//!
//! The GPU traverses the same tree (`shaders/bvh.wgsl`): it uploads
//! [`WideBvh::gpu_nodes`] and, for the leaves, the triangle ranges of
//! [`WideBvh::leaf_triangles`], which it tests one by one. The boxes are the
//! binary tree's quantised outward as the GPU stores them
//! ([`GpuWideNode`]), so both traverse the same boxes, and a packet runs
//! [`crate::ray::intersect_triangle`]'s
//! Möller–Trumbore operations in the same order on each lane, so `t` and
//! the barycentrics are bit for bit the scalar test's (`tests` below checks
//! them against brute force), and both backends find the same hits. glam
//! maps `Vec4` to SSE on x86-64 and to plain floats elsewhere.

use bytemuck::{Pod, Zeroable};
use glam::{BVec4A, Vec3, Vec4};

use super::binary::{BVH_STACK, BvhNode};
use crate::geometry::Geometry;
use crate::ray::{Hit, HitKind, NO_INSTANCE, Ray};
use rayon::prelude::*;

/// Marks a [`WideNode::child`] that is a leaf: the rest is its index in
/// [`WideBvh::leaves`].
pub const LEAF: u32 = 1 << 31;

/// A [`GpuWideNode::child`] lane that holds no child.
pub const EMPTY_CHILD: u32 = u32::MAX;

/// Most stack entries a traversal of a tree `depth` nodes deep holds: each
/// node on the way down pushes at most three of its four children (the
/// nearest is visited next; [`WideBvh::occluded`] pushes four but pops
/// one).
pub const fn stack_for(depth: usize) -> usize {
    3 * depth + 1
}

/// Depth up to which a tree is traversed with the short stack (25
/// entries; the Cornell scenes are 3 deep, the real assets up to 13). The
/// stack is zero-filled on every traversal: on the Cornell variant one
/// sized for the deepest tree ([`BVH_STACK`] levels, 97 entries) measured
/// 1.71–1.89 M samples/s, 37 entries 1.78–1.81 M and 25 entries
/// 1.96–2.22 M, alternating runs.
const SHALLOW: usize = 8;

/// Up to four children's boxes, one lane per child (unused lanes are off
/// in `used`).
#[derive(Clone, Copy, Debug)]
struct WideNode {
    min: [Vec4; 3],
    max: [Vec4; 3],
    /// A [`WideBvh::nodes`] index, or [`LEAF`] | a [`WideBvh::leaves`] index.
    child: [u32; 4],
    used: BVec4A,
}

/// A [`WideNode`] as the GPU reads it (`WideNode` in `common.wgsl`): the
/// four children's boxes quantised to a byte a plane on a grid over the
/// node's own box, each plane rounded outward (the compressed wide BVH of
/// Ylitie, Karras & Laine 2017, "Efficient incoherent ray traversal on
/// GPUs through compressed wide BVHs", §3.1). A plane on axis `a` is
/// [`GpuWideNode::planes`]: `origin[a] + 2^(e[a] − 127)·q` for a byte
/// `q`; the step is a power of two, so `step·q` is exact and the plane one
/// rounding from exact, which the quantiser checks in `f32` as the kernel
/// computes it. A decoded box holds its child's, and the CPU's nodes keep
/// the decoded boxes too, so both backends enter the same nodes; 64 bytes
/// where exact boxes take 112. The unused lanes' children are
/// [`EMPTY_CHILD`] instead of a mask. The default is a node with no
/// children, which a traversal leaves at once.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuWideNode {
    /// The node's box's lower corner, where the grid starts.
    pub origin: [f32; 3],
    /// Per axis, the grid step's biased exponent `e`, a byte an axis (x
    /// lowest); 0 is a step of 0 (every child flat at `origin` there).
    pub exponents: u32,
    pub child: [u32; 4],
    /// Per axis (x, y, z; the fourth unused), each lane's lower plane's
    /// `q`, a byte a lane (lane 0 lowest).
    pub lo: [u32; 4],
    /// The upper planes', as `lo`.
    pub hi: [u32; 4],
}

impl Default for GpuWideNode {
    fn default() -> Self {
        GpuWideNode {
            origin: [0.0; 3],
            exponents: 0,
            child: [EMPTY_CHILD; 4],
            lo: [0; 4],
            hi: [0; 4],
        }
    }
}

impl GpuWideNode {
    /// Writes its decoded boxes into `node`'s used lanes: the CPU traverses
    /// the boxes the GPU does, so both enter the same nodes (and find a
    /// hit on a box's face that an exact box's slab test may round away).
    fn decode_into(&self, node: &mut WideNode) {
        for a in 0..3 {
            let (lo, hi) = (self.planes(a, self.lo[a]), self.planes(a, self.hi[a]));
            for l in (0..4).filter(|&l| node.used.test(l)) {
                node.min[a][l] = lo[l];
                node.max[a][l] = hi[l];
            }
        }
    }

    /// The grid step of biased exponent `e`: `2^(e − 127)`, 0 for `e = 0`.
    fn step(e: u32) -> f32 {
        f32::from_bits(e << 23)
    }

    /// The four lanes' planes on axis `a` whose bytes are `q` (`lo[a]` or
    /// `hi[a]`): `origin[a] + step·q` (`wide_node_planes` in bvh.wgsl).
    pub fn planes(&self, a: usize, q: u32) -> [f32; 4] {
        let step = Self::step((self.exponents >> (8 * a)) & 255);
        [0, 8, 16, 24].map(|shift| self.origin[a] + step * ((q >> shift) & 255) as f32)
    }

    /// `node` quantised: per axis, the smallest step whose 255th plane
    /// reaches the node's box, then each lane's lower plane the highest at
    /// or below its box, the upper the lowest at or above, checked as
    /// [`Self::planes`] computes them. The planes' own boxes quantise to
    /// the same bytes (the lowest plane is `origin`, the highest needs the
    /// same step): the CPU keeps the decoded boxes, and the GPU's node is
    /// made from them again.
    fn quantise(node: &WideNode) -> GpuWideNode {
        let mut out = GpuWideNode::default();
        if !node.used.any() {
            return out;
        }
        let (zero, one, last) = (Vec4::ZERO, Vec4::ONE, Vec4::splat(255.0));
        for a in 0..3 {
            let (min, max) = (node.min[a], node.max[a]);
            let lo = Vec4::select(node.used, min, Vec4::INFINITY).min_element();
            let hi = Vec4::select(node.used, max, Vec4::NEG_INFINITY).max_element();
            out.origin[a] = lo;
            let reach = |e: u32| lo + Self::step(e) * 255.0;
            let mut e = 0;
            if hi > lo {
                // The exponent of (hi − lo)/255 rounded up to a power of
                // two, then the smallest that reaches `hi` as the kernel
                // computes the plane.
                let x = ((hi - lo) * (1.0 / 255.0)).to_bits();
                e = ((x >> 23) + u32::from(x & 0x7f_ffff != 0)).clamp(1, 254);
                while e > 1 && reach(e - 1) >= hi {
                    e -= 1;
                }
                while e < 254 && reach(e) < hi {
                    e += 1;
                }
            }
            out.exponents |= e << (8 * a);
            if e == 0 {
                // Every lane flat at `origin`: all bytes 0.
                continue;
            }
            let step = Vec4::splat(Self::step(e));
            let plane = |q: Vec4| Vec4::splat(lo) + step * q;
            // 1/step, exact (a power of two): each byte's first guess,
            // which the loops make the tightest on every lane at once.
            let inv_step = 1.0 / Self::step(e);
            let at = |x: Vec4| (x - Vec4::splat(lo)) * inv_step;
            let mut q_lo = at(min).floor().clamp(zero, last);
            let mut q_hi = at(max).ceil().clamp(zero, last);
            let step_where = |m: BVec4A| Vec4::select(m, one, zero);
            loop {
                let down = plane(q_lo).cmpgt(min) & q_lo.cmpgt(zero);
                let up = plane(q_lo + one).cmple(min) & q_lo.cmplt(last);
                if !(down | up).any() {
                    break;
                }
                q_lo += step_where(up) - step_where(down);
            }
            loop {
                let up = plane(q_hi).cmplt(max) & q_hi.cmplt(last);
                let down = plane(q_hi - one).cmpge(max) & q_hi.cmpgt(zero);
                if !(down | up).any() {
                    break;
                }
                q_hi += step_where(up) - step_where(down);
            }
            debug_assert!((!node.used | (plane(q_lo).cmple(min) & plane(q_hi).cmpge(max))).all());
            let bytes = |q: Vec4| {
                let q = Vec4::select(node.used, q, zero).to_array();
                (0..4).fold(0, |w, l| w | (q[l] as u32) << (8 * l))
            };
            out.lo[a] = bytes(q_lo);
            out.hi[a] = bytes(q_hi);
        }
        for l in (0..4).filter(|&l| node.used.test(l)) {
            out.child[l] = node.child[l];
        }
        out
    }
}

/// Four triangles' Möller–Trumbore inputs, one lane each, as the scalar
/// test computes them: `p0`, `e1 = p1 − p0`, `e2 = p2 − p0`, per axis.
/// Unused lanes have zero edges, which the determinant test rejects.
#[derive(Clone, Copy, Debug)]
struct TrianglePacket {
    p0: [Vec4; 3],
    e1: [Vec4; 3],
    e2: [Vec4; 3],
    /// Each lane's triangle index (in BVH order), `u32::MAX` if unused.
    index: [u32; 4],
}

#[derive(Clone, Debug, Default)]
pub struct WideBvh {
    nodes: Vec<WideNode>,
    /// Nodes on the longest path from the root (≤ the binary tree's).
    depth: usize,
    /// Per leaf: its first packet and how many.
    leaves: Vec<[u32; 2]>,
    /// Per leaf: its first triangle (in BVH order) and how many.
    leaf_triangles: Vec<[u32; 2]>,
    packets: Vec<TrianglePacket>,
}

/// The ray in the form every box and triangle test reads: each component
/// of its origin, direction and inverse direction splatted to four lanes.
pub(crate) struct Ray4 {
    o: [Vec4; 3],
    d: [Vec4; 3],
    inv: [Vec4; 3],
}

impl Ray4 {
    fn new(ray: &Ray) -> Self {
        let inv = ray.dir.recip();
        let splat = |v: Vec3| [Vec4::splat(v.x), Vec4::splat(v.y), Vec4::splat(v.z)];
        Ray4 {
            o: splat(ray.origin),
            d: splat(ray.dir),
            inv: splat(inv),
        }
    }
}

/// `a × b` on four lanes, in glam's `Vec3::cross` order of operations.
fn cross4(a: &[Vec4; 3], b: &[Vec4; 3]) -> [Vec4; 3] {
    [
        a[1] * b[2] - b[1] * a[2],
        a[2] * b[0] - b[2] * a[0],
        a[0] * b[1] - b[0] * a[1],
    ]
}

/// `a · b` on four lanes, in glam's `Vec3::dot` order.
fn dot4(a: &[Vec4; 3], b: &[Vec4; 3]) -> Vec4 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl WideNode {
    /// The slab test ([`crate::bvh`]'s) on the four children: each lane's
    /// entry distance, and which lanes the ray enters within (t_min, t_max).
    fn enter(&self, r: &Ray4, t_min: f32, t_max: f32) -> (Vec4, u32) {
        let mut near = Vec4::splat(t_min);
        let mut far = Vec4::splat(t_max);
        for a in 0..3 {
            let t0 = (self.min[a] - r.o[a]) * r.inv[a];
            let t1 = (self.max[a] - r.o[a]) * r.inv[a];
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        (near, (near.cmple(far) & self.used).bitmask())
    }
}

impl TrianglePacket {
    /// [`crate::ray::intersect_triangle`] on four lanes: which lanes hit
    /// within (t_min, t_max), with their t, b1 and b2.
    fn intersect(&self, r: &Ray4, t_min: f32, t_max: f32) -> (u32, Vec4, Vec4, Vec4) {
        let pv = cross4(&r.d, &self.e2);
        let det = dot4(&self.e1, &pv);
        let inv = Vec4::ONE / det;
        let tv = [
            r.o[0] - self.p0[0],
            r.o[1] - self.p0[1],
            r.o[2] - self.p0[2],
        ];
        let b1 = dot4(&tv, &pv) * inv;
        let qv = cross4(&tv, &self.e1);
        let b2 = dot4(&r.d, &qv) * inv;
        let t = dot4(&self.e2, &qv) * inv;
        // Every comparison is false for a NaN lane, as in the scalar test.
        let hit = det.abs().cmpge(Vec4::splat(1e-20))
            & b1.cmpge(Vec4::ZERO)
            & b1.cmple(Vec4::ONE)
            & b2.cmpge(Vec4::ZERO)
            & (b1 + b2).cmple(Vec4::ONE)
            & t.cmpgt(Vec4::splat(t_min))
            & t.cmplt(Vec4::splat(t_max));
        (hit.bitmask(), t, b1, b2)
    }
}

impl WideBvh {
    /// Collapses the binary tree `nodes`, built over `tris` and with
    /// `tris` put in its leaf order ([`crate::bvh::Bvh::build_in_order`]), so that each node
    /// takes the children of its largest-area interior children until it
    /// has four (the collapse of Wald et al. 2008, "Getting rid of
    /// packets"). Hits name triangles by their place in `tris`.
    pub fn collapse(nodes: &[BvhNode], tris: &Geometry) -> WideBvh {
        Self::collapse_over(nodes, Some(tris))
    }

    /// [`Self::collapse`] of a tree over boxes that are not triangles (the
    /// instances of [`crate::bvh::instances`]): a leaf is its range of the
    /// leaf order alone, in both [`Self::leaf_triangles`] and the leaves a
    /// traversal's `leaf` callback is given.
    pub fn collapse_boxes(nodes: &[BvhNode]) -> WideBvh {
        Self::collapse_over(nodes, None)
    }

    fn collapse_over(nodes: &[BvhNode], tris: Option<&Geometry>) -> WideBvh {
        let mut w = WideBvh::default();
        let leaves = nodes.iter().filter(|n| n.count > 0).count();
        w.leaf_triangles.reserve(leaves);
        w.nodes = crate::huge_pages::with_capacity(nodes.len() / 2);
        if !nodes.is_empty() {
            w.emit(nodes, 0, 1);
        }
        w.nodes
            .par_iter_mut()
            .for_each(|n| GpuWideNode::quantise(n).decode_into(n));
        match tris {
            Some(tris) => w.pack_leaves(tris),
            None => w.leaves.clone_from(&w.leaf_triangles),
        }
        assert!(
            w.depth < BVH_STACK,
            "the builder caps the binary tree's depth"
        );
        w
    }

    /// Emits the wide node holding binary node `n`'s children (or `n`
    /// itself, at the root of a tree that is one leaf) at `depth` (1 at
    /// the root); returns its index.
    fn emit(&mut self, nodes: &[BvhNode], n: usize, depth: usize) -> u32 {
        self.depth = self.depth.max(depth);
        let area = |i: usize| nodes[i].surface_area();
        let interior = |i: usize| nodes[i].count == 0;
        let mut kids: Vec<usize> = if interior(n) {
            let l = nodes[n].left_first as usize;
            vec![l, l + 1]
        } else {
            debug_assert_eq!(depth, 1);
            vec![n]
        };
        while kids.len() < 4 {
            let Some(k) = (0..kids.len())
                .filter(|&k| interior(kids[k]))
                .max_by(|&a, &b| area(kids[a]).total_cmp(&area(kids[b])))
            else {
                break;
            };
            let l = nodes[kids[k]].left_first as usize;
            kids[k] = l;
            kids.insert(k + 1, l + 1);
        }
        let mut node = WideNode {
            min: [Vec4::ZERO; 3],
            max: [Vec4::ZERO; 3],
            child: [0; 4],
            used: BVec4A::from_array([0, 1, 2, 3].map(|lane| lane < kids.len())),
        };
        // Its place comes before its children's; it is written once they are.
        let index = self.nodes.len();
        self.nodes.push(node);
        for (lane, &k) in kids.iter().enumerate() {
            for a in 0..3 {
                node.min[a][lane] = nodes[k].min[a];
                node.max[a][lane] = nodes[k].max[a];
            }
            node.child[lane] = if interior(k) {
                self.emit(nodes, k, depth + 1)
            } else {
                self.leaf_triangles
                    .push([nodes[k].left_first, nodes[k].count]);
                LEAF | (self.leaf_triangles.len() as u32 - 1)
            };
        }
        self.nodes[index] = node;
        index as u32
    }

    /// Packs each leaf's triangles four to a packet, the leaves' packets
    /// in leaf order (in parallel: each packet is one leaf's range).
    fn pack_leaves(&mut self, tris: &Geometry) {
        let mut ranges = Vec::new();
        self.leaves.reserve(self.leaf_triangles.len());
        for &[first, count] in &self.leaf_triangles {
            self.leaves.push([ranges.len() as u32, count.div_ceil(4)]);
            ranges.extend(
                (first..first + count)
                    .step_by(4)
                    .map(|start| start..(start + 4).min(first + count)),
            );
        }
        self.packets = crate::huge_pages::with_capacity(ranges.len());
        ranges
            .into_par_iter()
            .map(|range| {
                let mut p = TrianglePacket {
                    p0: [Vec4::ZERO; 3],
                    e1: [Vec4::ZERO; 3],
                    e2: [Vec4::ZERO; 3],
                    index: [u32::MAX; 4],
                };
                for (lane, i) in range.enumerate() {
                    let [p0, p1, p2] = tris.positions(i as usize);
                    let (e1, e2) = (p1 - p0, p2 - p0);
                    for a in 0..3 {
                        p.p0[a][lane] = p0[a];
                        p.e1[a][lane] = e1[a];
                        p.e2[a][lane] = e2[a];
                    }
                    p.index[lane] = i;
                }
                p
            })
            .collect_into_vec(&mut self.packets);
    }

    /// Nodes on the longest path from the root: a traversal's stack needs
    /// [`stack_for`] of it.
    pub fn depth(&self) -> usize {
        self.depth
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The bytes its arrays hold: nodes, leaf ranges and packets.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * size_of::<WideNode>()
            + (self.leaves.len() + self.leaf_triangles.len()) * size_of::<[u32; 2]>()
            + self.packets.len() * size_of::<TrianglePacket>()
    }

    /// The nodes as the GPU reads them, root first.
    pub fn gpu_nodes(&self) -> Vec<GpuWideNode> {
        self.nodes.par_iter().map(GpuWideNode::quantise).collect()
    }

    /// Per leaf (the [`LEAF`] children's index), as the GPU reads it: its
    /// first triangle (in BVH order) and how many, the triangles its
    /// packets hold.
    pub fn leaf_triangles(&self) -> &[[u32; 2]] {
        &self.leaf_triangles
    }

    /// The nearest triangle hit in (t_min, t_max): nodes are visited
    /// nearest child first, and a node whose entry lies beyond the
    /// nearest hit found since it was pushed is skipped.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        if self.depth <= SHALLOW {
            self.intersect_with::<{ stack_for(SHALLOW) }>(ray, t_min, t_max)
        } else {
            self.intersect_with::<{ stack_for(BVH_STACK) }>(ray, t_min, t_max)
        }
    }

    /// [`Self::intersect`] with an `N`-entry stack (≥ `stack_for(depth)`).
    fn intersect_with<const N: usize>(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        self.nearest_with::<N>(ray, t_min, t_max, |leaf, r, t_max| {
            let [first, count] = self.leaves[leaf];
            let (mut best, mut t_best) = (None, t_max);
            for p in &self.packets[first as usize..(first + count) as usize] {
                let (mut mask, t, b1, b2) = p.intersect(r, t_min, t_best);
                while mask != 0 {
                    let lane = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    if t[lane] < t_best {
                        t_best = t[lane];
                        best = Some(Hit {
                            t: t[lane],
                            kind: HitKind::Triangle(p.index[lane]),
                            b1: b1[lane],
                            b2: b2[lane],
                            instance: NO_INSTANCE,
                        });
                    }
                }
            }
            best
        })
    }

    /// The traversal of [`Self::intersect`], whatever the leaves hold:
    /// `leaf(leaf index, the ray's lanes, t_best)` gives the nearest hit in
    /// the leaf nearer than `t_best`. Nodes are visited nearest child
    /// first, and a node whose entry lies beyond the nearest hit found
    /// since it was pushed is skipped.
    pub(crate) fn nearest_with<const N: usize>(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        mut leaf: impl FnMut(usize, &Ray4, f32) -> Option<Hit>,
    ) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let r = Ray4::new(ray);
        let mut best = None;
        let mut t_best = t_max;
        let mut stack = [(0u32, 0f32); N];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let (mut item, t_enter) = stack[sp];
            if t_enter > t_best {
                continue;
            }
            loop {
                if item & LEAF != 0 {
                    if let Some(h) = leaf((item & !LEAF) as usize, &r, t_best) {
                        t_best = h.t;
                        best = Some(h);
                    }
                    break;
                }
                let node = &self.nodes[item as usize];
                let (near, mut mask) = node.enter(&r, t_min, t_best);
                if mask == 0 {
                    break;
                }
                // The nearest child is visited next; the others are pushed
                // farthest first, so that they are popped nearest first.
                let mut hits = [(0u32, 0f32); 4];
                let mut n = 0;
                while mask != 0 {
                    let lane = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let mut k = n;
                    while k > 0 && hits[k - 1].1 < near[lane] {
                        hits[k] = hits[k - 1];
                        k -= 1;
                    }
                    hits[k] = (node.child[lane], near[lane]);
                    n += 1;
                }
                for &h in &hits[..n - 1] {
                    stack[sp] = h;
                    sp += 1;
                }
                item = hits[n - 1].0;
            }
        }
        best
    }

    /// Whether any triangle lies along the ray in (t_min, t_max).
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        if self.depth <= SHALLOW {
            self.occluded_with::<{ stack_for(SHALLOW) }>(ray, t_min, t_max)
        } else {
            self.occluded_with::<{ stack_for(BVH_STACK) }>(ray, t_min, t_max)
        }
    }

    /// [`Self::occluded`] with an `N`-entry stack (≥ `stack_for(depth)`).
    fn occluded_with<const N: usize>(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.any_with::<N>(ray, t_min, t_max, |leaf, r| {
            let [first, count] = self.leaves[leaf];
            self.packets[first as usize..(first + count) as usize]
                .iter()
                .any(|p| p.intersect(r, t_min, t_max).0 != 0)
        })
    }

    /// The traversal of [`Self::occluded`], whatever the leaves hold:
    /// `leaf(leaf index, the ray's lanes)` says whether something in the
    /// leaf blocks the ray.
    pub(crate) fn any_with<const N: usize>(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        mut leaf: impl FnMut(usize, &Ray4) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let r = Ray4::new(ray);
        let mut stack = [0u32; N];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let item = stack[sp];
            if item & LEAF != 0 {
                if leaf((item & !LEAF) as usize, &r) {
                    return true;
                }
                continue;
            }
            let node = &self.nodes[item as usize];
            let mut mask = node.enter(&r, t_min, t_max).1;
            while mask != 0 {
                let lane = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                stack[sp] = node.child[lane];
                sp += 1;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec3, vec3};

    use super::{EMPTY_CHILD, LEAF, SHALLOW, WideBvh};
    use crate::bvh::{Bvh, binary};
    use crate::geometry::{Geometry, Triangle};
    use crate::ray::{HitKind, Ray, intersect_triangle};
    use crate::rng::SampleStream;

    fn point(r: &mut SampleStream, scale: f32) -> Vec3 {
        scale * vec3(r.next_f32(), r.next_f32(), r.next_f32()) - Vec3::splat(0.5 * scale)
    }

    /// Random rays through the soup find bit for bit the nearest hit and
    /// barycentrics of brute force over the scalar Möller–Trumbore test,
    /// and the same occlusion; returns how many hit and the tree's depth.
    fn matches_brute_force(tris: &[Triangle], rays: u32) -> (u32, usize) {
        let mut geometry = Geometry::from_triangles(tris);
        let bvh = Bvh::build_in_order(&mut geometry).wide;
        let tris: Vec<Triangle> = geometry.triangles().collect();
        let mut hits = 0;
        for i in 0..rays {
            let mut r = SampleStream::new(3, i, 0);
            let o = point(&mut r, 4.0);
            let mut ray = Ray {
                origin: o,
                dir: (point(&mut r, 1.0) - o).normalize(),
            };
            if i == 0 {
                // Through the origin, where a node's unused lanes keep
                // their zero boxes: entered at the same t on every axis.
                ray = Ray {
                    origin: Vec3::splat(-1.0),
                    dir: Vec3::ONE.normalize(),
                };
            }
            let t_max = if i % 2 == 0 { f32::INFINITY } else { 2.0 };
            let brute = (0..tris.len())
                .filter_map(|k| intersect_triangle(&ray, &tris[k], 0.0, t_max).map(|h| (h, k)))
                .min_by(|a, b| a.0.0.total_cmp(&b.0.0));
            let wide = bvh.intersect(&ray, 0.0, t_max);
            match (brute, wide) {
                (Some(((t, b1, b2), k)), Some(h)) => {
                    assert_eq!(h.kind, HitKind::Triangle(k as u32), "ray {i}");
                    assert_eq!((h.t, h.b1, h.b2), (t, b1, b2), "ray {i}");
                    hits += 1;
                }
                (None, None) => {}
                (b, w) => panic!("ray {i}: brute {b:?} vs wide {w:?}"),
            }
            assert_eq!(bvh.occluded(&ray, 0.0, t_max), brute.is_some(), "ray {i}");
        }
        gpu_form_is_the_tree(&bvh, tris.len());
        (hits, bvh.depth)
    }

    /// What the GPU reads names the same tree: each used lane's child,
    /// [`EMPTY_CHILD`] in the others, and leaf ranges that hold their
    /// packets' triangles and cover every triangle once.
    fn gpu_form_is_the_tree(bvh: &WideBvh, triangles: usize) {
        let ranges = bvh.leaf_triangles();
        assert_eq!(ranges.len(), bvh.leaves.len());
        for (node, gpu) in bvh.nodes.iter().zip(bvh.gpu_nodes()) {
            for lane in 0..4 {
                if !node.used.test(lane) {
                    assert_eq!(gpu.child[lane], EMPTY_CHILD);
                    continue;
                }
                for a in 0..3 {
                    assert_eq!(gpu.planes(a, gpu.lo[a])[lane], node.min[a][lane]);
                    assert_eq!(gpu.planes(a, gpu.hi[a])[lane], node.max[a][lane]);
                }
                let child = gpu.child[lane];
                assert_eq!(child, node.child[lane]);
                if child & LEAF != 0 {
                    assert!(((child & !LEAF) as usize) < ranges.len());
                } else {
                    assert!((child as usize) < bvh.nodes.len());
                }
            }
        }
        let mut covered = vec![0; triangles];
        for (&[first, count], &[p, packets]) in ranges.iter().zip(&bvh.leaves) {
            let held: Vec<u32> = bvh.packets[p as usize..(p + packets) as usize]
                .iter()
                .flat_map(|p| p.index)
                .filter(|&i| i != u32::MAX)
                .collect();
            assert_eq!(held, (first..first + count).collect::<Vec<_>>());
            for i in held {
                covered[i as usize] += 1;
            }
        }
        assert!(covered.iter().all(|&c| c == 1), "{covered:?}");
    }

    /// The GPU's quantised box of `lane` holds the exact box, each plane
    /// within one grid step of it (and an ulp of the rounding): the
    /// tightest planes on the grid, which a quantiser that rounds a step
    /// too far, or inward, fails.
    fn holds_tightly(node: &super::WideNode, gpu: &super::GpuWideNode, lane: usize) {
        for a in 0..3 {
            let (lo, hi) = (
                gpu.planes(a, gpu.lo[a])[lane],
                gpu.planes(a, gpu.hi[a])[lane],
            );
            let (min, max) = (node.min[a][lane], node.max[a][lane]);
            assert!(
                lo <= min && hi >= max,
                "axis {a}: [{lo}, {hi}] misses [{min}, {max}]"
            );
            let step = super::GpuWideNode::step((gpu.exponents >> (8 * a)) & 255);
            let slack = |x: f32| step + 2.0 * (x.abs() * f32::EPSILON);
            assert!(
                min - lo <= slack(min) && hi - max <= slack(max),
                "axis {a}: [{lo}, {hi}] loose around [{min}, {max}] (step {step})"
            );
        }
    }

    /// Random nodes' quantised boxes hold their boxes tightly, and the
    /// decoded boxes quantise to the same node (what the CPU keeps is what
    /// the GPU reads): one to four lanes, boxes of every size from flat to
    /// the node's, near the origin and at 10⁴ with extents of a few ulps.
    #[test]
    fn quantised_boxes_hold_their_boxes_tightly() {
        use super::{GpuWideNode, WideNode};
        use glam::{BVec4A, Vec4};
        for i in 0..4000u32 {
            let mut r = SampleStream::new(17, i, 0);
            let mut next = || r.next_f32();
            let lanes = 1 + (i % 4) as usize;
            let (offset, scale) = match i % 5 {
                0 => (1.0e4, 1.0e-3),
                1 => (-3.0, 0.0),
                _ => (10.0 * next() - 5.0, 10.0 * next()),
            };
            let mut node = WideNode {
                min: [Vec4::ZERO; 3],
                max: [Vec4::ZERO; 3],
                child: [0, 1, 2, 3],
                used: BVec4A::from_array([0, 1, 2, 3].map(|l| l < lanes)),
            };
            for a in 0..3 {
                for l in 0..lanes {
                    let lo = offset + scale * next();
                    node.min[a][l] = lo;
                    node.max[a][l] = if next() < 0.2 {
                        lo
                    } else {
                        lo + scale * next()
                    };
                }
            }
            let gpu = GpuWideNode::quantise(&node);
            for l in 0..lanes {
                holds_tightly(&node, &gpu, l);
            }
            let mut decoded = node;
            gpu.decode_into(&mut decoded);
            assert_eq!(GpuWideNode::quantise(&decoded), gpu, "node {i}");
        }
    }

    /// The grid's step is the smallest power of two whose 255 steps span
    /// the node: halved, its last plane falls short of the node's box.
    #[test]
    fn quantised_nodes_use_the_finest_grid() {
        let mut geometry = Geometry::from_triangles(&soup(3000, 5, 0.3, 20.0));
        let bvh = Bvh::build_in_order(&mut geometry).wide;
        let mut finest = 0;
        for (node, gpu) in bvh.nodes.iter().zip(bvh.gpu_nodes()) {
            for a in 0..3 {
                let e = (gpu.exponents >> (8 * a)) & 255;
                let hi = (0..4)
                    .filter(|&l| node.used.test(l))
                    .map(|l| node.max[a][l])
                    .fold(f32::NEG_INFINITY, f32::max);
                let reach = |e: u32| gpu.origin[a] + super::GpuWideNode::step(e) * 255.0;
                assert!(reach(e) >= hi);
                assert!(
                    e <= 1 || reach(e - 1) < hi,
                    "axis {a}: exponent {e} not the finest"
                );
                finest += usize::from(e > 1);
            }
        }
        assert!(
            finest > 3 * bvh.nodes.len() / 2,
            "{finest} axes of {} nodes",
            bvh.nodes.len()
        );
    }

    fn soup(n: u32, seed: u32, scale: f32, spread: f32) -> Vec<Triangle> {
        (0..n)
            .map(|i| {
                let mut r = SampleStream::new(seed, i, 0);
                let c = point(&mut r, spread);
                let p = [
                    c + point(&mut r, scale),
                    c + point(&mut r, scale),
                    c + point(&mut r, scale),
                ];
                Triangle::new(p, None, 0, false)
            })
            .collect()
    }

    /// `n` triangles through corners of the cube [−½, ½]³ that span it on
    /// every axis: their boxes and centroids coincide, so no split helps.
    fn same_box(n: usize) -> Vec<Triangle> {
        let corner =
            |c: usize| vec3((c & 1) as f32, ((c >> 1) & 1) as f32, ((c >> 2) & 1) as f32) - 0.5;
        let mut tris = Vec::new();
        for a in 0..8 {
            for b in a + 1..8 {
                for c in b + 1..8 {
                    if a & b & c == 0 && (a | b | c) == 7 && tris.len() < n {
                        let p = [corner(a), corner(b), corner(c)];
                        tris.push(Triangle::new(p, None, 0, false));
                    }
                }
            }
        }
        assert_eq!(tris.len(), n);
        tris
    }

    /// `n` clusters of four triangles, each cluster 0.8 times the size of
    /// the previous and as much closer to x = −½: the heuristic peels
    /// them off one at a time, into a deep, unbalanced tree.
    fn receding(n: u32) -> Vec<Triangle> {
        let mut tris = Vec::new();
        for k in 0..n {
            let scale = 0.8f32.powi(k as i32);
            let c = vec3(scale - 0.5, 0.0, 0.0);
            for j in 0..4 {
                let mut r = SampleStream::new(5, k * 4 + j, 0);
                let p = [0, 1, 2].map(|_| c + point(&mut r, 0.5 * scale));
                tris.push(Triangle::new(p, None, 0, false));
            }
        }
        tris
    }

    /// A tree that is one leaf (three triangles), one whose leaves hold
    /// more than a packet (nine triangles with one box, which the binned
    /// area heuristic cannot split: three packets, the last one
    /// partly empty), a balanced one (2000 small triangles) and an unbalanced
    /// one deeper than the short stack's bound.
    #[test]
    fn the_wide_traversal_finds_the_scalar_hits() {
        let one_leaf = soup(3, 1, 1.0, 0.1);
        assert_eq!(
            binary::build(&Geometry::from_triangles(&one_leaf)).0.len(),
            1
        );
        assert!(matches_brute_force(&one_leaf, 4000).0 > 400);

        let overlapping = same_box(9);
        let (nodes, _) = binary::build(&Geometry::from_triangles(&overlapping));
        assert!(nodes.iter().any(|n| n.count > 4), "{nodes:?}");
        assert!(matches_brute_force(&overlapping, 4000).0 > 400);

        // Both stacks: a tree within the short one's depth and one beyond.
        let shallow = soup(2000, 3, 0.1, 1.0);
        let (hits, depth) = matches_brute_force(&shallow, 4000);
        assert!(
            hits > 400 && depth > 3 && depth <= SHALLOW,
            "{hits} {depth}"
        );
        let deep = receding(40);
        let (hits, depth) = matches_brute_force(&deep, 4000);
        assert!(hits > 100 && depth > SHALLOW, "{hits} {depth}");
    }
}
