//! See `printready_fuzz_checks::obj`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| printready_fuzz_checks::obj(data));
