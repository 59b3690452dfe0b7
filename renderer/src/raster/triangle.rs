//! Triangle filling with edge functions (§5.4).
//!
//! Two rasterizers:
//! - [`fill_triangle_inclusive`]: the book's version on integer vertices, sampling the integer
//!   lattice points of the bounding box and keeping those where all three edge functions are
//!   `≥ 0`. Pixels on an edge shared by two triangles are produced by both.
//! - [`TriangleSetup`] / [`fill_triangle`]: vertices snapped to fixed point (1/256 pixel, i64),
//!   sampling pixel centres `(x + ½, y + ½)` (or, on request, lattice points), with the
//!   **top-left rule**: a sample on an edge belongs to the triangle iff the edge is a top edge
//!   (horizontal, interior below it; rows go down) or a left edge (interior to its right). The
//!   edge functions are exact integers, so triangles sharing edges (same snapped vertices) cover
//!   every sample of their union exactly once.
//!
//! Either winding is accepted; zero-area triangles produce nothing.
use glam::Vec2;

use super::{Pixel, PixelRect};

/// Largest `|coordinate|` accepted by [`fill_triangle_inclusive`]; beyond it nothing is drawn
/// (keeps `a·x + b·y + c` inside `i64`).
pub const LATTICE_LIMIT: i32 = 1 << 29;

/// Half-plane `a·x + b·y + c ≥ 0` through `p1`, `p2`, oriented so that `p3` is inside (the
/// book's `buildPlane`).
pub fn edge_equation(p1: Pixel, p2: Pixel, p3: Pixel) -> (i64, i64, i64) {
    let (x1, y1, x2, y2) = (p1.0 as i64, p1.1 as i64, p2.0 as i64, p2.1 as i64);
    let a = y2 - y1;
    let b = x1 - x2;
    // ERRATUM (5.4): c = p1.y·p2.x − p1.x·p2.y (printed with the opposite sign).
    let c = y1 * x2 - x1 * y2;
    if a * p3.0 as i64 + b * p3.1 as i64 + c < 0 {
        (-a, -b, -c)
    } else {
        (a, b, c)
    }
}

/// The book's inclusive edge-function fill on integer vertices: calls `plot` for every lattice
/// point `(x, y)` of the closed triangle and returns how many. Zero-area triangles and vertices
/// beyond ±[`LATTICE_LIMIT`] give 0.
pub fn fill_triangle_inclusive(tri: [Pixel; 3], plot: impl FnMut(i32, i32)) -> usize {
    let [p0, p1, p2] = tri;
    let edges = [
        edge_equation(p0, p1, p2),
        edge_equation(p0, p2, p1),
        edge_equation(p1, p2, p0),
    ];
    scan_inclusive(tri, edges, plot)
}

/// Scans the bounding box of `tri`, stepping each edge function by `a` per column and `b` per
/// row, and plots where all three are `≥ 0`.
fn scan_inclusive(
    tri: [Pixel; 3],
    edges: [(i64, i64, i64); 3],
    mut plot: impl FnMut(i32, i32),
) -> usize {
    let lim = LATTICE_LIMIT.unsigned_abs();
    if tri
        .iter()
        .any(|p| p.0.unsigned_abs() > lim || p.1.unsigned_abs() > lim)
    {
        return 0;
    }
    let [p0, p1, p2] = tri.map(|p| (p.0 as i64, p.1 as i64));
    if (p1.0 - p0.0) * (p2.1 - p0.1) - (p1.1 - p0.1) * (p2.0 - p0.0) == 0 {
        return 0;
    }
    let (x_min, x_max) = (p0.0.min(p1.0).min(p2.0), p0.0.max(p1.0).max(p2.0));
    let (y_min, y_max) = (p0.1.min(p1.1).min(p2.1), p0.1.max(p1.1).max(p2.1));
    let mut row = edges.map(|(a, b, c)| a * x_min + b * y_min + c);
    let mut n = 0;
    for y in y_min..=y_max {
        let mut f = row;
        for x in x_min..=x_max {
            if f[0] >= 0 && f[1] >= 0 && f[2] >= 0 {
                plot(x as i32, y as i32);
                n += 1;
            }
            for (fi, e) in f.iter_mut().zip(&edges) {
                *fi += e.0;
            }
        }
        for (ri, e) in row.iter_mut().zip(&edges) {
            *ri += e.1;
        }
    }
    n
}

/// Fixed-point fraction bits of vertex coordinates: 8, i.e. 1/256 pixel.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;
/// Largest `|coordinate|` in pixels accepted by [`TriangleSetup::new`] (keeps every edge
/// function value below 2⁶⁰).
pub const MAX_COORD: f32 = (1u32 << 20) as f32;

/// Where a pixel is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum SamplePoint {
    /// `(x + ½, y + ½)`, as GPUs do.
    #[default]
    PixelCenter,
    /// The lattice point `(x, y)`, as the book's inclusive rasterizer does.
    LatticePoint,
}

impl SamplePoint {
    fn offset(self) -> i64 {
        match self {
            SamplePoint::PixelCenter => SUBPIXEL / 2,
            SamplePoint::LatticePoint => 0,
        }
    }
}

/// A triangle ready for top-left rasterization: snapped vertices and three integer edge
/// functions `E_i = a_i·X + b_i·Y + c_i` (X, Y in 1/256 pixel), `E_i` vanishing on the edge
/// opposite vertex `i` and equal to `2·area` at vertex `i`, so `E_i / 2·area` are the
/// barycentric coordinates of a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleSetup {
    v: [[i64; 2]; 3],
    a: [i64; 3],
    b: [i64; 3],
    /// Added before the `≥ 0` test: 0 on top-left edges, −1 on the others (so they need `E > 0`).
    bias: [i64; 3],
    area2: i64,
    signed_area2: i64,
    offset: i64,
}

impl TriangleSetup {
    /// Snaps `v` (in pixels) to 1/256 pixel. `None` for non-finite or out-of-range
    /// (`|coord| > MAX_COORD`) vertices and for triangles of zero area after snapping.
    pub fn new(v: [Vec2; 3], sample: SamplePoint) -> Option<Self> {
        let mut f = [[0i64; 2]; 3];
        for (fi, p) in f.iter_mut().zip(v) {
            if !(p.is_finite() && p.x.abs() <= MAX_COORD && p.y.abs() <= MAX_COORD) {
                return None;
            }
            *fi = [snap(p.x), snap(p.y)];
        }
        Self::from_fixed(f, sample)
    }

    /// Vertices given in 1/256 pixel units. `None` if a coordinate exceeds `MAX_COORD` pixels
    /// or the triangle has zero area.
    pub fn from_fixed(v: [[i64; 2]; 3], sample: SamplePoint) -> Option<Self> {
        let lim = MAX_COORD as u64 * SUBPIXEL as u64;
        if v.iter().flatten().any(|c| c.unsigned_abs() > lim) {
            return None;
        }
        let [p0, p1, p2] = v;
        let signed = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
        if signed == 0 {
            return None;
        }
        let s = signed.signum();
        let mut a = [0; 3];
        let mut b = [0; 3];
        let mut bias = [0; 3];
        for i in 0..3 {
            let (p, q) = (v[(i + 1) % 3], v[(i + 2) % 3]);
            // E_i(P) = cross(q − p, P − p), made positive inside.
            a[i] = s * (p[1] - q[1]);
            b[i] = s * (q[0] - p[0]);
            // Inward normal (a, b): left edge iff a > 0; top edge iff horizontal and b > 0.
            let top_left = a[i] > 0 || (a[i] == 0 && b[i] > 0);
            bias[i] = if top_left { 0 } else { -1 };
        }
        Some(Self {
            v,
            a,
            b,
            bias,
            area2: signed.abs(),
            signed_area2: signed,
            offset: sample.offset(),
        })
    }

    /// Twice the signed area in (1/256 pixel)² units with rows going down: negative for a
    /// triangle that appears counter-clockwise on screen.
    pub fn signed_area2(&self) -> i64 {
        self.signed_area2
    }

    /// Twice the area, > 0: the sum of the three edge functions at any point.
    pub fn area2(&self) -> i64 {
        self.area2
    }

    /// The snapped vertices in 1/256 pixel.
    pub fn vertices(&self) -> [[i64; 2]; 3] {
        self.v
    }

    /// The pixels whose sample point can lie in the triangle (bounding box of the vertices).
    pub fn bounds(&self) -> PixelRect {
        let xs = self.v.map(|p| p[0]);
        let ys = self.v.map(|p| p[1]);
        let lo = |m: i64| ceil_div(m - self.offset, SUBPIXEL) as i32;
        let hi = |m: i64| (m - self.offset).div_euclid(SUBPIXEL) as i32 + 1;
        PixelRect::new(
            lo(xs[0].min(xs[1]).min(xs[2])),
            lo(ys[0].min(ys[1]).min(ys[2])),
            hi(xs[0].max(xs[1]).max(xs[2])),
            hi(ys[0].max(ys[1]).max(ys[2])),
        )
    }

    /// The three edge functions at pixel `(x, y)`'s sample (not biased); only called for pixels
    /// inside [`Self::bounds`], where no value can overflow.
    fn edges_at(&self, x: i32, y: i32) -> [i64; 3] {
        let px = x as i64 * SUBPIXEL + self.offset;
        let py = y as i64 * SUBPIXEL + self.offset;
        std::array::from_fn(|i| {
            let p = self.v[(i + 1) % 3];
            self.a[i] * (px - p[0]) + self.b[i] * (py - p[1])
        })
    }

    /// Whether pixel `(x, y)`'s sample is covered under the top-left rule.
    pub fn covers(&self, x: i32, y: i32) -> bool {
        if !self.bounds().contains(x, y) {
            return false;
        }
        let e = self.edges_at(x, y);
        (0..3).all(|i| e[i] + self.bias[i] >= 0)
    }

    /// Calls `f(x, y, [E0, E1, E2])` for every covered pixel inside `clip` (all covered pixels
    /// if `None`), row by row; `E_i / area2()` are the pixel's barycentric coordinates.
    /// Returns the number of pixels.
    pub fn rasterize(
        &self,
        clip: Option<PixelRect>,
        mut f: impl FnMut(i32, i32, [i64; 3]),
    ) -> usize {
        let mut r = self.bounds();
        if let Some(c) = clip {
            r = r.intersect(&c);
        }
        if r.is_empty() {
            return 0;
        }
        let step_x = self.a.map(|a| a * SUBPIXEL);
        let step_y = self.b.map(|b| b * SUBPIXEL);
        let e0 = self.edges_at(r.x0, r.y0);
        // Biased row values: covered iff all three are ≥ 0.
        let mut row: [i64; 3] = std::array::from_fn(|i| e0[i] + self.bias[i]);
        let mut n = 0;
        for y in r.y0..r.y1 {
            let mut e = row;
            for x in r.x0..r.x1 {
                if (e[0] | e[1] | e[2]) >= 0 {
                    f(
                        x,
                        y,
                        [
                            e[0] - self.bias[0],
                            e[1] - self.bias[1],
                            e[2] - self.bias[2],
                        ],
                    );
                    n += 1;
                }
                for i in 0..3 {
                    e[i] += step_x[i];
                }
            }
            for i in 0..3 {
                row[i] += step_y[i];
            }
        }
        n
    }
}

/// Top-left fill of a triangle given in pixels: calls `plot` for every covered pixel inside
/// `clip` (all if `None`) and returns the count. Invalid or degenerate triangles give 0.
pub fn fill_triangle(
    v: [Vec2; 3],
    sample: SamplePoint,
    clip: Option<PixelRect>,
    mut plot: impl FnMut(i32, i32),
) -> usize {
    match TriangleSetup::new(v, sample) {
        Some(t) => t.rasterize(clip, |x, y, _| plot(x, y)),
        None => 0,
    }
}

/// `v` in 1/256 pixel, rounded to nearest (the caller checked the range).
fn snap(v: f32) -> i64 {
    (v as f64 * SUBPIXEL as f64).round() as i64
}

/// `v` pixels in 1/256 pixel, rounded to nearest; `None` if non-finite or beyond `MAX_COORD`.
pub fn snap_f64(v: f64) -> Option<i64> {
    (v.is_finite() && v.abs() <= MAX_COORD as f64).then(|| (v * SUBPIXEL as f64).round() as i64)
}

fn ceil_div(n: i64, d: i64) -> i64 {
    -(-n).div_euclid(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::{HashMap, HashSet};

    fn collect_inclusive(tri: [Pixel; 3]) -> HashSet<Pixel> {
        let mut s = HashSet::new();
        let n = fill_triangle_inclusive(tri, |x, y| {
            assert!(s.insert((x, y)), "pixel produced twice");
        });
        assert_eq!(n, s.len());
        s
    }

    #[test]
    fn fact8_inclusive_triangle_has_15_pixels() {
        let s = collect_inclusive([(0, 0), (4, 0), (0, 4)]);
        let expect: HashSet<Pixel> = (0..=4)
            .flat_map(|x| (0..=4 - x).map(move |y| (x, y)))
            .collect();
        assert_eq!(s.len(), 15);
        assert_eq!(s, expect);
        // Either winding.
        assert_eq!(collect_inclusive([(0, 4), (4, 0), (0, 0)]), expect);
    }

    #[test]
    fn fact8_inclusive_split_square_shares_5_pixels() {
        let t1 = collect_inclusive([(0, 0), (4, 0), (0, 4)]);
        let t2 = collect_inclusive([(4, 0), (4, 4), (0, 4)]);
        assert_eq!((t1.len(), t2.len()), (15, 15));
        assert_eq!(t1.intersection(&t2).count(), 5);
        assert_eq!(t1.union(&t2).count(), 25);
    }

    #[test]
    fn fact8_top_left_split_square_shares_none() {
        let v = |x: f32, y: f32| Vec2::new(x, y);
        let tris = [
            [v(0., 0.), v(4., 0.), v(0., 4.)],
            [v(4., 0.), v(4., 4.), v(0., 4.)],
        ];
        let mut count: HashMap<Pixel, u32> = HashMap::new();
        for t in tris {
            fill_triangle(t, SamplePoint::LatticePoint, None, |x, y| {
                *count.entry((x, y)).or_default() += 1
            });
        }
        assert!(count.values().all(|&c| c == 1), "shared lattice points");
        // The top-left rule also drops the square's own right (x = 4) and bottom (y = 4) edges,
        // so the union is the half-open square's 16 points, not the closed square's 25.
        let expect: HashSet<Pixel> = (0..4).flat_map(|x| (0..4).map(move |y| (x, y))).collect();
        assert_eq!(count.keys().copied().collect::<HashSet<_>>(), expect);
    }

    #[test]
    fn fact9_misprinted_c_gives_25_pixels() {
        let tri = [(0, 0), (4, 0), (0, 4)];
        let misprint = |p1: Pixel, p2: Pixel, p3: Pixel| {
            let (x1, y1, x2, y2) = (p1.0 as i64, p1.1 as i64, p2.0 as i64, p2.1 as i64);
            let (a, b, c) = (y2 - y1, x1 - x2, x1 * y2 - y1 * x2);
            if a * p3.0 as i64 + b * p3.1 as i64 + c < 0 {
                (-a, -b, -c)
            } else {
                (a, b, c)
            }
        };
        let [p0, p1, p2] = tri;
        let edges = [
            misprint(p0, p1, p2),
            misprint(p0, p2, p1),
            misprint(p1, p2, p0),
        ];
        assert_eq!(scan_inclusive(tri, edges, |_, _| {}), 25);
        assert_eq!(fill_triangle_inclusive(tri, |_, _| {}), 15);
    }

    #[test]
    fn degenerate_triangles_produce_nothing() {
        assert_eq!(
            fill_triangle_inclusive([(0, 0), (2, 2), (4, 4)], |_, _| {}),
            0
        );
        assert_eq!(
            fill_triangle_inclusive([(1, 1), (1, 1), (1, 1)], |_, _| {}),
            0
        );
        let v = [Vec2::ZERO, Vec2::new(2.0, 2.0), Vec2::new(5.0, 5.0)];
        assert_eq!(
            fill_triangle(v, SamplePoint::PixelCenter, None, |_, _| {}),
            0
        );
        let nan = [Vec2::ZERO, Vec2::new(f32::NAN, 2.0), Vec2::new(5.0, 0.0)];
        assert!(TriangleSetup::new(nan, SamplePoint::PixelCenter).is_none());
        let far = [Vec2::ZERO, Vec2::new(1e9, 2.0), Vec2::new(5.0, 0.0)];
        assert!(TriangleSetup::new(far, SamplePoint::PixelCenter).is_none());
        let big = 1 << 30;
        assert_eq!(
            fill_triangle_inclusive([(0, 0), (big, 0), (0, 1)], |_, _| {}),
            0
        );
        assert_eq!(
            fill_triangle_inclusive([(i32::MIN, 0), (0, 0), (0, 1)], |_, _| {}),
            0
        );
        let huge = [[i64::MIN, 0], [0, 0], [0, 256]];
        assert!(TriangleSetup::from_fixed(huge, SamplePoint::PixelCenter).is_none());
        let quad = [Vec2::ZERO, Vec2::new(4.0, 0.0), Vec2::new(0.0, 4.0)];
        let t = TriangleSetup::new(quad, SamplePoint::PixelCenter).expect("valid");
        assert!(t.covers(0, 0) && t.covers(1, 1) && !t.covers(2, 1) && !t.covers(3, 3));
        assert!(!t.covers(i32::MAX, i32::MIN));
    }

    #[test]
    fn edges_sum_to_twice_the_area_and_vanish_at_vertices() {
        let v = [
            Vec2::new(1.25, 0.5),
            Vec2::new(9.0, 3.75),
            Vec2::new(2.5, 7.0),
        ];
        let t = TriangleSetup::new(v, SamplePoint::PixelCenter).unwrap();
        t.rasterize(None, |_, _, e| assert_eq!(e.iter().sum::<i64>(), t.area2()));
        let e = t.edges_at(4, 4);
        assert_eq!(e.iter().sum::<i64>(), t.area2());
    }

    /// Independent top-left classification of an edge `p → q` of a triangle whose third vertex
    /// is `r`, in the book's words (rows go down): a top edge is horizontal with the triangle
    /// below it; a left edge is non-horizontal with the triangle to its right.
    fn is_top_left(p: [i64; 2], q: [i64; 2], r: [i64; 2]) -> bool {
        if p[1] == q[1] {
            r[1] > p[1]
        } else {
            // x of the edge's line at r's row, compared with r.x (as fractions, exact).
            let (dy, dx) = (q[1] - p[1], q[0] - p[0]);
            let lhs = r[0] as i128 * dy as i128;
            let line = p[0] as i128 * dy as i128 + (r[1] - p[1]) as i128 * dx as i128;
            if dy > 0 {
                lhs > line
            } else {
                lhs < line
            }
        }
    }

    /// Independent coverage test of one sample against a fixed-point triangle, in i128.
    fn oracle_covers(v: [[i64; 2]; 3], s: [i64; 2]) -> bool {
        (0..3).all(|i| {
            let (p, q, r) = (v[i], v[(i + 1) % 3], v[(i + 2) % 3]);
            let side = |t: [i64; 2]| {
                (q[0] - p[0]) as i128 * (t[1] - p[1]) as i128
                    - (q[1] - p[1]) as i128 * (t[0] - p[0]) as i128
            };
            let (fs, fr) = (side(s), side(r));
            fs * fr.signum() > 0 || (fs == 0 && is_top_left(p, q, r))
        })
    }

    /// Crossing-number point-in-polygon on fixed-point vertices with the top-left rule on the
    /// boundary; `poly` counter-clockwise or clockwise, no sample on a vertex.
    fn oracle_in_polygon(poly: &[[i64; 2]], s: [i64; 2]) -> bool {
        let n = poly.len();
        let area: i128 = (0..n)
            .map(|i| {
                let (p, q) = (poly[i], poly[(i + 1) % n]);
                p[0] as i128 * q[1] as i128 - q[0] as i128 * p[1] as i128
            })
            .sum();
        let mut inside = false;
        for i in 0..n {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            let cross = (q[0] - p[0]) as i128 * (s[1] - p[1]) as i128
                - (q[1] - p[1]) as i128 * (s[0] - p[0]) as i128;
            let within = (s[0] - p[0]) * (s[0] - q[0]) <= 0 && (s[1] - p[1]) * (s[1] - q[1]) <= 0;
            if cross == 0 && within {
                // On the boundary: inward normal of p → q is (−dy, dx)·sign(area).
                let (nx, ny) = (
                    (p[1] - q[1]) as i128 * area.signum(),
                    (q[0] - p[0]) as i128 * area.signum(),
                );
                return nx > 0 || (nx == 0 && ny > 0);
            }
            if (p[1] > s[1]) != (q[1] > s[1]) {
                // x of the crossing > s.x ?
                let t = (s[1] - p[1]) as i128;
                let lhs = (s[0] - p[0]) as i128 * (q[1] - p[1]) as i128;
                let rhs = t * (q[0] - p[0]) as i128;
                if (q[1] > p[1] && rhs > lhs) || (q[1] < p[1] && rhs < lhs) {
                    inside = !inside;
                }
            }
        }
        inside
    }

    fn coverage(tris: &[[[i64; 2]; 3]]) -> HashMap<Pixel, u32> {
        let mut count = HashMap::new();
        for &t in tris {
            let s = TriangleSetup::from_fixed(t, SamplePoint::PixelCenter).expect("valid triangle");
            s.rasterize(None, |x, y, _| *count.entry((x, y)).or_insert(0) += 1);
        }
        count
    }

    fn center(x: i32, y: i32) -> [i64; 2] {
        [
            x as i64 * SUBPIXEL + SUBPIXEL / 2,
            y as i64 * SUBPIXEL + SUBPIXEL / 2,
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn single_triangle_matches_independent_edge_test(
            v in proptest::array::uniform3(proptest::array::uniform2(-2000i64..6000)),
            snap_half in proptest::array::uniform3(proptest::array::uniform2(any::<bool>())),
        ) {
            // Some coordinates land exactly on pixel-centre rows/columns to exercise ties.
            let mut v = v;
            for (p, h) in v.iter_mut().zip(snap_half) {
                for (c, h) in p.iter_mut().zip(h) {
                    if h { *c = c.div_euclid(SUBPIXEL) * SUBPIXEL + SUBPIXEL / 2; }
                }
            }
            let Some(t) = TriangleSetup::from_fixed(v, SamplePoint::PixelCenter) else {
                let [p0, p1, p2] = v;
                prop_assert_eq!((p1[0]-p0[0])*(p2[1]-p0[1]) - (p1[1]-p0[1])*(p2[0]-p0[0]), 0);
                return Ok(());
            };
            let mut got = HashSet::new();
            t.rasterize(None, |x, y, _| { got.insert((x, y)); });
            let mut expect = HashSet::new();
            for y in -10..30 {
                for x in -10..30 {
                    if oracle_covers(v, center(x, y)) { expect.insert((x, y)); }
                }
            }
            prop_assert_eq!(got, expect);
        }

        #[test]
        fn top_left_fan_covers_star_polygon_exactly_once(
            n in 5usize..12,
            jitter in proptest::collection::vec((0.0f64..0.8, 2.0f64..30.0), 12),
            c in proptest::array::uniform2(-2000i64..2000),
            c_on_center in any::<bool>(),
            reverse in any::<bool>(),
        ) {
            let mut c = c;
            if c_on_center { c = [c[0].div_euclid(SUBPIXEL) * SUBPIXEL + SUBPIXEL / 2, c[1].div_euclid(SUBPIXEL) * SUBPIXEL + SUBPIXEL / 2]; }
            // Outer vertices at odd fixed-point coordinates: never on a pixel centre.
            let mut ring: Vec<[i64; 2]> = (0..n).map(|i| {
                let (j, r) = jitter[i];
                let ang = (i as f64 + j) * std::f64::consts::TAU / n as f64;
                let x = c[0] + (r * ang.cos() * SUBPIXEL as f64) as i64;
                let y = c[1] + (r * ang.sin() * SUBPIXEL as f64) as i64;
                [x | 1, y | 1]
            }).collect();
            if reverse { ring.reverse(); }
            let tris: Vec<[[i64; 2]; 3]> = (0..n).map(|i| [c, ring[i], ring[(i + 1) % n]]).collect();
            let count = coverage(&tris);
            prop_assert!(count.values().all(|&k| k == 1), "duplicate pixel");
            let (cx, cy) = ((c[0] / SUBPIXEL) as i32, (c[1] / SUBPIXEL) as i32);
            let mut inside = 0;
            for y in cy - 32..=cy + 32 {
                for x in cx - 32..=cx + 32 {
                    let o = oracle_in_polygon(&ring, center(x, y));
                    inside += o as usize;
                    prop_assert_eq!(count.contains_key(&(x, y)), o, "pixel ({}, {})", x, y);
                }
            }
            prop_assert_eq!(count.len(), inside);
        }

        #[test]
        fn top_left_random_square_mesh_has_no_hole_or_duplicate(
            k in 1usize..6,
            cell in 2i64..9,
            jit in proptest::collection::vec(proptest::array::uniform2(-1.0f64..1.0), 49),
            half in proptest::collection::vec(any::<bool>(), 49),
            diag in proptest::collection::vec(any::<bool>(), 36),
            origin in proptest::array::uniform2(-50i32..50),
        ) {
            // (k+1)² vertices of a k×k grid on the square [ox, ox + k·cell]² (integer pixel
            // corners); interior vertices jittered by < cell/4 (some onto pixel centres),
            // boundary vertices slide along their side only.
            let o = [origin[0] as i64 * SUBPIXEL, origin[1] as i64 * SUBPIXEL];
            let idx = |i: usize, j: usize| j * (k + 1) + i;
            let mut pts = vec![[0i64; 2]; (k + 1) * (k + 1)];
            for j in 0..=k {
                for i in 0..=k {
                    let mut p = [o[0] + i as i64 * cell * SUBPIXEL, o[1] + j as i64 * cell * SUBPIXEL];
                    let m = idx(i, j);
                    for (ax, border) in [(0, i == 0 || i == k), (1, j == 0 || j == k)] {
                        if !border {
                            p[ax] += (jit[m][ax] * (cell * SUBPIXEL) as f64 / 4.2) as i64;
                            if half[m] { p[ax] = p[ax].div_euclid(SUBPIXEL) * SUBPIXEL + SUBPIXEL / 2; }
                        }
                    }
                    pts[m] = p;
                }
            }
            let orient = |t: [[i64; 2]; 3]| (t[1][0]-t[0][0])*(t[2][1]-t[0][1]) - (t[1][1]-t[0][1])*(t[2][0]-t[0][0]);
            let mut tris = Vec::new();
            for j in 0..k {
                for i in 0..k {
                    let (a, b, c, d) = (pts[idx(i, j)], pts[idx(i + 1, j)], pts[idx(i + 1, j + 1)], pts[idx(i, j + 1)]);
                    let first = [[a, b, c], [a, c, d]];
                    let second = [[a, b, d], [b, c, d]];
                    let pick = if diag[j * k + i] { [first, second] } else { [second, first] };
                    let split = pick.into_iter().find(|s| s.iter().all(|&t| orient(t) > 0));
                    prop_assert!(split.is_some(), "quad not convex");
                    tris.extend(split.unwrap_or(first));
                }
            }
            let count = coverage(&tris);
            prop_assert!(count.values().all(|&n| n == 1), "duplicate pixel");
            let n = (k as i64 * cell) as i32;
            let expect: HashSet<Pixel> = (0..n).flat_map(|y| (0..n).map(move |x| (origin[0] + x, origin[1] + y))).collect();
            prop_assert_eq!(count.keys().copied().collect::<HashSet<_>>(), expect);
        }
    }
}
