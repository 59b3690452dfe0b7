#![no_main]
// The `spirv` target: see tools::fuzz::spirv.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::spirv(data));
