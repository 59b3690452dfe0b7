//! Bresenham's midpoint line (§5.1–5.2), 8-connected and 4-connected, integer arithmetic only.
//!
//! The book's rule for every octant: `sx = sign(xb − xa)`, `sy = sign(yb − ya)` with
//! `sign(0) = +1`; the axis with the larger extent drives. Starting from `d = 2dy − dx`, a
//! minor step happens iff `d > 0` (strict), so an exact half rounds *toward the start point*:
//! (0,0)→(8,3) lights (4,1) but (8,3)→(0,0) lights (4,2). Lines are therefore not symmetric
//! under swapping the endpoints, by design.
//!
//! Arithmetic is in `i64`, so any `i32` endpoints work without overflow; every emitted pixel
//! lies between the endpoints and so fits `i32`.
use super::Pixel;

/// Which axis drives, the extents along both axes (`dx ≥ dy`), and the signed steps.
struct Setup {
    x: i64,
    y: i64,
    dx: i64,
    dy: i64,
    sx: i64,
    sy: i64,
    /// True when y drives: the roles of x and y are swapped in `dx`, `dy`, `sx`, `sy`, `x`, `y`.
    steep: bool,
}

impl Setup {
    fn new(a: Pixel, b: Pixel) -> Self {
        let (xa, ya, xb, yb) = (a.0 as i64, a.1 as i64, b.0 as i64, b.1 as i64);
        let (dx, dy) = ((xb - xa).abs(), (yb - ya).abs());
        let sx = if xb >= xa { 1 } else { -1 };
        let sy = if yb >= ya { 1 } else { -1 };
        if dy <= dx {
            Self {
                x: xa,
                y: ya,
                dx,
                dy,
                sx,
                sy,
                steep: false,
            }
        } else {
            Self {
                x: ya,
                y: xa,
                dx: dy,
                dy: dx,
                sx: sy,
                sy: sx,
                steep: true,
            }
        }
    }

    #[inline]
    fn emit(&self, x: i64, y: i64, plot: &mut impl FnMut(i32, i32)) {
        // Both coordinates lie between the endpoints, which are i32.
        if self.steep {
            plot(y as i32, x as i32)
        } else {
            plot(x as i32, y as i32)
        }
    }
}

/// Calls `plot` for each pixel of the 8-connected line from `a` to `b`, in order from `a`:
/// `max(|dx|, |dy|) + 1` pixels, both endpoints included.
pub fn line8_each(a: Pixel, b: Pixel, mut plot: impl FnMut(i32, i32)) {
    let s = Setup::new(a, b);
    let (d1, d2) = (2 * s.dy, 2 * (s.dy - s.dx));
    let mut d = 2 * s.dy - s.dx;
    let (mut x, mut y) = (s.x, s.y);
    s.emit(x, y, &mut plot);
    for _ in 0..s.dx {
        // ERRATUM (5.2): the float version's y-step update is d += 2k − 2 (printed 2k + 2);
        // scaled by dx that is d2 = 2(dy − dx).
        if d > 0 {
            d += d2;
            y += s.sy;
        } else {
            d += d1;
        }
        x += s.sx;
        s.emit(x, y, &mut plot);
    }
}

/// The 8-connected line from `a` to `b` as a list of pixels (see [`line8_each`]).
pub fn line8(a: Pixel, b: Pixel) -> Vec<Pixel> {
    let n = (a.0 as i64 - b.0 as i64)
        .abs()
        .max((a.1 as i64 - b.1 as i64).abs())
        + 1;
    let mut out = Vec::with_capacity(usize::try_from(n.min(1 << 20)).unwrap_or(0));
    line8_each(a, b, |x, y| out.push((x, y)));
    out
}

/// Calls `plot` for each pixel of the 4-connected line from `a` to `b`, in order from `a`:
/// `|dx| + |dy| + 1` pixels, each step changes one coordinate by one, both endpoints included.
/// It is the 8-connected line with, at every diagonal step, the corner pixel that advances the
/// minor axis first. For steep lines the roles of x and y are swapped, as in [`line8_each`]
/// (the book gives only the base octant).
pub fn line4_each(a: Pixel, b: Pixel, mut plot: impl FnMut(i32, i32)) {
    let s = Setup::new(a, b);
    let mut d = 2 * s.dy - s.dx;
    let (mut x, mut y) = (s.x, s.y);
    s.emit(x, y, &mut plot);
    for _ in 0..(s.dx + s.dy) {
        // ERRATUM (5.2): drawLine4 must use d −= 2dx on a y-step and d += 2dy on an x-step
        // (the printed code reuses d2 = 2(dy − dx) and ends (0,0)→(8,3) at (7,4)).
        if d > 0 {
            d -= 2 * s.dx;
            y += s.sy;
        } else {
            d += 2 * s.dy;
            x += s.sx;
        }
        s.emit(x, y, &mut plot);
    }
}

/// The 4-connected line from `a` to `b` as a list of pixels (see [`line4_each`]).
pub fn line4(a: Pixel, b: Pixel) -> Vec<Pixel> {
    let n = (a.0 as i64 - b.0 as i64).abs() + (a.1 as i64 - b.1 as i64).abs() + 1;
    let mut out = Vec::with_capacity(usize::try_from(n.min(1 << 20)).unwrap_or(0));
    line4_each(a, b, |x, y| out.push((x, y)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Independent definition of the 8-connected line: along the driving axis, the minor
    /// coordinate is the integer nearest the ideal line, an exact half going toward the start.
    fn ideal8(a: Pixel, b: Pixel) -> Vec<Pixel> {
        let (xa, ya, xb, yb) = (a.0 as i128, a.1 as i128, b.0 as i128, b.1 as i128);
        let steep = (yb - ya).abs() > (xb - xa).abs();
        let (u0, v0, u1, v1) = if steep {
            (ya, xa, yb, xb)
        } else {
            (xa, ya, xb, yb)
        };
        let du = u1 - u0;
        let n = du.abs();
        let su = if du >= 0 { 1 } else { -1 };
        (0..=n)
            .map(|i| {
                let u = u0 + su * i;
                // v = v0 + (u − u0)·(v1 − v0)/du = v0 + num/den, den > 0.
                let (num, den) = if du == 0 {
                    (0, 1)
                } else {
                    ((u - u0) * (v1 - v0) * du.signum(), du.abs())
                };
                let fl = num.div_euclid(den);
                let rem2 = 2 * num.rem_euclid(den); // fraction·2·den
                let off = if rem2 < den {
                    fl
                } else if rem2 > den {
                    fl + 1
                } else if v1 >= v0 {
                    fl // tie: toward the start, which is below
                } else {
                    fl + 1
                };
                let v = v0 + off;
                if steep {
                    (v as i32, u as i32)
                } else {
                    (u as i32, v as i32)
                }
            })
            .collect()
    }

    #[test]
    fn fact1_bresenham_0_0_to_8_3_rounds_tie_down() {
        let expect = [
            (0, 0),
            (1, 0),
            (2, 1),
            (3, 1),
            (4, 1),
            (5, 2),
            (6, 2),
            (7, 3),
            (8, 3),
        ];
        assert_eq!(line8((0, 0), (8, 3)), expect);
    }

    #[test]
    fn fact2_reversed_endpoints_are_not_symmetric() {
        let fwd = line8((0, 0), (8, 3));
        let mut rev = line8((8, 3), (0, 0));
        rev.reverse();
        for (f, r) in fwd.iter().zip(&rev) {
            if f.0 == 4 {
                assert_eq!((*f, *r), ((4, 1), (4, 2)));
            } else {
                assert_eq!(f, r);
            }
        }
    }

    #[test]
    fn fact3_steep_diagonal_and_mirrored_lines() {
        let steep = [
            (0, 0),
            (0, 1),
            (1, 2),
            (1, 3),
            (1, 4),
            (2, 5),
            (2, 6),
            (3, 7),
            (3, 8),
        ];
        assert_eq!(line8((0, 0), (3, 8)), steep);
        assert_eq!(
            line8((0, 0), (5, 5)),
            (0..=5).map(|i| (i, i)).collect::<Vec<_>>()
        );
        let mirrored: Vec<Pixel> = line8((0, 0), (8, 3))
            .iter()
            .map(|&(x, y)| (-x, y))
            .collect();
        assert_eq!(line8((0, 0), (-8, 3)), mirrored);
    }

    #[test]
    fn fact4_diagonal_neighbours_are_8_but_not_4_connected() {
        let (p, q) = ((0i32, 0i32), (1i32, 1i32));
        assert!((p.0 - q.0).abs() <= 1 && (p.1 - q.1).abs() <= 1);
        assert!((p.0 - q.0).abs() + (p.1 - q.1).abs() > 1);
        assert_eq!(line8(p, q), vec![p, q]);
        assert_eq!(line4(p, q).len(), 3);
    }

    #[test]
    fn fact5_line4_0_0_to_8_3_has_12_pixels_and_ends_at_8_3() {
        let l = line4((0, 0), (8, 3));
        assert_eq!(l.len(), 12);
        assert_eq!(l.last(), Some(&(8, 3)));
        for w in l.windows(2) {
            assert_eq!((w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs(), 1);
        }
        // The book's printed drawLine4 ends at (7,4): the y-step reuses d2 = 2(dy − dx).
        let (dx, dy) = (8i64, 3i64);
        let (mut d, mut x, mut y) = (2 * dy - dx, 0, 0);
        for _ in 0..dx + dy {
            if d > 0 {
                d += 2 * (dy - dx);
                y += 1;
            } else {
                d += 2 * dy;
                x += 1;
            }
        }
        assert_eq!((x, y), (7, 4));
    }

    #[test]
    fn degenerate_line_is_one_pixel() {
        assert_eq!(line8((3, -7), (3, -7)), vec![(3, -7)]);
        assert_eq!(line4((3, -7), (3, -7)), vec![(3, -7)]);
    }

    #[test]
    fn extreme_endpoints_do_not_overflow() {
        for (a, b) in [
            ((i32::MIN, i32::MIN), (i32::MIN + 7, i32::MIN + 3)),
            ((i32::MAX, i32::MAX), (i32::MAX - 3, i32::MAX - 7)),
            ((i32::MAX, i32::MIN), (i32::MAX - 7, i32::MIN + 7)),
        ] {
            let l8 = line8(a, b);
            assert_eq!((l8.len(), l8.first(), l8.last()), (8, Some(&a), Some(&b)));
            let l4 = line4(a, b);
            assert_eq!(l4.last(), Some(&b));
        }
    }

    fn coord() -> impl Strategy<Value = i32> {
        prop_oneof![-40i32..40, -(1 << 29)..(1i32 << 29)]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        #[test]
        fn line8_matches_nearest_pixel_definition(
            xa in -60i32..60, ya in -60i32..60, xb in -60i32..60, yb in -60i32..60
        ) {
            let (a, b) = ((xa, ya), (xb, yb));
            let l = line8(a, b);
            prop_assert_eq!(l.len() as i32, (xb - xa).abs().max((yb - ya).abs()) + 1);
            prop_assert_eq!(l.first(), Some(&a));
            prop_assert_eq!(l.last(), Some(&b));
            for w in l.windows(2) {
                prop_assert!((w[0].0 - w[1].0).abs() <= 1 && (w[0].1 - w[1].1).abs() <= 1);
                prop_assert!(w[0] != w[1]);
            }
            // Within 0.5 of the ideal line, measured along the minor axis: |2(v−v0)du − 2(u−u0)dv| ≤ |du|.
            let steep = (yb - ya).abs() > (xb - xa).abs();
            for &(x, y) in &l {
                let (u, v, u0, v0, du, dv) = if steep {
                    (y, x, ya, xa, yb - ya, xb - xa)
                } else {
                    (x, y, xa, ya, xb - xa, yb - ya)
                };
                let (u, v, u0, v0, du, dv) = (u as i64, v as i64, u0 as i64, v0 as i64, du as i64, dv as i64);
                prop_assert!((2 * (v - v0) * du - 2 * (u - u0) * dv).abs() <= du.abs());
            }
            prop_assert_eq!(l, ideal8(a, b));
        }

        #[test]
        fn line8_far_coordinates_count_and_endpoints(xa in coord(), ya in coord(), dx in -50i32..50, dy in -50i32..50) {
            let (a, b) = ((xa, ya), (xa + dx, ya + dy));
            let l = line8(a, b);
            prop_assert_eq!(l.len() as i32, dx.abs().max(dy.abs()) + 1);
            prop_assert_eq!(l.last(), Some(&b));
            prop_assert_eq!(l, ideal8(a, b));
        }

        #[test]
        fn line4_is_line8_with_minor_step_corners(
            xa in -60i32..60, ya in -60i32..60, xb in -60i32..60, yb in -60i32..60
        ) {
            let (a, b) = ((xa, ya), (xb, yb));
            let l4 = line4(a, b);
            prop_assert_eq!(l4.len() as i32, (xb - xa).abs() + (yb - ya).abs() + 1);
            prop_assert_eq!(l4.first(), Some(&a));
            prop_assert_eq!(l4.last(), Some(&b));
            for w in l4.windows(2) {
                prop_assert_eq!((w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs(), 1);
            }
            // Oracle: the nearest-pixel 8-line with a corner inserted before each diagonal step,
            // the corner keeping the driving coordinate and taking the next minor coordinate.
            let steep = (yb - ya).abs() > (xb - xa).abs();
            let l8 = ideal8(a, b);
            let mut expect = vec![a];
            for w in l8.windows(2) {
                let (p, q) = (w[0], w[1]);
                if p.0 != q.0 && p.1 != q.1 {
                    expect.push(if steep { (q.0, p.1) } else { (p.0, q.1) });
                }
                expect.push(q);
            }
            prop_assert_eq!(l4, expect);
        }
    }
}
