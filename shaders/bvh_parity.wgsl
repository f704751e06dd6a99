// Test kernel: bvh.wgsl's traversal on the adapter, for comparison with
// glint-core's WideBvh (crates/glint-gpu/tests/gpu_parity.rs): the nearest
// hit and the shadow test of each query ray.

@group(0) @binding(0) var<storage, read> triangle_words: array<vec4<u32>>;
// One binding holds them all here (triangle_words.wgsl reads through it).
fn triangle_word(w: u32) -> vec4<u32> {
    return triangle_words[w];
}
@group(0) @binding(1) var<storage, read> wide_nodes: array<WideNode>;
@group(0) @binding(2) var<storage, read> wide_leaves: array<vec2<u32>>;
@group(0) @binding(3) var<storage, read> bvh_queries: array<BvhQuery>;
@group(0) @binding(4) var<storage, read> instances: array<Instance>;
@group(0) @binding(5) var<storage, read_write> bvh_results: array<BvhResult>;

struct BvhQuery {
    origin: vec3<f32>,
    t_max: f32,
    dir: vec3<f32>,
    _pad: f32,
}

struct BvhResult {
    t: f32,
    index: u32,
    b1: f32,
    b2: f32,
    // Hit::kind (0: none, 2: triangle) and whether bvh_occluded said so.
    kind: u32,
    occluded: u32,
    instance: u32,
    _pad: u32,
}

override HAS_TRIANGLES: bool = true;

@compute @workgroup_size(64)
fn bvh_parity(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= arrayLength(&bvh_queries)) {
        return;
    }
    let q = bvh_queries[i];
    let ray = Ray(q.origin, q.dir);
    // Scene::nearest_hit and Scene::occluded without spheres: the scene's
    // own tree (when HAS_TRIANGLES), then the instances'.
    var h = no_hit();
    var t_best = q.t_max;
    var occluded = 0u;
    if (HAS_TRIANGLES) {
        h = bvh_intersect(ray, 0.0, t_best, h);
        if (h.kind != 0u) {
            t_best = h.t;
        }
        occluded = select(0u, 1u, bvh_occluded(ray, 0.0, q.t_max));
    }
    if (HAS_INSTANCES) {
        h = instances_intersect(ray, 0.0, t_best, h);
        occluded = occluded | select(0u, 1u, instances_occluded(ray, 0.0, q.t_max));
    }
    bvh_results[i] = BvhResult(h.t, h.index, h.b1, h.b2, h.kind, occluded, h.instance, 0u);
}
