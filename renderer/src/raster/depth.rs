//! z-buffer storage (§8.3): 16/24/32-bit unsigned normalized depth, or 32-bit float.
//!
//! The book's rule: the buffer starts at the farthest representable value (`2ⁿ − 1` for an
//! n-bit integer buffer) and a fragment passes iff its depth is **strictly less** than the
//! stored one, so at equal depth the first-drawn surface stays. Every format is kept as `u32`
//! keys whose integer order is the depth order: unorm values `round(z·(2ⁿ − 1))`, and for
//! float the IEEE bits of `z ∈ [0, 1]` (non-negative floats order like their bit patterns).

/// A depth attachment format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum DepthFormat {
    Unorm16,
    Unorm24,
    /// The book's 32-bit integer buffer (not a Vulkan format; kept for §8.3).
    Unorm32,
    /// `D32_SFLOAT`.
    #[default]
    Float32,
}

impl DepthFormat {
    /// Bits per value.
    pub fn bits(self) -> u32 {
        match self {
            DepthFormat::Unorm16 => 16,
            DepthFormat::Unorm24 => 24,
            DepthFormat::Unorm32 | DepthFormat::Float32 => 32,
        }
    }

    /// The clear (far) key: 65535, 16777215, 4294967295, or the bits of 1.0.
    pub fn far(self) -> u32 {
        match self {
            DepthFormat::Float32 => 1.0f32.to_bits(),
            f => u32::MAX >> (32 - f.bits()),
        }
    }

    /// The key of depth `z`, clamped to `[0, 1]`; NaN maps to the far value (never passes).
    pub fn encode(self, z: f32) -> u32 {
        if z.is_nan() {
            return self.far();
        }
        // Also turns −0.0 into +0.0, whose bits order correctly.
        let z = if z > 0.0 { z.min(1.0) } else { 0.0 };
        match self {
            DepthFormat::Float32 => z.to_bits(),
            f => (z as f64 * f.far() as f64).round() as u32,
        }
    }

    /// The depth of a key (`key / (2ⁿ − 1)` for unorm).
    pub fn decode(self, key: u32) -> f32 {
        match self {
            DepthFormat::Float32 => f32::from_bits(key),
            f => (key as f64 / f.far() as f64) as f32,
        }
    }
}

/// A `width × height` depth buffer, row-major, cleared to the far value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DepthBuffer {
    format: DepthFormat,
    width: u32,
    height: u32,
    data: Vec<u32>,
}

impl DepthBuffer {
    pub fn new(width: u32, height: u32, format: DepthFormat) -> Self {
        Self {
            format,
            width,
            height,
            data: vec![format.far(); width as usize * height as usize],
        }
    }

    pub fn format(&self) -> DepthFormat {
        self.format
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// Resets every value to the far value.
    pub fn clear(&mut self) {
        self.data.fill(self.format.far());
    }

    /// The stored keys, row-major.
    pub fn keys(&self) -> &[u32] {
        &self.data
    }

    /// Stored key at `(x, y)`, `None` outside.
    pub fn key(&self, x: u32, y: u32) -> Option<u32> {
        self.index(x, y).and_then(|i| self.data.get(i).copied())
    }

    /// Stored depth at `(x, y)`, `None` outside.
    pub fn depth(&self, x: u32, y: u32) -> Option<f32> {
        self.key(x, y).map(|k| self.format.decode(k))
    }

    /// All depths, row-major (e.g. to build a [`super::ZPyramid`]).
    pub fn to_f32(&self) -> Vec<f32> {
        self.data.iter().map(|&k| self.format.decode(k)).collect()
    }

    fn index(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height).then(|| y as usize * self.width as usize + x as usize)
    }

    /// Whether depth `z` would pass at `(x, y)` (strictly less than stored); false outside.
    pub fn test(&self, x: u32, y: u32, z: f32) -> bool {
        self.key(x, y).is_some_and(|k| self.format.encode(z) < k)
    }

    /// The depth test with write: stores `z` and returns true iff it is strictly less than
    /// the stored value; false (no write) outside or on a tie.
    pub fn test_and_set(&mut self, x: u32, y: u32, z: f32) -> bool {
        let key = self.format.encode(z);
        match self.index(x, y).and_then(|i| self.data.get_mut(i)) {
            Some(k) if key < *k => {
                *k = key;
                true
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn fact35_integer_buffers_clear_to_max() {
        assert_eq!(DepthFormat::Unorm32.far(), 4294967295);
        assert_eq!(DepthFormat::Unorm24.far(), 16777215);
        assert_eq!(DepthFormat::Unorm16.far(), 65535);
        for (f, max) in [
            (DepthFormat::Unorm16, 65535u32),
            (DepthFormat::Unorm24, 16777215),
            (DepthFormat::Unorm32, 4294967295),
        ] {
            let mut b = DepthBuffer::new(3, 2, f);
            assert!(b.keys().iter().all(|&k| k == max));
            assert_eq!(b.depth(2, 1), Some(1.0));
            b.test_and_set(0, 0, 0.0);
            b.clear();
            assert!(b.keys().iter().all(|&k| k == max));
        }
        assert_eq!(
            DepthBuffer::new(1, 1, DepthFormat::Float32).depth(0, 0),
            Some(1.0)
        );
    }

    #[test]
    fn fact35_equal_depth_is_rejected_first_drawn_wins() {
        for f in [
            DepthFormat::Unorm16,
            DepthFormat::Unorm24,
            DepthFormat::Unorm32,
            DepthFormat::Float32,
        ] {
            let mut b = DepthBuffer::new(2, 2, f);
            assert!(b.test_and_set(1, 0, 0.5));
            assert!(!b.test(1, 0, 0.5));
            assert!(!b.test_and_set(1, 0, 0.5));
            assert!(!b.test_and_set(1, 0, 0.75));
            assert!(b.test_and_set(1, 0, 0.25));
            // A fragment at the far value never passes a cleared buffer.
            assert!(!b.test_and_set(0, 0, 1.0));
            assert!(!b.test_and_set(5, 0, 0.1));
        }
    }

    #[test]
    fn encode_clamps_and_handles_nan_and_negative_zero() {
        for f in [
            DepthFormat::Unorm16,
            DepthFormat::Unorm24,
            DepthFormat::Unorm32,
            DepthFormat::Float32,
        ] {
            assert_eq!(f.encode(f32::NAN), f.far());
            assert_eq!(f.encode(2.0), f.far());
            assert_eq!(f.encode(-0.0), 0);
            assert_eq!(f.encode(-3.0), 0);
        }
        assert_eq!(DepthFormat::Unorm16.encode(0.5), 32768); // round(0.5·65535) = 32767.5 → 32768
        assert_eq!(DepthFormat::Unorm24.encode(1.0 / 3.0), 5592405);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn key_order_is_depth_order(a in 0.0f32..=1.0, b in 0.0f32..=1.0) {
            let f = DepthFormat::Float32;
            prop_assert_eq!(f.encode(a) < f.encode(b), a < b);
            for f in [DepthFormat::Unorm16, DepthFormat::Unorm24, DepthFormat::Unorm32] {
                if a < b { prop_assert!(f.encode(a) <= f.encode(b)); }
                let step = 1.0 / f.far() as f64;
                prop_assert!((f.decode(f.encode(a)) as f64 - a as f64).abs() <= step / 2.0 + 1e-7);
            }
        }
    }
}
