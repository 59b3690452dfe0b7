//! Midpoint ("Bresenham's") circle (§5.3).
//!
//! One octant is rasterized from `(0, R)` while `y > x`, choosing between `(x+1, y)` and
//! `(x+1, y−1)` by the sign of `F(x+1, y−½)` with `F(x, y) = x² + y² − R²`. The other seven
//! octants follow by symmetry. The integer version drops the constant ¼ of `d₀ = 5/4 − R`
//! and updates `d` with second-order deltas; it produces exactly the float version's pixels.
//!
//! Conventions: `R < 0` gives no pixels; `R = 0` gives the centre pixel. Arithmetic is in
//! `i64`; symmetric pixels whose coordinates fall outside `i32` are skipped.
use super::Pixel;

/// The first octant relative to the centre, integer version: `d = 1 − R`, `delta1 = 3`,
/// `delta2 = 5 − 2R`. Starts at `(0, R)`; the last pixel may lie just past the diagonal
/// (R = 5 ends at (4, 3)), as in the book's loop.
pub fn circle_octant(r: i32) -> Vec<Pixel> {
    let mut out = Vec::new();
    octant_int(r, |x, y| out.push((x as i32, y as i32)));
    out
}

fn octant_int(r: i32, mut emit: impl FnMut(i64, i64)) {
    if r < 0 {
        return;
    }
    let r = r as i64;
    let (mut x, mut y) = (0i64, r);
    let (mut d, mut delta1, mut delta2) = (1 - r, 3i64, 5 - 2 * r);
    emit(x, y);
    while y > x {
        if d < 0 {
            d += delta1;
            delta1 += 2;
            delta2 += 2;
        } else {
            d += delta2;
            delta1 += 2;
            delta2 += 4;
            y -= 1;
        }
        x += 1;
        emit(x, y);
    }
}

/// The first octant with the book's floating-point decision variable `d = 1.25 − R`, updated by
/// `2x + 3` or `2(x − y) + 5`; kept for comparison with [`circle_octant`]. Computed in `f64`,
/// whose every value here (an integer plus ¼) is exact.
pub fn circle_octant_float(r: i32) -> Vec<Pixel> {
    let mut out = Vec::new();
    if r < 0 {
        return out;
    }
    let (mut x, mut y) = (0i64, r as i64);
    let mut d = 1.25 - r as f64;
    out.push((0, r));
    while y > x {
        if d < 0.0 {
            d += (2 * x + 3) as f64;
        } else {
            d += (2 * (x - y) + 5) as f64;
            y -= 1;
        }
        x += 1;
        out.push((x as i32, y as i32));
    }
    out
}

/// Calls `plot` with the 8 symmetric pixels `(xc ± x, yc ± y)`, `(xc ± y, yc ± x)` of every
/// octant pixel, like the book's `drawCirclePoints`: pixels on the axes and diagonals are
/// emitted more than once (the book does not deduplicate). See [`circle`] for the set.
pub fn circle_points_each(center: Pixel, r: i32, mut plot: impl FnMut(i32, i32)) {
    let (xc, yc) = (center.0 as i64, center.1 as i64);
    let mut put = |x: i64, y: i64| {
        if let (Ok(x), Ok(y)) = (i32::try_from(xc + x), i32::try_from(yc + y)) {
            plot(x, y);
        }
    };
    octant_int(r, |x, y| {
        for (u, v) in [(x, y), (y, x)] {
            put(u, v);
            put(-u, v);
            put(u, -v);
            put(-u, -v);
        }
    });
}

/// The circle of radius `r` around `center` as a set: the 8-way symmetric union of the octant,
/// deduplicated and sorted by `(x, y)`. R = 5 has 28 pixels, R = 10 has 56.
pub fn circle(center: Pixel, r: i32) -> Vec<Pixel> {
    let mut out = Vec::new();
    circle_points_each(center, r, |x, y| out.push((x, y)));
    out.sort_unstable();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn fact6_radius_5_octant_and_28_pixels() {
        assert_eq!(
            circle_octant(5),
            vec![(0, 5), (1, 5), (2, 5), (3, 4), (4, 3)]
        );
        assert_eq!(circle((0, 0), 5).len(), 28);
    }

    #[test]
    fn fact6_radius_10_octant_and_56_pixels() {
        let expect = [
            (0, 10),
            (1, 10),
            (2, 10),
            (3, 10),
            (4, 9),
            (5, 9),
            (6, 8),
            (7, 7),
        ];
        assert_eq!(circle_octant(10), expect);
        assert_eq!(circle((0, 0), 10).len(), 56);
    }

    #[test]
    fn fact6_radius_1_gives_4_pixels() {
        assert_eq!(circle((0, 0), 1), vec![(-1, 0), (0, -1), (0, 1), (1, 0)]);
    }

    #[test]
    fn book_emission_duplicates_axis_pixels() {
        let mut raw = Vec::new();
        circle_points_each((0, 0), 1, |x, y| raw.push((x, y)));
        // Two octant pixels (0,1), (1,0) times 8, but only 4 distinct pixels.
        assert_eq!(raw.len(), 16);
    }

    #[test]
    fn fact7_integer_equals_float_version() {
        for r in [1, 2, 3, 5, 8, 10] {
            assert_eq!(circle_octant(r), circle_octant_float(r), "R = {r}");
        }
        for r in 0..2000 {
            assert_eq!(circle_octant(r), circle_octant_float(r), "R = {r}");
        }
    }

    #[test]
    fn zero_and_negative_radius() {
        assert_eq!(circle((7, -3), 0), vec![(7, -3)]);
        assert!(circle((7, -3), -1).is_empty());
        assert!(circle_octant(-5).is_empty() && circle_octant_float(-5).is_empty());
    }

    #[test]
    fn pixels_outside_i32_are_skipped() {
        let c = circle((i32::MAX, 0), 3);
        assert!(!c.is_empty());
        assert!(c.iter().all(|&(x, _)| x >= i32::MAX - 3));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn circle_pixels_near_radius_and_8_way_symmetric(r in 0i32..2000, xc in -1000i32..1000, yc in -1000i32..1000) {
            let c = circle((xc, yc), r);
            // Radial error of the midpoint choice: |√(x²+y²) − R| ≤ ½ + ε (the choice is made on
            // F = x² + y² − R², not on the distance; ε = 1e-6 covers float rounding).
            for &(x, y) in &c {
                let (dx, dy) = ((x - xc) as f64, (y - yc) as f64);
                let e = ((dx * dx + dy * dy).sqrt() - r as f64).abs();
                prop_assert!(e <= 0.5 + 1e-6, "R = {}: ({}, {}) off by {}", r, dx, dy, e);
            }
            let set: std::collections::HashSet<Pixel> = c.iter().copied().collect();
            for &(x, y) in &c {
                let (u, v) = (x - xc, y - yc);
                for (p, q) in [(-u, v), (u, -v), (v, u), (-v, -u)] {
                    prop_assert!(set.contains(&(xc + p, yc + q)));
                }
            }
            // 8-connected closed curve: every pixel has a neighbour in the set (R > 0).
            if r > 0 {
                for &(x, y) in &c {
                    let n = (-1..=1).flat_map(|i| (-1..=1).map(move |j| (i, j)))
                        .filter(|&(i, j)| (i, j) != (0, 0) && set.contains(&(x + i, y + j)))
                        .count();
                    prop_assert!(n >= 2);
                }
            }
        }
    }
}
