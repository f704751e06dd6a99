// The traversal of glint-core::bvh's flattened binary tree, as built (the
// same hits as the CPU). The CPU traverses the same tree collapsed to four
// children per node with four-wide SSE box and triangle tests
// (glint-core::wide_bvh); the boxes and the Möller–Trumbore operations are
// the same, so both find the same nearest hit (equal-t ties aside). Here
// the box is tested again at the pop rather than keeping each pushed
// node's entry distance, because a second private array costs more than
// the test on lavapipe (measured 11% slower on cornell, 31% on
// mirrors-meshes). The private stack is BVH_STACK = 32 deep: WGSL
// zero-initialises a function-scope array on every call, and 64 entries
// measured 10–38% lower throughput on lavapipe (scripts/throughput.sh).

// Entry distance into the node's box, or -1 when it is missed before t_max.
fn slab(node: BvhNode, o: vec3<f32>, inv: vec3<f32>, t_min: f32, t_max: f32) -> f32 {
    let t0 = (node.min - o) * inv;
    let t1 = (node.max - o) * inv;
    let lo = min(t0, t1);
    let hi = max(t0, t1);
    let near = max(max(lo.x, max(lo.y, lo.z)), t_min);
    let far = min(min(hi.x, min(hi.y, hi.z)), t_max);
    if (near <= far) {
        return near;
    }
    return -1.0;
}

fn bvh_intersect(ray: Ray, t_min: f32, t_max_in: f32, best_in: Hit) -> Hit {
    var best = best_in;
    var t_best = t_max_in;
    let inv = vec3<f32>(1.0) / ray.dir;
    var stack: array<u32, BVH_STACK>;
    var sp = 1u;
    stack[0] = 0u;
    while (sp > 0u) {
        sp = sp - 1u;
        let node = bvh_node(stack[sp]);
        if (slab(node, ray.origin, inv, t_min, t_best) < 0.0) {
            continue;
        }
        if (node.count > 0u) {
            for (var i = node.left_first; i < node.left_first + node.count; i = i + 1u) {
                let h = intersect_triangle(ray, triangle(i), t_min, t_best);
                if (h.x >= 0.0) {
                    t_best = h.x;
                    best = Hit(h.x, 2u, i, h.y, h.z);
                }
            }
        } else {
            let a = node.left_first;
            let b = node.left_first + 1u;
            let ta = slab(bvh_node(a), ray.origin, inv, t_min, t_best);
            let tb = slab(bvh_node(b), ray.origin, inv, t_min, t_best);
            if (ta >= 0.0 && tb >= 0.0) {
                var near = a;
                var far = b;
                if (!(ta <= tb)) {
                    near = b;
                    far = a;
                }
                stack[sp] = far;
                stack[sp + 1u] = near;
                sp = sp + 2u;
            } else if (ta >= 0.0) {
                stack[sp] = a;
                sp = sp + 1u;
            } else if (tb >= 0.0) {
                stack[sp] = b;
                sp = sp + 1u;
            }
        }
    }
    return best;
}

fn bvh_occluded(ray: Ray, t_min: f32, t_max: f32) -> bool {
    let inv = vec3<f32>(1.0) / ray.dir;
    var stack: array<u32, BVH_STACK>;
    var sp = 1u;
    stack[0] = 0u;
    while (sp > 0u) {
        sp = sp - 1u;
        let node = bvh_node(stack[sp]);
        if (slab(node, ray.origin, inv, t_min, t_max) < 0.0) {
            continue;
        }
        if (node.count > 0u) {
            for (var i = node.left_first; i < node.left_first + node.count; i = i + 1u) {
                if (intersect_triangle(ray, triangle(i), t_min, t_max).x >= 0.0) {
                    return true;
                }
            }
        } else {
            stack[sp] = node.left_first;
            stack[sp + 1u] = node.left_first + 1u;
            sp = sp + 2u;
        }
    }
    return false;
}
