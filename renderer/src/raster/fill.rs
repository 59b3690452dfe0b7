//! Boundary and flood fill (§5.5) on a [`Canvas`].
//!
//! - *Boundary fill*: starting at a seed, paint every pixel reachable without crossing the
//!   border colour (pixels already of the fill colour also stop it, as in the book).
//! - *Flood fill*: paint the connected region of pixels that share the seed's colour.
//!
//! Two algorithms each: the span version (the book's `lineFill`: fill the maximal horizontal
//! span, then look for unfilled runs in the next row and in the parts of the previous row the
//! parent span did not cover) made iterative with an explicit stack, and the simple
//! neighbour-by-neighbour fill (the book's recursive `boundaryFill`, here iterative), kept as an
//! oracle. Both are 4- or 8-connected, and neither recurses, so regions of any size fill.
//!
//! A seed outside the canvas, a seed that is not fillable (on the border, or already of the
//! fill colour) and a flood fill whose fill colour equals the seed's colour all paint nothing
//! and return 0. Every function returns the number of pixels painted.
use super::{Canvas, Pixel};

/// Which neighbours are connected (§5.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Connectivity {
    /// `|x0 − x1| + |y0 − y1| ≤ 1`.
    #[default]
    Four,
    /// `|x0 − x1| ≤ 1` and `|y0 − y1| ≤ 1`.
    Eight,
}

/// Span boundary fill (the book's `lineFill` wrapper `boundaryFill`).
pub fn boundary_fill<T: Copy + PartialEq>(
    canvas: &mut Canvas<T>,
    seed: Pixel,
    connectivity: Connectivity,
    border: T,
    fill: T,
) -> usize {
    span_fill(
        canvas,
        seed,
        connectivity,
        |c| c != border && c != fill,
        fill,
    )
}

/// Span flood fill: replaces the seed's connected colour region by `fill`.
pub fn flood_fill<T: Copy + PartialEq>(
    canvas: &mut Canvas<T>,
    seed: Pixel,
    connectivity: Connectivity,
    fill: T,
) -> usize {
    match canvas.get(seed.0, seed.1) {
        Some(target) if target != fill => {
            span_fill(canvas, seed, connectivity, |c| c == target, fill)
        }
        _ => 0,
    }
}

/// Neighbour-by-neighbour boundary fill (the book's recursive `boundaryFill` with an explicit
/// stack): slow, but simple enough to serve as an oracle.
pub fn boundary_fill_simple<T: Copy + PartialEq>(
    canvas: &mut Canvas<T>,
    seed: Pixel,
    connectivity: Connectivity,
    border: T,
    fill: T,
) -> usize {
    simple_fill(
        canvas,
        seed,
        connectivity,
        |c| c != border && c != fill,
        fill,
    )
}

/// Neighbour-by-neighbour flood fill (oracle for [`flood_fill`]).
pub fn flood_fill_simple<T: Copy + PartialEq>(
    canvas: &mut Canvas<T>,
    seed: Pixel,
    connectivity: Connectivity,
    fill: T,
) -> usize {
    match canvas.get(seed.0, seed.1) {
        Some(target) if target != fill => {
            simple_fill(canvas, seed, connectivity, |c| c == target, fill)
        }
        _ => 0,
    }
}

/// A pending span search: pixel `(x, y)` starts an unfilled run, found while scanning from the
/// span `parent` (inclusive columns) of row `y − dir`.
struct Seed {
    x: usize,
    y: usize,
    down: bool,
    parent: Option<(usize, usize)>,
}

/// Span fill of the region where `inside` holds; `inside(fill)` must be false (the wrappers
/// guarantee it), so painted pixels are never revisited.
fn span_fill<T: Copy>(
    canvas: &mut Canvas<T>,
    seed: Pixel,
    connectivity: Connectivity,
    inside: impl Fn(T) -> bool,
    fill: T,
) -> usize {
    let (w, h) = (canvas.width() as usize, canvas.height() as usize);
    let Some(start) = canvas.index(seed.0, seed.1) else {
        return 0;
    };
    let data = canvas.data_mut();
    let ext = usize::from(connectivity == Connectivity::Eight);
    let is_inside = |data: &[T], i: usize| data.get(i).is_some_and(|&c| inside(c));
    let mut count = 0;
    // The book's wrapper lineFill(x, y, 1, x, x): going down, no parent span yet.
    let mut stack = vec![Seed {
        x: start % w,
        y: start / w,
        down: true,
        parent: None,
    }];
    while let Some(s) = stack.pop() {
        let row = s.y * w;
        if !is_inside(data, row + s.x) {
            continue; // filled meanwhile by another span
        }
        let (mut xl, mut xr) = (s.x, s.x);
        while xl > 0 && is_inside(data, row + xl - 1) {
            xl -= 1;
        }
        // ERRATUM (5.5): the right extension advances xr (the printed loop advances xl).
        while xr + 1 < w && is_inside(data, row + xr + 1) {
            xr += 1;
        }
        if let Some(span) = data.get_mut(row + xl..=row + xr) {
            span.fill(fill);
            count += span.len();
        }
        // Adjacent columns of the neighbour rows (one more each side when 8-connected).
        let (a, b) = (xl.saturating_sub(ext), (xr + ext).min(w - 1));
        let forward = if s.down { s.y + 1 } else { s.y.wrapping_sub(1) };
        let backward = if s.down { s.y.wrapping_sub(1) } else { s.y + 1 };
        for (ny, down, skip) in [(forward, s.down, None), (backward, !s.down, s.parent)] {
            if ny >= h {
                continue;
            }
            // In the row we came from, only the parts outside the parent span can be unfilled.
            let nrow = ny * w;
            let mut x = a;
            while x <= b {
                if let Some((pl, pr)) = skip {
                    if (pl..=pr).contains(&x) {
                        x = pr + 1;
                        continue;
                    }
                }
                if is_inside(data, nrow + x) {
                    stack.push(Seed {
                        x,
                        y: ny,
                        down,
                        parent: Some((xl, xr)),
                    });
                    while x <= b && is_inside(data, nrow + x) {
                        x += 1;
                    }
                } else {
                    x += 1;
                }
            }
        }
    }
    count
}

/// Pixel-by-pixel fill with an explicit stack.
fn simple_fill<T: Copy>(
    canvas: &mut Canvas<T>,
    seed: Pixel,
    connectivity: Connectivity,
    inside: impl Fn(T) -> bool,
    fill: T,
) -> usize {
    const FOUR: [(i32, i32); 4] = [(-1, 0), (1, 0), (0, -1), (0, 1)];
    const EIGHT: [(i32, i32); 8] = [
        (-1, 0),
        (1, 0),
        (0, -1),
        (0, 1),
        (-1, -1),
        (1, -1),
        (-1, 1),
        (1, 1),
    ];
    let neighbours: &[(i32, i32)] = match connectivity {
        Connectivity::Four => &FOUR,
        Connectivity::Eight => &EIGHT,
    };
    let mut count = 0;
    let mut stack = vec![seed];
    while let Some((x, y)) = stack.pop() {
        match canvas.get(x, y) {
            Some(c) if inside(c) => {
                canvas.set(x, y, fill);
                count += 1;
                for &(dx, dy) in neighbours {
                    if let (Some(nx), Some(ny)) = (x.checked_add(dx), y.checked_add(dy)) {
                        stack.push((nx, ny));
                    }
                }
            }
            _ => {}
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::VecDeque;

    /// Independent oracle: BFS over the region, returns the painted canvas and count.
    fn bfs<T: Copy + PartialEq>(
        c: &Canvas<T>,
        seed: Pixel,
        eight: bool,
        inside: impl Fn(T) -> bool,
        fill: T,
    ) -> (Canvas<T>, usize) {
        let mut out = c.clone();
        let mut seen = vec![false; c.data().len()];
        let mut q = VecDeque::new();
        if let Some(i) = c.index(seed.0, seed.1) {
            if inside(c.data()[i]) {
                seen[i] = true;
                q.push_back(seed);
            }
        }
        let mut n = 0;
        while let Some((x, y)) = q.pop_front() {
            out.set(x, y, fill);
            n += 1;
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if (dx, dy) == (0, 0) || (!eight && dx != 0 && dy != 0) {
                        continue;
                    }
                    if let Some(j) = c.index(x + dx, y + dy) {
                        if !seen[j] && inside(c.data()[j]) {
                            seen[j] = true;
                            q.push_back((x + dx, y + dy));
                        }
                    }
                }
            }
        }
        (out, n)
    }

    fn diamond() -> Canvas<u8> {
        let mut c = Canvas::new(10, 10, 0u8);
        for y in 0..10 {
            for x in 0..10 {
                if (x - 5i32).abs() + (y - 5i32).abs() == 4 {
                    c.set(x, y, 1);
                }
            }
        }
        c
    }

    #[test]
    fn fact10_four_connected_fill_of_diamond_stays_inside() {
        for span in [true, false] {
            let mut c = diamond();
            let n = if span {
                boundary_fill(&mut c, (5, 5), Connectivity::Four, 1, 2)
            } else {
                boundary_fill_simple(&mut c, (5, 5), Connectivity::Four, 1, 2)
            };
            assert_eq!(n, 25);
            for y in 0..10 {
                for x in 0..10 {
                    let d = (x - 5i32).abs() + (y - 5i32).abs();
                    let want = if d < 4 {
                        2
                    } else if d == 4 {
                        1
                    } else {
                        0
                    };
                    assert_eq!(c.get(x, y), Some(want), "({x}, {y})");
                }
            }
        }
        // An 8-connected fill leaks through the diagonal outline's gaps.
        let mut c = diamond();
        assert!(boundary_fill(&mut c, (5, 5), Connectivity::Eight, 1, 2) > 25);
    }

    #[test]
    fn seeds_that_cannot_fill_paint_nothing() {
        let mut c = diamond();
        let before = c.clone();
        assert_eq!(boundary_fill(&mut c, (-1, 3), Connectivity::Four, 1, 2), 0);
        assert_eq!(boundary_fill(&mut c, (10, 3), Connectivity::Four, 1, 2), 0);
        assert_eq!(boundary_fill(&mut c, (5, 1), Connectivity::Four, 1, 2), 0); // on the border
        assert_eq!(
            boundary_fill_simple(&mut c, (5, 1), Connectivity::Eight, 1, 2),
            0
        );
        assert_eq!(flood_fill(&mut c, (0, 0), Connectivity::Four, 0), 0); // same colour
        assert_eq!(flood_fill_simple(&mut c, (99, 0), Connectivity::Four, 3), 0);
        assert_eq!(c, before);
        let mut empty = Canvas::new(0, 0, 0u8);
        assert_eq!(flood_fill(&mut empty, (0, 0), Connectivity::Eight, 1), 0);
    }

    #[test]
    fn border_equal_to_fill_colour_terminates() {
        let mut c = diamond();
        assert_eq!(boundary_fill(&mut c, (5, 5), Connectivity::Four, 1, 1), 25);
    }

    #[test]
    fn serpentine_4096_maze_fills_without_stack_overflow() {
        // Walls on odd rows, each with one gap alternately at the right and the left end: one
        // corridor snaking through all 2048 open rows.
        const N: i32 = 4096;
        let mut c = Canvas::new(N as u32, N as u32, 0u8);
        for y in (1..N).step_by(2) {
            let gap = if y % 4 == 1 { N - 1 } else { 0 };
            if let Some(row) = c.row_mut(y) {
                row.fill(1);
                row[gap as usize] = 0;
            }
        }
        let n = boundary_fill(&mut c, (0, 0), Connectivity::Four, 1, 2);
        assert_eq!(n, (N as usize / 2) * N as usize + N as usize / 2); // rows + one gap per wall
                                                                       // Every non-wall pixel is painted, walls untouched.
        let walls = c.data().iter().filter(|&&v| v == 1).count();
        assert_eq!(walls + n, (N * N) as usize);
        assert!(c.data().iter().all(|&v| v != 0));
    }

    /// Random grids: walls (1) with density `p`%, a few pixels of colour 2, the rest 0.
    fn case() -> impl Strategy<Value = (Canvas<u8>, Pixel, bool)> {
        (1u32..40, 1u32..40, 10u8..55)
            .prop_flat_map(|(w, h, p)| {
                let cells =
                    proptest::collection::vec(0u8..100, (w * h) as usize).prop_map(move |v| {
                        let v = v.into_iter().map(|r| {
                            if r < p {
                                1
                            } else if r < p + 6 {
                                2
                            } else {
                                0
                            }
                        });
                        Canvas::from_vec(w, h, v.collect()).unwrap_or_else(|| Canvas::new(w, h, 0))
                    });
                (cells, -1..w as i32 + 1, -1..h as i32 + 1, any::<bool>())
            })
            .prop_map(|(c, x, y, e)| (c, (x, y), e))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        #[test]
        fn boundary_fill_matches_bfs((c, seed, eight) in case()) {
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            let (expect, n) = bfs(&c, seed, eight, |v| v != 1 && v != 9, 9);
            let mut span = c.clone();
            prop_assert_eq!(boundary_fill(&mut span, seed, conn, 1, 9), n);
            prop_assert_eq!(&span, &expect);
            let mut simple = c.clone();
            prop_assert_eq!(boundary_fill_simple(&mut simple, seed, conn, 1, 9), n);
            prop_assert_eq!(&simple, &expect);
        }

        #[test]
        fn flood_fill_matches_bfs((c, seed, eight) in case()) {
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            let Some(target) = c.get(seed.0, seed.1) else {
                let mut d = c.clone();
                prop_assert_eq!(flood_fill(&mut d, seed, conn, 7), 0);
                prop_assert_eq!(d, c);
                return Ok(());
            };
            let (expect, n) = bfs(&c, seed, eight, |v| v == target, 7);
            let mut span = c.clone();
            prop_assert_eq!(flood_fill(&mut span, seed, conn, 7), n);
            prop_assert_eq!(&span, &expect);
            let mut simple = c.clone();
            prop_assert_eq!(flood_fill_simple(&mut simple, seed, conn, 7), n);
            prop_assert_eq!(&simple, &expect);
        }
    }
}
