//! Chapter 16's special effects on the CPU: the equations the GPU techniques of
//! `techniques::ch16` evaluate in their shaders, in f64, as the independent references their
//! checks compare against (the `effects-check` kernel runs the shaders' own GLSL functions on
//! the same inputs).
//!
//! Conventions (but `ssao`, `dof` and `rsm`, which work in eye or world space: y up, the eye looking down −z):
//! the book's, z up (its `v.z` is the height above the horizon), right-handed,
//! vectors to the eye and to the light point away from the surface.
pub mod bump;
pub mod dof;
pub mod fog;
pub mod mirror;
pub mod parallax;
pub mod particles;
pub mod refraction;
pub mod rsm;
pub mod sky;
pub mod ssao;
pub mod tonemap;

use glam::DVec3;

/// Unit vector of `v`, or zero for a zero vector (GLSL's normalize is undefined there).
pub fn unit(v: DVec3) -> DVec3 {
    v.try_normalize().unwrap_or(DVec3::ZERO)
}
