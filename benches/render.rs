//! Full passes and end-to-end throughput (`cargo bench --bench render`):
//! one CPU pass on `cornell`, `mirrors` and `mirrors-meshes` at 64×64, and samples/s of the
//! CPU and GPU backends on the same scene in one run, so that their ratio
//! is measured on one machine state. The GPU group runs on the adapter
//! GLINT_ADAPTER selects and is skipped, with a message, when none exists
//! (benchmarks are not tests).

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, load_scene};
use glint_core::progressive::CpuRenderer;
use glint_core::scene::Scene;
use glint_gpu::device::AdapterChoice;
use glint_gpu::{GpuContext, GpuRenderer, Specialization};

const W: u32 = 64;
const H: u32 = 64;

/// One CPU pass (one sample per pixel) of `scene`.
fn bench_cpu_pass(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    scene: &Scene,
    s: &TraceSettings,
) {
    g.bench_function(format!("cpu/{name}"), |b| {
        let mut r = CpuRenderer::new(scene, s, W, H);
        b.iter(|| r.add_pass());
    });
}

fn passes(c: &mut Criterion) {
    let mut g = c.benchmark_group("pass_64x64");
    g.throughput(Throughput::Elements(u64::from(W * H)));
    g.sample_size(20);
    for name in ["cornell", "mirrors", "mirrors-meshes"] {
        let scene = load_scene(name, &LoadOptions::default()).unwrap();
        let s = TraceSettings::default();
        bench_cpu_pass(&mut g, name, &scene, &s);
    }
    g.finish();
}

fn backends(c: &mut Criterion) {
    let ctx = match GpuContext::new(&AdapterChoice::from_env(AdapterChoice::Any)) {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("skipping the GPU benchmarks: {e}");
            return;
        }
    };
    let mut g = c.benchmark_group("end_to_end_64x64");
    g.throughput(Throughput::Elements(u64::from(W * H)));
    g.sample_size(10);
    for name in ["cornell", "mirrors", "mirrors-meshes"] {
        let scene = load_scene(name, &LoadOptions::default()).unwrap();
        let s = TraceSettings::default();
        bench_cpu_pass(&mut g, name, &scene, &s);
        let mut r = GpuRenderer::new(&ctx, &scene, &s, W, H, Specialization::Scene).unwrap();
        g.bench_function(format!("gpu/{name} ({})", ctx.adapter_name), |b| {
            b.iter(|| r.add_pass().unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, passes, backends);
criterion_main!(benches);
