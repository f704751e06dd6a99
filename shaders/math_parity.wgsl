// Test kernel: math.wgsl's functions on the adapter, for comparison with
// glint-core::math bit for bit (crates/glint-gpu/tests/gpu_parity.rs).

struct MathResult {
    trigonometry: vec4<f32>,
    exp_log: vec4<f32>,
}

@group(0) @binding(0) var<storage, read> math_queries: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> math_results: array<MathResult>;

@compute @workgroup_size(64)
fn math_parity(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= arrayLength(&math_queries)) {
        return;
    }
    let q = math_queries[i];
    let sc = sin_cos_glint(q.x);
    math_results[i] = MathResult(
        vec4<f32>(sc.x, sc.y, atan2_glint(q.y, q.z), acos_glint(q.w)),
        vec4<f32>(exp_glint(q.x), log_glint(abs(q.y)), expm1_glint(q.w), log1p_glint(q.w)));
}
