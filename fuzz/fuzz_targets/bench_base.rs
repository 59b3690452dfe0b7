#![no_main]
// The `bench_base` target: see tools::fuzz::bench_base.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::bench_base(data));
