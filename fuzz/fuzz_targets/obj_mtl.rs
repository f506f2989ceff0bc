//! See `printready_fuzz_checks::obj_with_mtl`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| printready_fuzz_checks::obj_with_mtl(data));
