// Mirror of glint-core::brdf::gltf_pbr, function for function and in the
// same order of operations: glTF 2.0's metallic-roughness BRDF (Appendix B
// with KHR_materials_ior and KHR_materials_specular) over the GGX of
// brdf_ggx.wgsl, under KHR_materials_sheen's layer (brdf_sheen.wgsl) and
// KHR_materials_clearcoat's, its four-lobe sampler and its pdf. A Rust
// method `GltfPbr::name` is `gltf_pbr_name` here. See brdf/gltf_pbr.rs for
// the formulas and their sources.

struct GltfPbr {
    base_color: vec3<f32>,
    metallic: f32,
    roughness: f32,
    ior: f32,
    specular: f32,
    specular_color: vec3<f32>,
    clearcoat: f32,
    clearcoat_roughness: f32,
    sheen_color: vec3<f32>,
    sheen_roughness: f32,
    transmission: f32,
    thickness: f32,
    attenuation_color: vec3<f32>,
    attenuation_distance: f32,
    // The trace's energy compensation (GGX_COMPENSATION), as
    // GltfPbr::energy_compensation.
    compensate: u32,
    // The hit's coat normal, 0 for n (GltfPbr::coat_normal).
    coat_normal: vec3<f32>,
    // The hit's side (GltfPbr::entering).
    entering: bool,
}

// The material's payload as `Model::gpu_payload` packs it (PARAMS order:
// base_color, metallic, roughness, ior, specular, specular_color,
// clearcoat, clearcoat_roughness, sheen_color, sheen_roughness,
// transmission, thickness, attenuation_color, attenuation_distance, then
// the hit's coat normal and side), under the context's energy compensation
// (`GltfPbr::in_context`).
fn gltf_pbr_from_material(mat: Material) -> GltfPbr {
    let p = mat.payload;
    let c = GLTF_PBR_COAT_NORMAL_WORD;
    return GltfPbr(vec3<f32>(p[0], p[1], p[2]), p[3], p[4], p[5], p[6], vec3<f32>(p[7], p[8], p[9]), p[10], p[11], vec3<f32>(p[12], p[13], p[14]), p[15], p[16], p[17], vec3<f32>(p[18], p[19], p[20]), p[21], GGX_COMPENSATION, vec3<f32>(p[c], p[c + 1u], p[c + 2u]), p[GLTF_PBR_ENTERING_WORD] != 0.0);
}

// Model::at_hit for this model: the payload's side set.
fn gltf_pbr_material_at_hit(mat: Material, nc: vec3<f32>, front: bool) -> Material {
    var m = gltf_pbr_material_with_coat_normal(mat, nc);
    m.payload[GLTF_PBR_ENTERING_WORD] = select(0.0, 1.0, front);
    return m;
}

// Model::with_coat_normal for this model: the payload's coat normal set.
fn gltf_pbr_material_with_coat_normal(mat: Material, nc: vec3<f32>) -> Material {
    var m = mat;
    m.payload[GLTF_PBR_COAT_NORMAL_WORD] = nc.x;
    m.payload[GLTF_PBR_COAT_NORMAL_WORD + 1u] = nc.y;
    m.payload[GLTF_PBR_COAT_NORMAL_WORD + 2u] = nc.z;
    return m;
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
    p[10] = g.clearcoat;
    p[11] = g.clearcoat_roughness;
    p[12] = g.sheen_color.x;
    p[13] = g.sheen_color.y;
    p[14] = g.sheen_color.z;
    p[15] = g.sheen_roughness;
    p[16] = g.transmission;
    p[17] = g.thickness;
    p[18] = g.attenuation_color.x;
    p[19] = g.attenuation_color.y;
    p[20] = g.attenuation_color.z;
    p[21] = g.attenuation_distance;
    p[GLTF_PBR_COAT_NORMAL_WORD] = g.coat_normal.x;
    p[GLTF_PBR_COAT_NORMAL_WORD + 1u] = g.coat_normal.y;
    p[GLTF_PBR_COAT_NORMAL_WORD + 2u] = g.coat_normal.z;
    p[GLTF_PBR_ENTERING_WORD] = select(0.0, 1.0, g.entering);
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

fn gltf_pbr_clearcoat_clamped(g: GltfPbr) -> f32 {
    return clamp(g.clearcoat, 0.0, 1.0);
}

// GltfPbr::transmission_weight; 0 where the pipeline is specialised on a
// scene without glTF transmission (HAS_GLTF_TRANSMISSION).
fn gltf_pbr_transmission_weight(g: GltfPbr) -> f32 {
    if (!HAS_GLTF_TRANSMISSION) {
        return 0.0;
    }
    return (1.0 - gltf_pbr_metallic_clamped(g)) * clamp(g.transmission, 0.0, 1.0);
}

fn gltf_pbr_glass(g: GltfPbr) -> RoughDielectric {
    return RoughDielectric(gltf_pbr_ndf(g).alpha, g.ior, g.base_color, g.attenuation_color, g.attenuation_distance, G1_FIT, MICROFACET_GGX, g.thickness <= 0.0, g.entering);
}

fn gltf_pbr_glass_probability(g: GltfPbr, n_dot_v: f32, nc_dot_v: f32) -> f32 {
    let tau = gltf_pbr_transmission_weight(g);
    if (tau <= 0.0) {
        return 0.0;
    }
    if (tau >= 1.0 || !gltf_pbr_lobe_probabilities(g, n_dot_v, nc_dot_v).valid) {
        return 1.0;
    }
    return tau;
}

fn gltf_pbr_absorption(g: GltfPbr) -> vec3<f32> {
    if (gltf_pbr_transmission_weight(g) > 0.0) {
        return dielectric_absorption(gltf_pbr_glass(g));
    }
    return vec3<f32>(0.0);
}

fn gltf_pbr_ndf(g: GltfPbr) -> GgxNdf {
    return GgxNdf(ggx_alpha_from_roughness(g.roughness));
}

fn gltf_pbr_coat_ndf(g: GltfPbr) -> GgxNdf {
    return GgxNdf(ggx_alpha_from_roughness(g.clearcoat_roughness));
}

// GltfPbr::sheen: `has_sheen` is Rust's `is_some()`.
fn gltf_pbr_has_sheen(g: GltfPbr) -> bool {
    return max_element3(g.sheen_color) > 0.0;
}

fn gltf_pbr_sheen(g: GltfPbr) -> CharlieSheen {
    return charlie_sheen_from_roughness(g.sheen_roughness);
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

fn gltf_pbr_coat_normal_or(g: GltfPbr, n: vec3<f32>) -> vec3<f32> {
    if (all(g.coat_normal == vec3<f32>(0.0))) {
        return n;
    }
    return g.coat_normal;
}

fn gltf_pbr_coat_fresnel(g: GltfPbr, n_dot_v: f32) -> f32 {
    let w = schlick_weight(n_dot_v);
    return w + 0.04 * (1.0 - w);
}

fn gltf_pbr_coat_weight(g: GltfPbr, nc_dot_v: f32) -> f32 {
    if (nc_dot_v > 0.0) {
        return gltf_pbr_clearcoat_clamped(g) * gltf_pbr_coat_fresnel(g, nc_dot_v);
    }
    return 0.0;
}

fn gltf_pbr_sheen_albedo_scaling(g: GltfPbr, n_dot_l: f32, n_dot_v: f32) -> f32 {
    let c = max_element3(g.sheen_color);
    let ev = sheen_albedo(n_dot_v, g.sheen_roughness);
    let el = sheen_albedo(n_dot_l, g.sheen_roughness);
    return clamp(min(1.0 - c * ev, 1.0 - c * el), 0.0, 1.0);
}

fn gltf_pbr_narrow(a: f32) -> bool {
    return NEAR_MIRROR_ALPHA > 0.0 && 2.0 / (a * a) - 2.0 >= NEAR_MIRROR_ALPHA;
}

fn gltf_pbr_lobes(g: GltfPbr) -> u32 {
    let tau = gltf_pbr_transmission_weight(g);
    var opaque = BSDF_EMPTY;
    if (tau < 1.0) {
        opaque = gltf_pbr_opaque_lobes(g);
    }
    if (tau > 0.0) {
        return opaque | dielectric_lobes(gltf_pbr_glass(g));
    }
    return opaque;
}

fn gltf_pbr_opaque_lobes(g: GltfPbr) -> u32 {
    let metallic = gltf_pbr_metallic_clamped(g);
    let has_coat = gltf_pbr_clearcoat_clamped(g) > 0.0;
    let has_sheen = gltf_pbr_has_sheen(g);
    let diffuse = metallic < 1.0 && any(g.base_color != vec3<f32>(0.0));
    let glossy = metallic > 0.0 || gltf_pbr_specular_clamped(g) > 0.0 || has_coat || has_sheen;
    let near_mirror = gltf_pbr_narrow(gltf_pbr_ndf(g).alpha)
        && (!has_coat || gltf_pbr_narrow(gltf_pbr_coat_ndf(g).alpha))
        && !has_sheen;
    return bsdf_flags_reflection(diffuse, glossy, near_mirror);
}

// GltfPbr::has_specular: some metal, or a dielectric specular factor above 0.
fn gltf_pbr_has_specular(g: GltfPbr) -> bool {
    return gltf_pbr_metallic_clamped(g) > 0.0 || gltf_pbr_specular_clamped(g) > 0.0;
}

// GltfPbr::is_lambertian: the diffuse base its only lobe.
fn gltf_pbr_is_lambertian(g: GltfPbr) -> bool {
    return !gltf_pbr_has_specular(g)
        && !(gltf_pbr_clearcoat_clamped(g) > 0.0)
        && !gltf_pbr_has_sheen(g)
        && gltf_pbr_transmission_weight(g) <= 0.0;
}

// GltfPbr::lambertian_eval_pdf: `(N·L)·base/π` and `(N·L)/π`; zero where
// L or V is below the surface or the base is black.
fn gltf_pbr_lambertian_eval_pdf(g: GltfPbr, n_dot_l: f32, n_dot_v: f32) -> LobesPdf {
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0 || !(mean3(g.base_color) > 0.0)) {
        return LobesPdf(Lobes(vec3<f32>(0.0), vec3<f32>(0.0)), 0.0);
    }
    return LobesPdf(Lobes(n_dot_l * (g.base_color / PI), vec3<f32>(0.0)), n_dot_l / PI);
}

// GltfPbr::specular_tint: `(1 − m)·s·Fd + m·Fm`, each term scaled by
// Turquin 2019's `1 + F0·(1 − E)/E` where energy is compensated.
fn gltf_pbr_specular_tint(g: GltfPbr, n_dot_v: f32, metallic: f32, s: f32, fd: vec3<f32>, fm: vec3<f32>) -> vec3<f32> {
    if (g.compensate != 0u) {
        let e = ggx_albedo(n_dot_v, g.roughness);
        let k = (1.0 - e) / e;
        let f0 = gltf_pbr_dielectric_f0(g);
        return (1.0 - metallic) * s * (fd * (vec3<f32>(1.0) + f0 * k))
            + metallic * (fm * (vec3<f32>(1.0) + g.base_color * k));
    }
    return (1.0 - metallic) * s * fd + metallic * fm;
}

// GltfPbr's LobeProbabilities; `valid` false is Rust's `None`.
struct LobeProbabilities {
    diffuse: f32,
    specular: f32,
    clearcoat: f32,
    sheen: f32,
    valid: bool,
}

fn gltf_pbr_lobe_probabilities(g: GltfPbr, n_dot_v: f32, nc_dot_v: f32) -> LobeProbabilities {
    let metallic = gltf_pbr_metallic_clamped(g);
    let s = gltf_pbr_specular_clamped(g);
    let fr = gltf_pbr_fresnels(g, schlick_weight(n_dot_v));
    let fd = fr.dielectric;
    let fm = fr.metal;
    var specular = (1.0 - metallic) * (s * mean3(fd)) + metallic * mean3(fm);
    var diffuse = (1.0 - metallic) * ((1.0 - s * max_element3(fd)) * mean3(g.base_color));
    var sheen = 0.0;
    if (gltf_pbr_has_sheen(g)) {
        let e = sheen_albedo(n_dot_v, g.sheen_roughness);
        let scale = clamp(1.0 - max_element3(g.sheen_color) * e, 0.0, 1.0);
        specular = specular * scale;
        diffuse = diffuse * scale;
        sheen = mean3(g.sheen_color) * e;
    }
    let coat = gltf_pbr_coat_weight(g, nc_dot_v);
    let under = 1.0 - coat;
    let total = under * (diffuse + specular + sheen) + coat;
    if (total > 0.0) {
        return LobeProbabilities(under * diffuse / total, under * specular / total, coat / total, under * sheen / total, true);
    }
    return LobeProbabilities(0.0, 0.0, 0.0, 0.0, false);
}

fn gltf_pbr_eval_lobes(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> Lobes {
    return gltf_pbr_eval_pdf_lobes(g, n, l, v).lobes;
}

fn gltf_pbr_pdf(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> f32 {
    return gltf_pbr_eval_pdf_lobes(g, n, l, v).pdf;
}

fn gltf_pbr_eval_pdf_lobes(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> LobesPdf {
    return gltf_pbr_eval_pdf_lobes_given(g, n, l, v, no_lobe_probabilities());
}

// The lobe probabilities of no view: `given` as Rust's None.
fn no_lobe_probabilities() -> LobeProbabilities {
    return LobeProbabilities(0.0, 0.0, 0.0, 0.0, false);
}

// GltfPbr::eval_pdf_parts: `given`, where valid, is the lobe probabilities
// at this view the caller has (gltf_pbr_sample chose its lobe by them).
fn gltf_pbr_eval_pdf_lobes_given(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, given: LobeProbabilities) -> LobesPdf {
    if (gltf_pbr_is_lambertian(g)) {
        return gltf_pbr_lambertian_eval_pdf(g, dot3(l, n), dot3(v, n));
    }
    let opaque = gltf_pbr_opaque_eval_pdf_lobes(g, n, l, v, given);
    let tau = gltf_pbr_transmission_weight(g);
    if (tau <= 0.0) {
        return opaque;
    }
    let n_dot_v = dot3(v, n);
    if (n_dot_v <= 0.0) {
        return LobesPdf(Lobes(vec3<f32>(0.0), vec3<f32>(0.0)), 0.0);
    }
    let p_glass = gltf_pbr_glass_probability(g, n_dot_v, dot3(v, gltf_pbr_coat_normal_or(g, n)));
    let glass = dielectric_eval_pdf_lobes(gltf_pbr_glass(g), n, l, v);
    let lobes = Lobes((1.0 - tau) * opaque.lobes.diffuse, (1.0 - tau) * opaque.lobes.specular + tau * glass.lobes.specular);
    let pdf = (1.0 - p_glass) * opaque.pdf + p_glass * glass.pdf;
    return LobesPdf(lobes, pdf);
}

fn gltf_pbr_opaque_eval_pdf_lobes(g: GltfPbr, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, given: LobeProbabilities) -> LobesPdf {
    let n_dot_l = dot3(l, n);
    let n_dot_v = dot3(v, n);
    let none = LobesPdf(Lobes(vec3<f32>(0.0), vec3<f32>(0.0)), 0.0);
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) {
        return none;
    }
    let nc = gltf_pbr_coat_normal_or(g, n);
    let nc_dot_l = dot3(l, nc);
    let nc_dot_v = dot3(v, nc);
    var p = given;
    if (!p.valid) {
        p = gltf_pbr_lobe_probabilities(g, n_dot_v, nc_dot_v);
    }
    if (!p.valid) {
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
    // Without a specular lobe its D, visibility and tint are not computed.
    let has_specular = gltf_pbr_has_specular(g);
    var d = 0.0;
    if (has_specular) {
        d = ggx_ndf_distribution(ndf, n, h);
    }
    let has_coat = gltf_pbr_clearcoat_clamped(g) > 0.0;
    let coat_ndf = gltf_pbr_coat_ndf(g);
    var dc = 0.0;
    if (has_coat) {
        dc = ggx_ndf_distribution(coat_ndf, nc, h);
    }
    let fr = gltf_pbr_fresnels(g, schlick_weight(dot3(v, h)));
    let fd = fr.dielectric;
    let fm = fr.metal;
    let base = (1.0 - metallic) * (1.0 - s * max_element3(fd));
    var diffuse = n_dot_l * (base * g.base_color / PI);
    var specular = vec3<f32>(0.0);
    if (has_specular) {
        let dv = d * ggx_ndf_visibility(ndf, n_dot_l, n_dot_v);
        specular = n_dot_l * (dv * gltf_pbr_specular_tint(g, n_dot_v, metallic, s, fd, fm));
    }
    if (gltf_pbr_has_sheen(g)) {
        let sheen = gltf_pbr_sheen(g);
        let scale = gltf_pbr_sheen_albedo_scaling(g, n_dot_l, n_dot_v);
        let ds = charlie_sheen_distribution(sheen, n, h) * charlie_sheen_visibility(sheen, n_dot_l, n_dot_v);
        diffuse = scale * diffuse;
        specular = n_dot_l * (ds * g.sheen_color) + scale * specular;
    }
    if (has_coat) {
        let wc = gltf_pbr_coat_weight(g, nc_dot_v);
        var coat = 0.0;
        if (nc_dot_l > 0.0 && nc_dot_v > 0.0) {
            coat = nc_dot_l * (dc * ggx_ndf_visibility(coat_ndf, nc_dot_l, nc_dot_v));
        }
        diffuse = (1.0 - wc) * diffuse;
        specular = (1.0 - wc) * specular + vec3<f32>(wc * coat);
    }
    var pdf = p.diffuse * (n_dot_l / PI);
    if (has_specular) {
        pdf = pdf + p.specular * ggx_ndf_pdf_visible_reflected_given_d(ndf, d, n_dot_v);
    }
    if (has_coat) {
        pdf = pdf + p.clearcoat * ggx_ndf_pdf_visible_reflected_given_d(coat_ndf, dc, nc_dot_v);
    }
    if (gltf_pbr_has_sheen(g)) {
        pdf = pdf + p.sheen / (2.0 * PI);
    }
    return LobesPdf(Lobes(diffuse, specular), pdf);
}

fn gltf_pbr_sample(g: GltfPbr, n: vec3<f32>, v: vec3<f32>, u: vec3<f32>) -> BsdfSample {
    let n_dot_v = dot3(v, n);
    if (n_dot_v <= 0.0) {
        return invalid_sample();
    }
    if (gltf_pbr_is_lambertian(g)) {
        let l = frame_to_world(frame_from_normal(n), sample_cosine_hemisphere(u.y, u.z));
        let lobes = gltf_pbr_lambertian_eval_pdf(g, dot3(l, n), n_dot_v);
        return scattered_sample(l, lobes, BSDF_DIFFUSE | BSDF_REFLECTION, 1.0);
    }
    let nc = gltf_pbr_coat_normal_or(g, n);
    let p_glass = gltf_pbr_glass_probability(g, n_dot_v, dot3(v, nc));
    if (u.x < p_glass) {
        var s = dielectric_sample(gltf_pbr_glass(g), n, v, vec3<f32>(u.x / p_glass, u.y, u.z));
        if (!s.valid) {
            return s;
        }
        if (bsdf_flags_is_specular(s.flags)) {
            let tau = gltf_pbr_transmission_weight(g);
            s.pdf = p_glass * s.pdf;
            s.weight = s.weight * (tau / p_glass);
            return s;
        }
        return scattered_sample(s.l, gltf_pbr_eval_pdf_lobes(g, n, s.l, v), s.flags, s.eta);
    }
    var u0 = u.x;
    if (p_glass > 0.0) {
        u0 = (u.x - p_glass) / (1.0 - p_glass);
    }
    let d = gltf_pbr_opaque_direction(g, n, v, nc, vec3<f32>(u0, u.y, u.z));
    if (!d.valid) {
        return invalid_sample();
    }
    // The lobe probabilities the direction was drawn by weigh its pdf too.
    return scattered_sample(d.l, gltf_pbr_eval_pdf_lobes_given(g, n, d.l, v, d.p), d.flags, 1.0);
}

// GltfPbr::opaque_direction: (L, flags, the lobe probabilities), valid
// false for Rust's None.
struct OpaqueDirection {
    l: vec3<f32>,
    flags: u32,
    p: LobeProbabilities,
    valid: bool,
}

fn gltf_pbr_opaque_direction(g: GltfPbr, n: vec3<f32>, v: vec3<f32>, nc: vec3<f32>, u: vec3<f32>) -> OpaqueDirection {
    let none = OpaqueDirection(vec3<f32>(0.0), 0u, no_lobe_probabilities(), false);
    let p = gltf_pbr_lobe_probabilities(g, dot3(v, n), dot3(v, nc));
    if (!p.valid) {
        return none;
    }
    let frame = frame_from_normal(n);
    let to_specular = p.diffuse + p.specular;
    let to_coat = p.diffuse + p.specular + p.clearcoat;
    var l: vec3<f32>;
    var flags: u32;
    if (u.x < p.diffuse) {
        l = frame_to_world(frame, sample_cosine_hemisphere(u.y, u.z));
        flags = BSDF_DIFFUSE | BSDF_REFLECTION;
    } else if (u.x < to_coat || p.sheen == 0.0) {
        var ndf = gltf_pbr_ndf(g);
        var lobe_frame = frame;
        if (!(u.x < to_specular || p.clearcoat == 0.0)) {
            ndf = gltf_pbr_coat_ndf(g);
            lobe_frame = frame_from_normal(nc);
        }
        let m = frame_to_world(lobe_frame, ggx_ndf_sample_visible_normal(ndf, frame_to_local(lobe_frame, v), u.y, u.z));
        let v_dot_m = dot3(v, m);
        if (v_dot_m <= 0.0) {
            return none;
        }
        l = 2.0 * v_dot_m * m - v;
        flags = BSDF_GLOSSY | BSDF_REFLECTION;
    } else {
        l = frame_to_world(frame, sample_uniform_cone(u.y, u.z, 1.0));
        flags = BSDF_GLOSSY | BSDF_REFLECTION;
    }
    if (dot3(l, n) <= 0.0) {
        return none;
    }
    return OpaqueDirection(l, flags, p, true);
}
