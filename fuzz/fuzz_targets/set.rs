#![no_main]
// The `set` target: see tools::fuzz::set.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::set(data));
