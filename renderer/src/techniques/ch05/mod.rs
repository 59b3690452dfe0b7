//! Chapter 5, "Raster algorithms": the GPU's rasterization next to ashlar's CPU algorithms.
mod raster_lines;

pub use raster_lines::{cpu_raster, scaled, Primitive, Shape, SCENE, SCENE_GRID};

use crate::technique::TechniqueInfo;

/// The techniques of chapter 5.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[raster_lines::INFO];
