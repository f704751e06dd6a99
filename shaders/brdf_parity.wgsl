// Test kernels for CPU/GPU parity (composed after the BRDF prefix: common,
// math, rng, sampling, the models). Each invocation evaluates every BRDF function
// on one input and draws one sample from its Bsdf (under the BSDF context's
// overrides, G1_FORM and NEAR_MIRROR_ALPHA).

struct ParityIn {
    n: vec3<f32>,
    alpha: f32,
    l: vec3<f32>,
    mis_p: f32,
    v: vec3<f32>,
    mis_q: f32,
    kd: vec3<f32>,
    _pad0: f32,
    ks: vec3<f32>,
    _pad1: f32,
    u: vec3<f32>,
    _pad2: f32,
}

struct ParityOut {
    d: f32,
    g: f32,
    pdf: f32,
    sample_pdf: f32,
    f: vec3<f32>,
    sample_valid: f32,
    eval: vec3<f32>,
    w_equal: f32,
    sample_l: vec3<f32>,
    w_balance: f32,
    sample_weight: vec3<f32>,
    w_power: f32,
    eval_pdf_f: vec3<f32>,
    eval_pdf_pdf: f32,
    sample_flags: u32,
    sample_eta: f32,
    lobes: u32,
    _pad3: u32,
}

@group(0) @binding(0) var<storage, read> parity_in: array<ParityIn>;
@group(0) @binding(1) var<storage, read_write> parity_out: array<ParityOut>;

fn flat_index(gid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return gid.x + gid.y * nwg.x * 64u;
}

@compute @workgroup_size(64, 1, 1)
fn brdf_parity(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = flat_index(gid, nwg);
    if (i >= arrayLength(&parity_in)) {
        return;
    }
    let x = parity_in[i];
    let mat = cook_torrance_material(x.kd, x.ks, x.alpha, vec3<f32>(0.0));
    let ndf = phong_ndf_new(x.alpha, G1_FORM);
    var o: ParityOut;
    let hm = half_vector(x.l, x.v);
    var m = x.n;
    if (hm.w != 0.0) {
        m = hm.xyz;
    }
    o.d = phong_ndf_distribution(ndf, x.n, m);
    o.g = phong_ndf_smith_g(ndf, x.n, x.l, x.v, m);
    o.f = fresnel_schlick(x.l, m, x.ks);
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
    o.w_equal = mis_weight(MIS_EQUAL, x.mis_p, x.mis_q);
    o.w_balance = mis_weight(MIS_BALANCE, x.mis_p, x.mis_q);
    o.w_power = mis_weight(MIS_POWER, x.mis_p, x.mis_q);
    parity_out[i] = o;
}
