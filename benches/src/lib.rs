//! The bench crate: criterion benches of the CPU code live in `benches/*.rs`
//! (`cargo bench -p benches`); GPU workloads are benchmarked by `ashlar bench`. This library
//! holds what the benches share.
use glam::Vec3;

/// A tiny deterministic generator (splitmix64), so every run measures the same scenes.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: u32) -> i32 {
        (self.next_u64() % n.max(1) as u64) as i32
    }
    /// Uniform in [0, s)³.
    pub fn point(&mut self, s: f32) -> Vec3 {
        Vec3::new(self.f32(), self.f32(), self.f32()) * s
    }
}
