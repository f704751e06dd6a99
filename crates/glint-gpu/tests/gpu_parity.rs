//! CPU/GPU parity on the software adapter (GLINT_ADAPTER, `software` by
//! default here): the BRDF functions and RNG bit for bit, the GPU sampler
//! by χ², and rendered images statistically. A test that needs an adapter
//! fails when there is none; it never passes silently.

mod parity;
#[path = "../../glint-core/tests/sky/mod.rs"]
mod sky;
#[path = "../../glint-core/tests/support/mod.rs"]
mod support;

use glint_core::brdf::{
    BsdfContext, CookTorrance, Material, PhongNdf, eval_pdf, eval_scattering, fresnel_schlick,
    half_vector, pdf_brdf,
};
use glint_core::chi2::{Chi2Binning, chi2_test, sidak};
use glint_core::film::Film;
use glint_core::glam::Vec3;
use glint_core::integrator::TraceSettings;
use glint_core::io::{EnvironmentChoice, LoadOptions, Source, load_scene, scene_from_toml};
use glint_core::mis::{MisMode, mis_weight};
use glint_core::progressive::render;
use glint_core::rng::SampleStream;
use glint_core::scene::Scene;
use glint_gpu::compute::run_kernel;
use glint_gpu::device::AdapterChoice;
use glint_gpu::shader::{parity_source, rng_parity_source};
use glint_gpu::{GpuContext, GpuRenderer, Specialization};
use parity::{
    BvhQuery, BvhResult, MapQuery, MapResult, ModelParityIn, ModelParityOut, ParityIn, ParityOut,
    TextureQuery, TextureResult,
};

/// The Cook–Torrance parameters of a test material.
fn ct(m: &Material) -> CookTorrance {
    *m.model
        .as_cook_torrance()
        .expect("a Cook–Torrance material")
}

fn ctx() -> GpuContext {
    let ctx = GpuContext::new(&AdapterChoice::from_env(AdapterChoice::Software))
        .unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    eprintln!("adapter: {}", ctx.adapter_name);
    ctx
}

/// The CPU's values of the parity kernel's input `x` (its sample drawn
/// from the material's `Bsdf` under `bsdf`, the kernel's overrides).
fn cpu_parity(x: &ParityIn, bsdf: &BsdfContext) -> ParityOut {
    let (n, l, v) = (Vec3::from(x.n), Vec3::from(x.l), Vec3::from(x.v));
    let mat = Material::cook_torrance(x.kd.into(), x.ks.into(), x.alpha);
    let m = half_vector(l, v).unwrap_or(n);
    let s = mat.bsdf(bsdf).sample(n, v, x.u);
    let (eval_pdf_f, eval_pdf_pdf) = eval_pdf(n, l, v, &mat);
    ParityOut {
        d: PhongNdf::new(x.alpha).distribution(n, m),
        g: PhongNdf::new(x.alpha).smith_g(n, l, v, m),
        f: fresnel_schlick(l, m, Vec3::from(x.ks)).into(),
        eval: eval_scattering(n, l, v, &mat).into(),
        pdf: pdf_brdf(n, l, v, &mat),
        sample_valid: if s.is_some() { 1.0 } else { 0.0 },
        sample_l: s.map_or([0.0; 3], |s| s.l.into()),
        sample_pdf: s.map_or(0.0, |s| s.pdf),
        sample_weight: s.map_or([0.0; 3], |s| s.weight.into()),
        w_equal: mis_weight(MisMode::Equal, x.mis_p, x.mis_q),
        w_balance: mis_weight(MisMode::Balance, x.mis_p, x.mis_q),
        w_power: mis_weight(MisMode::Power, x.mis_p, x.mis_q),
        eval_pdf_f: eval_pdf_f.into(),
        eval_pdf_pdf,
        sample_flags: s.map_or(0, |s| s.flags.0),
        sample_eta: s.map_or(1.0, |s| s.eta),
        lobes: mat.bsdf(bsdf).flags().0,
        _pad3: 0,
    }
}

/// Distance in units in the last place (0 = identical bits).
fn ulps(a: f32, b: f32) -> u64 {
    let key = |x: f32| {
        let i = x.to_bits() as i32;
        if i < 0 {
            i64::from(i32::MIN) - i64::from(i)
        } else {
            i64::from(i)
        }
    };
    (key(a) - key(b)).unsigned_abs()
}

fn dir(sin2: f32, phi: f32) -> Vec3 {
    Vec3::new(
        sin2.sqrt() * phi.cos(),
        sin2.sqrt() * phi.sin(),
        (1.0 - sin2).max(0.0).sqrt(),
    )
}

/// Three random unit vectors (a normal, a light and a view direction on
/// the whole sphere) from stream `(seed, i)`.
fn random_triple(seed: u32, i: u32) -> (Vec3, Vec3, Vec3) {
    let mut r = SampleStream::new(seed, i, 0);
    let mut rd = || {
        let z = 2.0 * r.next_f32() - 1.0;
        let phi = std::f32::consts::TAU * r.next_f32();
        let s = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z)
    };
    (rd(), rd(), rd())
}

/// The glint-core extreme sweep (alpha 0 … 1e8, grazing N·V down to 1e-8,
/// black, diffuse, pure-specular and Ks = 1 materials), plus random
/// directions in random frames.
fn inputs() -> Vec<ParityIn> {
    let mut out = Vec::new();
    let alphas = [0.0f32, 1e-6, 1.0, 10.0, 1e3, 1e5, 1e6, 1e7, 1e8];
    let mats = [
        (Vec3::ZERO, Vec3::ZERO),
        (Vec3::new(0.8, 0.5, 0.2), Vec3::ZERO),
        (Vec3::ZERO, Vec3::new(0.9, 0.6, 0.3)),
        (Vec3::splat(0.2), Vec3::ONE),
    ];
    let mut k = 0u32;
    let next = |r: &mut SampleStream| r.next_f32();
    for &alpha in &alphas {
        for &(kd, ks) in &mats {
            for nv in [1e-8f32, 1e-4, 1e-2, 0.3, 0.8, 1.0] {
                let v = Vec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv);
                for s2 in [0.0f32, 1e-9, 1e-7, 1e-5, 1e-3, 0.01, 0.1, 0.5, 0.9] {
                    for phi in [0.0f32, 1.3, 3.0] {
                        let m = dir(s2 * 0.25, phi);
                        let l = 2.0 * v.dot(m) * m - v;
                        let mut r = SampleStream::new(77, k, 0);
                        k += 1;
                        let u = [next(&mut r), next(&mut r), next(&mut r)];
                        let (p, q) = (
                            next(&mut r) * 10f32.powi((next(&mut r) * 20.0) as i32 - 10),
                            next(&mut r) * 3.0,
                        );
                        out.push(ParityIn {
                            n: Vec3::Z.into(),
                            alpha,
                            l: l.into(),
                            v: v.into(),
                            kd: kd.into(),
                            ks: ks.into(),
                            u,
                            mis_p: p,
                            mis_q: if k.is_multiple_of(7) { 0.0 } else { q },
                            ..Default::default()
                        });
                    }
                }
            }
        }
    }
    for i in 0..20_000u32 {
        let (n, l, v) = random_triple(78, i);
        let mut r = SampleStream::new(79, i, 0);
        let (kd, ks) = mats[(i % 4) as usize];
        out.push(ParityIn {
            n: n.into(),
            alpha: alphas[(i % 9) as usize],
            l: l.into(),
            v: v.into(),
            kd: kd.into(),
            ks: ks.into(),
            u: [r.next_f32(), r.next_f32(), r.next_f32()],
            mis_p: r.next_f32(),
            mis_q: r.next_f32(),
            ..Default::default()
        });
    }
    out
}

/// Worst ULP distance per function over the battery, and non-finite values.
/// Under the near-mirror rule (NEAR_MIRROR_ALPHA = 1000, as
/// `--near-mirror-alpha 1000`), the GPU's Bsdf has the CPU's lobe flags
/// for every input of the battery, and its samples the same flags (a lone
/// Phong lobe's promoted to specular), directions and weights, bit for
/// bit. The battery has such lobes (Kd = 0, alpha ≥ 1000): the test
/// counts them, so that it is not vacuous. Without the promotion in
/// `bsdf_sample`, or with the rule applied where Kd ≠ 0, it fails.
#[test]
fn bsdf_flags_match_cpu_under_the_near_mirror_rule() {
    use glint_core::brdf::BsdfFlags;
    use glint_gpu::compute::run_kernel_specialised;
    let ctx = ctx();
    let input = inputs();
    let rule = BsdfContext {
        near_mirror_alpha: 1000.0,
        ..BsdfContext::default()
    };
    let bytes = run_kernel_specialised(
        &ctx,
        &parity_source(),
        "brdf_parity",
        &[bytemuck::cast_slice(&input)],
        &[("NEAR_MIRROR_ALPHA", f64::from(rule.near_mirror_alpha))],
        (input.len() * size_of::<ParityOut>()) as u64,
        input.len() as u32,
    )
    .expect("parity kernel");
    let gpu: &[ParityOut] = bytemuck::cast_slice(&bytes);
    let (mut specular_lobes, mut specular_samples) = (0, 0);
    for (x, g) in input.iter().zip(gpu) {
        let c = cpu_parity(x, &rule);
        assert_eq!(c.lobes, g.lobes, "lobe flags of {x:?}");
        assert_eq!(c.sample_valid, g.sample_valid, "validity of {x:?}");
        let bits = |o: &ParityOut| {
            (
                o.sample_flags,
                o.sample_l.map(f32::to_bits),
                o.sample_weight.map(f32::to_bits),
            )
        };
        assert_eq!(bits(&c), bits(g), "sample of {x:?}");
        specular_lobes += usize::from(c.lobes == BsdfFlags::SPECULAR_REFLECTION.0);
        specular_samples += usize::from(
            c.sample_valid == 1.0 && c.sample_flags == BsdfFlags::SPECULAR_REFLECTION.0,
        );
    }
    eprintln!(
        "{} inputs: {specular_lobes} near-mirror lobes, {specular_samples} specular samples",
        input.len()
    );
    assert!(
        specular_lobes > 1000 && specular_samples > 100,
        "the battery has {specular_lobes} near-mirror lobes and {specular_samples} specular samples"
    );
}

/// glTF's BRDF over its extremes: roughness 0 (the α floor) to 1,
/// dielectric, metal, a mix, coloured specular above 1, ior 0 and black,
/// and each of the first three under a clear coat (smooth and rough), a
/// coloured sheen (at the roughness floor and rough) and both, and the
/// coated ones with the coat's own normal tilted from n;
/// V from grazing (N·V = 1e-8) to normal, L reflected about microfacet
/// normals from the pole out to the tail and random pairs on the sphere in
/// random frames; each with its three uniforms.
fn gltf_pbr_inputs() -> Vec<ModelParityIn> {
    use glint_core::brdf::{GltfPbr, Model};
    let mut mats = Vec::new();
    for (base, metallic, specular, colour, ior) in [
        (Vec3::new(0.8, 0.5, 0.2), 0.0, 1.0, Vec3::ONE, 1.5),
        (Vec3::new(0.95, 0.64, 0.54), 1.0, 1.0, Vec3::ONE, 1.5),
        (Vec3::splat(0.7), 0.4, 0.5, Vec3::new(1.0, 0.5, 2.0), 1.8),
        (Vec3::ZERO, 0.0, 1.0, Vec3::new(0.9, 0.6, 0.3), 0.0),
        (Vec3::ZERO, 0.0, 0.0, Vec3::ONE, 1.5),
        // The diffuse base alone (KHR_materials_specular's 0, no metal:
        // the Cornell variant's walls): GltfPbr::is_lambertian's shortcut.
        (Vec3::new(0.3, 0.45, 0.75), 0.0, 0.0, Vec3::ONE, 1.5),
    ] {
        for roughness in [0.0f32, 0.005, 0.01, 0.05, 0.2, 0.5, 0.8, 1.0] {
            mats.push(Model::GltfPbr(GltfPbr {
                base_color: base,
                metallic,
                roughness,
                ior,
                specular,
                specular_color: colour,
                ..GltfPbr::default()
            }));
        }
    }
    let layered: Vec<_> = mats
        .iter()
        .step_by(8)
        .take(3)
        .flat_map(|m| {
            let Model::GltfPbr(g) = *m else {
                unreachable!()
            };
            let sheen = Vec3::new(0.9, 0.5, 0.2);
            [
                (1.0, 0.0, Vec3::ZERO, 0.0),
                (0.6, 0.4, Vec3::ZERO, 0.0),
                (0.0, 0.0, sheen, 0.0),
                (0.0, 0.0, sheen, 0.7),
                (0.7, 0.1, Vec3::splat(0.6), 1.0),
            ]
            .into_iter()
            .flat_map(
                move |(clearcoat, clearcoat_roughness, sheen_color, sheen_roughness)| {
                    [0.0f32, 0.2, 0.8].map(|roughness| {
                        Model::GltfPbr(GltfPbr {
                            roughness,
                            clearcoat,
                            clearcoat_roughness,
                            sheen_color,
                            sheen_roughness,
                            ..g
                        })
                    })
                },
            )
        })
        .collect();
    // The coated ones again with the coat's own normal, tilted 25° and 70°
    // from n (the second puts V below the coat at some views), held in n's
    // frame and turned into each input's by `payload_at`.
    let tilted: Vec<_> = layered
        .iter()
        .filter_map(|m| m.as_gltf_pbr().filter(|g| g.clearcoat > 0.0))
        .flat_map(|g| {
            [(25.0f32, 0.7f32), (70.0, 2.0)].map(|(tilt, phi)| {
                let (st, ct) = tilt.to_radians().sin_cos();
                Model::GltfPbr(GltfPbr {
                    coat_normal: Vec3::new(st * phi.cos(), st * phi.sin(), ct),
                    ..*g
                })
            })
        })
        .collect();
    // glTF's transmission: clear and tinted glass, thin-walled and a
    // volume, smooth, rough and in between, fully and partly transmissive
    // (over a coloured plastic, under a coat, and a metal's share), each
    // seen from outside and from inside (`entering`).
    let mut glass = Vec::new();
    for (transmission, thickness, base, metallic, clearcoat) in [
        (1.0f32, 1.0f32, Vec3::ONE, 0.0f32, 0.0f32),
        (1.0, 0.0, Vec3::new(0.9, 0.6, 0.3), 0.0, 0.0),
        (0.6, 0.5, Vec3::new(0.8, 0.5, 0.2), 0.0, 0.0),
        (0.5, 0.0, Vec3::splat(0.7), 0.3, 0.8),
    ] {
        for roughness in [0.0f32, 0.05, 0.3, 0.8] {
            for entering in [true, false] {
                glass.push(Model::GltfPbr(GltfPbr {
                    base_color: base,
                    metallic,
                    roughness,
                    ior: 1.5,
                    clearcoat,
                    transmission,
                    thickness,
                    attenuation_color: Vec3::new(0.9, 0.5, 0.2),
                    entering,
                    ..GltfPbr::default()
                }));
            }
        }
    }
    mats.extend(layered);
    mats.extend(tilted);
    mats.extend(glass);
    let payload_at = |m: &Model, n: Vec3| match m {
        Model::GltfPbr(g) if g.coat_normal != Vec3::ZERO => Model::GltfPbr(GltfPbr {
            coat_normal: glint_core::sampling::Frame::from_normal(n).to_world(g.coat_normal),
            ..*g
        })
        .gpu_payload(),
        _ => m.gpu_payload(),
    };
    let mut out = Vec::new();
    let mut k = 0u32;
    for m in &mats {
        let payload = payload_at(m, Vec3::Z);
        for nv in [1e-8f32, 1e-4, 1e-2, 0.3, 0.8, 1.0] {
            let v = Vec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv);
            for s2 in [0.0f32, 1e-9, 1e-7, 1e-5, 1e-3, 0.01, 0.1, 0.5, 0.9] {
                for phi in [0.0f32, 1.3, 3.0] {
                    let h = dir(s2 * 0.25, phi);
                    let l = 2.0 * v.dot(h) * h - v;
                    let mut r = SampleStream::new(81, k, 0);
                    k += 1;
                    out.push(ModelParityIn {
                        n: Vec3::Z.into(),
                        model: m.kind() as u32,
                        l: l.into(),
                        v: v.into(),
                        u: [r.next_f32(), r.next_f32(), r.next_f32()],
                        payload,
                        ..Default::default()
                    });
                }
            }
        }
    }
    out.extend(random_model_inputs(&mats, 82, payload_at));
    out
}

/// 20 000 random (N, L, V) triples on the sphere (`random_triple` from
/// `seed`), each for the next of `mats` in turn with its payload at that N
/// and three uniforms (from `seed + 1`).
fn random_model_inputs(
    mats: &[glint_core::brdf::Model],
    seed: u32,
    payload_at: impl Fn(
        &glint_core::brdf::Model,
        Vec3,
    ) -> [f32; glint_core::brdf::MATERIAL_PAYLOAD_WORDS],
) -> Vec<ModelParityIn> {
    (0..20_000u32)
        .map(|i| {
            let (n, l, v) = random_triple(seed, i);
            let m = &mats[(i as usize) % mats.len()];
            let mut r = SampleStream::new(seed + 1, i, 0);
            ModelParityIn {
                n: n.into(),
                model: m.kind() as u32,
                l: l.into(),
                v: v.into(),
                u: [r.next_f32(), r.next_f32(), r.next_f32()],
                payload: payload_at(m, n),
                ..Default::default()
            }
        })
        .collect()
}

/// The CPU's values of the model kernel's input `x` under `ctx` (the
/// kernel's overrides).
fn cpu_model_parity(x: &ModelParityIn, ctx: &BsdfContext) -> ModelParityOut {
    use glint_core::brdf::{GgxNdf, Model, eval_scattering_lobes};
    let (n, l, v) = (Vec3::from(x.n), Vec3::from(x.l), Vec3::from(x.v));
    let model = Model::from_gpu(x.model, &x.payload)
        .expect("a known model")
        .in_context(ctx);
    let mat = Material {
        model,
        emission: Vec3::ZERO,
    };
    let bsdf = mat.bsdf(ctx);
    let s = bsdf.sample(n, v, x.u);
    let lobes = eval_scattering_lobes(n, l, v, &mat);
    let (eval_pdf_f, eval_pdf_pdf) = eval_pdf(n, l, v, &mat);
    let (mut d, mut vis, mut g1) = (0.0, 0.0, 0.0);
    if let Some(g) = model.as_gltf_pbr() {
        let ndf: GgxNdf = g.ndf();
        let m = half_vector(l, v).unwrap_or(n);
        d = ndf.distribution(n, m);
        vis = ndf.visibility(l.dot(n), v.dot(n));
        g1 = ndf.g1(v.dot(n));
    }
    ModelParityOut {
        eval: eval_scattering(n, l, v, &mat).into(),
        pdf: pdf_brdf(n, l, v, &mat),
        eval_pdf_f: eval_pdf_f.into(),
        eval_pdf_pdf,
        sample_l: s.map_or([0.0; 3], |s| s.l.into()),
        sample_pdf: s.map_or(0.0, |s| s.pdf),
        sample_weight: s.map_or([0.0; 3], |s| s.weight.into()),
        sample_valid: if s.is_some() { 1.0 } else { 0.0 },
        diffuse: lobes.diffuse.into(),
        sample_flags: s.map_or(0, |s| s.flags.0),
        specular: lobes.specular.into(),
        sample_eta: s.map_or(1.0, |s| s.eta),
        d,
        vis,
        g1,
        lobes: bsdf.flags().0,
    }
}

/// glTF's BRDF on the adapter, bit for bit against the CPU's, over the
/// extreme battery (48 998 inputs): D, V, G1, both lobes, eval, pdf,
/// eval+pdf, the lobe flags, and the sample (validity, direction, pdf,
/// weight, flags, η). Changing one operation on either side breaks it: D
/// as `α²/(π·t²)` was 1–2 ULP off, and the cap sampler's `z + wi.z` up to
/// 45 000 ULP in the sampled pdf at α's floor (ggx.rs says why). The
/// battery is checked not to be vacuous (measured: 27 948 inputs with a
/// non-zero pdf, 9 046 diffuse and 22 475 glossy samples). A WGSL
/// `gltf_pbr_has_specular` that forgets the specular factor fails it.
#[test]
fn gltf_brdf_matches_cpu_bit_for_bit() {
    gltf_brdf_parity(&BsdfContext::default());
}

/// The same with the energy compensation on (`GGX_COMPENSATION`, Turquin
/// 2019: the albedo table's lookup from its storage binding and the scaled
/// specular terms): bit for bit too.
#[test]
fn gltf_brdf_with_energy_compensation_matches_cpu_bit_for_bit() {
    gltf_brdf_parity(&BsdfContext {
        ggx_compensation: true,
        ..BsdfContext::default()
    });
}

fn gltf_brdf_parity(bsdf: &BsdfContext) {
    let cpu = model_parity(&gltf_pbr_inputs(), bsdf, "glTF's BRDF");
    let positive = cpu.iter().filter(|c| c.pdf > 0.0).count();
    let sampled = |flags: glint_core::brdf::BsdfFlags| {
        cpu.iter()
            .filter(|c| c.sample_valid == 1.0 && c.sample_flags & flags.0 == flags.0)
            .count()
    };
    let diffuse_samples = sampled(glint_core::brdf::BsdfFlags::DIFFUSE_REFLECTION);
    let glossy_samples = cpu
        .iter()
        .filter(|c| {
            c.sample_valid == 1.0
                && c.sample_flags == glint_core::brdf::BsdfFlags::GLOSSY_REFLECTION.0
        })
        .count();
    let glossy_t = sampled(glint_core::brdf::BsdfFlags::GLOSSY_TRANSMISSION);
    let specular_t = sampled(glint_core::brdf::BsdfFlags::SPECULAR_TRANSMISSION);
    eprintln!(
        "{} inputs: {positive} with pdf > 0, {diffuse_samples} diffuse and {glossy_samples} glossy samples, transmitted {glossy_t} glossy and {specular_t} specular",
        cpu.len()
    );
    assert!(
        positive > 7_000
            && diffuse_samples > 3_000
            && glossy_samples > 8_000
            && glossy_t > 1_000
            && specular_t > 300,
        "a vacuous battery: {positive} positive pdfs, {diffuse_samples} diffuse and {glossy_samples} glossy samples, {glossy_t} and {specular_t} transmitted"
    );
}

/// The model kernel on `input` under `bsdf`, bit for bit against the CPU
/// in every word of `ModelParityOut` (no NaN on the GPU that the CPU does
/// not have); the CPU's outputs, for the caller's count of what the
/// battery exercised.
fn model_parity(input: &[ModelParityIn], bsdf: &BsdfContext, what: &str) -> Vec<ModelParityOut> {
    use glint_gpu::compute::run_kernel_specialised;
    let ctx = ctx();
    let bytes = run_kernel_specialised(
        &ctx,
        &glint_gpu::shader::model_parity_source(),
        "model_parity",
        &[
            bytemuck::cast_slice(input),
            bytemuck::cast_slice(&glint_core::brdf::albedo_tables()),
        ],
        &[(
            "GGX_COMPENSATION",
            f64::from(u32::from(bsdf.ggx_compensation)),
        )],
        (input.len() * size_of::<ModelParityOut>()) as u64,
        input.len() as u32,
    )
    .expect("model parity kernel");
    let gpu: &[ModelParityOut] = bytemuck::cast_slice(&bytes);
    // Worst ULP distance per output word, and where the first one is.
    let mut worst = [0u64; 28];
    let mut at = String::new();
    let mut out = Vec::with_capacity(input.len());
    for (x, g) in input.iter().zip(gpu) {
        let c = cpu_model_parity(x, bsdf);
        let cw: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&c));
        let gw: &[f32] = bytemuck::cast_slice(std::slice::from_ref(g));
        for (i, (a, b)) in cw.iter().zip(gw).enumerate() {
            assert!(
                !b.is_nan() || a.is_nan(),
                "NaN on the GPU in word {i} of {x:?}"
            );
            let d = ulps(*a, *b);
            if d > 0 && at.is_empty() {
                at = format!("word {i}: cpu {a:e} gpu {b:e} for {x:?}");
            }
            worst[i] = worst[i].max(d);
        }
        out.push(c);
    }
    assert_eq!(
        worst, [0; 28],
        "{what} differs (ULP per word of ModelParityOut), first at {at}"
    );
    out
}

/// The rough dielectric over its extremes: alpha 0 to 1e5 and smooth (1e8),
/// glass, water and diamond, from outside and from inside (past the
/// critical angle), V from grazing (N·V = 1e-6) to normal, L reflected
/// about and refracted through microfacet normals from the pole out to the
/// tail, and random pairs on the sphere in random frames; each with its
/// three uniforms.
fn dielectric_inputs() -> Vec<ModelParityIn> {
    use glint_core::brdf::dielectric::refract;
    use glint_core::brdf::{Model, RoughDielectric};
    let mut mats = Vec::new();
    for alpha in [0.0f32, 1.0, 10.0, 300.0, 1e5, 1e8] {
        for ior in [1.33f32, 1.5, 2.42] {
            for entering in [true, false] {
                mats.push(Model::Dielectric(RoughDielectric {
                    alpha,
                    ior,
                    transmittance: Vec3::new(0.95, 0.8, 0.5),
                    entering,
                    ..RoughDielectric::default()
                }));
            }
        }
    }
    let mut out = Vec::new();
    let mut k = 0u32;
    for m in &mats {
        let Model::Dielectric(d) = m else {
            unreachable!()
        };
        let payload = m.gpu_payload();
        for nv in [1e-6f32, 1e-2, 0.3, 0.8, 1.0] {
            let v = Vec3::new((1.0 - nv * nv).max(0.0).sqrt(), 0.0, nv);
            for s2 in [0.0f32, 1e-7, 1e-4, 1e-2, 0.1, 0.5] {
                for phi in [0.0f32, 1.3, 3.0] {
                    let h = dir(s2, phi);
                    let reflected = 2.0 * v.dot(h) * h - v;
                    let refracted = refract(v, h, d.eta()).unwrap_or(-reflected);
                    for l in [reflected, refracted] {
                        let mut r = SampleStream::new(91, k, 0);
                        k += 1;
                        out.push(ModelParityIn {
                            n: Vec3::Z.into(),
                            model: m.kind() as u32,
                            l: l.into(),
                            v: v.into(),
                            u: [r.next_f32(), r.next_f32(), r.next_f32()],
                            payload,
                            ..Default::default()
                        });
                    }
                }
            }
        }
    }
    out.extend(random_model_inputs(&mats, 92, |m, _| m.gpu_payload()));
    out
}

/// The rough dielectric on the adapter, bit for bit against the CPU's,
/// over its extreme battery (26 480 inputs): both lobes, eval, pdf,
/// eval+pdf, the lobe flags and the sample (validity, direction, pdf,
/// weight, flags, η), for glossy and specular interfaces from either
/// side. Checked not to be vacuous: reflected and transmitted values and
/// samples, glossy and specular, are all present.
#[test]
fn dielectric_matches_cpu_bit_for_bit() {
    use glint_core::brdf::BsdfFlags;
    let input = dielectric_inputs();
    let cpu = model_parity(&input, &BsdfContext::default(), "the dielectric");
    // Values with a pdf above (reflected) and below (transmitted) the surface.
    let valued = |below: bool| {
        input
            .iter()
            .zip(&cpu)
            .filter(|(x, c)| c.pdf > 0.0 && (Vec3::from(x.l).dot(Vec3::from(x.n)) < 0.0) == below)
            .count()
    };
    let sampled = |flags: BsdfFlags| {
        cpu.iter()
            .filter(|c| c.sample_valid == 1.0 && c.sample_flags == flags.0)
            .count()
    };
    let counts = [
        valued(false),
        valued(true),
        sampled(BsdfFlags::GLOSSY_REFLECTION),
        sampled(BsdfFlags::GLOSSY_TRANSMISSION),
        sampled(BsdfFlags::SPECULAR_REFLECTION),
        sampled(BsdfFlags::SPECULAR_TRANSMISSION),
    ];
    eprintln!(
        "{} inputs: values R {} T {}, samples glossy R {} T {}, specular R {} T {}",
        cpu.len(),
        counts[0],
        counts[1],
        counts[2],
        counts[3],
        counts[4],
        counts[5]
    );
    assert!(
        counts.iter().all(|&c| c > 500),
        "a vacuous battery: {counts:?}"
    );
}

#[test]
fn brdf_functions_match_cpu_bit_for_bit() {
    let ctx = ctx();
    let input = inputs();
    let bytes = run_kernel(
        &ctx,
        &parity_source(),
        "brdf_parity",
        bytemuck::cast_slice(&input),
        (input.len() * size_of::<ParityOut>()) as u64,
        input.len() as u32,
    )
    .expect("parity kernel");
    let gpu: &[ParityOut] = bytemuck::cast_slice(&bytes);
    let names = [
        "D",
        "G",
        "F",
        "eval",
        "pdf",
        "mis_equal",
        "mis_balance",
        "mis_power",
        "eval_pdf.f",
        "eval_pdf.pdf",
    ];
    let mut worst = [0u64; 10];
    let mut sample_valid_mismatch = 0;
    let (mut sample_l_worst, mut sample_w_rel) = (0.0f32, 0.0f64);
    for (x, g) in input.iter().zip(gpu) {
        let c = cpu_parity(x, &BsdfContext::default());
        let all_g = [
            g.d,
            g.g,
            g.pdf,
            g.sample_pdf,
            g.w_equal,
            g.w_balance,
            g.w_power,
            g.eval_pdf_pdf,
        ];
        assert!(
            all_g
                .iter()
                .chain(&g.f)
                .chain(&g.eval)
                .chain(&g.eval_pdf_f)
                .chain(&g.sample_weight)
                .all(|v| v.is_finite()),
            "GPU non-finite: {g:?}"
        );
        let pairs = [
            (0, c.d, g.d),
            (1, c.g, g.g),
            (4, c.pdf, g.pdf),
            (5, c.w_equal, g.w_equal),
            (6, c.w_balance, g.w_balance),
            (7, c.w_power, g.w_power),
            (9, c.eval_pdf_pdf, g.eval_pdf_pdf),
        ];
        for (k, a, b) in pairs {
            worst[k] = worst[k].max(ulps(a, b));
        }
        for ch in 0..3 {
            worst[2] = worst[2].max(ulps(c.f[ch], g.f[ch]));
            worst[3] = worst[3].max(ulps(c.eval[ch], g.eval[ch]));
            worst[8] = worst[8].max(ulps(c.eval_pdf_f[ch], g.eval_pdf_f[ch]));
        }
        assert_eq!(c.lobes, g.lobes, "lobe flags of {x:?}");
        if c.sample_valid != g.sample_valid {
            sample_valid_mismatch += 1;
        } else if c.sample_valid == 1.0 {
            assert_eq!(
                (c.sample_flags, c.sample_eta.to_bits()),
                (g.sample_flags, g.sample_eta.to_bits()),
                "sampled lobe flags and eta of {x:?}"
            );
            for ch in 0..3 {
                sample_l_worst = sample_l_worst.max((c.sample_l[ch] - g.sample_l[ch]).abs());
                let (a, b) = (
                    f64::from(c.sample_weight[ch]),
                    f64::from(g.sample_weight[ch]),
                );
                sample_w_rel = sample_w_rel.max((a - b).abs() / a.abs().max(1e-6));
            }
        }
    }
    let report: Vec<String> = names
        .iter()
        .zip(worst)
        .map(|(n, w)| format!("{n}: {w}"))
        .collect();
    eprintln!(
        "max ULP over {} inputs: {}; sample_brdf: L within {sample_l_worst:.1e} (absolute, unit vectors), weight within {sample_w_rel:.2e} relative, {sample_valid_mismatch} validity flips",
        input.len(),
        report.join(", ")
    );
    // D, G, F, eval, pdf and the MIS weights use only + − × ÷ sqrt and the
    // mirrored exp/log: on lavapipe they are bit-exact. Any ULP here means
    // the mirror's order of operations drifted from the Rust reference (or
    // the driver fused an a·b + c·d: the G1 fit is in Horner form for that).
    assert!(
        worst.iter().all(|&w| w == 0),
        "not bit-exact: {}",
        report.join(", ")
    );
    // sample_brdf draws its azimuth through math.wgsl's sin_cos, the CPU's
    // own, so it is bit-exact too: the same direction, weight and validity
    // for every draw (with the adapter's cos/sin, directions differed by up
    // to 4.8e-7, weights by 6.7e-6 relative).
    assert!(
        sample_l_worst == 0.0,
        "sampled directions differ by {sample_l_worst:e}"
    );
    assert!(
        sample_w_rel == 0.0,
        "sample weights differ by {sample_w_rel:e}"
    );
    assert!(
        sample_valid_mismatch == 0,
        "{sample_valid_mismatch} validity flips"
    );
}

#[test]
fn rng_streams_match_cpu_for_millions_of_triples() {
    let ctx = ctx();
    let n = 1u32 << 22;
    let input: Vec<[u32; 4]> = (0..n)
        .map(|i| {
            let h = glint_core::rng::pcg_hash(i);
            [
                h % 7,
                i % 1_048_576,
                i / 1_048_576 + (h >> 20),
                (h >> 8) % 300,
            ]
        })
        .collect();
    let bytes = run_kernel(
        &ctx,
        &rng_parity_source(),
        "rng_parity",
        bytemuck::cast_slice(&input),
        u64::from(n) * 4,
        n,
    )
    .expect("rng kernel");
    let gpu: &[u32] = bytemuck::cast_slice(&bytes);
    let mismatches = input
        .iter()
        .zip(gpu)
        .filter(|(t, g)| SampleStream::new(t[0], t[1], t[2]).at(t[3]) != **g)
        .count();
    assert_eq!(mismatches, 0, "{mismatches} of {n} RNG values differ");
}

/// `math.wgsl` against glint-core's `math` bit for bit, directly rather
/// than through the BRDF: sin and cos over [−4π, 4π] (the lat–long map's
/// angles and then some), atan2 around the whole circle at radii from 1e-3
/// to 1e3 and on the axes, acos over [−1, 1] with the ±½ branch points,
/// exp and log, expm1 and log1p. The adapter's own `sin`, `atan2` and
/// `acos` differ from Rust's by up to a few ULP (the reason these exist),
/// so a mirror that called them, or changed one operation's order, fails.
#[test]
fn math_functions_match_cpu_bit_for_bit() {
    use glint_core::math;
    let ctx = ctx();
    let n = 1u32 << 16;
    let tau = std::f32::consts::TAU;
    let mut queries: Vec<[f32; 4]> = (0..n)
        .map(|i| {
            let t = i as f32 / n as f32;
            let h = glint_core::rng::pcg_hash(i);
            let phi = tau * (h as f32 / u32::MAX as f32);
            let r = 10f32.powf(-3.0 + 6.0 * ((h >> 7) % 1000) as f32 / 1000.0);
            [
                -2.0 * tau * (1.0 - 2.0 * t),
                r * phi.sin(),
                r * phi.cos(),
                -1.0 + 2.0 * t,
            ]
        })
        .collect();
    let half = 0.5f32;
    for (y, x, w) in [
        (0.0, 1.0, 1.0),
        (1.0, 0.0, -1.0),
        (0.0, -1.0, half),
        (-1.0, 0.0, -half),
        (0.0, 0.0, f32::from_bits(half.to_bits() + 1)),
        (1.0, 1.0, -f32::from_bits(half.to_bits() + 1)),
        (-1.0, -1.0, 0.0),
    ] {
        queries.push([std::f32::consts::PI * x, y, x, w]);
    }
    let bytes = run_kernel(
        &ctx,
        &glint_gpu::shader::math_parity_source(),
        "math_parity",
        bytemuck::cast_slice(&queries),
        (queries.len() * 32) as u64,
        queries.len() as u32,
    )
    .expect("math kernel");
    let gpu: &[[f32; 8]] = bytemuck::cast_slice(&bytes);
    let names = [
        "sin", "cos", "atan2", "acos", "exp", "log", "expm1", "log1p",
    ];
    let mut worst = [0u64; 8];
    let mut first: [Option<([f32; 4], f32, f32)>; 8] = [None; 8];
    for (q, g) in queries.iter().zip(gpu) {
        let (s, c) = math::sin_cos(q[0]);
        let cpu = [
            s,
            c,
            math::atan2(q[1], q[2]),
            math::acos(q[3]),
            math::exp(q[0]),
            math::log(q[1].abs()),
            math::expm1(q[3]),
            math::log1p(q[3]),
        ];
        for k in 0..8 {
            worst[k] = worst[k].max(ulps(cpu[k], g[k]));
            if cpu[k].to_bits() != g[k].to_bits() && first[k].is_none() {
                first[k] = Some((*q, cpu[k], g[k]));
            }
        }
    }
    let report: Vec<String> = names
        .iter()
        .zip(worst)
        .zip(first)
        .map(|((n, w), f)| match f {
            Some((q, c, g)) => format!("{n} {w} (first at {q:?}: CPU {c:e}, GPU {g:e})"),
            None => format!("{n} {w}"),
        })
        .collect();
    assert_eq!(worst, [0; 8], "ULP differences: {}", report.join(", "));
}

/// The GPU's sample_brdf drawn on the adapter, binned on the CPU, tested
/// with glint-core's χ² harness against glint-core's pdf_brdf.
#[test]
fn gpu_sampler_passes_chi2() {
    let ctx = ctx();
    let samples = 1u32 << 20;
    let grey = |pd: f32, alpha: f32| {
        Material::cook_torrance(Vec3::splat(pd), Vec3::splat(1.0 - pd), alpha)
    };
    // The last two are coloured with 0 < pd < 1 and unequal channels (the
    // mirrors table, and a red diffuse under a blue-ish coat), where a lobe
    // choice other than |Kd| / (|Kd| + |Ks|) disagrees with the pdf.
    let cases = [
        (grey(0.0, 10.0), 30.0f32),
        (grey(0.0, 1e4), 60.0),
        (grey(0.5, 100.0), 85.0),
        (grey(0.5, 1.0), 0.0),
        (grey(0.0, 1e6), 30.0),
        (
            Material::cook_torrance(Vec3::new(0.12, 0.09, 0.07), Vec3::splat(0.6), 3000.0),
            30.0,
        ),
        (
            Material::cook_torrance(Vec3::new(0.8, 0.1, 0.1), Vec3::new(0.05, 0.3, 0.6), 30.0),
            60.0,
        ),
    ];
    let level = sidak(0.01, cases.len());
    for (mat, theta) in cases {
        let t = theta.to_radians();
        let v = Vec3::new(t.sin(), 0.0, t.cos());
        let alpha = ct(&mat).alpha;
        let pd = ct(&mat).diffuse_probability().unwrap();
        let input: Vec<ParityIn> = (0..samples)
            .map(|i| {
                let mut r = SampleStream::new(4242, i, 0);
                ParityIn {
                    n: Vec3::Z.into(),
                    alpha,
                    l: Vec3::Z.into(),
                    v: v.into(),
                    kd: ct(&mat).kd.into(),
                    ks: ct(&mat).ks.into(),
                    u: [r.next_f32(), r.next_f32(), r.next_f32()],
                    ..Default::default()
                }
            })
            .collect();
        let bytes = run_kernel(
            &ctx,
            &parity_source(),
            "brdf_parity",
            bytemuck::cast_slice(&input),
            (input.len() * size_of::<ParityOut>()) as u64,
            samples,
        )
        .expect("sampling kernel");
        let gpu: &[ParityOut] = bytemuck::cast_slice(&bytes);
        let binning = if pd == 1.0 {
            Chi2Binning::for_lobe(Vec3::Z, 0.0)
        } else {
            Chi2Binning::for_lobe(Vec3::new(-v.x, 0.0, v.z), alpha)
        };
        let r = chi2_test(
            &|i| {
                let o = &gpu[i as usize];
                (o.sample_valid == 1.0).then(|| Vec3::from(o.sample_l))
            },
            &|l| pdf_brdf(Vec3::Z, l, v, &mat),
            &binning,
            samples,
        );
        eprintln!(
            "GPU χ² alpha={alpha} θ={theta} pd={pd}: p = {:.3e}",
            r.p_value
        );
        assert!(
            r.p_value >= level,
            "GPU sampler rejected at alpha={alpha} θ={theta} pd={pd}: p = {:e}",
            r.p_value
        );
    }
}

fn gpu_film(ctx: &GpuContext, scene: &Scene, s: &TraceSettings, w: u32, h: u32, spp: u32) -> Film {
    let mut r = GpuRenderer::new(ctx, scene, s, w, h, Specialization::Scene).expect("renderer");
    for _ in 0..spp {
        r.add_pass().expect("pass");
    }
    r.readback().expect("readback")
}

/// The glass furnace (smooth and rough) and the absorbing slab's closed
/// form hold on the GPU as on the CPU, with the same scenes, seeds and
/// bounds (`glint-core/tests/support`: `check_glass_furnace`,
/// `check_slab`, which say why the bounds are what they are).
#[test]
fn glass_furnace_and_slab_hold_on_the_gpu() {
    let ctx = ctx();
    for (alpha, spp) in support::GLASS_FURNACES {
        let scene = support::glass_furnace(alpha);
        let w = support::GLASS_W;
        let film = gpu_film(&ctx, &scene, &support::glass_settings(), w, w, spp);
        if let Err(e) = support::check_glass_furnace(&scene, &film, alpha) {
            panic!("GPU: {e}");
        }
    }
    let scene = support::glass_scene("slab.toml", &[]);
    let w = support::SLAB_W;
    let film = gpu_film(
        &ctx,
        &scene,
        &support::glass_settings(),
        w,
        w,
        support::SLAB_SPP,
    );
    if let Err(e) = support::check_slab(&film) {
        panic!("GPU: {e}");
    }
}

/// CPU and GPU render the same image: with the same seeds both trace the
/// same random streams, and the GPU's paths differ only where a few still
/// diverge by rounding and later cross an edge or a Russian-roulette
/// threshold. Measured on the software adapter (64×64, 64 spp): image
/// means within 3.7e-8 relative and 99.935–100% of pixel channels equal to
/// 1e-5, per scene (the map: 100%, see below). Bounds: the means within
/// 1e-5 (about 270× that; the old 1% was 10⁷× the agreement) and ≥ 99% of
/// pixel channels equal (99.9% under the map), so a bias of 1e-5 anywhere, or any
/// change to most paths (a wrong BRDF, pdf, light choice or MIS weight),
/// fails; and ≥ 99% of 4×4 blocks within 4 summed standard errors, which
/// independent renders also pass. The scenes cover every light kind
/// (triangles, spheres, the environment, its map, point, spot and
/// directional lights, the deltas also with MIS off, the exact G1 and the
/// near-mirror rule, where only their light samples
/// are taken), textures (a real textured asset, an emissive texture), glTF's
/// back-face culling, alpha modes and vertex colours, an orthographic
/// camera, instanced meshes, and every material class (diffuse,
/// glossy, near-mirror, coloured glossy floor, glTF's BRDF with its clear
/// coat and sheen, with and without the energy compensation, smooth,
/// rough and tinted glass, and glTF's transmission with absorbing
/// volumes and a thin wall).
#[test]
fn images_match_cpu_within_noise() {
    let ctx = ctx();
    for (name, spp, mis) in [
        ("cornell", 64u32, MisMode::Power),
        ("mirrors", 64, MisMode::Power),
        ("two-spheres", 64, MisMode::Power),
        ("mirrors-lamp", 64, MisMode::Power),
        ("environment", 64, MisMode::Power),
        ("environment-map", 64, MisMode::Power),
        ("punctual", 64, MisMode::Power),
        ("punctual", 64, MisMode::None),
        ("textured", 64, MisMode::Power),
        ("emissive-textured", 64, MisMode::Power),
        ("normal-mapped", 64, MisMode::Power),
        ("coat-normal", 64, MisMode::Power),
        ("mirrors-exact-g1", 64, MisMode::Power),
        ("mirrors-near-mirror", 64, MisMode::Power),
        ("Avocado", 64, MisMode::Power),
        ("single-sided", 64, MisMode::Power),
        ("alpha", 64, MisMode::Power),
        ("Cameras-orthographic", 64, MisMode::Power),
        ("vertex-colors", 64, MisMode::Power),
        ("SimpleInstancing", 64, MisMode::Power),
        ("layers", 64, MisMode::Power),
        ("layers-compensated", 64, MisMode::Power),
        ("glass", 64, MisMode::Power),
        ("gltf-glass", 64, MisMode::Power),
    ] {
        let scene = match name {
            "mirrors-lamp" => mirrors_with_a_sphere_lamp(),
            "mirrors-exact-g1" | "mirrors-near-mirror" => {
                load_scene("mirrors", &LoadOptions::default()).unwrap()
            }
            "environment" => glossy_ball_under_an_environment(),
            "environment-map" => glossy_ball_under_a_map(),
            "punctual" => glossy_ball_under_punctual_lights(),
            "textured" => {
                // The real SpecularTest asset: bilinear base-colour textures
                // (labels, grids), framed and lit by the studio.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/gltf/SpecularTest/SpecularTest.gltf"
                );
                let scene = load_scene(path, &LoadOptions::default()).unwrap();
                assert!(!scene.textures().is_empty());
                scene
            }
            "normal-mapped" | "coat-normal" | "Avocado" => {
                // Normal textures: a flat quad's two tilts under a
                // directional and a point light; the same under a clear
                // coat that keeps the vertex normal, beside a coat bent by
                // the texture (the coat's own normal); and a real asset's
                // bilinear map on its MikkTSpace tangents.
                let path = match name {
                    "Avocado" => concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/../../tests/data/gltf/Avocado/Avocado.gltf"
                    ),
                    "coat-normal" => concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/../../tests/data/normal-map/coat-normal-quad.gltf"
                    ),
                    _ => concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/../../tests/data/normal-map/normal-quad.gltf"
                    ),
                };
                let scene = load_scene(path, &own_light(name)).unwrap();
                assert!(
                    scene
                        .material_textures()
                        .iter()
                        .any(|m| m.slot(glint_core::texture::Slot::Normal) != u32::MAX)
                );
                scene
            }
            "emissive-textured" => {
                // An emissive texture lighting a coloured glossy floor:
                // its texels at light samples and at BRDF hits, its
                // triangles weighed by their texels.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/emissive-texture/emissive-quad.gltf"
                );
                let scene = load_scene(path, &own_light(name)).unwrap();
                assert_eq!(scene.lights().lights.len(), 2);
                scene
            }
            "Cameras-orthographic" => {
                // The real Cameras asset seen through its orthographic
                // camera (parallel rays from the view rectangle).
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/gltf/Cameras/Cameras.gltf"
                );
                let opts = LoadOptions {
                    camera: Some("#1".into()),
                    ..LoadOptions::default()
                };
                let scene = load_scene(path, &opts).unwrap();
                assert!(scene.camera().ortho_half_height > 0.0);
                scene
            }
            "SimpleInstancing" => {
                // 125 instances of one cube, rotated and scaled
                // (EXT_mesh_gpu_instancing): the surface brought back to the
                // world from each instance's frame.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/gltf/SimpleInstancing/SimpleInstancing.gltf"
                );
                let scene = load_scene(path, &always_instancing()).unwrap();
                assert_eq!(scene.instances().map(|i| i.instances.len()), Some(125));
                scene
            }
            "vertex-colors" => {
                // COLOR_0 on a textured quad and a masked one, under the
                // studio environment.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/vertex-colors/vertex-colors.gltf"
                );
                let scene = load_scene(path, &LoadOptions::default()).unwrap();
                assert!(!scene.triangle_colors().is_empty());
                scene
            }
            "alpha" => {
                // glTF's alphaMode: an emitter through BLEND and MASK quads.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/alpha/alpha.gltf"
                );
                let scene = load_scene(path, &own_light(name)).unwrap();
                assert!(!scene.coverage().is_empty());
                scene
            }
            "single-sided" => {
                // Camera rays through the back of a single-sided quad (glTF
                // back-face culling) and onto a double-sided one's back,
                // under a constant environment.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/single-sided/single-sided.gltf"
                );
                let env = glint_core::light::Environment::constant(Vec3::new(0.2, 0.3, 0.4));
                let opts = LoadOptions {
                    environment: EnvironmentChoice::Replace(env),
                    ..LoadOptions::default()
                };
                let scene = load_scene(path, &opts).unwrap();
                assert!(
                    scene
                        .triangles()
                        .triangles()
                        .any(|t| t.camera_culls_back != 0)
                );
                scene
            }
            "glass" => {
                // The rough dielectric: smooth, rough and tinted glass
                // spheres (reflection, refraction from both sides, total
                // internal reflection) over two tiles and before a ball,
                // under the studio environment.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/glass/glass.toml"
                );
                load_scene(path, &LoadOptions::default()).unwrap()
            }
            "gltf-glass" => {
                // glTF's transmission (GGX glass: a smooth volume
                // absorbing, rough, a thin-walled shell) and an absorbing
                // Phong dielectric: Beer–Lambert inside on both backends.
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/glass/gltf-glass.toml"
                );
                load_scene(path, &LoadOptions::default()).unwrap()
            }
            "layers" | "layers-compensated" => {
                // glTF's BRDF with its clear coat and sheen on spheres under
                // the studio environment, and again with the GGX energy
                // compensation (its albedo table).
                let path = concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../tests/data/layers/layers.toml"
                );
                load_scene(path, &LoadOptions::default()).unwrap()
            }
            _ => load_scene(name, &LoadOptions::default()).unwrap(),
        };
        let s = TraceSettings {
            seed: 9,
            mis,
            // The exact G1 (erf on both sides) and the near-mirror rule
            // (no light sampling at the α = 5000 sphere).
            g1: if name == "mirrors-exact-g1" {
                glint_core::brdf::G1Form::Exact
            } else {
                Default::default()
            },
            near_mirror_alpha: if name == "mirrors-near-mirror" {
                1000.0
            } else {
                0.0
            },
            ggx_compensation: name == "layers-compensated",
            ..Default::default()
        };
        let name = format!("{name} (mis {})", mis.name());
        let (w, h) = (64, 64);
        let cpu = render(&scene, &s, w, h, spp);
        let gpu = gpu_film(&ctx, &scene, &s, w, h, spp);
        assert_eq!(gpu.dropped, 0, "{name}: GPU dropped non-finite samples");
        let (cm, gm) = (cpu.mean(), gpu.mean());
        let (cv, gv) = (cpu.variance_of_mean(), gpu.variance_of_mean());
        let total = |m: &[[f32; 3]]| m.iter().flatten().map(|&x| f64::from(x)).sum::<f64>();
        let rel = (total(&gm) - total(&cm)).abs() / total(&cm);
        let mut within = 0;
        let mut blocks = 0;
        for by in 0..16 {
            for bx in 0..16 {
                for ch in 0..3 {
                    let (mut a, mut b, mut var) = (0.0f64, 0.0f64, 0.0f64);
                    for y in by * 4..by * 4 + 4 {
                        for x in bx * 4..bx * 4 + 4 {
                            let i = y * 64 + x;
                            a += f64::from(cm[i][ch]);
                            b += f64::from(gm[i][ch]);
                            var += f64::from(cv[i][ch]) + f64::from(gv[i][ch]);
                        }
                    }
                    blocks += 1;
                    if (a - b).abs() <= 4.0 * var.sqrt() + 1e-6 {
                        within += 1;
                    }
                }
            }
        }
        let frac = within as f64 / blocks as f64;
        // Per pixel and channel: the same paths give values equal to float
        // rounding; a path that diverged (a few-ULP direction change that
        // later crosses an edge or a Russian-roulette threshold) differs by
        // sampling noise.
        let pairs: Vec<(f32, f32)> = cm
            .iter()
            .flatten()
            .copied()
            .zip(gm.iter().flatten().copied())
            .collect();
        let same = pairs
            .iter()
            .filter(|(a, b)| (a - b).abs() <= 1e-5 * a.abs().max(b.abs()).max(1e-3))
            .count();
        let same_frac = same as f64 / pairs.len() as f64;
        eprintln!(
            "{name}: image means differ by {:.2e} (relative), {:.1}% of blocks within 4σ, {:.3}% of pixel channels equal to 1e-5",
            rel,
            100.0 * frac,
            100.0 * same_frac
        );
        assert!(rel < 1e-5, "{name}: image means differ by {rel:.2e}");
        // Measured 99.935–99.951% on the rooms (a few paths still diverge
        // by rounding somewhere not yet located, then cross an edge),
        // 100% on the rest. The
        // environment maps' angles and the samplers' azimuths go through
        // math.wgsl, the CPU's own: 100% under the map (96.5% with the
        // adapter's atan2 and acos), held to 99.9%.
        let same_bound = if name.starts_with("environment-map") {
            0.999
        } else {
            0.99
        };
        assert!(
            same_frac >= same_bound,
            "{name}: only {:.2}% of pixel channels equal to 1e-5 (the rest diverged)",
            100.0 * same_frac
        );
        assert!(
            frac >= 0.99,
            "{name}: only {:.1}% of blocks within 4σ",
            100.0 * frac
        );
    }
}

/// The mirrors room with an orange emitting sphere beside its ceiling
/// light: both light kinds, of unequal power, so the GPU runs sphere-light
/// sampling and the power-proportional choice between kinds.
fn mirrors_with_a_sphere_lamp() -> Scene {
    let (_, text) = glint_core::builtin::scene("mirrors").expect("built-in mirrors");
    let text = format!(
        "{text}\n[materials.lamp]\nemission = [30.0, 12.0, 4.0]\n\n\
         [[spheres]]\ncenter = [0.6, 0.5, 0.2]\nradius = 0.08\nmaterial = \"lamp\"\n"
    );
    let scene = scene_from_toml(&text, "mirrors-lamp", &Source::Builtin).expect("scene");
    assert_eq!(scene.lights().kinds_mask(), 0b11, "both light kinds");
    scene
}

/// A coloured glossy ball on a coloured glossy floor under a constant coloured
/// environment, with a small sphere lamp: the environment's sampling and
/// its escaped-ray MIS weight, next to a second light kind of other power.
fn glossy_ball_under_an_environment() -> Scene {
    let text = "[camera]\nposition = [0, 0.6, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n\
         [environment]\nradiance = [1.0, 2.0, 0.5]\n\
         [materials.ball]\nkd = [0.6, 0.3, 0.1]\nks = [0.2, 0.3, 0.5]\nalpha = 60.0\n\
         [materials.floor]\nkd = [0.5, 0.4, 0.3]\nks = [0.1, 0.15, 0.2]\nalpha = 200.0\n\
         [materials.lamp]\nemission = [30.0, 12.0, 4.0]\n\
         [[spheres]]\ncenter = [0, 0, 0]\nradius = 0.5\nmaterial = \"ball\"\n\
         [[spheres]]\ncenter = [0.8, 0.7, 0.3]\nradius = 0.08\nmaterial = \"lamp\"\n\
         [[quads]]\ncorner = [-2, -0.5, -2]\nu = [0, 0, 4]\nv = [4, 0, 0]\nmaterial = \"floor\"\n";
    let scene = scene_from_toml(text, "environment", &Source::Builtin).expect("scene");
    assert_eq!(
        scene.lights().kinds_mask(),
        0b110,
        "sphere and environment lights"
    );
    scene
}

/// The glossy ball scene under a turned environment map (a coloured sky, a
/// dim ground, a small bright sun, one black patch) tinted (0.8, 1, 1.2),
/// next to the sphere lamp: the map's sampler, lookup and escaped-ray MIS
/// weight. Its trigonometry (sin, cos, atan2, acos) is the adapter's, so
/// its directions can differ from the CPU's in the last bits.
fn glossy_ball_under_a_map() -> Scene {
    use glint_core::light::{Environment, EnvironmentMap};
    let mut scene = glossy_ball_under_an_environment();
    let (w, h) = (64u32, 32u32);
    let texels = (0..w * h)
        .map(|k| {
            let (u, v) = ((k % w) as f32 / w as f32, (k / w) as f32 / h as f32);
            let sun = sky::Sun {
                uv: (0.7, 0.25),
                radius: 0.03,
                radiance: [300.0, 280.0, 250.0],
            };
            sky::sky_texel(u, v, &sun)
        })
        .collect();
    let map = EnvironmentMap::new(w, h, texels, 35.0, "test".into());
    scene
        .set_environment(Environment {
            radiance: Vec3::new(0.8, 1.0, 1.2),
            map: Some(map),
        })
        .expect("map");
    assert_eq!(
        scene.lights().kinds_mask(),
        (1 << 1) | (1 << 6),
        "sphere and environment-map lights"
    );
    scene
}

/// The glossy ball and floor lit by a coloured point light, a spot whose
/// cone edge crosses the floor and a directional light, of unequal power,
/// beside a small emitting quad: the three delta kinds and an area light.
fn glossy_ball_under_punctual_lights() -> Scene {
    let text = "[camera]\nposition = [0, 0.6, 3]\nlook_at = [0, 0, 0]\nyfov_deg = 40\n\
         [materials.ball]\nkd = [0.6, 0.3, 0.1]\nks = [0.2, 0.3, 0.5]\nalpha = 60.0\n\
         [materials.floor]\nkd = [0.5, 0.4, 0.3]\nks = [0.1, 0.15, 0.2]\nalpha = 200.0\n\
         [materials.lamp]\nemission = [3.0, 6.0, 9.0]\n\
         [[spheres]]\ncenter = [0, 0, 0]\nradius = 0.5\nmaterial = \"ball\"\n\
         [[quads]]\ncorner = [-2, -0.5, -2]\nu = [0, 0, 4]\nv = [4, 0, 0]\nmaterial = \"floor\"\n\
         [[quads]]\ncorner = [-1.2, 1.0, -0.2]\nu = [0.3, 0, 0]\nv = [0, 0, 0.3]\nmaterial = \"lamp\"\n\
         [[lights]]\ntype = \"point\"\nposition = [0.9, 0.8, 0.6]\nintensity = 2.0\ncolor = [1.0, 0.6, 0.3]\n\
         [[lights]]\ntype = \"spot\"\nposition = [-0.6, 1.2, 0.4]\ndirection = [0.3, -1, 0.2]\nintensity = 5.0\n\
         color = [0.4, 0.8, 1.0]\ninner_cone_deg = 15\nouter_cone_deg = 30\n\
         [[lights]]\ntype = \"directional\"\ndirection = [-0.5, -1, -0.3]\nintensity = 0.7\n";
    let scene = scene_from_toml(text, "punctual", &Source::Builtin).expect("scene");
    assert_eq!(
        scene.lights().kinds_mask(),
        0b111001,
        "triangle, point, spot and directional lights"
    );
    scene
}

/// A renderer of `scene` (the built-in Cornell box in the display, preview
/// and fault tests) with default settings.
/// Load options for the test data built with lights of its own: those
/// alone (the real assets get the studio environment, `name` aside).
fn own_light(name: &str) -> LoadOptions {
    LoadOptions {
        environment: match name {
            "Avocado" => EnvironmentChoice::Own,
            _ => EnvironmentChoice::None,
        },
        ..LoadOptions::default()
    }
}

fn default_renderer(ctx: &GpuContext, scene: &Scene, w: usize, h: usize) -> GpuRenderer {
    GpuRenderer::new(
        ctx,
        scene,
        &TraceSettings::default(),
        w as u32,
        h as u32,
        Specialization::Scene,
    )
    .unwrap()
}

/// Largest difference, in 1/255, between the display's RGBA bytes and the
/// expected sRGB bytes over `pixels`.
fn srgb_worst(rgba: &[u8], srgb: &[u8], pixels: std::ops::Range<usize>) -> i32 {
    pixels
        .flat_map(|i| (0..3).map(move |c| (i, c)))
        .map(|(i, c)| (i32::from(rgba[4 * i + c]) - i32::from(srgb[3 * i + c])).abs())
        .max()
        .unwrap()
}

/// The inspector's texture: the GPU tone maps the accumulation into sRGB
/// bytes equal to what glint-core writes into a PNG from the read-back
/// mean, bit for bit, under every tone mapper (`glint_core::tonemap`) and
/// at two exposures (1 and 4 stops: the Cornell box's lamp and walls
/// pushed into every operator's compression). Both sides take the sRGB
/// power and AgX's through glint's own exp and log; the GPU's `pow` was 1/255
/// off before.
#[test]
fn display_texture_matches_cpu_tonemapping() {
    use glint_core::tonemap::Tonemap;
    let ctx = ctx();
    let scene = load_scene("cornell", &LoadOptions::default()).unwrap();
    let mut r = default_renderer(&ctx, &scene, 40, 30);
    for _ in 0..4 {
        r.add_pass().unwrap();
    }
    let film = r.readback().unwrap();
    for t in Tonemap::ALL {
        for exposure in [1.0f32, 4.0] {
            r.update_display_tonemapped(exposure, t);
            let rgba = r.read_display().unwrap();
            let srgb = glint_core::image_io::to_srgb8_with(&film.mean(), exposure, t);
            assert!(rgba.chunks_exact(4).all(|px| px[3] == 255));
            let worst = srgb_worst(&rgba, &srgb, 0..rgba.len() / 4);
            assert_eq!(
                worst,
                0,
                "{} at exposure {exposure}: the display texture differs from the CPU's bytes by {worst}/255",
                t.name()
            );
        }
    }
}

/// Mid-pass, the rows the pass in progress has reached hold one sample more
/// and are shown divided by it (no bright band sweeping down); during the
/// first pass after a reset, rows not reached yet keep the previous image.
#[test]
fn display_mid_pass_divides_by_each_rows_samples() {
    let ctx = ctx();
    let scene = load_scene("cornell", &LoadOptions::default()).unwrap();
    let (w, h) = (40usize, 32usize);
    let mut r = default_renderer(&ctx, &scene, w, h);
    for _ in 0..4 {
        r.add_pass().unwrap();
    }
    // A zero budget makes exactly one dispatch of one workgroup row.
    assert!(!r.advance(std::time::Duration::ZERO).unwrap());
    let reached = glint_gpu::renderer::PATHTRACE_GROUP[1] as usize;
    let expect = |film: &glint_core::film::Film, row_samples: &dyn Fn(usize) -> f64| {
        let px: Vec<[f32; 3]> = film
            .sum
            .iter()
            .enumerate()
            .map(|(i, s)| s.map(|c| (c / row_samples(i / w)) as f32))
            .collect();
        glint_core::image_io::to_srgb8(&px, 0.0)
    };
    let worst = |rgba: &[u8], srgb: &[u8], rows: std::ops::Range<usize>| {
        srgb_worst(rgba, srgb, rows.start * w..rows.end * w)
    };
    r.update_display(0.0);
    let old = r.read_display().unwrap();
    let film = r.readback().unwrap();
    let srgb = expect(&film, &|y| if y < reached { 5.0 } else { 4.0 });
    assert!(
        worst(&old, &srgb, 0..h) <= 1,
        "mid-pass rows are not divided by their own sample count"
    );

    r.reset();
    assert!(!r.advance(std::time::Duration::ZERO).unwrap());
    r.update_display(0.0);
    let new = r.read_display().unwrap();
    let film = r.readback().unwrap();
    let srgb = expect(&film, &|_| 1.0);
    assert!(
        worst(&new, &srgb, 0..reached) <= 1,
        "the new pass's rows are not shown"
    );
    assert_eq!(
        new[4 * reached * w..],
        old[4 * reached * w..],
        "rows the first pass has not reached must keep the previous image"
    );
}

/// A material edit rewrites the material buffer only and resets the
/// accumulation; the next passes render the edited material, as the CPU
/// does with the same edit.
#[test]
fn material_edit_resets_and_takes_effect() {
    let ctx = ctx();
    let mut scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let s = TraceSettings {
        seed: 2,
        ..Default::default()
    };
    let mut r = GpuRenderer::new(&ctx, &scene, &s, 32, 32, Specialization::Scene).unwrap();
    for _ in 0..3 {
        r.add_pass().unwrap();
    }
    assert_eq!(r.passes, 3);
    let i = scene.material_index("green").unwrap();
    let mut m = scene.materials()[i];
    m.model.as_cook_torrance_mut().unwrap().kd = Vec3::new(0.9, 0.1, 0.1);
    scene.set_material(i, m).unwrap();
    r.set_material(i, &m);
    assert_eq!(r.passes, 0, "a material edit must reset the accumulation");
    for _ in 0..8 {
        r.add_pass().unwrap();
    }
    let gpu = r.readback().unwrap();
    let cpu = render(&scene, &s, 32, 32, 8);
    let red = |f: &Film| f.mean().iter().map(|p| f64::from(p[0] - p[1])).sum::<f64>();
    let (g, c) = (red(&gpu), red(&cpu));
    assert!(
        (g - c).abs() <= 0.02 * c.abs(),
        "after the edit: GPU red excess {g:.3} vs CPU {c:.3}"
    );
    assert!(c > 0.0, "the wall turned red on the CPU too");
}

/// An orbit move (`set_camera`) and a map rotation
/// (`set_environment_rotation`) reset the accumulation and then render
/// exactly what a renderer built with that camera and rotation renders:
/// the same film, bit for bit.
#[test]
fn camera_and_map_rotation_edits_match_a_fresh_renderer() {
    use glint_core::camera::Orbit;
    let ctx = ctx();
    let mut scene = glossy_ball_under_a_map();
    let s = TraceSettings {
        seed: 4,
        ..Default::default()
    };
    let mut r = GpuRenderer::new(&ctx, &scene, &s, 24, 24, Specialization::Scene).unwrap();
    r.add_pass().unwrap();
    let mut orbit = Orbit::around(&scene.camera(), Vec3::ZERO);
    orbit.rotate(0.7, 0.2);
    orbit.zoom(0.8);
    scene.set_camera(orbit.camera().unwrap());
    r.set_camera(&scene.camera());
    assert_eq!(r.passes, 0, "a camera move must reset the accumulation");
    let rotation = scene.set_environment_rotation(-70.0).unwrap();
    r.set_environment_rotation(rotation);
    for _ in 0..2 {
        r.add_pass().unwrap();
    }
    let mut fresh = GpuRenderer::new(&ctx, &scene, &s, 24, 24, Specialization::Scene).unwrap();
    for _ in 0..2 {
        fresh.add_pass().unwrap();
    }
    let (a, b) = (r.readback().unwrap(), fresh.readback().unwrap());
    assert_eq!(a.mean(), b.mean(), "edited and fresh renderers differ");
    let before = GpuRenderer::new(
        &ctx,
        &glossy_ball_under_a_map(),
        &s,
        24,
        24,
        Specialization::Scene,
    )
    .and_then(|mut r| r.add_pass().and_then(|()| r.readback()))
    .unwrap();
    assert_ne!(before.mean(), a.mean(), "the edits changed nothing");
}

/// Where an f32 running sum fails, and that the Kahan-compensated sum the
/// GPU accumulation uses does not: after n samples of value v (n from 1e6 to
/// 6.7e7, the 1e6 … 1e8 spp of a long progressive render), how much of the
/// next 2^16 samples the sum still absorbs.
#[test]
fn f32_accumulation_stalls_and_kahan_does_not() {
    let ctx = ctx();
    let ns = [1u32 << 20, 1 << 22, 1 << 23, 1 << 24, 1 << 25, 1 << 26];
    let values = [0.1f32, 0.7, 1.3];
    let input: Vec<[f32; 4]> = ns
        .iter()
        .flat_map(|&n| values.iter().map(move |&v| [v, n as f32, 0.0, 0.0]))
        .collect();
    let bytes = run_kernel(
        &ctx,
        &glint_gpu::shader::accumulate_demo_source(),
        "accumulate_demo",
        bytemuck::cast_slice(&input),
        (input.len() * 16) as u64,
        input.len() as u32,
    )
    .expect("accumulate kernel");
    let out: &[[f32; 4]] = bytemuck::cast_slice(&bytes);
    let mut plain_at_2e7 = 1.0f32;
    for (x, o) in input.iter().zip(out) {
        eprintln!(
            "after {:>9} samples of {}: the next ones count {:.4} (f32), {:.6} (Kahan)",
            x[1], x[0], o[0], o[1]
        );
        // Kahan keeps every sample to within f32 rounding of the total.
        assert!(
            (o[1] - 1.0).abs() < 1e-3,
            "Kahan sum absorbs {} of new samples after {} samples",
            o[1],
            x[1]
        );
        if x[1] >= 1.6e7 {
            plain_at_2e7 = plain_at_2e7.min((o[0] - 1.0).abs().max(0.0));
        }
    }
    // Past ~2^24 samples a plain f32 sum is off by ≥ 10% on every new sample
    // (or ignores it outright): the increment is about an ULP of the sum.
    assert!(
        plain_at_2e7 > 0.1,
        "plain f32 sum unexpectedly accurate past 1.6e7 samples: {plain_at_2e7}"
    );
}

/// A device lost mid-render (here destroyed on purpose, as a driver reset
/// would) makes the next pass and readback fail with an error that says so
/// and how to go on — no panic, no hang, and the passes done are kept.
#[test]
fn device_lost_mid_render_is_an_error_not_a_panic() {
    let ctx = ctx();
    let scene = load_scene("cornell", &LoadOptions::default()).unwrap();
    let mut r = default_renderer(&ctx, &scene, 16, 16);
    r.add_pass().unwrap();
    ctx.device.destroy();
    let e = r.add_pass().unwrap_err().to_string();
    assert!(e.contains("was lost") && e.contains("--backend cpu"), "{e}");
    assert!(r.readback().unwrap_err().to_string().contains("was lost"));
    assert_eq!(r.passes, 1);
}

/// The inspector's preview (one sample per 8 × 8 block before pass 0) never
/// reaches the accumulation: the sums after three passes are bit for bit
/// those of a renderer without it. While pass 0 has not reached a row, the
/// display shows the preview's block there — the CPU tonemap of the
/// preview's value within 1/255.
#[test]
fn preview_is_shown_until_the_pass_arrives_and_never_accumulated() {
    use glint_gpu::renderer::PREVIEW_STRIDE;
    let ctx = ctx();
    let scene = load_scene("cornell", &LoadOptions::default()).unwrap();
    let (w, h) = (40usize, 32usize);
    let new = || default_renderer(&ctx, &scene, w, h);
    let (mut with, mut without) = (new(), new());
    with.set_preview(true);
    for _ in 0..3 {
        with.add_pass().unwrap();
        without.add_pass().unwrap();
    }
    assert!(with.preview_done());
    let (a, b) = (with.readback().unwrap(), without.readback().unwrap());
    assert!(
        a.sum == b.sum && a.sum_sq == b.sum_sq,
        "the preview changed the accumulation"
    );

    with.reset();
    assert!(!with.preview_done());
    // The first advance traces the whole preview, then stops (zero budget).
    assert!(!with.advance(std::time::Duration::ZERO).unwrap());
    assert!(with.preview_done());
    let preview = with.read_preview().unwrap();
    let cols = w.div_ceil(PREVIEW_STRIDE as usize);
    assert_eq!(preview.len(), cols * h.div_ceil(PREVIEW_STRIDE as usize));
    assert!(preview.iter().all(|p| p.iter().all(|c| c.is_finite())));
    assert!(preview.iter().any(|p| p[0] > 0.0), "the preview is black");
    // One more dispatch: the first workgroup row of pass 0.
    assert!(!with.advance(std::time::Duration::ZERO).unwrap());
    let reached = glint_gpu::renderer::PATHTRACE_GROUP[1] as usize;
    with.update_display(0.0);
    let rgba = with.read_display().unwrap();
    let film = with.readback().unwrap();
    let expected: Vec<[f32; 3]> = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            if y < reached {
                film.sum[i].map(|c| c as f32)
            } else {
                let s = PREVIEW_STRIDE as usize;
                let p = preview[(y / s) * cols + x / s];
                [p[0], p[1], p[2]]
            }
        })
        .collect();
    let srgb = glint_core::image_io::to_srgb8(&expected, 0.0);
    let worst = srgb_worst(&rgba, &srgb, 0..w * h);
    assert!(
        worst <= 1,
        "display differs from pass rows + preview blocks by {worst}/255"
    );
}

/// `complete_pass` finishes a pass interrupted mid-image, so the film read
/// back after it is exactly that of whole passes (what the inspector saves).
#[test]
fn complete_pass_after_a_partial_pass_gives_whole_passes() {
    let ctx = ctx();
    let scene = load_scene("cornell", &LoadOptions::default()).unwrap();
    let new = || default_renderer(&ctx, &scene, 24, 24);
    let (mut a, mut b) = (new(), new());
    a.add_pass().unwrap();
    assert!(!a.advance(std::time::Duration::ZERO).unwrap());
    a.complete_pass().unwrap();
    a.complete_pass().unwrap(); // between passes: nothing to finish
    b.add_pass().unwrap();
    b.add_pass().unwrap();
    assert_eq!(a.passes, 2);
    let (fa, fb) = (a.readback().unwrap(), b.readback().unwrap());
    assert!(
        fa.sum == fb.sum,
        "a completed pass differs from a whole one"
    );
}

/// Texel fetch in the three formats (`f32`, 8-bit linear and 8-bit sRGB
/// through the decoding tables), the three wrap modes, nearest and bilinear filtering and
/// the metallic-roughness mapping (with both specular slots), the
/// emission and the normal-mapped shading normals (the base's and the
/// clear coat's, at their own scales) of a textured material (every slot
/// textured, reading the six UV rows in turn) give the same bits on the GPU as on the CPU, for 8192
/// UVs from −2.3 to 3.2 (every wrap period and edge). texCoord and
/// KHR_texture_transform are resolved into the vertices' UVs at load, so
/// the GPU interpolates them as it does normals. Changing one operation of
/// either side (a bilinear weight, a wrap) breaks bit equality.
#[test]
fn texture_functions_match_cpu_bit_for_bit() {
    use glint_core::geometry::TriangleUvs;
    use glint_core::glam::{Vec2, Vec4};
    use glint_core::metallic_roughness::textured_material;
    use glint_core::texture::{
        HitUvs, MaterialTextures, Slot, TextureInfo, Textures, WRAP_CLAMP, WRAP_MIRROR,
        WRAP_REPEAT, pack_rows, sample_texture,
    };
    let ctx = ctx();
    use glint_core::texture::Texels;
    let mut tex = Textures::default();
    let bytes = |k: u32| glint_core::rng::pcg_hash(k.wrapping_mul(2654435761)).to_le_bytes();
    // Odd sizes, so that a texture's last word is part-filled and the next
    // starts on a word of its own.
    for (w, h, s, t, linear, format) in [
        (5u32, 3u32, WRAP_REPEAT, WRAP_CLAMP, false, 0),
        (4, 4, WRAP_MIRROR, WRAP_REPEAT, true, 1),
        (7, 2, WRAP_CLAMP, WRAP_MIRROR, true, 2),
    ] {
        let b: Vec<[u8; 4]> = (0..w * h).map(|k| bytes(1000 * w + k)).collect();
        let texels = match format {
            0 => Texels::Rgba32F(
                b.iter()
                    .map(|c| c.map(|x| f32::from(x) / 255.0 * 1.7 - 0.2))
                    .collect(),
            ),
            1 => Texels::Rgba8 {
                bytes: b,
                srgb: false,
            },
            _ => Texels::Rgba8 {
                bytes: b,
                srgb: true,
            },
        };
        tex.push_texels(w, h, &texels, TextureInfo::sampler_bits(s, t, linear));
    }
    let mut slots = MaterialTextures::factors(Vec3::new(0.9, 0.7, 0.5), 0.8, 0.6)
        .with_specular(0.7, Vec3::new(1.0, 1.25, 1.5), 1.6)
        .with_layers(0.8, 0.4, Vec3::new(0.9, 0.6, 0.3), 0.7)
        .with_transmission(0.6, 0.5, Vec3::new(0.8, 0.5, 0.3), 2.0);
    // Every slot textured, slot k reading UV row k mod 6 (of the six the
    // kernel builds).
    slots.slots = [1, 2, 0, 1, 2, 1, 0, 2, 1, 0, 2, 1];
    slots.slot_rows = pack_rows(&std::array::from_fn(|k| k % 6));
    slots.normal_scale = 0.8;
    slots.clearcoat_normal_scale = 1.3;
    // glTF's BRDF, the chapter's mapping of the same slots, and the factors alone.
    let slot_list = [
        slots,
        slots.with_model(glint_core::brdf::ModelKind::CookTorrance),
        MaterialTextures::default(),
    ];
    let mut queries: Vec<TextureQuery> = (0..8192u32)
        .map(|i| {
            let u = -2.3 + 5.5 * ((i * 37 % 8192) as f32 / 8192.0);
            let v = -2.3 + 5.5 * (i as f32 / 8192.0);
            TextureQuery {
                uv0: [u, v],
                uv1: [v * 0.7, u * 1.3],
                uv2: [u * 0.9 + 0.1, v * 1.1],
                texture: i % 3,
                slots: (i / 3) % 3,
                // A vertex normal, a tangent not orthogonal to it (of
                // either handedness) and a geometric normal near it.
                s: Vec3::new(u, 1.0, v).normalize().extend(0.0).into(),
                tangent: [1.0, 0.3 * u, -0.2 * v, if i % 2 == 0 { 1.0 } else { -1.0 }],
                ng: Vec3::new(0.8 * u, 1.0, 0.7 * v)
                    .normalize()
                    .extend(0.0)
                    .into(),
                ..Default::default()
            }
        })
        .collect();
    // Six UV rows per query from its three UVs, stored as a loaded
    // triangle's are: query i's block keeps 1 + i mod 6 of them (a slot
    // whose row is past them reads its first) and its tangents for even i.
    let mut store = glint_core::geometry::UvStore::default();
    let triangle_uvs: Vec<TriangleUvs> = queries
        .iter()
        .map(|q| {
            let (a, b, c) = (Vec2::from(q.uv0), Vec2::from(q.uv1), Vec2::from(q.uv2));
            let rows = [
                [a, b, c],
                [b, c, a],
                [c * 1.5, a, b * 0.5],
                [a * 0.5, c, b],
                [b * 1.5, b, a],
                [c, c * 0.5, a * 1.5],
            ]
            .map(|r| r.map(|uv| uv.to_array()));
            TriangleUvs {
                rows,
                tangent: [
                    [0.3, -0.2, 0.9, 1.0],
                    [0.1, 0.5, 0.7, 1.0],
                    [-0.4, 0.2, 0.6, 1.0],
                ],
            }
        })
        .collect();
    for (i, (q, uvs)) in queries.iter_mut().zip(&triangle_uvs).enumerate() {
        q.uvs = store.push(uvs, 1 + i % 6, i % 2 == 0);
    }
    let out = glint_gpu::compute::run_kernel_with(
        &ctx,
        &glint_gpu::shader::texture_parity_source(),
        "texture_parity",
        &[
            bytemuck::cast_slice(&queries),
            bytemuck::cast_slice(&tex.words),
            bytemuck::cast_slice(&tex.infos),
            bytemuck::cast_slice(&slot_list),
            bytemuck::cast_slice(&store.words),
            bytemuck::cast_slice(glint_core::texture::texel_decode()),
        ],
        (queries.len() * size_of::<TextureResult>()) as u64,
        queries.len() as u32,
    )
    .unwrap();
    let gpu: Vec<TextureResult> = bytemuck::pod_collect_to_vec(&out);
    let mut worst = 0u64;
    for (q, g) in queries.iter().zip(&gpu) {
        let s = sample_texture(&tex, &tex.infos[q.texture as usize], Vec2::from(q.uv0));
        let uvs = HitUvs {
            store: &store,
            at: q.uvs,
            b: [0.2, 0.3, 0.5],
        };
        let m = textured_material(
            &tex,
            &slot_list[q.slots as usize],
            &uvs,
            Vec3::new(3.0, 0.5, 1.25),
        );
        let normal = |slot| {
            glint_core::texture::normal_mapped(
                &tex,
                &slot_list[q.slots as usize],
                slot,
                Vec2::from(q.uv0),
                Vec4::from(q.s).truncate(),
                Vec4::from(q.tangent),
                Vec4::from(q.ng).truncate(),
            )
            .into()
        };
        let cpu = TextureResult {
            sample: s.into(),
            payload: m.model.gpu_payload(),
            emission: m.emission.into(),
            model: m.model.kind() as u32,
            normal: normal(Slot::Normal),
            _pad: 0.0,
            coat_normal: normal(Slot::ClearcoatNormal),
            _pad1: 0.0,
        };
        let c: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&cpu));
        let gg: &[f32] = bytemuck::cast_slice(std::slice::from_ref(g));
        for (a, b) in c.iter().zip(gg) {
            worst = worst.max(ulps(*a, *b));
        }
    }
    assert_eq!(worst, 0, "texture functions differ by up to {worst} ULP");
}

/// The environment map's functions on the GPU against the CPU for 16384
/// sample pairs and directions on the turned map of the image parity, bit
/// for bit: the row the marginal CDF picks, the sampled direction, pdf and
/// radiance, and a direction's texel, radiance and pdf. The angles go
/// through `math.wgsl`'s sin/cos/atan2/acos, the CPU's own; with the
/// adapter's built-ins instead, directions differed by up to 1.7e-7, pdfs
/// by 2.4e-4 relative and 17 directions fell in the neighbouring texel.
#[test]
fn environment_map_functions_match_cpu() {
    use glint_core::light::environment_map;
    use glint_gpu::layout::{GpuParams, PunctualLight};
    let ctx = ctx();
    let scene = glossy_ball_under_a_map();
    let map = scene.environment_map().cloned().unwrap();
    let params = GpuParams::new(
        &scene.camera(),
        8,
        8,
        0,
        scene.lights(),
        (scene.environment(), Some(&map)),
    );
    let queries: Vec<MapQuery> = (0..16384u32)
        .map(|i| {
            let mut s = SampleStream::new(3, i, 0);
            let u = [s.next_f32(), s.next_f32()];
            let d = glint_core::sampling::sample_uniform_sphere(s.next_f32(), s.next_f32());
            MapQuery {
                u,
                _pad: [0.0; 2],
                dir: [d.x, d.y, d.z, 0.0],
            }
        })
        .collect();
    let mats: Vec<glint_gpu::layout::GpuMaterial> =
        scene.materials().iter().map(Into::into).collect();
    let words = map.gpu_words();
    let out = glint_gpu::compute::run_kernel_with(
        &ctx,
        &glint_gpu::shader::environment_map_parity_source(),
        "environment_map_parity",
        &[
            bytemuck::bytes_of(&params),
            bytemuck::cast_slice(&mats),
            bytemuck::bytes_of(&glint_core::scene::Triangle::default()),
            bytemuck::cast_slice(scene.spheres()),
            bytemuck::cast_slice(&scene.lights().lights),
            bytemuck::bytes_of(&PunctualLight::default()),
            bytemuck::cast_slice(&words),
            bytemuck::cast_slice(&queries),
            // The texture arrays a triangle light would read (none here).
            bytemuck::bytes_of(&[0f32; 4]),
            bytemuck::bytes_of(&glint_core::texture::TextureInfo::default()),
            bytemuck::bytes_of(&glint_core::texture::MaterialTextures::default()),
            bytemuck::bytes_of(&0u32),
            bytemuck::cast_slice(glint_core::texture::texel_decode()),
        ],
        (queries.len() * size_of::<MapResult>()) as u64,
        queries.len() as u32,
    )
    .unwrap();
    let gpu: Vec<MapResult> = bytemuck::pod_collect_to_vec(&out);
    for (i, (q, g)) in queries.iter().zip(&gpu).enumerate() {
        let s = environment_map::sample(&map, Vec3::ONE, 1.0, q.u).unwrap();
        let dir = Vec3::new(q.dir[0], q.dir[1], q.dir[2]);
        let row = environment_map::find_interval(&map.marginal_cdf, q.u[1]) as u32;
        let (u, v) = map.coordinates(dir);
        assert_eq!(g.valid, 1.0);
        assert_eq!(g.row, row, "query {i}: the marginal CDF picks another row");
        assert_eq!(
            g.radiance,
            s.radiance.to_array(),
            "query {i}: sampled radiance"
        );
        assert_eq!(g.wi, s.wi.to_array(), "query {i}: sampled direction");
        assert_eq!(g.pdf, s.pdf, "query {i}: sampled pdf");
        assert_eq!(
            g.texel,
            map.texel_index(u, v) as u32,
            "query {i}: texel of {dir}"
        );
        assert_eq!(g.lookup, map.lookup(dir).to_array(), "query {i}: lookup");
        assert_eq!(
            g.pdf_dir,
            environment_map::pdf(&map, 1.0, dir),
            "query {i}: pdf of {dir}"
        );
    }
}

/// The GPU's traversal of the wide BVH (`bvh.wgsl`) finds the CPU's
/// (`WideBvh::intersect` and `occluded`) on the room with the bunny and
/// the teapot: rays from random points in the scene's box, half aimed at
/// a random triangle's centroid (so most reach the meshes), half with a
/// finite t_max. The nearest triangle, t and barycentrics must be the
/// CPU's bit for bit, and the shadow test the same. A traversal that
/// skips a node it should visit, mis-sorts a node's children against the
/// nearest hit so far or drops a leaf's last triangle fails here, where
/// the images' statistical test could miss a rare wrong hit.
#[test]
fn bvh_traversal_matches_cpu_bit_for_bit() {
    let scene = load_scene("mirrors-meshes", &LoadOptions::default()).unwrap();
    assert!(scene.instances().is_none());
    traversal_matches_cpu_bit_for_bit(&scene, 11);
}

/// The same for the two-level BVH of instanced meshes
/// (`Instances::intersect` and `occluded`): SimpleInstancing's 125
/// rotated and scaled instances of one cube (EXT_mesh_gpu_instancing), and
/// NegativeScaleTest's meshes drawn both as they are and mirrored (each
/// mirrored draw is a mesh wound the other way). The instance and the
/// mesh's triangle must be the CPU's, and t and the barycentrics bit for
/// bit: the GPU takes each ray into the instance's frame with the CPU's
/// operations. A ray transformed in another order, a mesh root or leaf
/// offset wrong in the packed node array, or an instance index taken
/// from the tree's leaf rather than its place fails.
#[test]
fn instanced_traversal_matches_cpu_bit_for_bit() {
    for name in ["SimpleInstancing", "NegativeScaleTest"] {
        let path = format!(
            "{}/../../tests/data/gltf/{name}/{name}.gltf",
            env!("CARGO_MANIFEST_DIR")
        );
        let scene = load_scene(&path, &always_instancing()).unwrap();
        let inst = scene.instances().expect("instanced meshes");
        assert!(inst.instances.len() >= 6, "{name}");
        traversal_matches_cpu_bit_for_bit(&scene, 12);
    }
}

/// Every mesh drawn more than once instanced, however small (the default
/// flattens SimpleInstancing's 12-triangle cube).
fn always_instancing() -> LoadOptions {
    LoadOptions {
        instancing: glint_core::io::Instancing::Always,
        ..LoadOptions::default()
    }
}

/// Rays through `scene`'s bounds (half aimed at a drawn triangle's
/// centroid, half with a finite t_max) traced by `bvh_parity.wgsl` and by
/// the CPU's trees; every hit, its t and barycentrics, and every shadow
/// test must agree exactly.
fn traversal_matches_cpu_bit_for_bit(scene: &Scene, seed: u32) {
    use glint_core::ray::{HitKind, NO_INSTANCE, Ray};
    let ctx = ctx();
    // The drawn triangles in world space, for the rays' targets.
    let mut drawn: Vec<glint_core::scene::Triangle> = scene
        .triangles()
        .triangles()
        .take(scene.own_triangles())
        .collect();
    if let Some(inst) = scene.instances() {
        for (k, i) in inst.instances.iter().enumerate() {
            let m = &inst.meshes[i.mesh as usize];
            for t in m.first..m.first + m.count {
                drawn.push(scene.hit_triangle(t, k as u32));
            }
        }
    }
    let (lo, hi) = drawn.iter().flat_map(|t| t.vertices()).fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    );
    let n = 1u32 << 16;
    let rays: Vec<(Ray, f32)> = (0..n)
        .map(|i| {
            let mut s = SampleStream::new(seed, i, 0);
            let mut point = || lo + (hi - lo) * Vec3::new(s.next_f32(), s.next_f32(), s.next_f32());
            let origin = point();
            let target = if i % 2 == 0 {
                let k = (i as usize / 2 * 7919) % drawn.len();
                let [a, b, c] = drawn[k].vertices();
                (a + b + c) / 3.0
            } else {
                point()
            };
            let dir = (target - origin).normalize();
            let t_max = if i % 4 < 2 {
                f32::INFINITY
            } else {
                (target - origin).length()
            };
            (Ray { origin, dir }, t_max)
        })
        .collect();
    let queries: Vec<BvhQuery> = rays
        .iter()
        .map(|(r, t_max)| BvhQuery {
            origin: r.origin.into(),
            t_max: *t_max,
            dir: r.dir.into(),
            _pad: 0.0,
        })
        .collect();
    let packed = glint_core::bvh::instances::pack(scene.bvh(), scene.instances());
    let dummy = [glint_core::instance::Instance::default()];
    let instances = if packed.instances.is_empty() {
        &dummy[..]
    } else {
        &packed.instances[..]
    };
    let b = |v: bool| if v { 1.0 } else { 0.0 };
    let g = scene.triangles();
    let triangles: Vec<[u32; 4]> = (0..g.gpu_words()).map(|w| g.gpu_word(w)).collect();
    let out = glint_gpu::compute::run_kernel_specialised(
        &ctx,
        &glint_gpu::shader::bvh_parity_source(glint_core::bvh::instances::deepest_tree(
            scene.bvh(),
            scene.instances(),
        )),
        "bvh_parity",
        &[
            bytemuck::cast_slice(&triangles),
            bytemuck::cast_slice(&packed.nodes),
            bytemuck::cast_slice(&packed.leaves),
            bytemuck::cast_slice(&queries),
            bytemuck::cast_slice(instances),
        ],
        &[
            ("HAS_TRIANGLES", b(scene.bvh().is_some())),
            ("HAS_INSTANCES", b(scene.instances().is_some())),
            ("TOP_ROOT", f64::from(packed.top_root)),
        ],
        (queries.len() * size_of::<BvhResult>()) as u64,
        n,
    )
    .unwrap();
    let gpu: Vec<BvhResult> = bytemuck::pod_collect_to_vec(&out);
    let cpu_nearest = |ray: &Ray, t_max: f32| {
        let mut best = scene.bvh().and_then(|b| b.intersect(ray, 0.0, t_max));
        let t_best = best.map_or(t_max, |h| h.t);
        if let Some(h) = scene
            .instances()
            .and_then(|i| i.intersect(ray, 0.0, t_best))
        {
            best = Some(h);
        }
        best
    };
    let cpu_occluded = |ray: &Ray, t_max: f32| {
        scene.bvh().is_some_and(|b| b.occluded(ray, 0.0, t_max))
            || scene
                .instances()
                .is_some_and(|i| i.occluded(ray, 0.0, t_max))
    };
    let (mut hits, mut instanced, mut wrong_hit, mut wrong_value, mut wrong_shadow, mut worst) =
        (0, 0, 0, 0, 0, 0);
    for (i, ((ray, t_max), g)) in rays.iter().zip(&gpu).enumerate() {
        match cpu_nearest(ray, *t_max) {
            Some(h) => {
                hits += 1;
                instanced += usize::from(h.instance != NO_INSTANCE);
                let HitKind::Triangle(k) = h.kind else {
                    unreachable!()
                };
                if g.kind != 2 || g.index != k || g.instance != h.instance {
                    wrong_hit += 1;
                    eprintln!(
                        "ray {i}: CPU triangle {k} of instance {} at t {}, GPU {g:?}",
                        h.instance, h.t
                    );
                } else if (g.t, g.b1, g.b2) != (h.t, h.b1, h.b2) {
                    wrong_value += 1;
                    worst = worst
                        .max(ulps(g.t, h.t))
                        .max(ulps(g.b1, h.b1))
                        .max(ulps(g.b2, h.b2));
                }
            }
            None if g.kind != 0 => {
                wrong_hit += 1;
                eprintln!("ray {i}: CPU no hit, GPU {g:?}");
            }
            None => {}
        }
        if cpu_occluded(ray, *t_max) != (g.occluded != 0) {
            wrong_shadow += 1;
        }
    }
    eprintln!(
        "{hits} of {n} rays hit ({instanced} on instances); wrong hits {wrong_hit}, other t or \
         barycentrics {wrong_value} (worst {worst} ULP), other shadow tests {wrong_shadow}"
    );
    assert!(hits > n / 2, "the rays must mostly hit: {hits} of {n}");
    if scene.instances().is_some() {
        assert!(
            instanced > n as usize / 4,
            "most hits on instances: {instanced}"
        );
    }
    assert_eq!((wrong_hit, wrong_value, wrong_shadow), (0, 0, 0));
}

/// The denoiser's features (glint-core's `integrator::Features`) on the
/// GPU equal the CPU's, bit for bit after one pass, where both hold the
/// same f32 samples (after more, the GPU's f32 sums round where the CPU's
/// f64 ones do not): the chapter's room (glossy, diffuse and lamp
/// vertices), the glTF glass scene (delta chains through absorbing, thin
/// and rough glass, escapes to the studio environment) and a textured
/// asset. The GPU's radiance with the features kept is the same as
/// without. Dropping the delta-chain rule on one side, or the chain's
/// throughput, fails it.
#[test]
fn features_match_cpu_bit_for_bit() {
    let ctx = ctx();
    let (w, h) = (40u32, 30u32);
    let s = TraceSettings::default();
    let specular_test = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/gltf/SpecularTest/SpecularTest.gltf"
    );
    let gltf_glass = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/glass/gltf-glass.toml"
    );
    for spec in ["mirrors", gltf_glass, specular_test] {
        let scene = load_scene(spec, &LoadOptions::default()).unwrap();
        let mut cpu = glint_core::progressive::CpuRenderer::with_features(&scene, &s, w, h);
        cpu.add_pass();
        let mut gpu = GpuRenderer::with_features(&ctx, &scene, &s, w, h, Specialization::Scene)
            .expect("renderer");
        gpu.add_pass().unwrap();
        let want = glint_core::progressive::Progressive::features(&cpu)
            .unwrap()
            .unwrap();
        let got = gpu.read_features().unwrap().expect("kept");
        let differ = |a: &Film, b: &Film| a.sum.iter().zip(&b.sum).filter(|(x, y)| x != y).count();
        let (da, dn) = (
            differ(&got.albedo, &want.albedo),
            differ(&got.normal, &want.normal),
        );
        assert!(
            da == 0 && dn == 0,
            "{spec}: {da} albedo and {dn} normal pixels of {} differ from the CPU's",
            w * h
        );
        assert!(want.albedo.sum.iter().any(|a| a != &[0.0; 3]));
        let plain = gpu_film(&ctx, &scene, &s, w, h, 1);
        assert!(
            gpu.readback().unwrap().sum == plain.sum,
            "{spec}: keeping the features changed the GPU's radiance"
        );
    }
}

/// A quad filling the view under a constant environment, its two
/// triangles in two textures of random texels (every texel unlike its
/// neighbours): 37×23 bilinear and repeated, 29×31 nearest and mirrored,
/// their UVs running past [0, 1] so that both wrap.
fn noise_textured_quad() -> Scene {
    use glint_core::brdf::Material;
    use glint_core::light::EnvironmentLight;
    use glint_core::scene::{SceneParts, Triangle, TriangleUvs};
    use glint_core::texture::{
        MaterialTextures, Slot, TextureInfo, Textures, UV_ROWS, WRAP_MIRROR, WRAP_REPEAT,
    };
    let corners = [
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
    ];
    let uv = [[-0.5, -0.3], [2.5, -0.3], [2.5, 1.7], [-0.5, 1.7]];
    let (mut tris, mut uvs) = (Vec::new(), glint_core::scene::UvStore::default());
    for (k, f) in [[0usize, 3, 2], [0, 2, 1]].iter().enumerate() {
        let mut t = Triangle::new(f.map(|i| corners[i]), None, k as u32, false);
        let rows = TriangleUvs {
            rows: [f.map(|i| uv[i]); UV_ROWS],
            tangent: [[0.0; 4]; 3],
        };
        t.uvs = uvs.push(&rows, 1, false);
        tris.push(t);
    }
    let camera = support::square_camera(Vec3::new(0.0, 2.6, 0.0), Vec3::ZERO, Vec3::NEG_Z, 0.7);
    let diffuse = Material::cook_torrance(Vec3::ONE, Vec3::ZERO, 0.0);
    let mut scene = Scene::build(SceneParts {
        materials: vec![("a".into(), diffuse), ("b".into(), diffuse)],
        triangles: tris,
        environment: Some(EnvironmentLight {
            radiance: Vec3::new(1.0, 0.8, 0.6),
            radius: 2.0,
        }),
        ..SceneParts::new(camera)
    })
    .expect("the quad");
    let mut tex = Textures::default();
    let noise = |seed: u32, n: u32| -> Vec<[f32; 4]> {
        (0..n)
            .map(|k| {
                let h = glint_core::rng::pcg_hash(seed ^ glint_core::rng::pcg_hash(k));
                let c = |s: u32| ((h >> s) & 0xff) as f32 / 255.0;
                [c(0), c(8), c(16), 1.0]
            })
            .collect()
    };
    tex.push(
        37,
        23,
        &noise(1, 37 * 23),
        TextureInfo::sampler_bits(WRAP_REPEAT, WRAP_REPEAT, true),
    );
    // 8-bit sRGB texels, four a word: with the f32 texture's 851 words and
    // the tables' 128, 1788 words, whose quarters end within each texture.
    let bytes: Vec<[u8; 4]> = (0..61 * 53)
        .map(|k| glint_core::rng::pcg_hash(3 ^ glint_core::rng::pcg_hash(k)).to_le_bytes())
        .collect();
    tex.push_texels(
        61,
        53,
        &glint_core::texture::Texels::Rgba8 { bytes, srgb: true },
        TextureInfo::sampler_bits(WRAP_MIRROR, WRAP_MIRROR, false),
    );
    let slots: Vec<MaterialTextures> = (0..2)
        .map(|k| {
            let mut m =
                MaterialTextures::factors(Vec3::ONE, 0.0, 1.0).with_specular(0.0, Vec3::ONE, 1.5);
            m.slots[Slot::BaseColor as usize] = k;
            m
        })
        .collect();
    scene.set_textures(tex, slots, uvs);
    scene
}

/// Texels over the binding limit spread over up to four bindings
/// (`split_texels`, `texel_word`), as the triangles do: [`noise_textured_quad`]
/// passes [`split_renders_as_one`] (both textures, one of `f32` texels and
/// one of 8-bit sRGB ones, straddle a binding's end), and its one-binding
/// render is the CPU's. A texel read from the
/// wrong binding, or one texel off, fails the split's comparison; leaving
/// out the model the textures name (`Scene::model_kinds_mask`) rendered
/// the quad black. (Avocado's three 2048² textures, 201 MB, which one
/// 128 MiB binding cannot hold, render over two in the real-asset
/// parity.)
#[test]
fn texels_split_over_bindings_render_as_one() {
    let ctx = ctx();
    let scene = noise_textured_quad();
    let s = TraceSettings::default();
    let n = scene.textures().words.len() as u64;
    let one = split_renders_as_one(&ctx, &scene, (64, 64, 1), n, "texels", |c, bytes| {
        c.with_texel_binding_limit(bytes)
    });
    // The chapter's materials shading with glTF's BRDF where textured
    // (MaterialTextures::model): the GPU compiles that model in.
    assert_eq!(
        one.mean(),
        render(&scene, &s, 64, 64, 1).mean(),
        "GPU against CPU"
    );
}

/// The check both splits pass: `scene` at `(w, h, spp)` with each binding
/// of the array `what` (`n` 16-byte words) held to a quarter of them by
/// `limit` (rounded up, so all four are used, the last part full) renders
/// bit for bit what the adapter's own limit renders, not black; with a cap
/// four cannot hold the renderer refuses the scene, naming the array and
/// the bytes it needs. Returns the film of the adapter's own limit.
fn split_renders_as_one(
    ctx: &GpuContext,
    scene: &Scene,
    (w, h, spp): (u32, u32, u32),
    n: u64,
    what: &str,
    limit: impl Fn(GpuContext, u64) -> GpuContext,
) -> Film {
    let s = TraceSettings::default();
    let size = 16;
    let one = gpu_film(ctx, scene, &s, w, h, spp);
    let four = gpu_film(
        &limit(ctx.clone(), n.div_ceil(4) * size),
        scene,
        &s,
        w,
        h,
        spp,
    );
    assert!(one.mean().iter().any(|p| p.iter().any(|&c| c > 0.0)));
    assert_eq!(
        one.mean(),
        four.mean(),
        "{n} words of {what} over four bindings"
    );
    let too_small = limit(ctx.clone(), n / 5 * size);
    let err = GpuRenderer::new(&too_small, scene, &s, w, h, Specialization::Scene)
        .err()
        .expect("refused");
    let msg = err.to_string();
    assert!(
        msg.contains(&format!("{what} (over 4 bindings)")) && msg.contains(&(n * size).to_string()),
        "{msg}"
    );
    one
}

/// Triangles over the binding limit spread over up to four bindings
/// (`split_triangles`, `triangle_word`): `mirrors-meshes` passes
/// [`split_renders_as_one`] over its triangles' words. Reading a word from
/// the wrong binding (an off-by-one in the split) fails its comparison.
#[test]
fn triangles_split_over_bindings_render_as_one() {
    let ctx = ctx();
    let scene = load_scene("mirrors-meshes", &LoadOptions::default()).expect("scene");
    let n = scene.triangles().gpu_words();
    split_renders_as_one(&ctx, &scene, (32, 24, 2), n, "triangles", |c, bytes| {
        c.with_triangle_binding_limit(bytes)
    });
}
