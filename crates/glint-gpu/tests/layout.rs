//! One source of truth for shared structs: the `#[repr(C)]` Rust structs
//! uploaded as bytes must have exactly the layout naga computes for the
//! WGSL structs of the same name: size, every field's offset, and a size
//! that is a multiple of the WGSL alignment (so arrays have one stride).

mod parity;

use std::mem::{offset_of, size_of};

use glint_gpu::layout::{
    Coverage, DisplayParams, GpuMaterial, GpuParams, GpuWideNode, Instance, Light,
    MaterialTextures, PunctualLight, Sphere, TextureInfo, Triangle, TriangleColors,
};
use glint_gpu::shader::{display_source, pathtrace_source};

struct RustLayout {
    name: &'static str,
    size: usize,
    fields: Vec<(&'static str, usize)>,
}

macro_rules! layout {
    ($wgsl:literal, $t:ty, [$($f:ident),* $(,)?]) => {
        RustLayout { name: $wgsl, size: size_of::<$t>(), fields: vec![$((stringify!($f), offset_of!($t, $f))),*] }
    };
}

/// The renderer sizes its dispatches in whole workgroups of `pathtrace_pass`.
#[test]
fn pathtrace_workgroup_matches_the_renderer() {
    let module = naga::front::wgsl::parse_str(&pathtrace_source()).expect("parses");
    let ep = module
        .entry_points
        .iter()
        .find(|e| e.name == "pathtrace_pass")
        .expect("pathtrace_pass entry point");
    let [w, h] = glint_gpu::renderer::PATHTRACE_GROUP;
    assert_eq!(ep.workgroup_size, [w, h, 1]);
}

/// A constant's value as naga evaluates it.
#[derive(Debug, PartialEq)]
enum Value {
    F32(f32),
    U32(u32),
}

/// One source for the constants shared with WGSL: every `const` of
/// `common.wgsl`, as naga evaluates it, equals its Rust twin, and every one
/// of them has a twin here (a new shared constant must be added to both).
#[test]
fn wgsl_constants_are_the_rust_constants() {
    use glint_core::brdf::{
        ALPHA_MAX, G1_FIT_LIMIT, G1Form, MATERIAL_PAYLOAD_WORDS, NV_EPSILON, SQRT_PI, flags,
    };
    use glint_core::integrator::{DIMS_CAMERA, DIMS_PER_BOUNCE, RAY_EPS};
    use glint_core::light::LightKind;
    use glint_core::mis::MisMode;
    use glint_core::texture::Slot;
    use std::f32::consts::{PI, TAU};
    let rust = [
        ("PI", Value::F32(PI)),
        ("FACE_WORDS", Value::U32(glint_core::geometry::FACE_WORDS)),
        (
            "FACE_DOUBLE_SIDED",
            Value::U32(glint_core::geometry::FACE_DOUBLE_SIDED),
        ),
        (
            "FACE_CULLS_CAMERA",
            Value::U32(glint_core::geometry::FACE_CULLS_CAMERA),
        ),
        ("FACE_FLAT", Value::U32(glint_core::geometry::FACE_FLAT)),
        ("TWO_PI", Value::F32(TAU)),
        ("ALPHA_MAX", Value::F32(ALPHA_MAX)),
        ("NV_EPSILON", Value::F32(NV_EPSILON)),
        ("G1_FIT_LIMIT", Value::F32(G1_FIT_LIMIT)),
        ("G1_FIT", Value::U32(G1Form::Fit as u32)),
        ("G1_EXACT", Value::U32(G1Form::Exact as u32)),
        ("SQRT_PI", Value::F32(SQRT_PI)),
        ("NO_LIGHT", Value::U32(glint_core::scene::NO_LIGHT)),
        ("NO_COLOR", Value::U32(glint_core::geometry::NO_COLOR)),
        (
            "MAX_PASSED_HITS",
            Value::U32(glint_core::scene::MAX_PASSED_HITS),
        ),
        (
            "ALPHA_OPAQUE",
            Value::U32(glint_core::coverage::ALPHA_OPAQUE),
        ),
        ("ALPHA_MASK", Value::U32(glint_core::coverage::ALPHA_MASK)),
        ("ALPHA_BLEND", Value::U32(glint_core::coverage::ALPHA_BLEND)),
        (
            "MODEL_COOK_TORRANCE",
            Value::U32(glint_core::brdf::ModelKind::CookTorrance as u32),
        ),
        (
            "MODEL_GLTF_PBR",
            Value::U32(glint_core::brdf::ModelKind::GltfPbr as u32),
        ),
        (
            "MODEL_DIELECTRIC",
            Value::U32(glint_core::brdf::ModelKind::Dielectric as u32),
        ),
        (
            "DIELECTRIC_ENTERING_WORD",
            Value::U32(glint_core::brdf::dielectric::ENTERING_WORD as u32),
        ),
        (
            "DIELECTRIC_IOR_MIN",
            Value::F32(glint_core::brdf::dielectric::IOR_MIN),
        ),
        (
            "ATTENUATION_DISTANCE_MIN",
            Value::F32(glint_core::brdf::dielectric::ATTENUATION_DISTANCE_MIN),
        ),
        (
            "ATTENUATION_DISTANCE_MAX",
            Value::F32(glint_core::brdf::dielectric::ATTENUATION_DISTANCE_MAX),
        ),
        ("F32_MAX", Value::F32(f32::MAX)),
        (
            "MICROFACET_PHONG",
            Value::U32(glint_core::brdf::MicrofacetKind::Phong as u32),
        ),
        (
            "MICROFACET_GGX",
            Value::U32(glint_core::brdf::MicrofacetKind::Ggx as u32),
        ),
        ("GGX_ALPHA_MIN", Value::F32(glint_core::brdf::GGX_ALPHA_MIN)),
        (
            "SHEEN_ROUGHNESS_MIN",
            Value::F32(glint_core::brdf::SHEEN_ROUGHNESS_MIN),
        ),
        (
            "SHEEN_ALBEDO_OFFSET",
            Value::U32(glint_core::brdf::SHEEN_ALBEDO_OFFSET as u32),
        ),
        ("LIGHT_TRIANGLE", Value::U32(LightKind::Triangle as u32)),
        ("LIGHT_SPHERE", Value::U32(LightKind::Sphere as u32)),
        (
            "LIGHT_ENVIRONMENT",
            Value::U32(LightKind::Environment as u32),
        ),
        ("LIGHT_POINT", Value::U32(LightKind::Point as u32)),
        ("NO_TEXTURE", Value::U32(glint_core::texture::NO_TEXTURE)),
        ("SLOTS", Value::U32(glint_core::texture::SLOTS as u32)),
        ("UV_ROWS", Value::U32(glint_core::texture::UV_ROWS as u32)),
        (
            "ROW_WORDS",
            Value::U32(glint_core::texture::ROW_WORDS as u32),
        ),
        ("ROW_BITS", Value::U32(glint_core::texture::ROW_BITS as u32)),
        (
            "SLOTS_PER_ROW_WORD",
            Value::U32(glint_core::texture::SLOTS_PER_ROW_WORD as u32),
        ),
        ("SLOT_BASE_COLOR", Value::U32(Slot::BaseColor as u32)),
        (
            "SLOT_METALLIC_ROUGHNESS",
            Value::U32(Slot::MetallicRoughness as u32),
        ),
        ("SLOT_EMISSIVE", Value::U32(Slot::Emissive as u32)),
        ("SLOT_NORMAL", Value::U32(Slot::Normal as u32)),
        ("SLOT_SPECULAR", Value::U32(Slot::Specular as u32)),
        (
            "SLOT_SPECULAR_COLOR",
            Value::U32(Slot::SpecularColor as u32),
        ),
        ("SLOT_CLEARCOAT", Value::U32(Slot::Clearcoat as u32)),
        (
            "SLOT_CLEARCOAT_ROUGHNESS",
            Value::U32(Slot::ClearcoatRoughness as u32),
        ),
        ("SLOT_SHEEN_COLOR", Value::U32(Slot::SheenColor as u32)),
        (
            "SLOT_SHEEN_ROUGHNESS",
            Value::U32(Slot::SheenRoughness as u32),
        ),
        (
            "SLOT_CLEARCOAT_NORMAL",
            Value::U32(Slot::ClearcoatNormal as u32),
        ),
        ("SLOT_TRANSMISSION", Value::U32(Slot::Transmission as u32)),
        (
            "GLTF_PBR_COAT_NORMAL_WORD",
            Value::U32(glint_core::brdf::gltf_pbr::COAT_NORMAL_WORD as u32),
        ),
        ("NO_UV", Value::U32(glint_core::scene::NO_UV)),
        ("WRAP_REPEAT", Value::U32(glint_core::texture::WRAP_REPEAT)),
        ("WRAP_CLAMP", Value::U32(glint_core::texture::WRAP_CLAMP)),
        ("WRAP_MIRROR", Value::U32(glint_core::texture::WRAP_MIRROR)),
        (
            "TEXELS_RGBA32F",
            Value::U32(glint_core::texture::TEXELS_RGBA32F),
        ),
        (
            "TEXELS_RGBA8",
            Value::U32(glint_core::texture::TEXELS_RGBA8),
        ),
        (
            "TEXELS_RGBA8_SRGB",
            Value::U32(glint_core::texture::TEXELS_RGBA8_SRGB),
        ),
        ("SRGB_DECODE", Value::U32(glint_core::texture::SRGB_DECODE)),
        (
            "LINEAR_DECODE",
            Value::U32(glint_core::texture::LINEAR_DECODE),
        ),
        (
            "UV_ROW_WORDS",
            Value::U32(glint_core::geometry::UV_ROW_WORDS),
        ),
        (
            "UV_HAS_TANGENTS",
            Value::U32(glint_core::geometry::UV_HAS_TANGENTS),
        ),
        (
            "LIGHT_ENVIRONMENT_MAP",
            Value::U32(LightKind::EnvironmentMap as u32),
        ),
        ("LIGHT_SPOT", Value::U32(LightKind::Spot as u32)),
        (
            "LIGHT_DIRECTIONAL",
            Value::U32(LightKind::Directional as u32),
        ),
        ("DIMS_CAMERA", Value::U32(DIMS_CAMERA)),
        ("DIMS_PER_BOUNCE", Value::U32(DIMS_PER_BOUNCE)),
        ("LEAF", Value::U32(glint_core::bvh::wide::LEAF)),
        (
            "EMPTY_CHILD",
            Value::U32(glint_core::bvh::wide::EMPTY_CHILD),
        ),
        ("RAY_EPS", Value::F32(RAY_EPS)),
        ("MIS_NONE", Value::U32(MisMode::None.index())),
        ("MIS_EQUAL", Value::U32(MisMode::Equal.index())),
        ("MIS_BALANCE", Value::U32(MisMode::Balance.index())),
        ("MIS_POWER", Value::U32(MisMode::Power.index())),
        ("BSDF_REFLECTION", Value::U32(flags::FLAG_REFLECTION)),
        ("BSDF_TRANSMISSION", Value::U32(flags::FLAG_TRANSMISSION)),
        ("BSDF_DIFFUSE", Value::U32(flags::FLAG_DIFFUSE)),
        ("BSDF_GLOSSY", Value::U32(flags::FLAG_GLOSSY)),
        ("BSDF_SPECULAR", Value::U32(flags::FLAG_SPECULAR)),
        (
            "BSDF_EMPTY",
            Value::U32(glint_core::brdf::BsdfFlags::EMPTY.0),
        ),
        (
            "GLTF_PBR_ENTERING_WORD",
            Value::U32(glint_core::brdf::gltf_pbr::ENTERING_WORD as u32),
        ),
        (
            "GLTF_TRANSMISSION_FEATURE",
            Value::U32(glint_core::scene::GLTF_TRANSMISSION_FEATURE),
        ),
        (
            "MATERIAL_PAYLOAD_WORDS",
            Value::U32(MATERIAL_PAYLOAD_WORDS as u32),
        ),
    ];
    let module = naga::front::wgsl::parse_str(glint_gpu::shader::COMMON.1).expect("parses");
    let mut wgsl: Vec<(String, Value)> = Vec::new();
    for (_, c) in module.constants.iter() {
        let name = c.name.clone().expect("named constant");
        let value = match module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::F32(x)) => Value::F32(x),
            naga::Expression::Literal(naga::Literal::U32(x)) => Value::U32(x),
            ref e => panic!("common.wgsl's {name} is {e:?}: give it an f32 or u32 literal"),
        };
        wgsl.push((name, value));
    }
    for (name, value) in &wgsl {
        let twin = rust.iter().find(|(n, _)| n == name).unwrap_or_else(|| {
            panic!("common.wgsl's {name} has no Rust twin in this test: add it to both sides")
        });
        assert_eq!(&twin.1, value, "{name}: Rust {:?}, WGSL {value:?}", twin.1);
    }
    for (name, _) in &rust {
        assert!(
            wgsl.iter().any(|(n, _)| n == name),
            "{name} is missing from common.wgsl"
        );
    }
}

/// The material payload has room for every model's parameter list, and
/// holds the values in that list's order, a colour as three words: what
/// each model's `MODEL_from_material` reads. Checked with values that
/// differ in every word (a default model could hide a swap of two zeros).
#[test]
fn every_model_packs_its_parameters_into_the_payload_in_order() {
    use glint_core::brdf::{MATERIAL_PAYLOAD_WORDS, ModelKind, ParamValue};
    use glint_core::glam::Vec3;
    for kind in ModelKind::ALL {
        let words: usize = kind.params().iter().map(|p| p.kind.words()).sum();
        assert!(
            words <= MATERIAL_PAYLOAD_WORDS,
            "{} needs {words} payload words, the material has {MATERIAL_PAYLOAD_WORDS}",
            kind.name()
        );
        let mut model = kind.default_model();
        let mut next = 1.0f32;
        let mut want = Vec::new();
        for p in kind.params() {
            let v = match p.kind.default() {
                ParamValue::Scalar(_) => ParamValue::Scalar(next),
                ParamValue::Colour(_) => {
                    ParamValue::Colour(Vec3::new(next, next + 1.0, next + 2.0))
                }
            };
            next += p.kind.words() as f32;
            assert!(model.set(p.name, v), "{}.{}", kind.name(), p.name);
        }
        for p in kind.params() {
            match model.get(p.name).unwrap() {
                ParamValue::Scalar(x) => want.push(x),
                ParamValue::Colour(c) => want.extend(c.to_array()),
            }
        }
        // The words past the parameters are the model's per-hit inputs
        // (`the_per_hit_inputs_ride_in_the_payload_past_the_parameters`).
        assert_eq!(model.gpu_payload()[..words], want, "{}", kind.name());
        assert_eq!(
            glint_core::brdf::Model::from_gpu(*kind as u32, &model.gpu_payload()),
            Some(model),
            "{}",
            kind.name()
        );
        let gpu = GpuMaterial::from(&glint_core::brdf::Material {
            model,
            emission: Vec3::new(7.0, 8.0, 9.0),
        });
        assert_eq!((gpu.emission, gpu.model), ([7.0, 8.0, 9.0], *kind as u32));
    }
}

/// The models' per-hit inputs ride in the payload past their parameters:
/// glTF's coat normal at `COAT_NORMAL_WORD` and the dielectric's side at
/// `ENTERING_WORD` (their WGSL twins checked with the constants), and come
/// back from it: overlapping a parameter, or a `from_gpu` that drops one,
/// fails.
#[test]
fn the_per_hit_inputs_ride_in_the_payload_past_the_parameters() {
    use glint_core::brdf::gltf_pbr::{COAT_NORMAL_WORD, PARAMS};
    use glint_core::brdf::{GltfPbr, MATERIAL_PAYLOAD_WORDS, Model};
    use glint_core::glam::Vec3;
    let words: usize = PARAMS.iter().map(|p| p.kind.words()).sum();
    assert!(words <= COAT_NORMAL_WORD && COAT_NORMAL_WORD + 3 <= MATERIAL_PAYLOAD_WORDS);
    let nc = Vec3::new(0.36, -0.48, 0.8);
    let m = Model::GltfPbr(GltfPbr {
        coat_normal: nc,
        ..GltfPbr::default()
    });
    let p = m.gpu_payload();
    assert_eq!(p[COAT_NORMAL_WORD..COAT_NORMAL_WORD + 3], nc.to_array());
    assert_eq!(Model::from_gpu(m.kind() as u32, &p), Some(m));
    use glint_core::brdf::RoughDielectric;
    use glint_core::brdf::dielectric::{ENTERING_WORD, PARAMS as DIELECTRIC};
    let words: usize = DIELECTRIC.iter().map(|p| p.kind.words()).sum();
    assert!(words <= ENTERING_WORD && ENTERING_WORD < MATERIAL_PAYLOAD_WORDS);
    for entering in [true, false] {
        let m = Model::Dielectric(RoughDielectric {
            entering,
            ..RoughDielectric::default()
        });
        let p = m.gpu_payload();
        assert_eq!(p[ENTERING_WORD], f32::from(u8::from(entering)));
        assert_eq!(Model::from_gpu(m.kind() as u32, &p), Some(m));
    }
}

/// The renderer's binding table is the WGSL's: every `@binding` of the
/// composed path tracer is in `glint_gpu::bindings::Binding` with its name,
/// index and access (read or read-write storage), and every table entry is
/// in the WGSL. A binding renumbered, renamed or made writable on one side
/// fails here.
#[test]
fn the_binding_table_is_the_wgsl_bindings() {
    use glint_gpu::bindings::{Access, Binding};
    let module = naga::front::wgsl::parse_str(&pathtrace_source()).expect("parses");
    let mut wgsl: Vec<(String, u32, Access)> = Vec::new();
    for (_, g) in module.global_variables.iter() {
        let Some(rb) = &g.binding else { continue };
        let name = g.name.clone().unwrap_or_default();
        assert_eq!(rb.group, 0, "{name} is not in group 0");
        let naga::AddressSpace::Storage { access } = g.space else {
            panic!("{name} is bound but is not a storage buffer: {:?}", g.space)
        };
        let access = if access.contains(naga::StorageAccess::STORE) {
            Access::ReadWrite
        } else {
            Access::Read
        };
        wgsl.push((name, rb.binding, access));
    }
    for b in Binding::ALL {
        let want = (b.wgsl_name().to_string(), b.index(), b.access());
        assert!(
            wgsl.contains(&want),
            "{b:?}: the table says {want:?}, the WGSL has {:?}",
            wgsl.iter().find(|w| w.0 == want.0)
        );
    }
    assert_eq!(
        wgsl.len(),
        Binding::ALL.len(),
        "the WGSL binds {wgsl:?}, the table has {} entries",
        Binding::ALL.len()
    );
}

/// No shader that glint dispatches repeatedly binds a uniform buffer: the
/// software adapter CI uses (lavapipe 22.3) compiles and leaks a shader
/// variant per dispatch for uniforms that reach control flow
/// (`PARAMS_USAGE` in `renderer/mod.rs`; `tests/memory.rs` measures it). This
/// says so at once, where a driver without the leak would let a uniform
/// back in unnoticed.
#[test]
fn dispatched_shaders_bind_no_uniform_buffers() {
    for (name, source) in [
        ("pathtrace", pathtrace_source()),
        ("display", display_source()),
    ] {
        let module = naga::front::wgsl::parse_str(&source).expect("parses");
        let uniforms: Vec<String> = module
            .global_variables
            .iter()
            .filter(|(_, g)| g.space == naga::AddressSpace::Uniform)
            .map(|(_, g)| g.name.clone().unwrap_or_default())
            .collect();
        assert!(
            uniforms.is_empty(),
            "the {name} shader binds uniform buffers {uniforms:?}: bind them as \
             var<storage, read> (and the buffer with PARAMS_USAGE), see renderer/mod.rs"
        );
    }
}

#[test]
fn display_params_match_wgsl_reflection() {
    check(
        &display_source(),
        vec![layout!(
            "DisplayParams",
            DisplayParams,
            [
                width,
                height,
                passes,
                scale,
                row_cursor,
                preview_stride,
                preview_rows,
                tonemap
            ]
        )],
    );
}

#[test]
fn rust_structs_match_wgsl_reflection() {
    let expected = vec![
        layout!("Material", GpuMaterial, [emission, model, payload]),
        layout!(
            "Triangle",
            Triangle,
            [
                p0,
                material,
                p1,
                light,
                p2,
                double_sided,
                n0,
                uvs,
                n1,
                camera_culls_back,
                n2,
                colors
            ]
        ),
        layout!("Sphere", Sphere, [center, radius, material, light, _pad]),
        layout!("Coverage", Coverage, [mode, cutoff, alpha, texture]),
        layout!("TriangleColors", TriangleColors, [rgba]),
        layout!("WideNode", GpuWideNode, [origin, exponents, child, lo, hi]),
        layout!(
            "Instance",
            Instance,
            [world_from_object, object_from_world, mesh, root, _pad]
        ),
        layout!("Light", Light, [kind, index, pmf, cdf]),
        layout!("TextureInfo", TextureInfo, [offset, width, height, sampler]),
        layout!(
            "MaterialTextures",
            MaterialTextures,
            [
                base_metallic,
                specular_color_roughness,
                sheen_color_roughness,
                attenuation,
                slots,
                slot_rows,
                normal_scale,
                specular_factor,
                ior,
                model,
                clearcoat,
                clearcoat_roughness,
                clearcoat_normal_scale,
                transmission,
                thickness,
                _pad
            ]
        ),
        layout!(
            "PunctualLight",
            PunctualLight,
            [position, kind, direction, cos_outer, intensity, cos_inner]
        ),
        layout!(
            "Params",
            GpuParams,
            [
                cam_position,
                width,
                cam_forward,
                height,
                cam_up,
                pass_index,
                cam_right,
                seed,
                tan_half_fov,
                aspect,
                row_offset,
                light_count,
                preview_stride,
                environment_light,
                env_width,
                env_height,
                env_integral,
                ortho_half_height,
                env_rotation,
                environment_radiance,
                _pad2
            ]
        ),
    ];
    check(&pathtrace_source(), expected);
}

/// The parity kernels' queries and results (`tests/parity`), which
/// `gpu_parity.rs` uploads and reads back as bytes, against their kernels.
#[test]
fn parity_kernel_structs_match_wgsl_reflection() {
    use glint_gpu::shader::{
        bvh_parity_source, environment_map_parity_source, parity_source, texture_parity_source,
    };
    use parity::*;
    check(
        &parity_source(),
        vec![
            layout!(
                "ParityIn",
                ParityIn,
                [n, alpha, l, mis_p, v, mis_q, kd, _pad0, ks, _pad1, u, _pad2]
            ),
            layout!(
                "ParityOut",
                ParityOut,
                [
                    d,
                    g,
                    pdf,
                    sample_pdf,
                    f,
                    sample_valid,
                    eval,
                    w_equal,
                    sample_l,
                    w_balance,
                    sample_weight,
                    w_power,
                    eval_pdf_f,
                    eval_pdf_pdf,
                    sample_flags,
                    sample_eta,
                    lobes,
                    _pad3
                ]
            ),
        ],
    );
    check(
        &texture_parity_source(),
        vec![
            layout!(
                "TextureQuery",
                TextureQuery,
                [uv0, uv1, uv2, texture, slots, uvs, s, tangent, ng]
            ),
            layout!(
                "TextureResult",
                TextureResult,
                [
                    sample,
                    payload,
                    emission,
                    model,
                    normal,
                    _pad,
                    coat_normal,
                    _pad1
                ]
            ),
        ],
    );
    check(
        &glint_gpu::shader::model_parity_source(),
        vec![
            layout!(
                "ModelParityIn",
                ModelParityIn,
                [n, model, l, _pad0, v, _pad1, u, _pad2, payload]
            ),
            layout!(
                "ModelParityOut",
                ModelParityOut,
                [
                    eval,
                    pdf,
                    eval_pdf_f,
                    eval_pdf_pdf,
                    sample_l,
                    sample_pdf,
                    sample_weight,
                    sample_valid,
                    diffuse,
                    sample_flags,
                    specular,
                    sample_eta,
                    d,
                    vis,
                    g1,
                    lobes
                ]
            ),
        ],
    );
    check(
        &environment_map_parity_source(),
        vec![
            layout!("MapQuery", MapQuery, [u, _pad, dir]),
            layout!(
                "MapResult",
                MapResult,
                [wi, pdf, radiance, valid, lookup, pdf_dir, row, texel, _pad]
            ),
        ],
    );
    check(
        &bvh_parity_source(1),
        vec![
            layout!("BvhQuery", BvhQuery, [origin, t_max, dir, _pad]),
            layout!(
                "BvhResult",
                BvhResult,
                [t, index, b1, b2, kind, occluded, instance, _pad]
            ),
        ],
    );
}

/// Parses and validates `source` and compares each Rust layout with naga's.
fn check(source: &str, expected: Vec<RustLayout>) {
    let module = naga::front::wgsl::parse_str(source).expect("the composed shader parses");
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .expect("the composed path tracer validates");
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).expect("layouts");

    for rust in expected {
        let (handle, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(rust.name))
            .unwrap_or_else(|| panic!("WGSL has no struct {}", rust.name));
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{} is not a struct", rust.name)
        };
        let align = layouter[handle].alignment * 1;
        assert_eq!(
            *span as usize, rust.size,
            "{}: WGSL size {span}, Rust size {}",
            rust.name, rust.size
        );
        assert_eq!(
            rust.size % align as usize,
            0,
            "{}: Rust size {} is not a multiple of the WGSL alignment {align}",
            rust.name,
            rust.size
        );
        assert_eq!(
            members.len(),
            rust.fields.len(),
            "{}: field count",
            rust.name
        );
        for (m, (field, offset)) in members.iter().zip(&rust.fields) {
            assert_eq!(
                m.name.as_deref(),
                Some(*field),
                "{}: field order",
                rust.name
            );
            assert_eq!(
                m.offset as usize, *offset,
                "{}.{field}: WGSL offset {}, Rust offset {offset}",
                rust.name, m.offset
            );
        }
    }
}

/// display_tonemap.wgsl's `TONEMAP_*` tags are glint-core's `Tonemap`
/// discriminants, one for each operator.
#[test]
fn tonemap_tags_are_the_rust_ones() {
    use glint_core::tonemap::Tonemap;
    let module =
        naga::front::wgsl::parse_str(&glint_gpu::shader::display_source()).expect("parses");
    let mut seen = 0;
    for (_, c) in module.constants.iter() {
        let name = c.name.clone().expect("named constant");
        let Some(op) = name.strip_prefix("TONEMAP_") else {
            continue;
        };
        let naga::Expression::Literal(naga::Literal::U32(tag)) = module.global_expressions[c.init]
        else {
            panic!("{name} is not a u32 literal");
        };
        let t = Tonemap::ALL
            .into_iter()
            .find(|t| t.name().eq_ignore_ascii_case(op))
            .unwrap_or_else(|| panic!("{name} names no Tonemap"));
        assert_eq!(t as u32, tag, "{name}");
        seen += 1;
    }
    assert_eq!(seen, Tonemap::ALL.len(), "a TONEMAP_ tag per operator");
}
