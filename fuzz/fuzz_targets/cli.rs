#![no_main]
// The `cli` target: see tools::fuzz::cli.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::cli(data));
