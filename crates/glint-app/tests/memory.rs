//! The inspector's resident memory stays flat over thousands of frames with
//! edits: the real app in egui_kittest's headless harness on the software
//! adapter, its alpha slider and exposure moved through the UI while the GPU
//! renders (and then while the CPU backend's worker does), the A/B split
//! view switched on and off.
//!
//! Its own test binary with one test, so that no other test allocates in
//! the process while it measures.

#![cfg(target_os = "linux")]

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glint_app::{Backend, Inspector, ViewerOptions};
use glint_core::io::{LoadOptions, load_scene};

fn harness(backend: Backend) -> Harness<'static, Inspector> {
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    glint_app::request_adapter_limits(&mut setup, "glint kittest");
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    Harness::builder()
        .with_size(egui::vec2(1000.0, 700.0))
        .wgpu_setup(setup)
        .build_eframe(move |cc| {
            let opts = ViewerOptions {
                backend,
                ..ViewerOptions::default()
            };
            Inspector::new(cc, scene, "mirrors".into(), opts).expect("inspector")
        })
}

fn resident_bytes() -> u64 {
    glint_core::process::resident_bytes().expect("VmRSS in /proc/self/status")
}

/// Frames per cycle of editing and pausing.
const CYCLE: u32 = 160;

fn is_alpha_edit(frame: u32) -> bool {
    frame % CYCLE < 40 && frame.is_multiple_of(4)
}

/// `frames` frames of a user at work, in cycles of [`CYCLE`] frames: a
/// slider drag (an alpha edit every 4th frame for 40 frames), then a pause
/// in which passes complete; an exposure change every 50th frame; the split
/// view switched on at `frames / 3` and off at `2 * frames / 3`. Returns
/// the passes completed.
fn work(h: &mut Harness<'static, Inspector>, frames: u32, edit0: u32) -> u32 {
    let mut completed = 0;
    for i in 0..frames {
        let before = h.state().passes();
        if is_alpha_edit(i) {
            let k = edit0 + i / 4;
            let alpha = 10f64.powf(1.0 + f64::from(k % 30) / 10.0);
            h.get_by_role_and_label(Role::Slider, "alpha (Phong exponent)")
                .set_value_accesskit(alpha);
        }
        if i % 50 == 25 {
            let stops = f64::from((edit0 + i / 50) % 5) * 0.25;
            h.get_by_role_and_label(Role::Slider, "exposure (stops)")
                .set_value_accesskit(stops);
        }
        if i == frames / 3 || i == 2 * frames / 3 {
            h.get_by_label("A/B split view").click_accesskit();
        }
        h.step();
        completed += h.state().passes().saturating_sub(before);
    }
    completed
}

#[test]
fn inspector_memory_is_flat_over_thousands_of_frames_with_edits() {
    // The CPU backend: edits copied into its worker's scene, resets,
    // uploads of the accumulation, split views with their own workers.
    // Measured alone over 3000 frames: −2.4 MB; +1.5 MB over 1000 after
    // the GPU's leg. 800 frames cover its cycle of edits five times (its
    // frames cost more here: the passes share the cores with egui's
    // drawing).
    memory_is_flat(Backend::Cpu, 800);
    memory_is_flat(Backend::Gpu, 3000);
}

fn memory_is_flat(backend: Backend, frames: u32) {
    let mut h = harness(backend);
    // Warm-up: pipelines compiled (the split view's too), egui's font atlas
    // and tessellation buffers, wgpu's pools, the allocator's arenas.
    work(&mut h, 300, 0);
    let warm = resident_bytes();
    let passes = work(&mut h, frames, 1000);
    let after = resident_bytes();
    let growth = after as i64 - warm as i64;
    eprintln!(
        "inspector resident memory ({backend:?}): {:.1} MB after warm-up, {:.1} MB after \
         {frames} more frames with {} alpha edits ({:+.2} MB); {passes} passes completed",
        warm as f64 / 1e6,
        after as f64 / 1e6,
        (0..frames).filter(|&i| is_alpha_edit(i)).count(),
        growth as f64 / 1e6,
    );
    // The GPU worked between the edits (a paused renderer would pass the
    // memory check without testing it).
    assert!(
        passes > 0,
        "no pass completed in {frames} frames ({backend:?})"
    );
    // Measured here (lavapipe, 2 cores): +0.31 and +0.28 MB with the fix
    // (egui's and the noise plot's bounded buffers settling); +5724 MB with
    // the old `var<uniform>` params. 16 MB is fifty times the fixed figure
    // and a leak of 5 kB per frame over 3000 frames.
    const BOUND: i64 = 16 << 20;
    assert!(
        growth < BOUND,
        "the inspector's resident memory ({backend:?}) grew by {:.1} MB over {frames} frames after \
         warm-up ({:.1} → {:.1} MB): something is allocated per frame, pass or edit and \
         never freed (bound {} MB)",
        growth as f64 / 1e6,
        warm as f64 / 1e6,
        after as f64 / 1e6,
        BOUND >> 20
    );
}
