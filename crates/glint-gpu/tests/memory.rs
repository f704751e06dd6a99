//! Resident memory stays flat while the GPU renders: many passes, display
//! updates and material edits (each a reset and a preview) must not grow
//! the process beyond a small bound over what a few of them used.
//!
//! This file is its own test binary with one test, so that no other test's
//! allocations run in the same process while it measures.
//!
//! The leak it guards against was in the shape of glint-gpu's bindings:
//! lavapipe 22.3 compiled a new shader variant, with the `var<uniform>`
//! values that reach control flow inlined, at every dispatch, and kept it. The
//! per-dispatch parameters are now read-only storage (`PARAMS_USAGE` in
//! `renderer/mod.rs`); with `var<uniform>` params this test fails.

#![cfg(target_os = "linux")]

use glint_core::brdf::ParamValue;
use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, load_scene};
use glint_gpu::device::AdapterChoice;
use glint_gpu::{GpuContext, GpuRenderer, Specialization};

/// The process's resident set, in bytes.
fn resident_bytes() -> u64 {
    glint_core::process::resident_bytes().expect("VmRSS in /proc/self/status")
}

/// What the inspector does to a renderer, `passes` times: a pass, the
/// display's tonemap, and every 25th pass a material edit (a reset and a
/// preview sweep) with the display read back.
fn exercise(r: &mut GpuRenderer, scene: &glint_core::scene::Scene, passes: u32, edit0: u32) {
    let mut m = scene.materials()[0];
    for i in 0..passes {
        r.add_pass().expect("pass");
        r.update_display(0.0);
        if i % 25 == 24 {
            let k = edit0 + i / 25;
            m.model.set(
                "alpha",
                ParamValue::Scalar(10f32.powf(1.0 + (k % 7) as f32 * 0.4)),
            );
            r.set_material(0, &m);
            r.advance(std::time::Duration::ZERO).expect("preview");
            r.update_display(0.0);
            r.read_display().expect("display readback");
        }
    }
}

#[test]
fn resident_memory_is_flat_over_many_passes_and_edits() {
    let ctx = GpuContext::new(&AdapterChoice::from_env(AdapterChoice::Software))
        .unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    eprintln!("adapter: {}", ctx.adapter_name);
    let scene = load_scene("cornell", &LoadOptions::default()).expect("cornell");
    // 32 × 32: a pass is one dispatch of a few ms, so the test makes many
    // submissions quickly; the leak followed dispatches, not pixels.
    let mut r = GpuRenderer::new(
        &ctx,
        &scene,
        &TraceSettings::default(),
        32,
        32,
        Specialization::Scene,
    )
    .expect("renderer");
    r.set_preview(true);

    // Warm-up: the driver's pipeline compilation, wgpu's staging pools and
    // the allocator's arenas all reach their size within the first few
    // dozen passes.
    exercise(&mut r, &scene, 100, 0);
    let warm = resident_bytes();
    const PASSES: u32 = 1500;
    exercise(&mut r, &scene, PASSES, 1000);
    let after = resident_bytes();
    let growth = after as i64 - warm as i64;
    eprintln!(
        "resident memory: {:.1} MB after warm-up, {:.1} MB after {PASSES} more passes \
         and {} edits ({:+.2} MB)",
        warm as f64 / 1e6,
        after as f64 / 1e6,
        PASSES / 25,
        growth as f64 / 1e6
    );
    // Measured here (lavapipe, 2 cores): with storage params the growth is
    // +0.00 MB (three runs; the resident set does not move by a page);
    // with the old `var<uniform>` params, +2432 MB. The bound, 8 MB, is
    // what a leak of 3 kB per dispatch (about 3100 dispatches: passes,
    // tonemaps, previews) would reach, and far above allocator noise.
    const BOUND: i64 = 8 << 20;
    assert!(
        growth < BOUND,
        "resident memory grew by {:.1} MB over {PASSES} passes after warm-up \
         ({:.1} → {:.1} MB): something is allocated per dispatch, pass or edit \
         and never freed (bound {} MB)",
        growth as f64 / 1e6,
        warm as f64 / 1e6,
        after as f64 / 1e6,
        BOUND >> 20
    );
}
