//! libFuzzer entry of the `rule` target (src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| adaptfuzz_fuzz::rule(data));
