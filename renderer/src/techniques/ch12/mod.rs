//! Chapter 12, animation, on the GPU: one file per technique. Key frames, skeletons and camera
//! paths are evaluated on the CPU (`renderer::animation`); only their results reach the GPU.
mod morph;
mod path_camera;
mod skinning;

pub use morph::{gpu_morphed_positions, morph_model, SHAPES as MORPH_SHAPES};
pub use path_camera::{camera_path, path_scene, CameraRig, PathAim};
pub use skinning::{
    gpu_skinned_positions, joint_matrices, skinning_model, MAX_JOINTS, WAVE_PERIOD,
};

use crate::error::Error;
use crate::technique::TechniqueInfo;

pub(super) fn model_err(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Model(format!("{what}: {e}"))
}

/// The techniques of chapter 12, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[morph::INFO, skinning::INFO, path_camera::INFO];
