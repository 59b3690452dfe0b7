//! Geometric algorithms in 2D (book chapter 3, §3.1–3.15): lines and half-planes, classification
//! of points, circles and boxes, areas, intersections, distances, convexity, point in polygon,
//! segment clipping (Cyrus–Beck, Liang–Barsky), polygon clipping (Sutherland–Hodgman) and
//! barycentric coordinates.
//!
//! Conventions are the book's: a line is `(p, n) + d = 0` and its positive half-plane is
//! `(p, n) + d > 0`; y points up, so a counter-clockwise polygon has positive signed area.
//! Every function returns an explicit value (`Option`, an enum, an empty list or a documented
//! number) for degenerate input; none panics.
//!
//! Tolerances: [`EPS`] is the default, used by the plain functions; the `*_eps` variants take it
//! as a parameter.
//!
//! Errata corrected (each marked `// ERRATUM (section)` at the fix):
//! - §3.7 [`intersect_segments`]: collinear segments overlap iff `max(a1, a2) ≤ min(b1, b2)` on
//!   intervals ordered `a ≤ b` (the code compares `min(a)`, and never orders the intervals).
//! - §3.9 [`closest_point_on_segment`]: the garbled snippet is replaced by
//!   `t = clamp((p − a, b − a)/|b − a|², 0, 1)`.
//! - §3.12 [`clip_segment_convex`] / [`clip_segment_box`]: with outer normals a segment parallel
//!   to an edge is outside iff `(n, a − p_i) > 0`; the text has the sign reversed.
//! - §3.13 [`clip_polygon_by_line`]: the snippet never evaluates `fCur` nor advances
//!   `prev`/`fPrev` (and takes `vec3*`); here each vertex is evaluated once and carried on.
//! - §3.15 [`barycentric`]: the printed `v` has its sign flipped; the correct one is
//!   `v = ((p − C, b)(a, a) − (p − C, a)(a, b))/d`, and the inside test is `u + v ≤ 1` (not
//!   "y + v").
//!
//! Choice made where the book disagrees with itself: §3.4 `classifyBox` says `f(p_n) ≥ 0` in
//! the text but `> 0` in the code. [`Line2::classify_box`] uses the closed tests `f(p_n) ≥ 0` →
//! positive and `f(p_{−n}) ≤ 0` → negative, so a box touching the line counts as lying on its
//! side, exactly like a tangent circle in `classifyCircle` (testable fact 17).

mod barycentric;
mod clip;
mod line;
mod polygon;
mod segment;

#[cfg(test)]
mod props;

pub use barycentric::{barycentric, barycentric_eps, Barycentric};
pub use clip::{
    clip_polygon_by_convex, clip_polygon_by_convex_split, clip_polygon_by_convex_split_eps,
    clip_polygon_by_line, clip_polygon_by_line_split, clip_polygon_by_line_split_eps,
    clip_segment_box, clip_segment_box_eps, clip_segment_convex, clip_segment_convex_eps,
    split_bridged, split_bridged_eps, ClippedSegment,
};
pub use line::{intersect_lines, intersect_lines_eps, Aabb2, Line2, LineIntersection, Side};
pub use polygon::{
    is_convex, is_convex_eps, point_in_polygon, polygon_area, polygon_signed_area, triangle_area,
    triangle_area_heron, triangle_signed_area,
};
pub use segment::{
    closest_point_on_segment, intersect_segments, intersect_segments_eps, SegmentClosest,
    SegmentIntersection,
};

/// Default tolerance: an absolute distance in the units of the coordinates (and, where a test
/// is about an angle, the sine of that angle). 1e-5 suits `f32` coordinates of magnitude up to
/// about 100; scale it with your data (use the `*_eps` variants) otherwise.
pub const EPS: f32 = 1e-5;
