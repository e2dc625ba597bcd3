//! libFuzzer entry of the `function` target (src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| adaptfuzz_fuzz::function(data));
