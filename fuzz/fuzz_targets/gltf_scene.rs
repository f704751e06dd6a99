//! Arbitrary bytes through the glTF-to-scene conversion (JSON or GLB):
//! errors are fine, panics are not.
#![no_main]

use glint_core::io::{LoadOptions, Source};
use glint_core::io::load_gltf;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = load_gltf(data, "fuzz.gltf", &Source::Builtin, &LoadOptions::default());
});
