// Test kernel: texture.wgsl's and metallic_roughness.wgsl's functions on
// the adapter, for bit-for-bit comparison with glint-core::texture and
// glint-core::metallic_roughness (crates/glint-gpu/tests/gpu_parity.rs).

@group(0) @binding(0) var<storage, read> texture_queries: array<TextureQuery>;
@group(0) @binding(1) var<storage, read> texels: array<vec4<u32>>;
// texture.wgsl's texel_word, over this one binding.
fn texel_word(k: u32) -> vec4<u32> {
    return texels[k];
}
@group(0) @binding(2) var<storage, read> texture_infos: array<TextureInfo>;
@group(0) @binding(3) var<storage, read> texture_slots: array<MaterialTextures>;
// One triangle's UV block per query (its `uvs`), built by the test from
// its UVs.
@group(0) @binding(4) var<storage, read> triangle_uvs: array<u32>;
@group(0) @binding(5) var<storage, read> texel_decode: array<f32>;
@group(0) @binding(6) var<storage, read_write> texture_results: array<TextureResult>;

struct TextureQuery {
    uv0: vec2<f32>,
    uv1: vec2<f32>,
    uv2: vec2<f32>,
    texture: u32,
    slots: u32,
    uvs: u32,
    s: vec4<f32>,
    tangent: vec4<f32>,
    ng: vec4<f32>,
}

struct TextureResult {
    sample: vec4<f32>,
    payload: array<f32, MATERIAL_PAYLOAD_WORDS>,
    emission: vec3<f32>,
    model: u32,
    normal: vec3<f32>,
    _pad: f32,
    coat_normal: vec3<f32>,
    _pad1: f32,
}

@compute @workgroup_size(64)
fn texture_parity(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= arrayLength(&texture_queries)) {
        return;
    }
    let q = texture_queries[i];
    let s = sample_texture(texture_infos[q.texture], q.uv0);
    let m = textured_material(texture_slots[q.slots], HitUvs(q.uvs, vec3<f32>(0.2, 0.3, 0.5)), vec3<f32>(3.0, 0.5, 1.25));
    let n = normal_mapped(texture_slots[q.slots], SLOT_NORMAL, q.uv0, q.s.xyz, q.tangent, q.ng.xyz);
    let nc = normal_mapped(texture_slots[q.slots], SLOT_CLEARCOAT_NORMAL, q.uv0, q.s.xyz, q.tangent, q.ng.xyz);
    texture_results[i] = TextureResult(s, m.payload, m.emission, m.model, n, 0.0, nc, 0.0);
}
