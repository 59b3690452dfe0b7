//! ashlar's renderer: an explicit Vulkan renderer (on `ash`) implementing the techniques of
//! Boreskov & Shikin, *Computer Graphics: From Pixels to Programmable Graphics Hardware*.
//!
//! Layers point down only: `techniques` → `vk`, `mesh`, `texture`, `scene`; `vk` knows nothing
//! of techniques. `capture` and `bench` are the two drivers users run.

// Links the system's glslang/SPIRV-Tools static libraries (see renderer/glslang-link).
extern crate glslang_link;

pub mod animation;
pub mod batch;
pub mod bench;
pub mod capture;
pub mod color;
pub mod compare;
pub mod compute;
pub mod curves;
pub mod effects;
pub mod error;
pub mod files;
pub mod frames;
pub mod geometry;
pub mod gpgpu;
pub mod imgproc;
pub mod kernel;
pub mod lighting;
pub mod math;
pub mod mesh;
pub mod present;
pub mod procedural;
pub mod raster;
pub mod scene;
pub mod spatial;
pub mod technique;
pub mod techniques;
pub mod texture;
pub mod util;
pub mod visibility;
pub mod vk;

pub use error::{Error, Result};
