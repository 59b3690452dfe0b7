//! 16.3: the particle system of `soft-particles` and the book's soft-particle fade. Each
//! particle is born at the emitter, rises with its own velocity under a small buoyancy, grows
//! and fades over its life; the system cycles, particle i born at i·life/N, so a frame at any
//! time is a pure function of it (deterministic captures).
use glam::DVec3;

/// One particle at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    pub pos: DVec3,
    pub size: f64,
    /// rgb and opacity.
    pub color: [f64; 4],
}

pub const LIFE: f64 = 4.0;
/// Upward acceleration (the book's "simple law such as gravity", here warm smoke rising).
pub const BUOYANCY: f64 = 0.08;

fn hash(i: u32, k: u32) -> f64 {
    let mut h = i.wrapping_mul(0x9E37_79B9) ^ k.wrapping_mul(0x85EB_CA6B);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    f64::from(h) / f64::from(u32::MAX)
}

/// Particle `i` of `n` at time `t` (seconds).
pub fn particle(i: u32, n: u32, t: f64) -> Particle {
    let age = (t + f64::from(i) * LIFE / f64::from(n.max(1))).rem_euclid(LIFE);
    let a = std::f64::consts::TAU * hash(i, 1);
    let spread = 0.25 * hash(i, 2);
    let v0 = DVec3::new(spread * a.cos(), spread * a.sin(), 0.45 + 0.25 * hash(i, 3));
    let start = DVec3::new(0.3 * (hash(i, 4) - 0.5), 0.3 * (hash(i, 5) - 0.5), 0.0);
    let pos = start + v0 * age + DVec3::new(0.0, 0.0, 0.5 * BUOYANCY * age * age);
    let k = age / LIFE;
    Particle {
        pos,
        size: 0.5 + 0.9 * k,
        color: [
            1.0,
            0.55 + 0.3 * k,
            0.3 + 0.5 * k,
            0.9 * (1.0 - k).powf(0.7),
        ],
    }
}

/// The book's soft-particle factor d = min(0.5, |d1 − d2|·0.3) of the scene's and the
/// fragment's linear depths.
pub fn soft_fade(scene_z: f64, fragment_z: f64) -> f64 {
    ((scene_z - fragment_z).abs() * 0.3).min(0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn particles_are_born_at_the_emitter_and_rise() {
        for i in 0..64 {
            // Born when its age is 0: at t = −i·life/n (mod life).
            let t0 = -f64::from(i) * LIFE / 64.0;
            let p = particle(i, 64, t0);
            assert!(p.pos.z.abs() < 1e-12 && p.pos.truncate().length() < 0.25);
            let later = particle(i, 64, t0 + 2.0);
            assert!(later.pos.z > 0.8 && later.size > p.size);
            // Periodic: the same particle one life later.
            let again = particle(i, 64, t0 + 2.0 + LIFE);
            assert!((again.pos - later.pos).length() < 1e-9);
        }
    }

    #[test]
    fn soft_fade_grows_with_the_depth_gap_and_saturates_at_one_half() {
        assert_eq!(soft_fade(-5.0, -5.0), 0.0);
        assert!((soft_fade(-5.0, -4.0) - 0.3).abs() < 1e-12);
        assert_eq!(soft_fade(-9.0, -4.0), 0.5);
        assert_eq!(soft_fade(-4.0, -9.0), 0.5);
    }
}
