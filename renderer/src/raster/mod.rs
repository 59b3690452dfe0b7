//! Raster algorithms (book chapter 5) and the CPU side of hidden-surface removal (chapter 8):
//!
//! - [`line`]: Bresenham's midpoint line, 8- and 4-connected (§5.1–5.2);
//! - [`circle`]: the midpoint circle, integer with second-order deltas and float (§5.3);
//! - [`triangle`]: edge-function triangle filling, the book's inclusive test and the top-left
//!   rule on fixed-point vertices (§5.4);
//! - [`canvas`] and [`fill`]: a 2D pixel grid and boundary / flood fill, simple and span
//!   ("lineFill") versions, 4- and 8-connected (§5.5);
//! - [`depth`]: z-buffer storage formats and the strict `<` depth rule (§8.3);
//! - [`clip`] and [`reference`]: a CPU reference rasterizer with Vulkan conventions (clip
//!   space in, perspective-correct attributes, z-buffer), the oracle for GPU tests;
//! - [`zpyramid`]: the hierarchical z-buffer's max pyramid and its conservative box test (§8.4).
//! - [`tessellator`]: the fixed-function tessellator's counting rules (§14.6).
//!
//! Pixel `(x, y)` is column x, row y; rows go down (Vulkan framebuffer convention), so "top"
//! means smaller y. Every function returns an explicit value for degenerate input (an empty
//! list, a zero count, `None`, or a documented enum variant); none panics.
//!
//! Errata corrected (each marked `// ERRATUM (section)` at the fix):
//! - §5.2 float Bresenham: the update on a y-step is `d += 2k − 2`, not `2k + 2` (the integer
//!   version implemented here uses `d2 = 2(dy − dx)`).
//! - §5.2 `drawLine4`: on a y-step the decision variable changes by `−2dx`, on an x-step by
//!   `+2dy` (the printed code reuses `d2 = 2(dy − dx)` and ends (0,0)→(8,3) at (7,4)).
//! - §5.4 `buildPlane`: `c = p1.y·p2.x − p1.x·p2.y` (the printed sign is wrong; the name
//!   `buildEquation` and index `c[2]` for `c[0]` are typos).
//! - §5.5 `lineFill`: the right extension advances `xr`, not `xl`.
//! - §8.4: a primitive is hidden by a pyramid cell iff its min depth `>` the cell's max (one
//!   sentence in the text states it reversed).

pub mod canvas;
pub mod circle;
pub mod clip;
pub mod depth;
pub mod fill;
pub mod line;
pub mod raycast;
pub mod reference;
pub mod tessellator;
pub mod triangle;
pub mod zpyramid;

pub use canvas::Canvas;
pub use circle::{circle, circle_octant, circle_octant_float, circle_points_each};
pub use clip::Vertex;
pub use depth::{DepthBuffer, DepthFormat};
pub use fill::{boundary_fill, boundary_fill_simple, flood_fill, flood_fill_simple, Connectivity};
pub use line::{line4, line4_each, line8, line8_each};
pub use reference::{CullMode, DrawStats, Fragment, FrontFace, Rasterizer};
pub use triangle::{fill_triangle, fill_triangle_inclusive, SamplePoint, TriangleSetup};
pub use zpyramid::{Occlusion, ZPyramid};

/// A pixel `(x, y)`: column, row.
pub type Pixel = (i32, i32);

/// A half-open pixel rectangle `[x0, x1) × [y0, y1)`; empty when `x1 ≤ x0` or `y1 ≤ y0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl PixelRect {
    pub const fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        Self { x0, y0, x1, y1 }
    }

    /// `[0, width) × [0, height)`, saturating at `i32::MAX`.
    pub fn of_size(width: u32, height: u32) -> Self {
        let w = i32::try_from(width).unwrap_or(i32::MAX);
        let h = i32::try_from(height).unwrap_or(i32::MAX);
        Self::new(0, 0, w, h)
    }

    pub fn is_empty(&self) -> bool {
        self.x1 <= self.x0 || self.y1 <= self.y0
    }

    /// The common part (possibly empty).
    pub fn intersect(&self, other: &PixelRect) -> PixelRect {
        PixelRect::new(
            self.x0.max(other.x0),
            self.y0.max(other.y0),
            self.x1.min(other.x1),
            self.y1.min(other.y1),
        )
    }

    pub fn contains(&self, x: i32, y: i32) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }
}
