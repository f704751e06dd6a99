//! A real window: the inspector under Xvfb renders N frames, saves egui's
//! own screenshot and exits 0. Needs `xvfb-run` (`.ci/run` installs it:
//! `apt-get install -y xvfb xauth libxcursor1 libxi6 libxkbcommon-x11-0`);
//! without it the test fails rather than passing silently.

use std::process::Command;

#[test]
fn viewer_opens_renders_and_screenshots_under_xvfb() {
    let shot = std::env::temp_dir().join(format!("glint-viewer-{}.png", std::process::id()));
    let _ = std::fs::remove_file(&shot);
    let o = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_glint"))
        .args(["view", "mirrors", "--frames", "30", "--screenshot"])
        .arg(&shot)
        .env(
            "GLINT_ADAPTER",
            std::env::var("GLINT_ADAPTER").unwrap_or_else(|_| "software".into()),
        )
        .output()
        .expect("xvfb-run is needed for this test: apt-get install -y xvfb xauth");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "viewer failed: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let img = image::open(&shot).expect("screenshot written").to_rgb8();
    assert!(
        img.width() >= 800 && img.height() >= 600,
        "{}×{}",
        img.width(),
        img.height()
    );
    // The rendered scene fills the left part: it must not be blank.
    let lit = img.pixels().filter(|p| p.0.iter().any(|&c| c > 60)).count();
    assert!(
        lit > (img.width() * img.height() / 10) as usize,
        "screenshot looks empty ({lit} lit pixels)"
    );
}

#[test]
fn viewer_without_display_is_a_one_line_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_glint"))
        .arg("view")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("no display") && err.contains("glint render"),
        "{err}"
    );
}
