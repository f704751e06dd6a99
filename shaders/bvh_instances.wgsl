// Mirror of glint-core::bvh::instances: the top tree over the instances'
// world boxes (root TOP_ROOT of wide_nodes; its leaves are ranges of
// `instances`, in the tree's order), whose leaves send the ray, in each
// instance's frame, down its mesh's tree (bvh_intersect_from at the
// instance's root). The traversal is bvh_intersect's, node for node;
// only the leaves differ.

override HAS_INSTANCES: bool = false;
override TOP_ROOT: u32 = 0u;

// Instances::intersect: the nearest hit on an instance in (t_min, t_max),
// or `best_in`.
fn instances_intersect(ray: Ray, t_min: f32, t_max_in: f32, best_in: Hit) -> Hit {
    var best = best_in;
    var t_best = t_max_in;
    let r = ray4(ray);
    var stack: array<vec2<u32>, WIDE_STACK>;
    stack[0] = vec2<u32>(TOP_ROOT, 0u);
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
                for (var k = leaf.x; k < leaf.x + leaf.y; k = k + 1u) {
                    let inst = instances[k];
                    let h = bvh_intersect_from(inst.root, instance_ray_to_object(inst, ray), t_min, t_best, no_hit());
                    if (h.kind != 0u) {
                        t_best = h.t;
                        best = Hit(h.t, h.kind, h.index, h.b1, h.b2, k);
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

// Instances::occluded: whether some instance blocks the ray in
// (t_min, t_max).
fn instances_occluded(ray: Ray, t_min: f32, t_max: f32) -> bool {
    let r = ray4(ray);
    var stack: array<u32, WIDE_STACK>;
    stack[0] = TOP_ROOT;
    var sp = 1u;
    while (sp > 0u) {
        sp = sp - 1u;
        let item = stack[sp];
        if ((item & LEAF) != 0u) {
            let leaf = wide_leaves[item & ~LEAF];
            for (var k = leaf.x; k < leaf.x + leaf.y; k = k + 1u) {
                let inst = instances[k];
                if (bvh_occluded_from(inst.root, instance_ray_to_object(inst, ray), t_min, t_max)) {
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

// Scene::hit_triangle: the hit's triangle in world space.
fn hit_triangle(hit: Hit) -> Triangle {
    let t = triangle(hit.index);
    if (HAS_INSTANCES && hit.instance != NO_INSTANCE) {
        return instance_world_triangle(instances[hit.instance], t);
    }
    return t;
}
