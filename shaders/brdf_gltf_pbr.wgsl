// Mirror of glint-core::brdf::gltf_pbr, function for function and in the
// same order of operations: glTF 2.0's metallic-roughness BRDF (Appendix B
// with KHR_materials_ior and KHR_materials_specular) over the GGX of
// brdf_ggx.wgsl, its two-lobe sampler and its pdf. A Rust method
// `GltfPbr::name` is `gltf_pbr_name` here. See brdf/gltf_pbr.rs for the
// formulas and their sources.

struct GltfPbr {
    base_color: vec3<f32>,
    metallic: f32,
    roughness: f32,
    ior: f32,
    specular: f32,
    specular_color: vec3<f32>,
    // The trace's energy compensation (GGX_COMPENSATION), as
    // GltfPbr::energy_compensation.
    compensate: u32,
}

// The material's payload as `Model::gpu_payload` packs it (PARAMS order:
// base_color, metallic, roughness, ior, specular, specular_color), under
// the context's energy compensation (`GltfPbr::in_context`).
fn gltf_pbr_from_material(mat: Material) -> GltfPbr {
    let p = mat.payload;
    return GltfPbr(vec3<f32>(p[0], p[1], p[2]), p[3], p[4], p[5], p[6], vec3<f32>(p[7], p[8], p[9]), GGX_COMPENSATION);
}

// Material { model: GltfPbr(g), emission }.
fn gltf_pbr_material(g: GltfPbr, emission: vec3<f32>) -> Material {
    var p: array<f32, MATERIAL_PAYLOAD_WORDS>;
    p[0] = g.base_color.x;
    p[1] = g.base_color.y;
    p[2] = g.base_color.z;
    p[3] = g.metallic;
    p[4] = g.roughness;
    p[5] = g.ior;
    p[6] = g.specular;
    p[7] = g.specular_color.x;
    p[8] = g.specular_color.y;
    p[9] = g.specular_color.z;
    return Material(emission, MODEL_GLTF_PBR, p);
}

fn schlick_weight(c: f32) -> f32 {
    let t = 1.0 - min(abs(c), 1.0);
    let t2 = t * t;
    return t2 * t2 * t;
}

fn mean3(c: vec3<f32>) -> f32 {
    return (c.x + c.y + c.z) / 3.0;
}

fn max_element3(c: vec3<f32>) -> f32 {
    return max(c.x, max(c.y, c.z));
}

fn gltf_pbr_metallic_clamped(g: GltfPbr) -> f32 {
    return clamp(g.metallic, 0.0, 1.0);
}

fn gltf_pbr_specular_clamped(g: GltfPbr) -> f32 {
    return clamp(g.specular, 0.0, 1.0);
}

fn gltf_pbr_ndf(g: GltfPbr) -> GgxNdf {
    return GgxNdf(ggx_alpha_from_roughness(g.roughness));
}

fn f0_of_ior(ior: f32) -> f32 {
    if (ior == 1.5) {
        return 0.04;
    }
    let r = (ior - 1.0) / (ior + 1.0);
    return r * r;
}

fn gltf_pbr_dielectric_f0(g: GltfPbr) -> vec3<f32> {
    return min(f0_of_ior(g.ior) * g.specular_color, vec3<f32>(1.0));
}

// GltfPbr::fresnels: Schlick's F of the dielectric and of the metal.
struct Fresnels {
    dielectric: vec3<f32>,
    metal: vec3<f32>,
}

fn gltf_pbr_fresnels(g: GltfPbr, w: f32) -> Fresnels {
    let f0 = gltf_pbr_dielectric_f0(g);
    let fd = f0 + (vec3<f32>(1.0) - f0) * w;
    let fm = g.base_color + (vec3<f32>(1.0) - g.base_color) * w;
    return Fresnels(fd, fm);
}

fn gltf_pbr_lobes(g: GltfPbr) -> u32 {
    let metallic = gltf_pbr_metallic_clamped(g);
    let diffuse = metallic < 1.0 && any(g.base_color != vec3<f32>(0.0));
    let glossy = metallic > 0.0 || gltf_pbr_specular_clamped(g) > 0.0;
    let a = gltf_pbr_ndf(g).alpha;
    let near_mirror = NEAR_MIRROR_ALPHA > 0.0 && 2.0 / (a * a) - 2.0 >= NEAR_MIRROR_ALPHA;
    return bsdf_flags_reflection(diffuse, glossy, near_mirror);
}

// GltfPbr::specular_probability; a negative value is Rust's `None`.
fn gltf_pbr_specular_probability(g: GltfPbr, n_dot_v: f32) -> f32 {
    let metallic = gltf_pbr_metallic_clamped(g);
    let s = gltf_pbr_specular_clamped(g);
    let fr = gltf_pbr_fresnels(g, schlick_weight(n_dot_v));
    let fd = fr.dielectric;
    let fm = fr.metal;
    let specular = (1.0 - metallic) * (s * mean3(fd)) + metallic * mean3(fm);
    let diffuse = (1.0 - metallic) * ((1.0 - s * max_element3(fd)) * mean3(g.base_color));
    let total = specular + diffuse;
    if (total > 0.0) {
        return specular / total;
    }
    return -1.0;
}

fn gltf_pbr_eval_lobes(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> Lobes {
    return gltf_pbr_eval_pdf_lobes(g, n, l, v).lobes;
}

fn gltf_pbr_pdf(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> f32 {
    return gltf_pbr_eval_pdf_lobes(g, n, l, v).pdf;
}

fn gltf_pbr_eval_pdf_lobes(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> LobesPdf {
    let n_dot_l = dot3(l, n);
    let n_dot_v = dot3(v, n);
    let none = LobesPdf(Lobes(vec3<f32>(0.0), vec3<f32>(0.0)), 0.0);
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) {
        return none;
    }
    let ps = gltf_pbr_specular_probability(g, n_dot_v);
    if (ps < 0.0) {
        return none;
    }
    let hm = half_vector(l, v);
    if (hm.w == 0.0) {
        return none;
    }
    let h = hm.xyz;
    let metallic = gltf_pbr_metallic_clamped(g);
    let s = gltf_pbr_specular_clamped(g);
    let ndf = gltf_pbr_ndf(g);
    let d = ggx_ndf_distribution(ndf, n, h);
    let fr = gltf_pbr_fresnels(g, schlick_weight(dot3(v, h)));
    let fd = fr.dielectric;
    let fm = fr.metal;
    let dv = d * ggx_ndf_visibility(ndf, n_dot_l, n_dot_v);
    let base = (1.0 - metallic) * (1.0 - s * max_element3(fd));
    var tint: vec3<f32>;
    if (g.compensate != 0u) {
        let e = ggx_albedo(n_dot_v, g.roughness);
        let k = (1.0 - e) / e;
        let f0 = gltf_pbr_dielectric_f0(g);
        tint = (1.0 - metallic) * s * (fd * (vec3<f32>(1.0) + f0 * k))
            + metallic * (fm * (vec3<f32>(1.0) + g.base_color * k));
    } else {
        tint = (1.0 - metallic) * s * fd + metallic * fm;
    }
    let lobes = Lobes(n_dot_l * (base * g.base_color / PI), n_dot_l * (dv * tint));
    let p_diffuse = n_dot_l / PI;
    let p_specular = ggx_ndf_pdf_visible_reflected_given_d(ndf, d, n_dot_v);
    return LobesPdf(lobes, (1.0 - ps) * p_diffuse + ps * p_specular);
}

fn gltf_pbr_sample(g: GltfPbr, n: vec3<f32>, v: vec3<f32>, u: vec3<f32>) -> BsdfSample {
    let n_dot_v = dot3(v, n);
    if (n_dot_v <= 0.0) {
        return invalid_sample();
    }
    let ps = gltf_pbr_specular_probability(g, n_dot_v);
    if (ps < 0.0) {
        return invalid_sample();
    }
    let frame = frame_from_normal(n);
    var l: vec3<f32>;
    var flags: u32;
    if (u.x < 1.0 - ps) {
        l = frame_to_world(frame, sample_cosine_hemisphere(u.y, u.z));
        flags = BSDF_DIFFUSE | BSDF_REFLECTION;
    } else {
        let m_local = ggx_ndf_sample_visible_normal(gltf_pbr_ndf(g), frame_to_local(frame, v), u.y, u.z);
        let m = frame_to_world(frame, m_local);
        let v_dot_m = dot3(v, m);
        if (v_dot_m <= 0.0) {
            return invalid_sample();
        }
        l = 2.0 * v_dot_m * m - v;
        flags = BSDF_GLOSSY | BSDF_REFLECTION;
    }
    if (dot3(l, n) <= 0.0) {
        return invalid_sample();
    }
    return reflected_sample(l, gltf_pbr_eval_pdf_lobes(g, n, l, v), flags);
}
