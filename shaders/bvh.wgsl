// Mirror of glint-core::bvh::wide: the scene's BVH collapsed to four
// children per node, as the CPU builds it, its boxes quantised
// (WideBvh::gpu_nodes). Each lane
// runs one ray and tests a node's four boxes as vec4 operations in the
// CPU's order. A leaf is a range of triangles (WideBvh::leaf_triangles),
// tested one by one with ray.wgsl's intersect_triangle, whose operations
// the CPU's four-triangle packets run on each lane: both backends find the
// same nearest hit, with the same t and barycentrics (equal-t ties aside:
// the children are ordered here by a sorting network, not the CPU's
// insertion sort, which needs a private array). The CPU's packets and its
// insertion sort measured slower than the binary tree together: on
// lavapipe, which loads storage buffers lane by lane, one loop per load
// instruction (pathtrace_bindings.wgsl), a packet is 10 loads for up to
// four triangles, a triangle 3. Against the binary tree this traversal
// measured +21 to +24% samples/s on the Cornell variant (4 alternating
// runs, 256 spp) and +17 to +25% on mirrors-meshes (3 runs, 64 spp).
//
// WIDE_STACK is the scene's `bvh::wide::stack_for(depth)`, written into the
// source by glint-gpu (shader::pathtrace_source_for): WGSL zero-fills a
// function's private array on every call, so the stack is no deeper than
// the tree needs.

// Ray4: the ray's origin and inverse direction, each axis splatted to
// four lanes (the CPU's also splats the direction, for its packets).
struct Ray4 {
    o: array<vec4<f32>, 3>,
    inv: array<vec4<f32>, 3>,
}

fn ray4(ray: Ray) -> Ray4 {
    let inv = vec3<f32>(1.0) / ray.dir;
    return Ray4(
        array<vec4<f32>, 3>(vec4<f32>(ray.origin.x), vec4<f32>(ray.origin.y), vec4<f32>(ray.origin.z)),
        array<vec4<f32>, 3>(vec4<f32>(inv.x), vec4<f32>(inv.y), vec4<f32>(inv.z)));
}

// One bit per true lane, lane 0 lowest (glam's BVec4A::bitmask).
fn lane_bits(b: vec4<bool>) -> u32 {
    return select(0u, 1u, b.x) | select(0u, 2u, b.y) | select(0u, 4u, b.z) | select(0u, 8u, b.w);
}

struct Entry {
    near: vec4<f32>,
    entered: vec4<bool>,
}

// GpuWideNode::planes: the four lanes' planes whose bytes are `q`,
// `origin + 2^(e − 127)·q` (a step of 0 for e = 0); `step·q` is exact, so
// each is one rounding from exact, as the CPU's quantiser checked it.
fn wide_node_planes(origin: f32, e: u32, q: u32) -> vec4<f32> {
    let step = bitcast<f32>(e << 23u);
    let bytes = (vec4<u32>(q) >> vec4<u32>(0u, 8u, 16u, 24u)) & vec4<u32>(255u);
    return vec4<f32>(origin) + step * vec4<f32>(bytes);
}

// WideNode::enter: the slab test on the four children's quantised boxes
// (which hold the CPU's exact ones), each lane's entry distance and which
// lanes the ray enters within (t_min, t_max).
fn wide_node_enter(node: WideNode, r: Ray4, t_min: f32, t_max: f32) -> Entry {
    var near = vec4<f32>(t_min);
    var far = vec4<f32>(t_max);
    for (var a = 0u; a < 3u; a = a + 1u) {
        let e = (node.exponents >> (8u * a)) & 255u;
        let t0 = (wide_node_planes(node.origin[a], e, node.lo[a]) - r.o[a]) * r.inv[a];
        let t1 = (wide_node_planes(node.origin[a], e, node.hi[a]) - r.o[a]) * r.inv[a];
        near = max(near, min(t0, t1));
        far = min(far, max(t0, t1));
    }
    return Entry(near, (near <= far) & (node.child != vec4<u32>(EMPTY_CHILD)));
}

// A compare-exchange of a sorting network: `a` ends up the farther of two
// (child, entry distance's bits).
fn farther_first(a: ptr<function, vec2<u32>>, b: ptr<function, vec2<u32>>) {
    if (bitcast<f32>((*a).y) < bitcast<f32>((*b).y)) {
        let t = *a;
        *a = *b;
        *b = t;
    }
}

// WideBvh::intersect: the nearest triangle hit in (t_min, t_max_in), or
// `best_in`. Nodes are visited nearest child first, and a node whose entry
// lies beyond the nearest hit found since it was pushed is skipped. A
// stack entry is (node or LEAF | leaf, entry distance's bits).
fn bvh_intersect(ray: Ray, t_min: f32, t_max_in: f32, best_in: Hit) -> Hit {
    return bvh_intersect_from(0u, ray, t_min, t_max_in, best_in);
}

// bvh_intersect of the tree whose root is node `root` (an instanced
// mesh's, bvh_instances.wgsl; the scene's own tree is at 0).
fn bvh_intersect_from(root: u32, ray: Ray, t_min: f32, t_max_in: f32, best_in: Hit) -> Hit {
    var best = best_in;
    var t_best = t_max_in;
    let r = ray4(ray);
    var stack: array<vec2<u32>, WIDE_STACK>;
    stack[0] = vec2<u32>(root, 0u);
    var sp = 1u;
    while (sp > 0u) {
        sp = sp - 1u;
        let top = stack[sp];
        if (bitcast<f32>(top.y) > t_best) {
            continue;
        }
        var item = top.x;
        loop {
            if ((item & LEAF) != 0u) {
                let leaf = wide_leaves[item & ~LEAF];
                for (var i = leaf.x; i < leaf.x + leaf.y; i = i + 1u) {
                    let h = intersect_triangle(ray, triangle(i), t_min, t_best);
                    if (h.x >= 0.0) {
                        t_best = h.x;
                        best = Hit(h.x, 2u, i, h.y, h.z, NO_INSTANCE);
                    }
                }
                break;
            }
            let node = wide_nodes[item];
            let e = wide_node_enter(node, r, t_min, t_best);
            let n = countOneBits(lane_bits(e.entered));
            if (n == 0u) {
                break;
            }
            // The nearest child is visited next; the others are pushed
            // farthest first, so that they are popped nearest first. The
            // lanes not entered sort last, below any entry distance
            // (≥ t_min ≥ 0).
            let key = select(vec4<f32>(-3.0e38), e.near, e.entered);
            var c0 = vec2<u32>(node.child.x, bitcast<u32>(key.x));
            var c1 = vec2<u32>(node.child.y, bitcast<u32>(key.y));
            var c2 = vec2<u32>(node.child.z, bitcast<u32>(key.z));
            var c3 = vec2<u32>(node.child.w, bitcast<u32>(key.w));
            farther_first(&c0, &c1);
            farther_first(&c2, &c3);
            farther_first(&c0, &c2);
            farther_first(&c1, &c3);
            farther_first(&c1, &c2);
            if (n > 1u) {
                stack[sp] = c0;
                sp = sp + 1u;
            }
            if (n > 2u) {
                stack[sp] = c1;
                sp = sp + 1u;
            }
            if (n > 3u) {
                stack[sp] = c2;
                sp = sp + 1u;
            }
            item = select(select(select(c3.x, c2.x, n == 3u), c1.x, n == 2u), c0.x, n == 1u);
        }
    }
    return best;
}

// WideBvh::occluded: whether any triangle lies along the ray in
// (t_min, t_max).
fn bvh_occluded(ray: Ray, t_min: f32, t_max: f32) -> bool {
    return bvh_occluded_from(0u, ray, t_min, t_max);
}

// bvh_occluded of the tree whose root is node `root`.
fn bvh_occluded_from(root: u32, ray: Ray, t_min: f32, t_max: f32) -> bool {
    let r = ray4(ray);
    var stack: array<u32, WIDE_STACK>;
    stack[0] = root;
    var sp = 1u;
    while (sp > 0u) {
        sp = sp - 1u;
        let item = stack[sp];
        if ((item & LEAF) != 0u) {
            let leaf = wide_leaves[item & ~LEAF];
            for (var i = leaf.x; i < leaf.x + leaf.y; i = i + 1u) {
                if (intersect_triangle(ray, triangle(i), t_min, t_max).x >= 0.0) {
                    return true;
                }
            }
            continue;
        }
        let node = wide_nodes[item];
        var mask = lane_bits(wide_node_enter(node, r, t_min, t_max).entered);
        while (mask != 0u) {
            let lane = firstTrailingBit(mask);
            mask = mask & (mask - 1u);
            stack[sp] = node.child[lane];
            sp = sp + 1u;
        }
    }
    return false;
}
