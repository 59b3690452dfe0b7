//! Visibility in the plan of a 2.5D level (8.6, 8.7; 8.1.4): cells and portals with frustum
//! narrowing through portals, a potentially-visible set from anti-penumbrae, and occluder
//! selection with fusion. Levels are walls in the xy-plane extruded upwards (the Doom model of
//! 8.5.2), so visibility from a level camera is a 2D problem: a view frustum with vertical side
//! planes is a wedge in the plan.
pub mod occluders;
pub mod portals;
pub mod pvs;

use glam::Vec2;

/// z of the 2D cross product: > 0 when `b` is counter-clockwise of `a`.
pub fn cross(a: Vec2, b: Vec2) -> f32 {
    a.x * b.y - a.y * b.x
}

/// The part of segment `[a, b]` where `f(p) ≥ 0` for the affine function `f` (a half-plane),
/// `None` if nothing is left.
pub fn clip_segment(a: Vec2, b: Vec2, f: impl Fn(Vec2) -> f32) -> Option<(Vec2, Vec2)> {
    let (fa, fb) = (f(a), f(b));
    match (fa >= 0.0, fb >= 0.0) {
        (true, true) => Some((a, b)),
        (false, false) => None,
        (true, false) => Some((a, a + (b - a) * (fa / (fa - fb)))),
        (false, true) => Some((a + (b - a) * (fa / (fa - fb)), b)),
    }
}
