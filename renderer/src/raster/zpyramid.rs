//! The z-pyramid of the hierarchical z-buffer (Greene, Kass, Miller 1993; §8.4).
//!
//! Level 0 is the depth buffer; each next level stores, per cell, the **maximum** (farthest)
//! depth of the 2×2 cells below it, halving each dimension, up to a single value: the
//! farthest depth of the whole buffer. With an odd size the last row or column of cells covers
//! only the cells that exist (the max of the available ones, i.e. no padding): every cell is
//! exactly the max of the level-0 pixels under it, which keeps the test conservative and tight.
//! NaN depths are stored as +∞ (never occluding).
//!
//! The visibility test of a screen rectangle with nearest depth `z` starts at the top (which
//! covers any rectangle with one cell), rejects a cell iff `z > cell max`, and descends only
//! into the children of surviving cells that the rectangle overlaps. A rejection proves that
//! every pixel of the rectangle under that cell stores a depth nearer than anything in the
//! primitive, so the primitive cannot pass the strict `<` depth test there.
use super::depth::DepthBuffer;
use super::PixelRect;

/// The outcome of a pyramid test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Occlusion {
    /// Every overlapped cell has max `< z`: the primitive is hidden. `level` is the finest
    /// level the proof needed (the top for a rectangle entirely off-screen).
    Hidden { level: usize },
    /// Some cell at `level` has max `≥ z`. At level 0 this is a pixel with stored depth
    /// `≥ z`; at a coarser level the test stopped there on request.
    Visible { level: usize },
}

#[derive(Clone, Debug, PartialEq)]
struct Level {
    width: usize,
    height: usize,
    data: Vec<f32>,
}

impl Level {
    fn at(&self, x: usize, y: usize) -> f32 {
        // Out of range cannot happen for indices the pyramid computes; +∞ is the safe answer.
        self.data
            .get(y * self.width + x)
            .copied()
            .unwrap_or(f32::INFINITY)
    }
}

/// A max pyramid over a `width × height` depth buffer.
#[derive(Clone, Debug, PartialEq)]
pub struct ZPyramid {
    levels: Vec<Level>,
}

impl ZPyramid {
    /// Builds the pyramid of row-major `depth`. `None` if a dimension is 0 or
    /// `depth.len() != width·height`.
    pub fn build(depth: &[f32], width: u32, height: u32) -> Option<Self> {
        let (w, h) = (width as usize, height as usize);
        if w == 0 || h == 0 || depth.len() != w * h {
            return None;
        }
        let base = Level {
            width: w,
            height: h,
            data: depth.iter().map(|&d| sanitize(d)).collect(),
        };
        let mut levels = vec![base];
        while let Some(below) = levels.last() {
            if below.width == 1 && below.height == 1 {
                break;
            }
            let (nw, nh) = (below.width.div_ceil(2), below.height.div_ceil(2));
            let data = (0..nh)
                .flat_map(|y| (0..nw).map(move |x| reduce(below, x, y)))
                .collect();
            levels.push(Level {
                width: nw,
                height: nh,
                data,
            });
        }
        Some(Self { levels })
    }

    /// The pyramid of a rasterizer's depth buffer (decoded to `f32`).
    pub fn from_depth_buffer(depth: &DepthBuffer) -> Option<Self> {
        Self::build(&depth.to_f32(), depth.width(), depth.height())
    }

    /// Number of levels, level 0 included (`1 + ⌈log₂ max(w, h)⌉`).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// `(width, height, values)` of level `k`, `None` beyond the top.
    pub fn level(&self, k: usize) -> Option<(u32, u32, &[f32])> {
        self.levels
            .get(k)
            .map(|l| (l.width as u32, l.height as u32, l.data.as_slice()))
    }

    /// The single top value: the farthest depth in the buffer.
    pub fn top(&self) -> f32 {
        self.levels.last().map_or(f32::INFINITY, |l| l.at(0, 0))
    }

    /// Copies `rect` of the (changed) depth buffer into level 0 and propagates it up. Returns
    /// false, changing nothing, if `depth` does not have the pyramid's size.
    pub fn update(&mut self, depth: &[f32], rect: PixelRect) -> bool {
        let Some(base) = self.levels.first_mut() else {
            return false;
        };
        if depth.len() != base.width * base.height {
            return false;
        }
        let r = rect.intersect(&PixelRect::of_size(base.width as u32, base.height as u32));
        if r.is_empty() {
            return true;
        }
        let (mut x0, mut y0, mut x1, mut y1) = (
            r.x0 as usize,
            r.y0 as usize,
            r.x1 as usize - 1,
            r.y1 as usize - 1,
        );
        for y in y0..=y1 {
            let row = y * base.width;
            for x in x0..=x1 {
                if let (Some(dst), Some(&src)) = (base.data.get_mut(row + x), depth.get(row + x)) {
                    *dst = sanitize(src);
                }
            }
        }
        for k in 1..self.levels.len() {
            (x0, y0, x1, y1) = (x0 / 2, y0 / 2, x1 / 2, y1 / 2);
            let (below, above) = self.levels.split_at_mut(k);
            let (Some(below), Some(level)) = (below.last(), above.first_mut()) else {
                break;
            };
            for y in y0..=y1.min(level.height - 1) {
                for x in x0..=x1.min(level.width - 1) {
                    let v = reduce(below, x, y);
                    if let Some(c) = level.data.get_mut(y * level.width + x) {
                        *c = v;
                    }
                }
            }
        }
        true
    }

    /// Full test of a primitive whose screen bounding rectangle is `rect` (level-0 pixels,
    /// half-open) and whose nearest depth is `z_min`. A NaN `z_min` is never hidden.
    pub fn test(&self, rect: PixelRect, z_min: f32) -> Occlusion {
        self.test_to_level(rect, z_min, 0)
    }

    /// Whether [`Self::test`] proves the primitive hidden.
    pub fn is_hidden(&self, rect: PixelRect, z_min: f32) -> bool {
        matches!(self.test(rect, z_min), Occlusion::Hidden { .. })
    }

    /// As [`Self::test`], but stops descending at level `finest` (clamped to the top): a cell
    /// surviving there answers `Visible { level: finest }`.
    pub fn test_to_level(&self, rect: PixelRect, z_min: f32, finest: usize) -> Occlusion {
        let top = self.levels.len().saturating_sub(1);
        let finest = finest.min(top);
        let Some(base) = self.levels.first() else {
            return Occlusion::Hidden { level: 0 };
        };
        let r = rect.intersect(&PixelRect::of_size(base.width as u32, base.height as u32));
        if r.is_empty() {
            return Occlusion::Hidden { level: top };
        }
        if z_min.is_nan() {
            return Occlusion::Visible { level: top };
        }
        let (x0, y0, x1, y1) = (
            r.x0 as usize,
            r.y0 as usize,
            r.x1 as usize - 1,
            r.y1 as usize - 1,
        );
        let mut stack = vec![(top, 0usize, 0usize)];
        let mut finest_seen = top;
        while let Some((k, cx, cy)) = stack.pop() {
            finest_seen = finest_seen.min(k);
            let Some(level) = self.levels.get(k) else {
                continue;
            };
            // ERRATUM (8.4): hidden iff the min depth is greater than the cell's max (one
            // sentence of the text states it reversed).
            if z_min > level.at(cx, cy) {
                continue;
            }
            if k == finest {
                return Occlusion::Visible { level: k };
            }
            let c = k - 1;
            let Some(child) = self.levels.get(c) else {
                continue;
            };
            // Children of (cx, cy) that the rectangle overlaps at level c.
            let (lx, hx) = (
                (2 * cx).max(x0 >> c),
                (2 * cx + 1).min(x1 >> c).min(child.width - 1),
            );
            let (ly, hy) = (
                (2 * cy).max(y0 >> c),
                (2 * cy + 1).min(y1 >> c).min(child.height - 1),
            );
            for ny in ly..=hy {
                for nx in lx..=hx {
                    stack.push((c, nx, ny));
                }
            }
        }
        Occlusion::Hidden { level: finest_seen }
    }
}

fn sanitize(d: f32) -> f32 {
    if d.is_nan() {
        f32::INFINITY
    } else {
        d
    }
}

/// Max of the (up to 2×2) cells of `below` under cell `(x, y)` of the next level.
fn reduce(below: &Level, x: usize, y: usize) -> f32 {
    let mut m = f32::NEG_INFINITY;
    for j in 2 * y..(2 * y + 2).min(below.height) {
        for i in 2 * x..(2 * x + 2).min(below.width) {
            m = m.max(below.at(i, j));
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const FACT36: [f32; 16] = [
        0.1, 0.2, 0.5, 0.5, //
        0.3, 0.4, 0.5, 0.6, //
        0.9, 0.9, 0.2, 0.2, //
        0.9, 0.8, 0.2, 0.3,
    ];

    #[test]
    fn fact36_levels_are_2x2_maxima() {
        let p = ZPyramid::build(&FACT36, 4, 4).unwrap();
        assert_eq!(p.level_count(), 3);
        assert_eq!(p.level(0), Some((4, 4, &FACT36[..])));
        assert_eq!(p.level(1), Some((2, 2, &[0.4, 0.6, 0.9, 0.3][..])));
        assert_eq!(p.level(2), Some((1, 1, &[0.9][..])));
        assert_eq!(p.top(), 0.9);
        assert!(p.level(3).is_none());
    }

    #[test]
    fn fact36_rejections_at_top_and_level_1() {
        let p = ZPyramid::build(&FACT36, 4, 4).unwrap();
        let all = PixelRect::new(0, 0, 4, 4);
        assert_eq!(p.test(all, 0.95), Occlusion::Hidden { level: 2 });
        // Top-left quadrant at 0.5: survives the top (0.5 ≤ 0.9), rejected at level 1
        // (0.5 > 0.4).
        let quadrant = PixelRect::new(0, 0, 2, 2);
        assert_eq!(
            p.test_to_level(quadrant, 0.5, 2),
            Occlusion::Visible { level: 2 }
        );
        assert_eq!(p.test(quadrant, 0.5), Occlusion::Hidden { level: 1 });
        // The top-right quadrant's max is 0.6: not hidden at 0.5 (pixels (2,0), (3,0) hold 0.5,
        // pixel (3,1) holds 0.6).
        assert_eq!(
            p.test(PixelRect::new(2, 0, 4, 2), 0.5),
            Occlusion::Visible { level: 0 }
        );
    }

    #[test]
    fn odd_sizes_nan_and_degenerate_input() {
        let d: Vec<f32> = (0..15).map(|i| i as f32 / 15.0).collect();
        let p = ZPyramid::build(&d, 3, 5).unwrap();
        let dims: Vec<(u32, u32)> = (0..p.level_count())
            .filter_map(|k| p.level(k))
            .map(|(w, h, _)| (w, h))
            .collect();
        assert_eq!(dims, vec![(3, 5), (2, 3), (1, 2), (1, 1)]);
        assert_eq!(
            p.level(1).unwrap().2,
            &[
                4.0 / 15.0,
                5.0 / 15.0,
                10.0 / 15.0,
                11.0 / 15.0,
                13.0 / 15.0,
                14.0 / 15.0
            ]
        );
        assert!(ZPyramid::build(&d, 4, 4).is_none());
        assert!(ZPyramid::build(&[], 0, 0).is_none());
        let p = ZPyramid::build(&[0.1, f32::NAN], 2, 1).unwrap();
        assert_eq!(p.top(), f32::INFINITY);
        assert!(!p.is_hidden(PixelRect::new(1, 0, 2, 1), 0.99));
        assert!(p.is_hidden(PixelRect::new(0, 0, 1, 1), 0.2));
        assert!(!p.is_hidden(PixelRect::new(0, 0, 1, 1), f32::NAN));
        assert_eq!(
            p.test(PixelRect::new(5, 5, 9, 9), 0.0),
            Occlusion::Hidden { level: 1 }
        );
        assert_eq!(
            p.test(PixelRect::new(0, 0, 0, 1), 0.0),
            Occlusion::Hidden { level: 1 }
        );
        let single = ZPyramid::build(&[0.5], 1, 1).unwrap();
        assert_eq!(single.level_count(), 1);
        assert_eq!(
            single.test(PixelRect::new(0, 0, 1, 1), 0.6),
            Occlusion::Hidden { level: 0 }
        );
    }

    #[test]
    fn pyramid_of_rasterizer_depth_buffer() {
        let mut b = DepthBuffer::new(4, 4, super::super::DepthFormat::Float32);
        for (i, &z) in FACT36.iter().enumerate() {
            b.test_and_set(i as u32 % 4, i as u32 / 4, z);
        }
        assert_eq!(
            ZPyramid::from_depth_buffer(&b),
            ZPyramid::build(&FACT36, 4, 4)
        );
    }

    fn buffer() -> impl Strategy<Value = (u32, u32, Vec<f32>)> {
        (1u32..24, 1u32..24).prop_flat_map(|(w, h)| {
            let v = prop_oneof![(0u8..8).prop_map(|k| k as f32 / 8.0), 0.0f32..1.0];
            (
                Just(w),
                Just(h),
                proptest::collection::vec(v, (w * h) as usize),
            )
        })
    }

    fn rect() -> impl Strategy<Value = PixelRect> {
        (-4i32..26, -4i32..26, 0i32..20, 0i32..20)
            .prop_map(|(x, y, w, h)| PixelRect::new(x, y, x + w, y + h))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        #[test]
        fn levels_are_block_maxima((w, h, d) in buffer()) {
            let p = ZPyramid::build(&d, w, h).unwrap();
            let max = d.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            prop_assert_eq!(p.top(), max);
            for k in 0..p.level_count() {
                let (lw, lh, v) = p.level(k).unwrap();
                prop_assert_eq!((lw, lh), (w.div_ceil(1 << k), h.div_ceil(1 << k)));
                for cy in 0..lh {
                    for cx in 0..lw {
                        let mut m = f32::NEG_INFINITY;
                        for y in (cy << k)..((cy + 1) << k).min(h) {
                            for x in (cx << k)..((cx + 1) << k).min(w) {
                                m = m.max(d[(y * w + x) as usize]);
                            }
                        }
                        prop_assert_eq!(v[(cy * lw + cx) as usize], m);
                    }
                }
            }
        }

        #[test]
        fn test_is_conservative_and_exact_at_level_0((w, h, d) in buffer(), r in rect(), z in 0.0f32..1.1, stop in 0usize..6) {
            let p = ZPyramid::build(&d, w, h).unwrap();
            // Brute force over the rectangle's on-screen pixels.
            let (mut visible, mut not_nearer) = (false, false);
            for y in r.y0.max(0)..r.y1.min(h as i32) {
                for x in r.x0.max(0)..r.x1.min(w as i32) {
                    let s = d[(y as u32 * w + x as u32) as usize];
                    visible |= z < s; // the fragment would pass the strict depth test
                    not_nearer |= s >= z;
                }
            }
            let full_hidden = p.is_hidden(r, z);
            prop_assert!(!(full_hidden && visible), "rejected a visible box");
            prop_assert_eq!(p.test(r, z) == Occlusion::Visible { level: 0 }, not_nearer);
            // Stopping early never hides more than the full test.
            let early_hidden = matches!(p.test_to_level(r, z, stop), Occlusion::Hidden { .. });
            prop_assert!(!early_hidden || full_hidden);
        }

        #[test]
        fn update_equals_rebuild((w, h, d) in buffer(), r in rect(), v in 0.0f32..1.0) {
            let mut p = ZPyramid::build(&d, w, h).unwrap();
            let mut d2 = d.clone();
            for y in r.y0.max(0)..r.y1.min(h as i32) {
                for x in r.x0.max(0)..r.x1.min(w as i32) {
                    d2[(y as u32 * w + x as u32) as usize] = v;
                }
            }
            prop_assert!(p.update(&d2, r));
            prop_assert_eq!(Some(p), ZPyramid::build(&d2, w, h));
        }
    }
}
