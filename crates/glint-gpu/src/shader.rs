//! Shader composition: the files of `shaders/` are concatenated in one fixed
//! order (each file uses only what the files before it define), with no
//! preprocessor. Per-scene specialisation uses WGSL `override` constants.

/// The path tracer's files, in composition order.
pub const PATHTRACE_FILES: [(&str, &str); 10] = [
    ("common.wgsl", include_str!("../../../shaders/common.wgsl")),
    ("math.wgsl", include_str!("../../../shaders/math.wgsl")),
    ("rng.wgsl", include_str!("../../../shaders/rng.wgsl")),
    (
        "sampling.wgsl",
        include_str!("../../../shaders/sampling.wgsl"),
    ),
    ("brdf.wgsl", include_str!("../../../shaders/brdf.wgsl")),
    (
        "pathtrace_bindings.wgsl",
        include_str!("../../../shaders/pathtrace_bindings.wgsl"),
    ),
    (
        "intersect.wgsl",
        include_str!("../../../shaders/intersect.wgsl"),
    ),
    ("light.wgsl", include_str!("../../../shaders/light.wgsl")),
    (
        "light_triangle.wgsl",
        include_str!("../../../shaders/light_triangle.wgsl"),
    ),
    (
        "light_sphere.wgsl",
        include_str!("../../../shaders/light_sphere.wgsl"),
    ),
];

pub const PATHTRACE_MAIN: (&str, &str) = (
    "pathtrace.wgsl",
    include_str!("../../../shaders/pathtrace.wgsl"),
);

/// The BRDF-only prefix (no bindings), for kernels that test functions.
pub fn brdf_source() -> String {
    compose(&PATHTRACE_FILES[..5])
}

/// The whole path tracer, entry point `pathtrace_pass`.
pub fn pathtrace_source() -> String {
    let mut files = PATHTRACE_FILES.to_vec();
    files.push(PATHTRACE_MAIN);
    compose(&files)
}

fn compose(files: &[(&str, &str)]) -> String {
    let mut s = String::new();
    for (name, text) in files {
        s.push_str(&format!("// ---- {name} ----\n"));
        s.push_str(text);
        s.push('\n');
    }
    s
}

/// Test kernels: BRDF function parity and BRDF sampling (`brdf_parity`).
pub fn parity_source() -> String {
    let mut files = PATHTRACE_FILES[..5].to_vec();
    files.push(("parity.wgsl", include_str!("../../../shaders/parity.wgsl")));
    compose(&files)
}

/// Test kernel: RNG streams (`rng_parity`).
pub fn rng_parity_source() -> String {
    let mut files = PATHTRACE_FILES[..3].to_vec();
    files.push((
        "rng_parity.wgsl",
        include_str!("../../../shaders/rng_parity.wgsl"),
    ));
    compose(&files)
}

/// The display kernel (`tonemap`): accumulation → sRGB Rgba8Unorm texture.
pub fn display_source() -> String {
    compose(&[(
        "display.wgsl",
        include_str!("../../../shaders/display.wgsl"),
    )])
}

/// Test kernel: plain against Kahan f32 accumulation (`accumulate_demo`).
pub fn accumulate_demo_source() -> String {
    compose(&[
        PATHTRACE_FILES[0],
        (
            "accumulate_demo.wgsl",
            include_str!("../../../shaders/accumulate_demo.wgsl"),
        ),
    ])
}
