// Test kernel: light_environment_map.wgsl's functions on the adapter, for
// comparison with glint-core::light::environment_map
// (crates/glint-gpu/tests/gpu_parity.rs). The light set's files need the
// path tracer's arrays: the test binds one-element ones it does not read.

override LIGHT_KINDS: u32 = 0xffffffffu;
override HAS_TEXTURES: bool = false;

@group(0) @binding(0) var<storage, read> params: Params;
@group(0) @binding(1) var<storage, read> materials: array<Material>;
// Read by triangle_words.wgsl's `triangle`, as in the path tracer.
@group(0) @binding(2) var<storage, read> triangle_words: array<vec4<u32>>;
// One binding holds them all here (triangle_words.wgsl reads through it).
fn triangle_word(w: u32) -> vec4<u32> {
    return triangle_words[w];
}
@group(0) @binding(3) var<storage, read> spheres: array<Sphere>;
@group(0) @binding(4) var<storage, read> lights: array<Light>;
@group(0) @binding(5) var<storage, read> punctual_lights: array<PunctualLight>;
@group(0) @binding(6) var<storage, read> environment_map: array<f32>;
@group(0) @binding(7) var<storage, read> map_queries: array<MapQuery>;
@group(0) @binding(8) var<storage, read> texels: array<vec4<u32>>;
// texture.wgsl's texel_word, over this one binding.
fn texel_word(k: u32) -> vec4<u32> {
    return texels[k];
}
@group(0) @binding(9) var<storage, read> texture_infos: array<TextureInfo>;
@group(0) @binding(10) var<storage, read> material_textures: array<MaterialTextures>;
@group(0) @binding(11) var<storage, read> triangle_uvs: array<u32>;
@group(0) @binding(12) var<storage, read> texel_decode: array<f32>;
@group(0) @binding(13) var<storage, read_write> map_results: array<MapResult>;

struct MapQuery {
    u: vec2<f32>,
    _pad: vec2<f32>,
    dir: vec4<f32>,
}

struct MapResult {
    wi: vec3<f32>,
    pdf: f32,
    radiance: vec3<f32>,
    valid: f32,
    lookup: vec3<f32>,
    pdf_dir: f32,
    row: u32,
    texel: u32,
    _pad: vec2<u32>,
}

@compute @workgroup_size(64)
fn environment_map_parity(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= arrayLength(&map_queries)) {
        return;
    }
    // Every binding is used, so that the pipeline's layout has them all.
    let bound = arrayLength(&materials) + arrayLength(&triangle_words) + arrayLength(&spheres)
        + arrayLength(&lights) + arrayLength(&punctual_lights) + params.width
        + arrayLength(&texels) + arrayLength(&texture_infos) + arrayLength(&material_textures)
        + arrayLength(&triangle_uvs) + arrayLength(&texel_decode);
    if (bound == 0u) {
        return;
    }
    let q = map_queries[i];
    let s = sample_environment_map_light(vec3<f32>(1.0), 1.0, q.u);
    let dir = q.dir.xyz;
    let uv = environment_map_coordinates(dir);
    let row = find_interval_environment_map(environment_map_marginal_offset(), params.env_height + 1u, q.u.y);
    map_results[i] = MapResult(
        s.wi, s.pdf, s.radiance, select(0.0, 1.0, s.valid),
        environment_map_lookup(dir), pdf_environment_map_light(1.0, dir),
        row, environment_map_texel_index(uv.x, uv.y), vec2<u32>(0u));
}
