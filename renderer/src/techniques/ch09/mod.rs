//! Chapter 9, "Modern OpenGL: the beginning", as Vulkan: one file per technique.
mod interpolation;
mod knot_textured;
mod triangle;

pub use interpolation::RGB_TRIANGLE;
pub use triangle::TRIANGLE;

use crate::technique::TechniqueInfo;

/// The techniques of chapter 9, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] =
    &[triangle::INFO, interpolation::INFO, knot_textured::INFO];
