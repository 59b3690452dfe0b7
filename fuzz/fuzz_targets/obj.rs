#![no_main]
// The `obj` target: see tools::fuzz::obj.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::obj(data));
