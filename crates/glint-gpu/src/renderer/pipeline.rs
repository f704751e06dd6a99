//! The path tracer's pipeline, specialised to a scene and the trace
//! settings by WGSL override constants (`shaders/pathtrace_bindings.wgsl`
//! and `shaders/brdf.wgsl` declare them).

use glint_core::integrator::TraceSettings;
use glint_core::scene::Scene;

use super::Specialization;
use crate::device::GpuContext;
use crate::shader::pathtrace_source_for;

/// The override constants for `scene` traced with `settings`: the scene's
/// geometry, light kinds and model kinds (all of them for
/// [`Specialization::Generic`]), whether it has textures, non-opaque
/// materials, camera-culled faces and vertex colours, the MIS mode, depths
/// and clamp, and the BSDF context.
pub(super) fn constants(
    scene: &Scene,
    settings: &TraceSettings,
    spec: Specialization,
    features: bool,
) -> Vec<(&'static str, f64)> {
    let b = |v: bool| if v { 1.0 } else { 0.0 };
    let generic = spec == Specialization::Generic;
    let ctx = settings.bsdf_context();
    vec![
        // The scene's own tree is node 0 only where it has one: a scene of
        // instances alone starts the node array with a mesh's tree.
        (
            "HAS_TRIANGLES",
            b(scene.bvh().is_some() || (generic && scene.instances().is_none())),
        ),
        ("HAS_INSTANCES", b(scene.instances().is_some())),
        ("TOP_ROOT", f64::from(top_root(scene))),
        ("HAS_SPHERES", b(generic || !scene.spheres().is_empty())),
        ("HAS_TEXTURES", b(!scene.textures().is_empty())),
        ("HAS_COVERAGE", b(!scene.coverage().is_empty())),
        (
            "HAS_CAMERA_CULLING",
            b(scene
                .triangles()
                .faces
                .iter()
                .any(|f| f.flags & glint_core::geometry::FACE_CULLS_CAMERA != 0)),
        ),
        ("HAS_VERTEX_COLORS", b(!scene.triangle_colors().is_empty())),
        (
            "LIGHT_KINDS",
            f64::from(if generic {
                u32::MAX
            } else {
                scene.lights().kinds_mask()
            }),
        ),
        (
            "MODEL_KINDS",
            f64::from(if generic {
                u32::MAX
            } else {
                scene.model_kinds_mask()
            }),
        ),
        ("MIS_MODE", f64::from(settings.mis.index())),
        ("MAX_DEPTH", f64::from(settings.max_depth)),
        ("RR_DEPTH", f64::from(settings.rr_depth)),
        ("CLAMP", f64::from(settings.clamp)),
        ("FEATURES", b(features)),
        ("NEAR_MIRROR_ALPHA", f64::from(ctx.near_mirror_alpha)),
        ("G1_FORM", f64::from(ctx.g1.index())),
        (
            "GGX_COMPENSATION",
            f64::from(u32::from(ctx.ggx_compensation)),
        ),
    ]
}

/// `pathtrace_pass` compiled for `scene` (its wide BVH's depth sizes the
/// traversal stack).
pub(super) fn pathtrace_pipeline(
    ctx: &GpuContext,
    scene: &Scene,
    settings: &TraceSettings,
    spec: Specialization,
    features: bool,
) -> wgpu::ComputePipeline {
    let depth = glint_core::bvh::instances::deepest_tree(scene.bvh(), scene.instances());
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("pathtrace"),
            source: wgpu::ShaderSource::Wgsl(pathtrace_source_for(depth).into()),
        });
    let mut constants = constants(scene, settings, spec, features);
    constants.extend(split_constants(
        ["TRIANGLE_WORDS_PER_BINDING", "TRIANGLE_BINDINGS_USED"],
        super::buffers::triangle_words_per_binding(ctx),
        scene.triangles().gpu_words(),
    ));
    constants.extend(split_constants(
        ["TEXEL_WORDS_PER_BINDING", "TEXEL_BINDINGS_USED"],
        super::buffers::texel_words_per_binding(ctx),
        scene.textures().words.len() as u64,
    ));
    ctx.device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("pathtrace"),
            layout: None,
            module: &module,
            entry_point: Some("pathtrace_pass"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            },
            cache: None,
        })
}

/// The overrides of an array `split_words` spread over bindings of `per`
/// words: the words a binding holds, and how many of them `n` words use
/// (at least one; `triangle_word` and `texel` fold to the first binding
/// where it is one).
fn split_constants(names: [&'static str; 2], per: u64, n: u64) -> [(&'static str, f64); 2] {
    [
        (names[0], per.min(u64::from(u32::MAX)) as f64),
        (names[1], n.div_ceil(per).max(1) as f64),
    ]
}

/// The top tree's root in the GPU's node array (0 without instances).
fn top_root(scene: &Scene) -> u32 {
    glint_core::bvh::instances::top_root(scene.bvh(), scene.instances())
}
