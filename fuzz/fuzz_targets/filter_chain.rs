#![no_main]
// The `filter_chain` target: see tools::fuzz::filter_chain.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::filter_chain(data));
