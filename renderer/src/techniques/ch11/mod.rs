//! Chapter 11, curves and surfaces, on the GPU: one file per technique. The curves, patches and
//! subdivision are evaluated on the CPU (`renderer::curves`); the GPU draws their results.
mod curves;
mod subdivision;
mod teapot;

pub use curves::{
    curve_scene, CurveParams, Strip, StripKind, BEZIER_COLOR, CATMULL_ROM_COLOR, CIRCLE_COLOR,
    CLAMPED_COLOR, UNIFORM_COLOR, WEIGHT_COLORS,
};
pub use subdivision::subdivided_cube;

use crate::technique::TechniqueInfo;

/// (k_a, k_d, k_s, p) of the ch. 11 surfaces.
pub(super) const SHINY: [f32; 4] = [0.12, 0.8, 0.45, 48.0];

/// The techniques of chapter 11, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[curves::INFO, teapot::INFO, subdivision::INFO];
