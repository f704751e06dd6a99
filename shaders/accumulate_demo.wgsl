// Test kernel: how much of the next 2^16 samples an f32 running sum still
// absorbs after n samples of value v have been accumulated, plain and with
// Kahan compensation (common.wgsl's kahan_add, as the accumulation uses).
// Input: (v, n, 0 (an opaque zero), 0); output: (absorbed by the plain sum, by the Kahan sum,
// both as a fraction of 2^16·v, 0, 0).

@group(0) @binding(0) var<storage, read> demo_in: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> demo_out: array<vec4<f32>>;

@compute @workgroup_size(64, 1, 1)
fn accumulate_demo(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= arrayLength(&demo_in)) {
        return;
    }
    let v = demo_in[i].x;
    let start = v * demo_in[i].y;
    var plain = start;
    var k = Kahan(vec4<f32>(start, 0.0, 0.0, 0.0), vec4<f32>(0.0));
    for (var j = 0u; j < 65536u; j = j + 1u) {
        plain = plain + v;
        k = kahan_add(k.sum, k.c, vec4<f32>(v, 0.0, 0.0, 0.0), bitcast<u32>(demo_in[i].z));
    }
    let expected = 65536.0 * v;
    demo_out[i] = vec4<f32>((plain - start) / expected, ((k.sum.x - start) + k.c.x * -1.0) / expected, 0.0, 0.0);
}
