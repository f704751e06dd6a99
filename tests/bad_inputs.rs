//! Every file in `tests/bad-inputs/` is refused (or, for degenerate
//! triangles, loaded with a warning) with a clear one-line message, no panic,
//! within seconds, on both backends. `EXPECTED.txt` says what each message
//! must contain.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/bad-inputs");

#[test]
fn every_bad_input_gets_a_clear_error_on_both_backends() {
    let expected = std::fs::read_to_string(Path::new(DIR).join("EXPECTED.txt")).unwrap();
    let mut checked = 0;
    let out_dir = std::env::temp_dir().join(format!("glint-bad-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    for line in expected
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let (file, want) = line.split_once(": ").expect("file: text");
        let (ok, want) = match want.strip_prefix("ok: ") {
            Some(w) => (true, w),
            None => (false, want),
        };
        for backend in ["cpu", "gpu"] {
            // Flat names: the output directory must exist before a render.
            let out = out_dir.join(format!("{}-{backend}.png", file.replace('/', "-")));
            let t0 = Instant::now();
            let o = Command::new(env!("CARGO_BIN_EXE_glint"))
                .args([
                    "render",
                    &format!("{DIR}/{file}"),
                    "--spp",
                    "1",
                    "--width",
                    "8",
                    "--height",
                    "8",
                    "--backend",
                    backend,
                ])
                .arg("--out")
                .arg(&out)
                .env(
                    "GLINT_ADAPTER",
                    std::env::var("GLINT_ADAPTER").unwrap_or_else(|_| "software".into()),
                )
                .output()
                .unwrap();
            let took = t0.elapsed();
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                !err.contains("panicked"),
                "{file} ({backend}) panicked:\n{err}"
            );
            assert!(
                took < Duration::from_secs(20),
                "{file} ({backend}) took {took:?}"
            );
            if ok {
                assert!(o.status.success(), "{file} ({backend}) should load:\n{err}");
                assert!(
                    err.contains(want),
                    "{file} ({backend}): warning '{want}' missing:\n{err}"
                );
            } else {
                assert!(!o.status.success(), "{file} ({backend}) was accepted");
                let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error")).collect();
                assert_eq!(
                    errors.len(),
                    1,
                    "{file} ({backend}): expected one error line:\n{err}"
                );
                assert!(
                    errors[0].contains(want),
                    "{file} ({backend}): '{}' does not say '{want}'",
                    errors[0]
                );
                assert!(!out.exists(), "{file} ({backend}) wrote an image");
            }
            checked += 1;
        }
    }
    assert!(checked >= 40, "only {checked} cases checked");
}
