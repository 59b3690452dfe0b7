#![no_main]
// The `glsl_include` target: see tools::fuzz::glsl_include.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::glsl_include(data));
