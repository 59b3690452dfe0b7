#![no_main]
// The `batch_manifest` target: see tools::fuzz::batch_manifest.
libfuzzer_sys::fuzz_target!(|data: &[u8]| tools::fuzz::batch_manifest(data));
