//! Chapter 19, non-photorealistic rendering, on the GPU: one file per technique, each the
//! kit's mesh pass (one render pass, colour + depth, the knot of 9.9 or a `--set mesh=` OBJ)
//! with its own fragment shader over the GLSL twins of [`crate::lighting::npr`]
//! (shaders-glsl/common/npr.glsl) and, where the book samples one, a lookup texture built on
//! the CPU and uploaded. The book names no mesh for Figs. 19.1–19.2.
mod gooch;
mod outlines;
mod toon;
mod toon_ramp;
mod watercolor;

pub use toon_ramp::{toon_map, FOG as TOON_RAMP_FOG};
pub use watercolor::noise_map;

use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{float, Setup, TechniqueInfo};
use crate::techniques::kit::{book_knot, knot_camera, mesh_or_obj};
use glam::{Vec3, Vec4};

/// The light of every ch. 19 technique, in world space (z up): above and to the left of the
/// knot camera's eye, fixed to the world, so the knot shows every band and a shadow side.
pub const LIGHT_WORLD: Vec3 = Vec3::new(-2.0, 8.0, 5.0);

/// The background the NPR techniques clear to (a paper white, so the strokes read).
pub const PAPER: [f32; 4] = [0.96, 0.95, 0.92, 1.0];

/// The mesh, the camera and the light in eye space every ch. 19 technique uses.
pub(super) fn npr_scene(setup: &Setup) -> Result<(Mesh, Camera, Vec4)> {
    let mesh = mesh_or_obj(setup, book_knot)?;
    let camera = knot_camera();
    let light = camera.view() * LIGHT_WORLD.extend(1.0);
    Ok((mesh, camera, light))
}

/// The techniques of chapter 19, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    toon::INFO,
    toon_ramp::INFO,
    gooch::INFO,
    watercolor::INFO,
    outlines::INFO,
];
