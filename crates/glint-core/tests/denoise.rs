//! Open Image Denoise through glint's binding (`glint_core::denoise`),
//! with the real library: `scripts/install-oidn.sh` installs it, and
//! `.ci/run` runs that script, so a missing library fails here, never
//! skips.

use glint_core::denoise::{DenoiserInputs, Oidn};
use glint_core::integrator::TraceSettings;
use glint_core::io::{LoadOptions, load_scene};
use glint_core::metrics::compare;
use glint_core::progressive::{CpuRenderer, Progressive, render};

fn oidn() -> Oidn {
    Oidn::load().unwrap_or_else(|e| panic!("{e}"))
}

/// The library is OIDN 2.x, and a denoise of the chapter's room at 4 spp
/// and 128² (its features kept) is closer to a 1024-spp reference than the
/// raw render: relMSE 0.489 raw against 0.0107 denoised here (46×), and
/// 0.0131 without the guides (at 64² the guides did not help: 0.0152
/// against 0.0130, too few pixels for OIDN's network). The bounds (raw /
/// 20, and the guides helping) hold with room for another CPU's OIDN
/// kernels; the seeds are fixed, so the figures repeat on one machine. A
/// denoise that ignored the guides, or returned the colour, fails.
#[test]
fn the_denoiser_takes_the_error_of_a_noisy_render_down() {
    let oidn = oidn();
    let version = oidn.version().unwrap();
    assert!((20000..30000).contains(&version), "OIDN version {version}");
    let scene = load_scene("mirrors", &LoadOptions::default()).unwrap();
    let s = TraceSettings::default();
    let w = 128;
    let reference = render(&scene, &s, w, w, 1024).mean();
    let noisy = TraceSettings { seed: 7, ..s };
    let mut r = CpuRenderer::with_features(&scene, &noisy, w, w);
    for _ in 0..4 {
        r.add_pass();
    }
    let features = Progressive::features(&r).unwrap().unwrap();
    let inputs = DenoiserInputs::new(&r.into_film(), &features);
    let guided = inputs.denoise(&oidn).unwrap();
    let unguided = oidn.denoise(w, w, &inputs.color, None).unwrap();
    let raw = compare(&inputs.color, &reference).relmse;
    let with = compare(&guided, &reference).relmse;
    let without = compare(&unguided, &reference).relmse;
    eprintln!("relMSE raw {raw:.4}, denoised {with:.4}, without guides {without:.4}");
    assert!(with < raw / 20.0, "denoised {with} against raw {raw}");
    assert!(
        with < without,
        "the guides did not help: {with} against {without}"
    );
    assert!(guided.iter().flatten().all(|c| c.is_finite()));
}

/// Images of another size than the one given are refused by name.
#[test]
fn images_of_the_wrong_size_are_an_error() {
    let e = oidn()
        .denoise(4, 4, &[[0.0; 3]; 15], None)
        .expect_err("15 pixels for 4×4");
    assert!(e.to_string().contains("16 pixels"), "{e}");
}
