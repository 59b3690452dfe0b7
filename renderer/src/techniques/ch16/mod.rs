//! Chapter 16, special effects, on the GPU: one file per technique.
mod deferred;

pub use deferred::{
    deferred_camera, ground_albedo, ground_mesh, knot_model, GROUND_SPECULAR, GROUND_Y, LIGHT_SEED,
    TRANSPARENT_ALBEDO, TRANSPARENT_CENTER, TRANSPARENT_RADIUS, TRANSPARENT_SPECULAR,
};

use crate::technique::TechniqueInfo;

/// The techniques of chapter 16, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[deferred::INFO];
