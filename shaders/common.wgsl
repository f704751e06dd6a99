// Structs and constants shared with Rust. Struct layouts are checked against
// the `#[repr(C)]` structs of glint-core / glint-gpu, and every constant here
// against its Rust twin, by naga reflection in
// `crates/glint-gpu/tests/layout.rs`: change both sides together.

const PI: f32 = 3.14159274;
// geometry::FACE_WORDS: the 16-byte words of a face in the triangles'
// words (triangle_words.wgsl), and its flags (geometry::FACE_*).
const FACE_WORDS: u32 = 2u;
const FACE_DOUBLE_SIDED: u32 = 1u;
const FACE_CULLS_CAMERA: u32 = 2u;
const FACE_FLAT: u32 = 4u;
const TWO_PI: f32 = 6.28318548;
const ALPHA_MAX: f32 = 1.0e8;
const NV_EPSILON: f32 = 1.0e-4;
const G1_FIT_LIMIT: f32 = 1.6;
const G1_FIT: u32 = 0u;
const G1_EXACT: u32 = 1u;
const SQRT_PI: f32 = 1.7724539;
const NO_LIGHT: u32 = 0xffffffffu;
const MODEL_COOK_TORRANCE: u32 = 0u;
const MODEL_GLTF_PBR: u32 = 1u;
const MODEL_DIELECTRIC: u32 = 2u;
const GGX_ALPHA_MIN: f32 = 1.0e-4;
const SHEEN_ROUGHNESS_MIN: f32 = 0.03125;
const SHEEN_ALBEDO_OFFSET: u32 = 1089u;
const LIGHT_TRIANGLE: u32 = 0u;
const LIGHT_SPHERE: u32 = 1u;
const LIGHT_ENVIRONMENT: u32 = 2u;
const LIGHT_POINT: u32 = 3u;
const LIGHT_SPOT: u32 = 4u;
const LIGHT_DIRECTIONAL: u32 = 5u;
const LIGHT_ENVIRONMENT_MAP: u32 = 6u;
const NO_TEXTURE: u32 = 0xffffffffu;
// texture::Slot and its sizes.
const SLOTS: u32 = 12u;
const UV_ROWS: u32 = 6u;
const ROW_WORDS: u32 = 2u;
const ROW_BITS: u32 = 3u;
const SLOTS_PER_ROW_WORD: u32 = 10u;
const SLOT_BASE_COLOR: u32 = 0u;
const SLOT_METALLIC_ROUGHNESS: u32 = 1u;
const SLOT_EMISSIVE: u32 = 2u;
const SLOT_NORMAL: u32 = 3u;
const SLOT_SPECULAR: u32 = 4u;
const SLOT_SPECULAR_COLOR: u32 = 5u;
const SLOT_CLEARCOAT: u32 = 6u;
const SLOT_CLEARCOAT_ROUGHNESS: u32 = 7u;
const SLOT_SHEEN_COLOR: u32 = 8u;
const SLOT_SHEEN_ROUGHNESS: u32 = 9u;
const SLOT_CLEARCOAT_NORMAL: u32 = 10u;
const SLOT_TRANSMISSION: u32 = 11u;
const NO_UV: u32 = 0xffffffffu;
const NO_COLOR: u32 = 0xffffffffu;
// How many surfaces a ray passes through at most (glint-core's
// scene::MAX_PASSED_HITS): culled back faces and transparent hits.
const MAX_PASSED_HITS: u32 = 128u;
// coverage::ALPHA_*: glTF's alphaMode.
const ALPHA_OPAQUE: u32 = 0u;
const ALPHA_MASK: u32 = 1u;
const ALPHA_BLEND: u32 = 2u;
const WRAP_REPEAT: u32 = 0u;
const WRAP_CLAMP: u32 = 1u;
const WRAP_MIRROR: u32 = 2u;
// texture::TEXELS_*: how a texture's texels are stored (TextureInfo's
// sampler bits 5-6), and where each table starts in texel_decode
// (texture::{SRGB,LINEAR}_DECODE).
const TEXELS_RGBA32F: u32 = 0u;
const TEXELS_RGBA8: u32 = 1u;
const TEXELS_RGBA8_SRGB: u32 = 2u;
const SRGB_DECODE: u32 = 0u;
const LINEAR_DECODE: u32 = 256u;
const DIMS_CAMERA: u32 = 2u;
const DIMS_PER_BOUNCE: u32 = 7u;
// bvh::wide::{LEAF, EMPTY_CHILD}: a WideNode child that is a leaf (the rest
// is its index in wide_leaves), and a lane without a child.
const LEAF: u32 = 0x80000000u;
const EMPTY_CHILD: u32 = 0xffffffffu;
const RAY_EPS: f32 = 1.0e-4;
const MIS_NONE: u32 = 0u;
const MIS_EQUAL: u32 = 1u;
const MIS_BALANCE: u32 = 2u;
const MIS_POWER: u32 = 3u;
// brdf::flags: the lobe flags (pbrt-v4's bits).
const BSDF_REFLECTION: u32 = 1u;
const BSDF_TRANSMISSION: u32 = 2u;
const BSDF_DIFFUSE: u32 = 4u;
const BSDF_GLOSSY: u32 = 8u;
const BSDF_SPECULAR: u32 = 16u;
const BSDF_EMPTY: u32 = 0u;
// brdf::MATERIAL_PAYLOAD_WORDS: room for any model's parameters and per-hit inputs.
const MATERIAL_PAYLOAD_WORDS: u32 = 28u;
// brdf::gltf_pbr::COAT_NORMAL_WORD: glTF's per-hit coat normal, past its
// parameters.
const GLTF_PBR_COAT_NORMAL_WORD: u32 = 22u;
// brdf::gltf_pbr::ENTERING_WORD: its per-hit side (1: V on the front).
const GLTF_PBR_ENTERING_WORD: u32 = 25u;
// scene::GLTF_TRANSMISSION_FEATURE: the bit of MODEL_KINDS set where a
// glTF material transmits.
const GLTF_TRANSMISSION_FEATURE: u32 = 65536u;
// brdf::dielectric::ENTERING_WORD: the dielectric's per-hit side (1: V
// outside), past its parameters; and its IOR_MIN.
const DIELECTRIC_ENTERING_WORD: u32 = 9u;
const DIELECTRIC_IOR_MIN: f32 = 1.01;
const ATTENUATION_DISTANCE_MIN: f32 = 1.0e-6;
const ATTENUATION_DISTANCE_MAX: f32 = 1.0e6;
// brdf::dielectric::MicrofacetKind: the rough dielectric's distribution.
const MICROFACET_PHONG: u32 = 0u;
// f32::MAX: the absorption of a black attenuation channel.
const F32_MAX: f32 = 3.40282347e38;
const MICROFACET_GGX: u32 = 1u;

// A material (glint-gpu's GpuMaterial): a header of the emitted radiance
// and the model's tag, then the model's parameters in its parameter-list
// order (brdf::Model::gpu_payload), which the model's file reads back in
// `MODEL_from_material`.
struct Material {
    emission: vec3<f32>,
    model: u32,
    payload: array<f32, MATERIAL_PAYLOAD_WORDS>,
}

struct Triangle {
    p0: vec3<f32>,
    material: u32,
    p1: vec3<f32>,
    light: u32,
    p2: vec3<f32>,
    double_sided: u32,
    n0: vec3<f32>,
    uvs: u32,
    n1: vec3<f32>,
    // 1: a camera ray passes through its back face (glTF single-sided).
    camera_culls_back: u32,
    n2: vec3<f32>,
    // Its vertex colours' index in `triangle_colors`, or NO_COLOR.
    colors: u32,
}

// glint-core's geometry::TriangleColors: COLOR_0 at the three vertices.
struct TriangleColors {
    rgba: array<vec4<f32>, 3>,
}

// glint-core's coverage::Coverage: a material's alphaMode (coverage.wgsl).
struct Coverage {
    mode: u32,
    cutoff: f32,
    alpha: f32,
    texture: u32,
}

struct Sphere {
    center: vec3<f32>,
    radius: f32,
    material: u32,
    light: u32,
    _pad: vec2<u32>,
}

// glint-core's bvh::wide::GpuWideNode: four children's boxes quantised to
// a byte a plane on a grid over the node's box (bvh.wgsl's
// wide_node_planes), one byte lane per child, per axis.
struct WideNode {
    origin: vec3<f32>,
    exponents: u32,
    child: vec4<u32>,
    lo: vec4<u32>,
    hi: vec4<u32>,
}

struct Light {
    kind: u32,
    index: u32,
    pmf: f32,
    cdf: f32,
}

// glint-core's texture::{TextureInfo, MaterialTextures} and
// the UV blocks of geometry::UvStore (texture.wgsl).
struct TextureInfo {
    offset: u32,
    width: u32,
    height: u32,
    // wrap_s | wrap_t << 2 | linear << 4 | format << 5 (a TEXELS_*)
    sampler: u32,
}

struct MaterialTextures {
    base_metallic: vec4<f32>,
    specular_color_roughness: vec4<f32>,
    // KHR_materials_sheen's colour factor (rgb) and roughness factor.
    sheen_color_roughness: vec4<f32>,
    // KHR_materials_volume's attenuation colour (rgb) and distance.
    attenuation: vec4<f32>,
    // Each slot's texture (SLOT_* indices) or NO_TEXTURE.
    slots: array<u32, SLOTS>,
    // Each slot's UV row, 3 bits per slot from slot 0 up, ten a word.
    slot_rows: array<u32, ROW_WORDS>,
    normal_scale: f32,
    specular_factor: f32,
    ior: f32,
    // MODEL_GLTF_PBR or MODEL_COOK_TORRANCE: the model the factors map onto.
    model: u32,
    // KHR_materials_clearcoat's factor and roughness factor.
    clearcoat: f32,
    clearcoat_roughness: f32,
    clearcoat_normal_scale: f32,
    // KHR_materials_transmission's factor, KHR_materials_volume's thickness.
    transmission: f32,
    thickness: f32,
    _pad: u32,
}

// geometry::{UV_ROW_WORDS, UV_HAS_TANGENTS}: a UV block's words per row
// and its layout word's tangents bit (texture.wgsl's triangle_uv_row
// reads a block).
const UV_ROW_WORDS: u32 = 6u;
const UV_HAS_TANGENTS: u32 = 8u;

// glint-core's light::PunctualLight: intensity in candela (point, spot) or
// lux (directional); `direction` is where the light travels.
struct PunctualLight {
    position: vec3<f32>,
    kind: u32,
    direction: vec3<f32>,
    cos_outer: f32,
    intensity: vec3<f32>,
    cos_inner: f32,
}

struct Params {
    cam_position: vec3<f32>,
    width: u32,
    cam_forward: vec3<f32>,
    height: u32,
    cam_up: vec3<f32>,
    pass_index: u32,
    cam_right: vec3<f32>,
    seed: u32,
    tan_half_fov: f32,
    aspect: f32,
    row_offset: u32,
    light_count: u32,
    // 1 for a pass; the block size for the inspector's preview.
    preview_stride: u32,
    // The environment's index in `lights`, or NO_LIGHT.
    environment_light: u32,
    // An environment map's size, ∫∫ func du dv, and (cos, sin) of its
    // rotation about +Y (light_environment_map.wgsl).
    env_width: u32,
    env_height: u32,
    env_integral: f32,
    // An orthographic camera's half view height; 0 for a perspective one.
    ortho_half_height: f32,
    env_rotation: vec2<f32>,
    // The environment's radiance (a map's tint; 0 without one): glint-core's
    // light::EnvironmentLight.
    environment_radiance: vec3<f32>,
    _pad2: u32,
}

// Vector operations in glam's order of operations (glam's Vec3 is scalar
// code: `dot` is (x·x + y·y) + z·z, `normalize` is v · (1 / sqrt(v·v))), so
// results match Rust bit for bit.
fn dot3(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

fn cross3(a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y);
}

fn length_sq3(a: vec3<f32>) -> f32 {
    return dot3(a, a);
}

fn length3(a: vec3<f32>) -> f32 {
    return sqrt(dot3(a, a));
}

fn normalize3(a: vec3<f32>) -> vec3<f32> {
    return a * (1.0 / sqrt(dot3(a, a)));
}

fn f32_inf() -> f32 {
    return bitcast<f32>(0x7f800000u);
}

fn is_finite3(v: vec3<f32>) -> bool {
    let inf = f32_inf();
    return abs(v.x) < inf && abs(v.y) < inf && abs(v.z) < inf;
}

// Kahan's compensated summation: (sum, compensation) after adding x. The
// running compensation carries the low bits that sum + x rounds away, so a
// per-pixel f32 sum keeps converging past 2^24 samples (a plain f32 sum of
// samples near 1 stops changing at ~1.7e7 spp).
//
// lavapipe's compiler reassociates float arithmetic and folds the textbook
// (t − sum) − y to 0 (measured: the compensation vanished). `opaque_zero`
// must be 0 at run time but unknown to the compiler (e.g. width >> 31): the
// xor hides that t = sum + y, so the compensation survives. Checked by
// crates/glint-gpu/tests/gpu_parity.rs::f32_accumulation_stalls_and_kahan_does_not.
struct Kahan {
    sum: vec4<f32>,
    c: vec4<f32>,
}

fn kahan_add(sum: vec4<f32>, c: vec4<f32>, x: vec4<f32>, opaque_zero: u32) -> Kahan {
    let y = x - c;
    let t = bitcast<vec4<f32>>(bitcast<vec4<u32>>(sum + y) ^ vec4<u32>(opaque_zero));
    return Kahan(t, (t - sum) - y);
}
