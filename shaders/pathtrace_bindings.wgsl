// The path tracer's bindings and pipeline-overridable constants. The
// constants specialise the pipeline per scene: a spheres-only scene compiles
// no BVH traversal, a light kind the scene lacks no sampling code; the MIS
// mode and path depth are constants too (glint-gpu's `Specialization`).

override HAS_TRIANGLES: bool = true;
override HAS_SPHERES: bool = true;
// Textures (texture.wgsl) only in a textured scene's pipeline.
override HAS_TEXTURES: bool = false;
// HAS_COVERAGE (coverage.wgsl): only where a material is not opaque.
// Camera rays test back faces (scene.wgsl) only where a triangle culls
// them (glTF's single-sided materials).
override HAS_CAMERA_CULLING: bool = false;
// Vertex colours (glTF's COLOR_0) only where a triangle has them.
override HAS_VERTEX_COLORS: bool = false;
// One bit per light kind present, `1 << LIGHT_*` (glint-core's
// LightKind::bit); each kind's file derives its HAS_* flag from it.
override LIGHT_KINDS: u32 = 0xffffffffu;
override MIS_MODE: u32 = 3u;
override MAX_DEPTH: u32 = 65u;
override RR_DEPTH: u32 = 5u;
// Firefly clamp on a pixel sample's largest channel; 0 = off.
override CLAMP: f32 = 0.0;
// Whether the denoiser's features are accumulated (`features` below).
override FEATURES: bool = false;
// The BSDF context (TraceSettings::bsdf_context) is G1_FORM and
// NEAR_MIRROR_ALPHA in brdf.wgsl.

// The per-dispatch parameters are a read-only storage buffer, not a
// uniform: Mesa's lavapipe 22.3 (Debian 12's software adapter) compiles a
// new shader variant with the uniform values that reach control flow
// inlined at every dispatch, and never frees it (glint-gpu's PARAMS_USAGE;
// crates/glint-gpu/tests/memory.rs).
@group(0) @binding(0) var<storage, read> params: Params;
@group(0) @binding(1) var<storage, read> materials: array<Material>;
// The triangles are read as 16-byte words and rebuilt by `triangle`
// (triangle_words.wgsl). lavapipe 22.3 (Debian 12's software
// adapter) turns every storage-buffer load into a loop over the lanes that
// tests each lane's execution mask (scripts/profile-lavapipe.sh shows
// these loops taking most of the kernel's time), and it loads a struct
// member by member, so a vec3 and the u32 beside it are two loops where a
// vec4<u32> word is one. On the Cornell variant, with the binary BVH's
// nodes read the same way, this measured +1 to +15% samples/s (+12%
// median, 4 alternating runs at 256 spp). Reading the same words from a
// texture (textureLoad) measured no faster: lavapipe gathers a texel lane
// by lane too. The wide BVH's nodes are all vec4 fields.
@group(0) @binding(2) var<storage, read> triangle_words: array<vec4<u32>>;
// The triangles past what one binding holds (glint-gpu's
// TRIANGLE_BINDINGS, split_triangles): TRIANGLE_WORDS_PER_BINDING words
// each, in order; TRIANGLE_BINDINGS_USED of the four hold triangles (one:
// the others hold a dummy, and `triangle_word` folds to the first). The
// first test is of the override alone: folded with the second's
// `|| w < …` it cost lavapipe 10–12% samples/s on the Cornell variant;
// alone it measured 1.03–1.08× the kernel before the split (2
// alternating runs).
@group(0) @binding(22) var<storage, read> triangle_words_1: array<vec4<u32>>;
@group(0) @binding(23) var<storage, read> triangle_words_2: array<vec4<u32>>;
@group(0) @binding(24) var<storage, read> triangle_words_3: array<vec4<u32>>;
override TRIANGLE_WORDS_PER_BINDING: u32 = 4294967295u;
override TRIANGLE_BINDINGS_USED: u32 = 1u;

// Word `w` of the triangles (triangle_words.wgsl's `triangle` reads them).
fn triangle_word(w: u32) -> vec4<u32> {
    if (TRIANGLE_BINDINGS_USED == 1u) {
        return triangle_words[w];
    }
    if (w < TRIANGLE_WORDS_PER_BINDING) {
        return triangle_words[w];
    }
    let r = w - TRIANGLE_WORDS_PER_BINDING;
    if (TRIANGLE_BINDINGS_USED == 2u || r < TRIANGLE_WORDS_PER_BINDING) {
        return triangle_words_1[r];
    }
    let r2 = r - TRIANGLE_WORDS_PER_BINDING;
    if (TRIANGLE_BINDINGS_USED == 3u || r2 < TRIANGLE_WORDS_PER_BINDING) {
        return triangle_words_2[r2];
    }
    return triangle_words_3[r2 - TRIANGLE_WORDS_PER_BINDING];
}
// The wide BVH (glint-core::bvh::wide, bvh.wgsl): nodes, root first.
@group(0) @binding(3) var<storage, read> wide_nodes: array<WideNode>;
@group(0) @binding(4) var<storage, read> spheres: array<Sphere>;
@group(0) @binding(5) var<storage, read> lights: array<Light>;
@group(0) @binding(6) var<storage, read_write> accum: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> accum_sq: array<vec4<f32>>;
// Kahan compensation of `accum` (Kahan 1965): an f32 running sum alone stops
// growing once it is ~2^24 times the samples (~1e7 spp), see common.wgsl.
@group(0) @binding(8) var<storage, read_write> accum_c: array<vec4<f32>>;

// The preview after a reset: one sample per block, never accumulated.
@group(0) @binding(9) var<storage, read_write> preview: array<vec4<f32>>;
// Point, spot and directional lights (`lights[i].index` for their kinds).
@group(0) @binding(10) var<storage, read> punctual_lights: array<PunctualLight>;
// An environment map's texels and sampling CDFs (light_environment_map.wgsl).
@group(0) @binding(11) var<storage, read> environment_map: array<f32>;
// Textures (texture.wgsl): texels, their table, each material's slots and
// the triangles' texture coordinates.
@group(0) @binding(12) var<storage, read> texels: array<vec4<u32>>;
// The texels past what one binding holds, as the triangles' words above
// (glint-gpu's TEXEL_BINDINGS, split_texels): TEXEL_WORDS_PER_BINDING
// each, in order; TEXEL_BINDINGS_USED of the four hold texels.
@group(0) @binding(25) var<storage, read> texels_1: array<vec4<u32>>;
@group(0) @binding(26) var<storage, read> texels_2: array<vec4<u32>>;
@group(0) @binding(27) var<storage, read> texels_3: array<vec4<u32>>;
override TEXEL_WORDS_PER_BINDING: u32 = 4294967295u;
override TEXEL_BINDINGS_USED: u32 = 1u;

// Word `k` of the texture array (texture.wgsl's `texel` reads it).
fn texel_word(k: u32) -> vec4<u32> {
    if (TEXEL_BINDINGS_USED == 1u) {
        return texels[k];
    }
    if (k < TEXEL_WORDS_PER_BINDING) {
        return texels[k];
    }
    let r = k - TEXEL_WORDS_PER_BINDING;
    if (TEXEL_BINDINGS_USED == 2u || r < TEXEL_WORDS_PER_BINDING) {
        return texels_1[r];
    }
    let r2 = r - TEXEL_WORDS_PER_BINDING;
    if (TEXEL_BINDINGS_USED == 3u || r2 < TEXEL_WORDS_PER_BINDING) {
        return texels_2[r2];
    }
    return texels_3[r2 - TEXEL_WORDS_PER_BINDING];
}
// The 8-bit texels' decoding tables (glint-core's texture::texel_decode).
@group(0) @binding(28) var<storage, read> texel_decode: array<f32>;
@group(0) @binding(13) var<storage, read> texture_infos: array<TextureInfo>;
@group(0) @binding(14) var<storage, read> material_textures: array<MaterialTextures>;
// Each textured triangle's UV block (glint-core's geometry::UvStore).
@group(0) @binding(15) var<storage, read> triangle_uvs: array<u32>;
// The wide BVH's leaves: (first triangle, triangles).
@group(0) @binding(16) var<storage, read> wide_leaves: array<vec2<u32>>;
// Per material, its coverage (coverage.wgsl; one opaque entry when every
// material is opaque).
@group(0) @binding(17) var<storage, read> coverage: array<Coverage>;
// Per triangle with vertex colours (`Triangle::colors`), its colours.
@group(0) @binding(18) var<storage, read> triangle_colors: array<TriangleColors>;
// Instances of the meshes stored once (instance.wgsl, bvh_instances.wgsl),
// in the top tree's order; one unused entry without instances.
@group(0) @binding(19) var<storage, read> instances: array<Instance>;
// glint-core's brdf::albedo_tables(): the GGX lobe's albedo table (the
// energy compensation's) and the sheen's (its albedo scaling's), which
// brdf_ggx.wgsl's albedo_lookup reads.
@group(0) @binding(20) var<storage, read> albedo_tables: array<f32>;
// The denoiser's features (integrator.wgsl's Features), summed per pixel:
// albedo at 2·pixel, normal at 2·pixel + 1; one unused element where
// FEATURES is off.
@group(0) @binding(21) var<storage, read_write> features: array<vec4<f32>>;
