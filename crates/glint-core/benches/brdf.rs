//! ns per `eval_scattering`, `sample_brdf` and `pdf_brdf` on random inputs
//! (a glossy material, V and L over the upper hemisphere).

use criterion::{Criterion, criterion_group, criterion_main};
use glint_core::brdf::{Material, eval_scattering, pdf_brdf, sample_brdf};
use glint_core::glam::Vec3;
use glint_core::rng::SampleStream;
use std::hint::black_box;

fn inputs(n: u32) -> Vec<(Vec3, Vec3, [f32; 3])> {
    (0..n)
        .map(|i| {
            let mut r = SampleStream::new(1, i, 0);
            let mut dir = || {
                let z = r.next_f32().max(1e-3);
                let phi = std::f32::consts::TAU * r.next_f32();
                let s = (1.0 - z * z).sqrt();
                Vec3::new(s * phi.cos(), s * phi.sin(), z)
            };
            let (v, l) = (dir(), dir());
            (v, l, [r.next_f32(), r.next_f32(), r.next_f32()])
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mat = Material::cook_torrance(Vec3::new(0.5, 0.3, 0.2), Vec3::splat(0.5), 200.0);
    let data = inputs(1024);
    let n = Vec3::Z;
    let mut g = c.benchmark_group("brdf");
    g.throughput(criterion::Throughput::Elements(data.len() as u64));
    g.bench_function("eval_scattering", |b| {
        b.iter(|| {
            data.iter()
                .map(|(v, l, _)| eval_scattering(n, *l, *v, black_box(&mat)).x)
                .sum::<f32>()
        })
    });
    g.bench_function("pdf_brdf", |b| {
        b.iter(|| {
            data.iter()
                .map(|(v, l, _)| pdf_brdf(n, *l, *v, black_box(&mat)))
                .sum::<f32>()
        })
    });
    g.bench_function("sample_brdf", |b| {
        b.iter(|| {
            data.iter()
                .filter_map(|(v, _, u)| sample_brdf(n, *v, black_box(&mat), *u))
                .map(|s| s.weight.x)
                .sum::<f32>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
