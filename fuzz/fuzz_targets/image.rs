#![no_main]
// The `image` target: see tools::fuzz::image.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::image(data));
