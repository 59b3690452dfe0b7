//! Bench crate: see benches/cpu.rs.
