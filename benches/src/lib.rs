//! The bench crate: criterion benches of the CPU code live in `benches/cpu.rs`
//! (`cargo bench -p benches`); GPU workloads are benchmarked by `ashlar bench`.
