//! Shader composition: the files of `shaders/` are concatenated in named
//! sets, with no preprocessor (WGSL resolves module-scope names in any
//! order; the sets list files in the order they are read). Per-scene
//! specialisation uses WGSL `override` constants.
//!
//! Naming rule: a WGSL file is named after the Rust module it mirrors
//! function for function, in the same order of operations: `brdf.wgsl` ↔
//! glint-core `brdf/mod.rs`, `ray.wgsl`, `bvh.wgsl`, `scene.wgsl` (the scene's
//! ray queries), `integrator.wgsl`, and so on; a file of a directory module
//! takes the directory as prefix (`light_sphere.wgsl` ↔ `light/sphere.rs`).
//! Functions keep their Rust names, except that WGSL has one namespace, so
//! a directory module's functions carry its kind: `sphere::sample` is
//! `sample_sphere_light`, `sphere::cone` is `sphere_cone`; and WGSL has no
//! methods, so `Type::method(&self, …)` is `type_method(self, …)`
//! (`PhongNdf::distribution` is `phong_ndf_distribution`,
//! `CookTorrance::sample` is `cook_torrance_sample`, in
//! `brdf_phong.wgsl` ↔ `brdf/phong.rs` and `brdf_cook_torrance.wgsl`). Two files have no
//! Rust module of their own and say what they hold instead: `common.wgsl`
//! (the structs and constants shared with Rust, which live in several Rust
//! modules; checked by naga in `tests/layout.rs`) and
//! `pathtrace_bindings.wgsl` (the bindings, named in the table of
//! `bindings.rs`, and the override constants that `renderer/` sets up).
//! `display.wgsl` is glint-gpu's tonemap, whose CPU counterpart is
//! `image_io::to_srgb8`. Test kernels end in `_parity` or
//! `_demo`.

/// A shader file: its name and its text.
pub type ShaderFile = (&'static str, &'static str);

macro_rules! wgsl {
    ($name:literal) => {
        ($name, include_str!(concat!("../../../shaders/", $name)))
    };
}

pub const COMMON: ShaderFile = wgsl!("common.wgsl");
pub const MATH: ShaderFile = wgsl!("math.wgsl");
pub const RNG: ShaderFile = wgsl!("rng.wgsl");
pub const SAMPLING: ShaderFile = wgsl!("sampling.wgsl");
pub const BRDF: ShaderFile = wgsl!("brdf.wgsl");
pub const BRDF_FLAGS: ShaderFile = wgsl!("brdf_flags.wgsl");
pub const PHONG: ShaderFile = wgsl!("brdf_phong.wgsl");
pub const COOK_TORRANCE: ShaderFile = wgsl!("brdf_cook_torrance.wgsl");
pub const GGX: ShaderFile = wgsl!("brdf_ggx.wgsl");
pub const ALBEDO_TABLES_UNBOUND: ShaderFile = wgsl!("brdf_albedo_tables_unbound.wgsl");
pub const GLTF_PBR: ShaderFile = wgsl!("brdf_gltf_pbr.wgsl");
pub const SHEEN: ShaderFile = wgsl!("brdf_sheen.wgsl");
pub const DIELECTRIC: ShaderFile = wgsl!("brdf_dielectric.wgsl");
pub const MIS: ShaderFile = wgsl!("mis.wgsl");
pub const PATHTRACE_BINDINGS: ShaderFile = wgsl!("pathtrace_bindings.wgsl");
pub const RAY: ShaderFile = wgsl!("ray.wgsl");
pub const BVH: ShaderFile = wgsl!("bvh.wgsl");
pub const INSTANCE: ShaderFile = wgsl!("instance.wgsl");
pub const BVH_INSTANCES: ShaderFile = wgsl!("bvh_instances.wgsl");
pub const TRIANGLE_WORDS: ShaderFile = wgsl!("triangle_words.wgsl");
pub const BVH_PARITY: ShaderFile = wgsl!("bvh_parity.wgsl");
pub const SCENE: ShaderFile = wgsl!("scene.wgsl");
pub const LIGHT: ShaderFile = wgsl!("light.wgsl");
pub const LIGHT_TRIANGLE: ShaderFile = wgsl!("light_triangle.wgsl");
pub const LIGHT_SPHERE: ShaderFile = wgsl!("light_sphere.wgsl");
pub const LIGHT_ENVIRONMENT: ShaderFile = wgsl!("light_environment.wgsl");
pub const LIGHT_PUNCTUAL: ShaderFile = wgsl!("light_punctual.wgsl");
pub const LIGHT_ENVIRONMENT_MAP: ShaderFile = wgsl!("light_environment_map.wgsl");
pub const INTEGRATOR: ShaderFile = wgsl!("integrator.wgsl");
pub const TEXTURE: ShaderFile = wgsl!("texture.wgsl");
pub const COVERAGE: ShaderFile = wgsl!("coverage.wgsl");
pub const METALLIC_ROUGHNESS: ShaderFile = wgsl!("metallic_roughness.wgsl");
pub const TEXTURE_PARITY: ShaderFile = wgsl!("texture_parity.wgsl");
pub const ENVIRONMENT_MAP_PARITY: ShaderFile = wgsl!("environment_map_parity.wgsl");
pub const DISPLAY: ShaderFile = wgsl!("display.wgsl");
pub const DISPLAY_TONEMAP: ShaderFile = wgsl!("display_tonemap.wgsl");
pub const PARITY: ShaderFile = wgsl!("brdf_parity.wgsl");
pub const MODEL_PARITY: ShaderFile = wgsl!("model_parity.wgsl");
pub const RNG_PARITY: ShaderFile = wgsl!("rng_parity.wgsl");
pub const MATH_PARITY: ShaderFile = wgsl!("math_parity.wgsl");
pub const ACCUMULATE_DEMO: ShaderFile = wgsl!("accumulate_demo.wgsl");

/// The random streams and what they use (no bindings).
pub const RNG_SET: &[ShaderFile] = &[COMMON, MATH, RNG];

/// The material models, one file each after the dispatch and the lobe
/// flags, and the microfacet distributions they use.
pub const MODEL_SET: &[ShaderFile] = &[
    BRDF,
    BRDF_FLAGS,
    COOK_TORRANCE,
    PHONG,
    GLTF_PBR,
    GGX,
    SHEEN,
    DIELECTRIC,
];

/// What the material models use: shared structs and constants, exp/log,
/// random streams and warps (no bindings).
pub const BASE_SET: &[ShaderFile] = &[COMMON, MATH, RNG, SAMPLING];

/// The light kinds, one file each after the selection and dispatch.
pub const LIGHT_SET: &[ShaderFile] = &[
    LIGHT,
    LIGHT_TRIANGLE,
    LIGHT_SPHERE,
    LIGHT_ENVIRONMENT,
    LIGHT_ENVIRONMENT_MAP,
    LIGHT_PUNCTUAL,
];

/// The whole path tracer, entry point `pathtrace_pass`, for the deepest
/// tree the BVH builder makes.
pub fn pathtrace_source() -> String {
    pathtrace_source_for(glint_core::bvh::BVH_STACK)
}

/// The path tracer for a scene whose wide BVH is `depth` nodes deep.
pub fn pathtrace_source_for(depth: usize) -> String {
    wide_stack(depth)
        + &compose(&[
            BASE_SET,
            MODEL_SET,
            &[MIS],
            &[
                PATHTRACE_BINDINGS,
                TRIANGLE_WORDS,
                RAY,
                BVH,
                INSTANCE,
                BVH_INSTANCES,
                SCENE,
                TEXTURE,
                COVERAGE,
                METALLIC_ROUGHNESS,
            ],
            LIGHT_SET,
            &[INTEGRATOR],
        ])
}

/// Test kernel: the BVH traversal of a tree `depth` nodes deep
/// (`bvh_parity`).
pub fn bvh_parity_source(depth: usize) -> String {
    wide_stack(depth)
        + &compose(&[&[
            COMMON,
            MATH,
            TRIANGLE_WORDS,
            RAY,
            BVH,
            INSTANCE,
            BVH_INSTANCES,
            BVH_PARITY,
        ]])
}

/// `WIDE_STACK` of `bvh.wgsl` for a tree `depth` nodes deep: the
/// traversal stack's `bvh::wide::stack_for(depth)` entries.
fn wide_stack(depth: usize) -> String {
    let entries = glint_core::bvh::wide::stack_for(depth);
    format!("// ---- generated ----\nconst WIDE_STACK: u32 = {entries}u;\n")
}

/// The BRDF-only set, for kernels that test functions.
pub fn brdf_source() -> String {
    compose(&[BASE_SET, MODEL_SET, &[ALBEDO_TABLES_UNBOUND, MIS]])
}

/// Test kernels: BRDF function parity and BRDF sampling (`brdf_parity`).
pub fn parity_source() -> String {
    compose(&[BASE_SET, MODEL_SET, &[ALBEDO_TABLES_UNBOUND, MIS, PARITY]])
}

/// Test kernel: any material model through the dispatch (`model_parity`).
pub fn model_parity_source() -> String {
    compose(&[BASE_SET, MODEL_SET, &[MIS, MODEL_PARITY]])
}

/// Test kernel: texture sampling and the textured material
/// (`texture_parity`).
pub fn texture_parity_source() -> String {
    compose(&[
        BASE_SET,
        MODEL_SET,
        &[
            ALBEDO_TABLES_UNBOUND,
            TEXTURE,
            METALLIC_ROUGHNESS,
            TEXTURE_PARITY,
        ],
    ])
}

/// Test kernel: the environment map's sampler, pdf and lookup
/// (`environment_map_parity`).
pub fn environment_map_parity_source() -> String {
    compose(&[
        BASE_SET,
        &[TRIANGLE_WORDS, RAY, TEXTURE],
        LIGHT_SET,
        &[ENVIRONMENT_MAP_PARITY],
    ])
}

/// Test kernel: exp/log and the trigonometry of `math.wgsl`
/// (`math_parity`).
pub fn math_parity_source() -> String {
    compose(&[&[COMMON, MATH, MATH_PARITY]])
}

/// Test kernel: RNG streams (`rng_parity`).
pub fn rng_parity_source() -> String {
    compose(&[RNG_SET, &[RNG_PARITY]])
}

/// The display kernel (`tonemap`): accumulation → tone mapped sRGB
/// Rgba8Unorm texture, its powers through glint's own exp and log.
pub fn display_source() -> String {
    compose(&[&[COMMON, MATH, DISPLAY_TONEMAP, DISPLAY]])
}

/// Test kernel: plain against Kahan f32 accumulation (`accumulate_demo`).
pub fn accumulate_demo_source() -> String {
    compose(&[&[COMMON, ACCUMULATE_DEMO]])
}

fn compose(sets: &[&[ShaderFile]]) -> String {
    let mut s = String::new();
    for (name, text) in sets.iter().flat_map(|set| set.iter()) {
        s.push_str(&format!("// ---- {name} ----\n"));
        s.push_str(text);
        s.push('\n');
    }
    s
}
