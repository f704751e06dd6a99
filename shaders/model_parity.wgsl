// Test kernel for CPU/GPU parity of any material model (composed after the
// BRDF prefix: common, math, rng, sampling, the models): each invocation
// evaluates the dispatch's functions on one material, given as its tag and
// payload, and draws one sample from its Bsdf; for glTF's BRDF also the
// GGX pieces (D and V at the half vector, G1 of V).
struct ModelParityIn {
    n: vec3<f32>,
    model: u32,
    l: vec3<f32>,
    _pad0: f32,
    v: vec3<f32>,
    _pad1: f32,
    u: vec3<f32>,
    _pad2: f32,
    payload: array<f32, MATERIAL_PAYLOAD_WORDS>,
}

struct ModelParityOut {
    eval: vec3<f32>,
    pdf: f32,
    eval_pdf_f: vec3<f32>,
    eval_pdf_pdf: f32,
    sample_l: vec3<f32>,
    sample_pdf: f32,
    sample_weight: vec3<f32>,
    sample_valid: f32,
    diffuse: vec3<f32>,
    sample_flags: u32,
    specular: vec3<f32>,
    sample_eta: f32,
    d: f32,
    vis: f32,
    g1: f32,
    lobes: u32,
}

@group(0) @binding(0) var<storage, read> model_parity_in: array<ModelParityIn>;
// glint-core's brdf::albedo_tables() (brdf_ggx.wgsl's albedo_lookup).
@group(0) @binding(1) var<storage, read> albedo_tables: array<f32>;
@group(0) @binding(2) var<storage, read_write> model_parity_out: array<ModelParityOut>;

@compute @workgroup_size(64, 1, 1)
fn model_parity(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if (i >= arrayLength(&model_parity_in)) {
        return;
    }
    let x = model_parity_in[i];
    let mat = Material(vec3<f32>(0.0), x.model, x.payload);
    var o: ModelParityOut;
    let lobes = eval_scattering_lobes(x.n, x.l, x.v, mat);
    o.diffuse = lobes.diffuse;
    o.specular = lobes.specular;
    o.eval = eval_scattering(x.n, x.l, x.v, mat);
    o.pdf = pdf_brdf(x.n, x.l, x.v, mat);
    let fp = eval_pdf(x.n, x.l, x.v, mat);
    o.eval_pdf_f = fp.xyz;
    o.eval_pdf_pdf = fp.w;
    let b = bsdf_new(mat);
    let s = bsdf_sample(b, x.n, x.v, x.u);
    o.sample_valid = select(0.0, 1.0, s.valid);
    o.sample_l = s.l;
    o.sample_pdf = s.pdf;
    o.sample_weight = s.weight;
    o.sample_flags = s.flags;
    o.sample_eta = s.eta;
    o.lobes = b.flags;
    if (x.model == MODEL_GLTF_PBR) {
        let ndf = gltf_pbr_ndf(gltf_pbr_from_material(mat));
        let hm = half_vector(x.l, x.v);
        var m = x.n;
        if (hm.w != 0.0) {
            m = hm.xyz;
        }
        o.d = ggx_ndf_distribution(ndf, x.n, m);
        o.vis = ggx_ndf_visibility(ndf, dot3(x.l, x.n), dot3(x.v, x.n));
        o.g1 = ggx_ndf_g1(ndf, dot3(x.v, x.n));
    }
    model_parity_out[i] = o;
}
