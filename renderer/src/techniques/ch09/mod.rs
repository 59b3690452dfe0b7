//! Chapter 9, "Modern OpenGL: the beginning", as Vulkan: one file per technique.
mod draw_calls;
mod instancing;
mod interpolation;
mod knot_textured;
mod triangle;

pub use draw_calls::{
    calls_per_frame, layout as draw_calls_layout, Mode as DrawMode, Object as DrawObject,
};
pub use instancing::{instance_offset, instancing_camera, instancing_model, INSTANCES};
pub use interpolation::RGB_TRIANGLE;
pub use triangle::TRIANGLE;

use crate::technique::TechniqueInfo;

/// The techniques of chapter 9, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    draw_calls::INFO,
    triangle::INFO,
    interpolation::INFO,
    knot_textured::INFO,
    instancing::INFO,
];
