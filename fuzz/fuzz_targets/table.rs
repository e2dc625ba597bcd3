//! libFuzzer entry of the `table` target (src/lib.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| adaptfuzz_fuzz::table(data));
