//! Arbitrary bytes through glint's TOML scene parser and scene builder:
//! errors are fine, panics are not.
#![no_main]

use glint_core::io::{Source, scene_from_toml};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = scene_from_toml(text, "fuzz.toml", &Source::Builtin);
    }
});
