//! Fractal mountains (18.2): midpoint displacement on triangles (Fig. 18.7) and diamond–square
//! (Fig. 18.8), seeded. Step n (1-based) displaces each new point by aⁿ·rand, rand uniform in
//! [−1, 1), with a = 2^(−H) for the roughness H ∈ (0, 1): the spacing halves and the amplitude
//! scales by 2^(−H) per step, so the surface is statistically self-affine with Hurst exponent
//! H (its structure function E[(h(x + d) − h(x))²] grows as d^(2H)); a test checks this.
//!
//! Every random number is a hash of (seed, the new point's lattice coordinates at the finest
//! level), not a draw from a running sequence: a shared edge's midpoint gets one height
//! whichever triangle reaches it first (no cracks), and the same seed rebuilds the same
//! terrain at any level of detail — a coarser level's points keep their heights.
use glam::Vec3;

/// Most subdivision steps (4^10 ≈ 10⁶ triangles; 1025² grid points).
pub const MAX_LEVELS: u32 = 10;

/// A uniform number in [−1, 1) from a seed and a lattice point.
fn rand(seed: u64, x: i64, y: i64) -> f32 {
    let mut r = crate::util::SplitMix64::new(
        seed ^ (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F),
    );
    r.next_u64();
    r.range(-1.0, 1.0)
}

/// The amplitude factor a = 2^(−H).
pub fn amplitude(h: f32) -> f32 {
    2f32.powf(-h)
}

/// A triangle mesh over [0, 1]² (x, z) with heights in y.
#[derive(Clone, Debug)]
pub struct Terrain {
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// Midpoint displacement on triangles: the unit square as two triangles, `levels` steps of
/// 1 → 4 splitting with edge midpoints displaced by aⁿ·rand (corners at height 0).
/// 2·4^levels triangles.
pub fn midpoint_displacement(levels: u32, h: f32, seed: u64) -> Terrain {
    let levels = levels.min(MAX_LEVELS);
    let a = amplitude(h);
    let n = 1i64 << levels; // lattice units per side at the finest level
                            // Random numbers keyed at MAX_LEVELS' resolution, so every level of detail shares them.
    let shift = MAX_LEVELS - levels;
    let mut lattice: Vec<(i64, i64)> = vec![(0, 0), (n, 0), (n, n), (0, n)];
    let mut heights = vec![0.0f32; 4];
    let mut tris: Vec<[u32; 3]> = vec![[0, 1, 2], [0, 2, 3]];
    let mut index = std::collections::HashMap::new();
    for (i, &p) in lattice.iter().enumerate() {
        index.insert(p, i as u32);
    }
    let mut amp = 1.0;
    for _ in 0..levels {
        amp *= a;
        let mut next = Vec::with_capacity(tris.len() * 4);
        for t in &tris {
            let mut mid = [0u32; 3];
            for e in 0..3 {
                let (u, v) = (t[e] as usize, t[(e + 1) % 3] as usize);
                let p = (
                    (lattice[u].0 + lattice[v].0) / 2,
                    (lattice[u].1 + lattice[v].1) / 2,
                );
                mid[e] = *index.entry(p).or_insert_with(|| {
                    lattice.push(p);
                    heights.push(
                        0.5 * (heights[u] + heights[v])
                            + amp * rand(seed, p.0 << shift, p.1 << shift),
                    );
                    (lattice.len() - 1) as u32
                });
            }
            next.push([t[0], mid[0], mid[2]]);
            next.push([mid[0], t[1], mid[1]]);
            next.push([mid[2], mid[1], t[2]]);
            next.push([mid[0], mid[1], mid[2]]);
        }
        tris = next;
    }
    let positions = lattice
        .iter()
        .zip(&heights)
        .map(|(&(x, z), &y)| Vec3::new(x as f32 / n as f32, y, z as f32 / n as f32))
        .collect();
    Terrain {
        positions,
        triangles: tris,
    }
}

/// Diamond–square on a (2^levels + 1)² grid: corners rand, then per step the diamond step
/// (each square's centre = mean of its 4 corners + aⁿ·rand) and the square step (each edge
/// midpoint = mean of the 3 or 4 points joined to it + aⁿ·rand). Row-major heights.
pub fn diamond_square(levels: u32, h: f32, seed: u64) -> (usize, Vec<f32>) {
    let levels = levels.min(MAX_LEVELS);
    let a = amplitude(h);
    let n = 1usize << levels;
    let side = n + 1;
    let shift = MAX_LEVELS - levels;
    let rand = |x: usize, y: usize| rand(seed, (x as i64) << shift, (y as i64) << shift);
    let mut g = vec![0.0f32; side * side];
    for (x, y) in [(0, 0), (n, 0), (0, n), (n, n)] {
        g[y * side + x] = rand(x, y);
    }
    let mut step = n;
    let mut amp = 1.0;
    while step > 1 {
        let half = step / 2;
        amp *= a;
        for y in (half..n).step_by(step) {
            for x in (half..n).step_by(step) {
                let m = (g[(y - half) * side + x - half]
                    + g[(y - half) * side + x + half]
                    + g[(y + half) * side + x - half]
                    + g[(y + half) * side + x + half])
                    / 4.0;
                g[y * side + x] = m + amp * rand(x, y);
            }
        }
        for y in (0..=n).step_by(half) {
            let x0 = if (y / half) % 2 == 0 { half } else { 0 };
            for x in (x0..=n).step_by(step) {
                let mut sum = 0.0;
                let mut cnt = 0.0;
                if x >= half {
                    sum += g[y * side + x - half];
                    cnt += 1.0;
                }
                if x + half <= n {
                    sum += g[y * side + x + half];
                    cnt += 1.0;
                }
                if y >= half {
                    sum += g[(y - half) * side + x];
                    cnt += 1.0;
                }
                if y + half <= n {
                    sum += g[(y + half) * side + x];
                    cnt += 1.0;
                }
                g[y * side + x] = sum / cnt + amp * rand(x, y);
            }
        }
        step = half;
    }
    (side, g)
}

/// The Hurst exponent estimated from a grid: half the least-squares slope of
/// ln E[(h(x + d) − h(x))²] against ln d over d = 2, 4, …, side/8 along both axes.
pub fn estimate_hurst(side: usize, g: &[f32]) -> f64 {
    let mut pts = Vec::new();
    let mut d = 2;
    while d <= side / 8 {
        let mut s = 0.0f64;
        let mut c = 0.0f64;
        for y in 0..side {
            for x in 0..side - d {
                let a = (g[y * side + x + d] - g[y * side + x]) as f64;
                let b = (g[x * side + y + d * side] - g[x * side + y]) as f64;
                s += a * a + b * b;
                c += 2.0;
            }
        }
        pts.push(((d as f64).ln(), (s / c).ln()));
        d *= 2;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    0.5 * sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn midpoint_displacement_makes_4n_triangles_without_cracks() {
        for levels in 0..6 {
            let t = midpoint_displacement(levels, 0.7, 3);
            assert_eq!(t.triangles.len(), 2 * 4usize.pow(levels));
            // Crack-free: every edge is shared by at most two triangles, and exactly the
            // square's border (4·2^levels edges) by one.
            let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
            for tri in &t.triangles {
                for e in 0..3 {
                    let (u, v) = (tri[e], tri[(e + 1) % 3]);
                    *edges.entry((u.min(v), u.max(v))).or_default() += 1;
                }
            }
            assert!(edges.values().all(|&c| c <= 2));
            let border = edges.values().filter(|&&c| c == 1).count();
            assert_eq!(border, 4 << levels);
            // No two vertices at one (x, z).
            let mut seen = std::collections::HashSet::new();
            for p in &t.positions {
                assert!(seen.insert(((p.x * 4096.0) as i32, (p.z * 4096.0) as i32)));
            }
        }
    }

    #[test]
    fn displacement_at_step_n_is_at_most_a_to_the_n_and_levels_nest() {
        let h = 0.6;
        let a = amplitude(h);
        let fine = midpoint_displacement(5, h, 11);
        let coarse = midpoint_displacement(3, h, 11);
        // Every coarse vertex keeps its height in the finer terrain.
        let at: HashMap<(i32, i32), f32> = fine
            .positions
            .iter()
            .map(|p| {
                (
                    ((p.x * 32.0).round() as i32, (p.z * 32.0).round() as i32),
                    p.y,
                )
            })
            .collect();
        for p in &coarse.positions {
            let k = ((p.x * 32.0).round() as i32, (p.z * 32.0).round() as i32);
            assert_eq!(at[&k], p.y);
        }
        // Heights are bounded by the sum of the amplitudes Σ aⁿ.
        let bound: f32 = (1..=5).map(|n| a.powi(n)).sum();
        assert!(fine.positions.iter().all(|p| p.y.abs() <= bound));
        // Diamond–square: a step's displacement from the mean is at most aⁿ.
        let (side, g) = diamond_square(1, h, 2);
        assert_eq!(side, 3);
        let centre = (g[0] + g[2] + g[6] + g[8]) / 4.0;
        assert!((g[4] - centre).abs() <= a);
        assert_eq!(
            diamond_square(6, h, 2),
            diamond_square(6, h, 2),
            "same seed, same terrain"
        );
        assert_ne!(diamond_square(6, h, 2).1, diamond_square(6, h, 3).1);
        assert_eq!(diamond_square(6, h, 2).1.len(), 65 * 65, "4^n cells");
    }

    #[test]
    fn the_measured_roughness_follows_h() {
        for h in [0.3f32, 0.5, 0.8] {
            let mut est = 0.0;
            for seed in 0..4 {
                let (side, g) = diamond_square(9, h, seed);
                est += estimate_hurst(side, &g) / 4.0;
            }
            assert!((est - h as f64).abs() < 0.12, "H = {h}: estimated {est}");
        }
    }
}
