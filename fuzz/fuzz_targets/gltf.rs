//! See `printready_fuzz_checks::gltf`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| printready_fuzz_checks::gltf(data));
