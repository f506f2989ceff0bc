//! See `printready_fuzz_checks::ply`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| printready_fuzz_checks::ply(data));
