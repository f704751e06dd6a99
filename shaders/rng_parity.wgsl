// Test kernel: the RNG stream value of (pixel, pass, dimension) triples.
// Input: array of vec4<u32> (seed, pixel, pass, dim); output: one u32 each.

@group(0) @binding(0) var<storage, read> rng_in: array<vec4<u32>>;
@group(0) @binding(1) var<storage, read_write> rng_out: array<u32>;

@compute @workgroup_size(64, 1, 1)
fn rng_parity(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if (i >= arrayLength(&rng_in)) {
        return;
    }
    let t = rng_in[i];
    rng_out[i] = stream_at(stream_key(t.x, t.y, t.z), t.w);
}
