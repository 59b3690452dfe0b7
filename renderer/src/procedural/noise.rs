//! Perlin gradient noise as the book's `Noise` class builds it (18.4): a 256-entry
//! permutation `p` and 256 unit gradients `g` from a seed, the hash
//! fold(i, j, k) = p[(p[(p[i & 255] + j) & 255] + k) & 255], the cubic falloff
//! drop(t) = 1 − 3t² + 2|t|³ on |t| ≤ 1, and noise(p) = Σ over the 8 lattice corners of
//! (g[fold]·d)·drop(d.x)·drop(d.y)·drop(d.z) with d = p − corner. The 2D and 4D versions
//! (4D: the fourth axis is time) are the same construction with 2D and 4D gradient tables.
//! fBm (18.3), turbulence (18.4) and the book's helpers are built on it.
//!
//! The GLSL twin is `shaders-glsl/common/noise.glsl`, reading the same tables from a storage
//! buffer ([`Perlin::table_words`]); a compute test checks the two within 1e-5.
//!
//! Conventions: the book's code tests `t <= 1` where it means |t| ≤ 1 (a negative t below −1
//! would give a non-zero weight); this implementation uses |t| ≤ 1, which is the formula. The
//! book's default seed is −1; [`Perlin::BOOK_SEED`] keeps it (as the 64-bit pattern of −1).
use crate::util::SplitMix64;
use glam::{Vec2, Vec3, Vec4};

/// The lattice table size: the noise has period 256 on every axis.
pub const TABLE: usize = 256;

/// The offset between the three components of [`Perlin::noise3d`] (the book's `large`).
pub const LARGE: Vec3 = Vec3::new(1739.0 / 16.0, 2843.0 / 16.0, 3571.0 / 16.0);

/// The book's falloff: 1 − 3t² + 2|t|³ for |t| ≤ 1, else 0. C¹: drop'(0) = drop'(±1) = 0.
pub fn drop(t: f32) -> f32 {
    let a = t.abs();
    if a <= 1.0 {
        1.0 + a * a * (2.0 * a - 3.0)
    } else {
        0.0
    }
}

/// The seeded tables of the book's `Noise` class.
#[derive(Clone, Debug)]
pub struct Perlin {
    /// The permutation of 0..256.
    pub perm: [u8; TABLE],
    /// Unit gradients in 2D, 3D and 4D (one table per dimension, all from the seed).
    pub g2: [Vec2; TABLE],
    pub g3: [Vec3; TABLE],
    pub g4: [Vec4; TABLE],
}

impl Perlin {
    /// The book's default seed (−1).
    pub const BOOK_SEED: i64 = -1;

    /// Builds the tables from `seed`: a Fisher–Yates shuffle of 0..256 and gradients drawn
    /// uniformly in the unit ball by rejection and normalised (so every direction is equally
    /// likely, as the book's random unit vectors are).
    pub fn new(seed: i64) -> Perlin {
        let mut rng = SplitMix64::new(seed as u64 ^ 0x5045_524c_494e_0018);
        let mut perm = [0u8; TABLE];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i as u8;
        }
        for i in (1..TABLE).rev() {
            let j = (rng.next_u64() % (i as u64 + 1)) as usize;
            perm.swap(i, j);
        }
        let mut ball = |dims: usize| -> [f32; 4] {
            loop {
                let mut v = [0.0f32; 4];
                let mut len2 = 0.0;
                for c in v.iter_mut().take(dims) {
                    *c = rng.range(-1.0, 1.0);
                    len2 += *c * *c;
                }
                if len2 > 1e-4 && len2 <= 1.0 {
                    let l = len2.sqrt();
                    return v.map(|c| c / l);
                }
            }
        };
        let mut g2 = [Vec2::ZERO; TABLE];
        let mut g3 = [Vec3::ZERO; TABLE];
        let mut g4 = [Vec4::ZERO; TABLE];
        for g in g2.iter_mut() {
            let v = ball(2);
            *g = Vec2::new(v[0], v[1]);
        }
        for g in g3.iter_mut() {
            let v = ball(3);
            *g = Vec3::new(v[0], v[1], v[2]);
        }
        for g in g4.iter_mut() {
            *g = Vec4::from_array(ball(4));
        }
        Perlin { perm, g2, g3, g4 }
    }

    /// The book's tables (seed −1).
    pub fn book() -> Perlin {
        Perlin::new(Self::BOOK_SEED)
    }

    fn p(&self, i: i32) -> i32 {
        self.perm[(i & 255) as usize] as i32
    }

    /// The book's hash, extended by one level per axis.
    pub fn fold(&self, idx: &[i32]) -> usize {
        let mut h = 0;
        for (n, &i) in idx.iter().enumerate() {
            h = if n == 0 { self.p(i) } else { self.p(h + i) };
        }
        h as usize
    }

    /// 2D noise.
    pub fn noise2(&self, p: Vec2) -> f32 {
        let b = p.floor();
        let (i0, j0) = (b.x as i32, b.y as i32);
        let mut sum = 0.0;
        for dj in 0..2 {
            for di in 0..2 {
                let d = p - (b + Vec2::new(di as f32, dj as f32));
                let g = self.g2[self.fold(&[i0 + di, j0 + dj])];
                sum += g.dot(d) * drop(d.x) * drop(d.y);
            }
        }
        sum
    }

    /// 2D noise with period `period` (1..=256) on both axes: the lattice indices wrap before
    /// the hash, so a texture of it tiles.
    pub fn noise2_tiled(&self, p: Vec2, period: i32) -> f32 {
        let period = period.clamp(1, TABLE as i32);
        let b = p.floor();
        let (i0, j0) = (b.x as i32, b.y as i32);
        let mut sum = 0.0;
        for dj in 0..2 {
            for di in 0..2 {
                let d = p - (b + Vec2::new(di as f32, dj as f32));
                let h = self.fold(&[(i0 + di).rem_euclid(period), (j0 + dj).rem_euclid(period)]);
                sum += self.g2[h].dot(d) * drop(d.x) * drop(d.y);
            }
        }
        sum
    }

    /// 3D noise: the book's `noise(p)`.
    pub fn noise(&self, p: Vec3) -> f32 {
        let b = p.floor();
        let (i0, j0, k0) = (b.x as i32, b.y as i32, b.z as i32);
        let mut sum = 0.0;
        for dk in 0..2 {
            for dj in 0..2 {
                for di in 0..2 {
                    let d = p - (b + Vec3::new(di as f32, dj as f32, dk as f32));
                    let g = self.g3[self.fold(&[i0 + di, j0 + dj, k0 + dk])];
                    sum += g.dot(d) * drop(d.x) * drop(d.y) * drop(d.z);
                }
            }
        }
        sum
    }

    /// 3D noise with period `period` (1..=256) on every axis (lattice indices wrap before the
    /// hash): the content of the periodic noise volumes the 18.5 shaders sample.
    pub fn noise_tiled(&self, p: Vec3, period: i32) -> f32 {
        let period = period.clamp(1, TABLE as i32);
        let b = p.floor();
        let (i0, j0, k0) = (b.x as i32, b.y as i32, b.z as i32);
        let mut sum = 0.0;
        for dk in 0..2 {
            for dj in 0..2 {
                for di in 0..2 {
                    let d = p - (b + Vec3::new(di as f32, dj as f32, dk as f32));
                    let h = self.fold(&[
                        (i0 + di).rem_euclid(period),
                        (j0 + dj).rem_euclid(period),
                        (k0 + dk).rem_euclid(period),
                    ]);
                    sum += self.g3[h].dot(d) * drop(d.x) * drop(d.y) * drop(d.z);
                }
            }
        }
        sum
    }

    /// [`Self::noise4c`] of the tiled noise: the four components of a periodic noise volume
    /// (each component is the tiled noise at a shifted point, so each tiles too).
    pub fn noise4c_tiled(&self, p: Vec3, period: i32) -> Vec4 {
        Vec4::new(
            self.noise_tiled(p - LARGE, period),
            self.noise_tiled(p, period),
            self.noise_tiled(p + LARGE, period),
            self.noise_tiled(p + 2.0 * LARGE, period),
        )
    }

    /// 4D noise (p, t): animated 3D noise.
    pub fn noise4(&self, p: Vec4) -> f32 {
        let b = p.floor();
        let i0 = [b.x as i32, b.y as i32, b.z as i32, b.w as i32];
        let mut sum = 0.0;
        for corner in 0..16 {
            let o = [
                corner & 1,
                (corner >> 1) & 1,
                (corner >> 2) & 1,
                (corner >> 3) & 1,
            ];
            let c = Vec4::new(o[0] as f32, o[1] as f32, o[2] as f32, o[3] as f32);
            let d = p - (b + c);
            let g = self.g4[self.fold(&[i0[0] + o[0], i0[1] + o[1], i0[2] + o[2], i0[3] + o[3]])];
            sum += g.dot(d) * drop(d.x) * drop(d.y) * drop(d.z) * drop(d.w);
        }
        sum
    }

    /// The book's `noise3D`: three decorrelated components (noise(p − large), noise(p),
    /// noise(p + large)).
    pub fn noise3d(&self, p: Vec3) -> Vec3 {
        Vec3::new(self.noise(p - LARGE), self.noise(p), self.noise(p + LARGE))
    }

    /// (18.3) with `octaves` terms: Σ_{i<octaves} 2^−i·noise(2^i·p).
    pub fn fbm(&self, p: Vec3, octaves: u32) -> f32 {
        self.fbm_general(p, 1.0, 2.0, octaves)
    }

    /// The book's declared `fBm(p, h, lacunarity, octaves)`: Σ_{i<octaves} λ^(−i·h)·noise(λ^i·p);
    /// h = 1, λ = 2 is (18.3).
    pub fn fbm_general(&self, p: Vec3, h: f32, lacunarity: f32, octaves: u32) -> f32 {
        let mut sum = 0.0;
        let mut f: f32 = 1.0;
        for _ in 0..octaves {
            sum += f.powf(-h) * self.noise(p * f);
            f *= lacunarity;
        }
        sum
    }

    /// (18.4) with `octaves` terms: Σ_{i<octaves} 2^−i·|noise(2^i·p)|; never negative, and
    /// not differentiable where a term crosses zero.
    pub fn turbulence(&self, p: Vec3, octaves: u32) -> f32 {
        let mut sum = 0.0;
        let mut f = 1.0;
        for _ in 0..octaves {
            sum += self.noise(p * f).abs() / f;
            f *= 2.0;
        }
        sum
    }

    /// The book's `turbulence(p, minFreq, maxFreq)`: Σ |noise(f·p)|/f for f = minFreq,
    /// 2·minFreq, … below maxFreq.
    pub fn turbulence_band(&self, p: Vec3, min_freq: f32, max_freq: f32) -> f32 {
        self.band(p, min_freq, max_freq, true)
    }

    /// The book's `signedTurbulence(p, minFreq, maxFreq)`: as [`Self::turbulence_band`]
    /// without the absolute value.
    pub fn signed_turbulence(&self, p: Vec3, min_freq: f32, max_freq: f32) -> f32 {
        self.band(p, min_freq, max_freq, false)
    }

    fn band(&self, p: Vec3, min_freq: f32, max_freq: f32, abs: bool) -> f32 {
        let mut sum = 0.0;
        let mut f = min_freq.max(1e-6);
        // Bounded: at most 32 octaves whatever the arguments.
        for _ in 0..32 {
            if f >= max_freq {
                break;
            }
            let n = self.noise(p * f);
            sum += if abs { n.abs() } else { n } / f;
            f *= 2.0;
        }
        sum
    }

    /// The shaders' turbulence over the noise texture, 2|N(t) − 0.5| + |N(2t) − 0.5| +
    /// 0.5|N(4t) − 0.5| with N = 0.5 + 0.5·noise: three octaves of (18.4), per component of
    /// the four-component noise the texture holds ([`Self::noise4c`]).
    pub fn texture_turbulence(&self, p: Vec3) -> Vec4 {
        let mut sum = Vec4::ZERO;
        let mut f = 1.0;
        for _ in 0..3 {
            sum += self.noise4c(p * f).abs() / f;
            f *= 2.0;
        }
        sum
    }

    /// The four components the noise textures hold: noise at p + k·large, k = −1, 0, 1, 2
    /// (the first three are [`Self::noise3d`]).
    pub fn noise4c(&self, p: Vec3) -> Vec4 {
        Vec4::new(
            self.noise(p - LARGE),
            self.noise(p),
            self.noise(p + LARGE),
            self.noise(p + 2.0 * LARGE),
        )
    }

    /// The tables as the GLSL twin reads them: 256 permutation words, then the 2D, 3D and 4D
    /// gradients as 256 vec4 each (std430: 4 + 3·4 floats per entry).
    pub fn table_words(&self) -> Vec<u32> {
        let mut w: Vec<u32> = self.perm.iter().map(|&p| p as u32).collect();
        for g in &self.g2 {
            w.extend([g.x, g.y, 0.0, 0.0].map(f32::to_bits));
        }
        for g in &self.g3 {
            w.extend([g.x, g.y, g.z, 0.0].map(f32::to_bits));
        }
        for g in &self.g4 {
            w.extend(g.to_array().map(f32::to_bits));
        }
        w
    }
}

/// (18.5) marble: 0.5(1 + sin(p.x + scale·turbulence(p))), in [0, 1].
pub fn marble(x: f32, turbulence: f32, scale: f32) -> f32 {
    0.5 * (1.0 + (x + scale * turbulence).sin())
}

/// (18.6) wood: 0.5(1 + sin(√(x² + y²) + scale·turbulence(p))); rings about the axis
/// perpendicular to the (x, y) plane given. The book's shader uses the x–z plane at
/// frequency 12 ([`wood_shader`]).
pub fn wood(x: f32, y: f32, turbulence: f32, scale: f32) -> f32 {
    0.5 * (1.0 + ((x * x + y * y).sqrt() + scale * turbulence).sin())
}

/// The book's wood shader's ring function: 0.5(1 + sin(12·√(x² + z²) + scale·ns)).
pub fn wood_shader(x: f32, z: f32, ns: f32, scale: f32) -> f32 {
    0.5 * (1.0 + (12.0 * (x * x + z * z).sqrt() + scale * ns).sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(n: usize, seed: u64, span: f32) -> Vec<Vec3> {
        let mut r = SplitMix64::new(seed);
        (0..n)
            .map(|_| {
                Vec3::new(
                    r.range(-span, span),
                    r.range(-span, span),
                    r.range(-span, span),
                )
            })
            .collect()
    }

    #[test]
    fn the_falloff_has_the_books_values_and_flat_ends() {
        assert_eq!(drop(0.0), 1.0);
        assert_eq!(drop(0.5), 0.5);
        assert_eq!(drop(1.0), 0.0);
        assert_eq!(drop(-1.0), 0.0);
        assert_eq!(drop(-1.5), 0.0, "|t| > 1 gives 0 on both sides");
        let h = 1e-3f32;
        for t in [0.0f32, 1.0, -1.0] {
            let d = (drop(t + h) - drop(t - h)) / (2.0 * h);
            assert!(d.abs() < 1e-2, "drop'({t}) = {d}");
        }
        // Monotone on [0, 1] from 1 to 0.
        let mut prev = 1.0;
        for i in 1..=100 {
            let v = drop(i as f32 / 100.0);
            assert!(v <= prev);
            prev = v;
        }
    }

    #[test]
    fn the_permutation_is_a_permutation_and_the_gradients_are_unit() {
        let n = Perlin::book();
        let mut seen = [false; 256];
        for &p in &n.perm {
            assert!(!seen[p as usize]);
            seen[p as usize] = true;
        }
        for g in &n.g3 {
            assert!((g.length() - 1.0).abs() < 1e-5);
        }
        for g in &n.g2 {
            assert!((g.length() - 1.0).abs() < 1e-5);
        }
        for g in &n.g4 {
            assert!((g.length() - 1.0).abs() < 1e-5);
        }
        let other = Perlin::new(7);
        assert_ne!(n.perm, other.perm, "the seed changes the tables");
        assert_eq!(
            Perlin::new(7).perm,
            other.perm,
            "and the same seed rebuilds them"
        );
    }

    #[test]
    fn noise_vanishes_on_the_lattice_and_has_period_256() {
        let n = Perlin::book();
        for (i, j, k) in [(0, 0, 0), (3, -7, 12), (-100, 55, 1), (255, 256, -256)] {
            let p = Vec3::new(i as f32, j as f32, k as f32);
            assert_eq!(n.noise(p), 0.0, "{p}");
            assert_eq!(n.noise2(p.truncate()), 0.0);
            assert_eq!(n.noise4(p.extend(5.0)), 0.0);
        }
        for p in samples(200, 1, 20.0) {
            let a = n.noise(p);
            for shift in [Vec3::X, Vec3::Y, Vec3::Z] {
                let b = n.noise(p + 256.0 * shift);
                assert!((a - b).abs() < 2e-4, "{p}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn noise_is_bounded_zero_mean_and_continuous() {
        let n = Perlin::book();
        let pts = samples(200_000, 2, 64.0);
        let mut sum = 0.0f64;
        let mut max = 0.0f32;
        for &p in &pts {
            let v = n.noise(p);
            sum += v as f64;
            max = max.max(v.abs());
        }
        let mean = sum / pts.len() as f64;
        assert!(max <= 1.0, "range: max |noise| = {max}");
        assert!(max > 0.3, "not flat: max |noise| = {max}");
        assert!(mean.abs() < 0.01, "mean {mean}");
        // Lipschitz: each corner term has gradient at most |g|·(1 + 3·max|drop'|) in any
        // direction; 8 corners bound |∇noise| by 8·(1 + 3·1.5) = 44, far above what occurs.
        let h = 1e-3;
        let mut worst = 0.0f32;
        for &p in pts.iter().take(20_000) {
            let d = (n.noise(p + Vec3::splat(h)) - n.noise(p)).abs() / (h * 3f32.sqrt());
            worst = worst.max(d);
        }
        assert!(worst < 44.0, "slope {worst}");
        // The 2D and 4D versions share the properties.
        let mut m2 = 0.0f32;
        let mut m4 = 0.0f32;
        for &p in pts.iter().take(50_000) {
            m2 = m2.max(n.noise2(p.truncate()).abs());
            m4 = m4.max(n.noise4(p.extend(p.x - p.y)).abs());
        }
        assert!(m2 <= 1.0 && m2 > 0.3 && m4 <= 1.0 && m4 > 0.2, "{m2} {m4}");
    }

    #[test]
    fn tiled_noise_tiles_and_equals_noise_for_the_full_period() {
        let n = Perlin::book();
        for p in samples(500, 6, 40.0) {
            let q = p.truncate();
            for period in [1, 5, 8, 64] {
                let a = n.noise2_tiled(q, period);
                let b = n.noise2_tiled(q + Vec2::new(period as f32, -2.0 * period as f32), period);
                assert!((a - b).abs() < 1e-4, "{q} {period}");
            }
            let r = q.rem_euclid(Vec2::splat(256.0));
            assert!((n.noise2_tiled(r, 256) - n.noise2(r)).abs() < 1e-6);
        }
    }

    #[test]
    fn tiled_3d_noise_tiles() {
        let n = Perlin::book();
        for p in samples(300, 8, 20.0) {
            for period in [3, 8] {
                let a = n.noise4c_tiled(p, period);
                let b =
                    n.noise4c_tiled(p + Vec3::new(period as f32, 0.0, -(period as f32)), period);
                assert!((a - b).abs().max_element() < 1e-4);
            }
        }
    }

    #[test]
    fn noise_is_statistically_isotropic() {
        // The variance along x, y, z and a diagonal direction agrees within 10%.
        let n = Perlin::book();
        let mut r = SplitMix64::new(3);
        let dirs = [Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE.normalize()];
        let mut var = [0.0f64; 4];
        for _ in 0..40_000 {
            let p = Vec3::new(
                r.range(0.0, 200.0),
                r.range(0.0, 200.0),
                r.range(0.0, 200.0),
            );
            for (k, d) in dirs.iter().enumerate() {
                let dv = n.noise(p + 0.37 * *d) - n.noise(p);
                var[k] += (dv * dv) as f64;
            }
        }
        let mean = var.iter().sum::<f64>() / 4.0;
        for v in var {
            assert!((v / mean - 1.0).abs() < 0.1, "{var:?}");
        }
    }

    #[test]
    fn turbulence_and_fbm_agree_with_their_definitions() {
        let n = Perlin::book();
        for p in samples(2000, 4, 30.0) {
            assert_eq!(n.turbulence(p, 1), n.noise(p).abs());
            assert_eq!(n.fbm(p, 1), n.noise(p));
            let t = n.turbulence(p, 6);
            let f = n.fbm(p, 6);
            assert!(t >= 0.0);
            assert!(f.abs() <= t + 1e-6, "|fBm| ≤ turbulence at {p}");
            let direct: f32 = (0..6)
                .map(|i| 0.5f32.powi(i) * n.noise(p * 2f32.powi(i)))
                .sum();
            assert!((f - direct).abs() < 1e-5);
            assert!((n.turbulence_band(p, 1.0, 64.0) - t).abs() < 1e-5);
            assert!((n.signed_turbulence(p, 1.0, 64.0) - f).abs() < 1e-5);
            let tex = n.texture_turbulence(p);
            assert!((tex.y - n.turbulence(p, 3)).abs() < 1e-5);
            assert_eq!(n.noise3d(p), n.noise4c(p).truncate());
        }
    }

    #[test]
    fn marble_and_wood_lie_in_the_unit_interval_with_the_books_symmetries() {
        let n = Perlin::book();
        for p in samples(2000, 5, 10.0) {
            let t = n.turbulence(p, 4);
            for v in [
                marble(p.x, t, 3.0),
                wood(p.x, p.y, t, 2.0),
                wood_shader(p.x, p.z, t, 2.0),
            ] {
                assert!((0.0..=1.0).contains(&v));
            }
            let tau = std::f32::consts::TAU;
            assert!((marble(p.x, t, 0.0) - marble(p.x + tau, 0.0, 5.0 * 0.0)).abs() < 1e-5);
            // Wood at scale 0 is constant on circles.
            let r = (p.x * p.x + p.y * p.y).sqrt();
            let a = p.z;
            assert!(
                (wood(p.x, p.y, t, 0.0) - wood(r * a.cos(), r * a.sin(), 0.0, 0.0)).abs() < 1e-4
            );
        }
    }
}
