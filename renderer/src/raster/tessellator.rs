//! The fixed-function tessellator's counting rules (book 14.6): how a tessellation level
//! becomes a number of edge segments for each spacing, and how many vertices and triangles
//! the triangle and quad domains generate for given outer and inner levels. The oracle for
//! the tessellation techniques' pipeline statistics (TES invocations = vertices, clipping
//! invocations = triangles).
//!
//! Rules (the book's, which are GLSL's): `equal_spacing` clamps a level to [1, max] and rounds
//! it up to an integer n; `fractional_even_spacing` clamps to [2, max] and rounds up to the
//! next even n; `fractional_odd_spacing` clamps to [1, max − 1] and rounds up to the next odd
//! n. A fractional level changes where the points lie, never how many there are. A patch with
//! an outer level ≤ 0 (or NaN) is discarded. Triangles: all levels 1 give one triangle; an
//! inner level of 1 with some outer level > 1 is taken as 1 + ε. Inner level n builds nested
//! rings inward, each with n − 2 segments an edge fewer than the one outside it, ending in a
//! point (n even) or a triangle (n odd); the outermost ring uses each edge's outer level.
//! Quads: inner levels split the u and v edges; all levels 1 give one quad (2 triangles), an
//! inner 1 otherwise is 1 + ε. The regions between rings are filled with triangles, so a
//! domain is a triangulated disk: T = 2V − B − 2, B the outer ring's vertex count.

/// The spacing of a tessellation evaluation shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    Equal,
    FractionalEven,
    FractionalOdd,
}

impl Spacing {
    pub const NAMES: [&'static str; 3] = ["equal", "fractional-even", "fractional-odd"];
    pub const ALL: [Spacing; 3] = [
        Spacing::Equal,
        Spacing::FractionalEven,
        Spacing::FractionalOdd,
    ];

    pub fn from_name(s: &str) -> Option<Spacing> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
    }
}

/// Vulkan's guaranteed minimum of `maxTessellationGenerationLevel`.
pub const MIN_MAX_LEVEL: u32 = 64;

/// The number of segments an edge with tessellation level `level` is split into, with the
/// device's maximum level `max`.
pub fn segments(level: f32, spacing: Spacing, max: u32) -> u32 {
    let max = max as f32;
    let round_up_to = |x: f32, parity: u32| {
        let n = x.ceil() as u32;
        if n % 2 == parity {
            n
        } else {
            n + 1
        }
    };
    match spacing {
        Spacing::Equal => level.clamp(1.0, max).ceil() as u32,
        Spacing::FractionalEven => round_up_to(level.clamp(2.0, max), 0),
        Spacing::FractionalOdd => round_up_to(level.clamp(1.0, max - 1.0), 1),
    }
}

/// The segments of an inner level that is 1 while some outer level is more: 1 + ε.
fn inner_segments(level: f32, spacing: Spacing, max: u32, all_one: bool) -> u32 {
    let n = segments(level, spacing, max);
    if n == 1 && !all_one {
        segments(1.0 + 1e-3, spacing, max)
    } else {
        n
    }
}

/// What the tessellator generates for one patch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Generated {
    /// Distinct domain points (TES invocations where the device shades each once).
    pub vertices: u64,
    pub triangles: u64,
}

const DISCARDED: Generated = Generated {
    vertices: 0,
    triangles: 0,
};

fn discarded(outer: &[f32]) -> bool {
    outer.iter().any(|&o| o.is_nan() || o <= 0.0)
}

/// The triangle domain with outer levels (edges u = 0, v = 0, w = 0) and one inner level.
pub fn triangles(outer: [f32; 3], inner: f32, spacing: Spacing, max: u32) -> Generated {
    if discarded(&outer) {
        return DISCARDED;
    }
    let o = outer.map(|l| u64::from(segments(l, spacing, max)));
    let all_one = o.iter().all(|&n| n == 1) && segments(inner, spacing, max) == 1;
    if all_one {
        return Generated {
            vertices: 3,
            triangles: 1,
        };
    }
    let n = u64::from(inner_segments(inner, spacing, max, false));
    let boundary: u64 = o.iter().sum();
    // Inner rings with n − 2k segments an edge, then the centre point when n is even.
    let mut vertices = boundary;
    let mut k = 1;
    while n > 2 * k {
        vertices += 3 * (n - 2 * k);
        k += 1;
    }
    if n % 2 == 0 {
        vertices += 1;
    }
    Generated {
        vertices,
        triangles: 2 * vertices - boundary - 2,
    }
}

/// The quad domain with outer levels (edges u = 0, v = 0, u = 1, v = 1, Vulkan/GL order) and
/// inner levels (along u, along v).
pub fn quads(outer: [f32; 4], inner: [f32; 2], spacing: Spacing, max: u32) -> Generated {
    if discarded(&outer) {
        return DISCARDED;
    }
    let o = outer.map(|l| u64::from(segments(l, spacing, max)));
    let all_one =
        o.iter().all(|&n| n == 1) && inner.iter().all(|&l| segments(l, spacing, max) == 1);
    if all_one {
        return Generated {
            vertices: 4,
            triangles: 2,
        };
    }
    let n = inner.map(|l| u64::from(inner_segments(l, spacing, max, false)));
    let boundary: u64 = o.iter().sum();
    // The interior grid points of an n0 × n1 subdivision.
    let vertices = boundary + (n[0] - 1) * (n[1] - 1);
    Generated {
        vertices,
        triangles: 2 * vertices - boundary - 2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Spacing::*;

    const MAX: u32 = MIN_MAX_LEVEL;

    /// The inventory's statements on edge splitting.
    #[test]
    fn levels_round_as_the_book_states() {
        // equal: clamp to [1, max], round up.
        assert_eq!(segments(0.3, Equal, MAX), 1);
        assert_eq!(segments(2.2, Equal, MAX), 3);
        assert_eq!(segments(4.0, Equal, MAX), 4);
        assert_eq!(segments(100.0, Equal, MAX), 64);
        // fractional even: clamp to [2, max], up to even.
        assert_eq!(segments(1.0, FractionalEven, MAX), 2);
        assert_eq!(segments(2.1, FractionalEven, MAX), 4);
        assert_eq!(segments(4.0, FractionalEven, MAX), 4);
        assert_eq!(segments(63.5, FractionalEven, MAX), 64);
        // fractional odd: clamp to [1, max - 1], up to odd.
        assert_eq!(segments(1.0, FractionalOdd, MAX), 1);
        assert_eq!(segments(1.5, FractionalOdd, MAX), 3);
        assert_eq!(segments(3.0, FractionalOdd, MAX), 3);
        assert_eq!(segments(64.0, FractionalOdd, MAX), 63);
    }

    #[test]
    fn triangle_domain_counts() {
        // All levels 1: one triangle of the three corners.
        assert_eq!(
            triangles([1.0; 3], 1.0, Equal, MAX),
            Generated {
                vertices: 3,
                triangles: 1
            }
        );
        // Inner 1 with an outer > 1 is 1 + ε: 2 segments (a centre point) for equal spacing.
        assert_eq!(triangles([2.0, 1.0, 1.0], 1.0, Equal, MAX).vertices, 4 + 1);
        // n = 2: the outer ring and a degenerate centre; 6 triangles.
        assert_eq!(
            triangles([2.0; 3], 2.0, Equal, MAX),
            Generated {
                vertices: 7,
                triangles: 6
            }
        );
        // n = 3: the outer ring and one inner triangle (13 triangles, by counting the strips:
        // 3 sides × (3 + 1) + 1).
        assert_eq!(
            triangles([3.0; 3], 3.0, Equal, MAX),
            Generated {
                vertices: 12,
                triangles: 13
            }
        );
        // n = 4: rings of 4, 2 segments and the centre: 3·(4 + 2) + 3·(2 + 0) triangles.
        assert_eq!(
            triangles([4.0; 3], 4.0, Equal, MAX),
            Generated {
                vertices: 19,
                triangles: 24
            }
        );
        // An outer level ≤ 0 discards the patch.
        assert_eq!(triangles([0.0, 2.0, 2.0], 2.0, Equal, MAX).triangles, 0);
        // Fractional odd at 1 + ε rounds to 3.
        assert_eq!(
            triangles([1.5; 3], 1.0, FractionalOdd, MAX),
            triangles([3.0; 3], 3.0, Equal, MAX)
        );
    }

    #[test]
    fn quad_domain_counts() {
        assert_eq!(
            quads([1.0; 4], [1.0; 2], Equal, MAX),
            Generated {
                vertices: 4,
                triangles: 2
            }
        );
        // A uniform n × n grid: (n + 1)² points, 2n² triangles.
        for n in 2..=8u64 {
            let g = quads([n as f32; 4], [n as f32; 2], Equal, MAX);
            assert_eq!(g.vertices, (n + 1) * (n + 1));
            assert_eq!(g.triangles, 2 * n * n);
        }
        // Inner 1 with outer > 1: 1 + ε, so 2 along that direction.
        assert_eq!(
            quads([2.0; 4], [1.0, 1.0], Equal, MAX),
            quads([2.0; 4], [2.0, 2.0], Equal, MAX)
        );
    }
}
