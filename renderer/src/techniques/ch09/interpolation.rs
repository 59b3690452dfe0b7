//! `interpolation` (9.6): an interleaved vertex buffer with two attributes (stride 6 floats,
//! locations 0 and 1) and the rasterizer interpolating color across the triangle; the pass and
//! pipeline are `triangle`'s ([`super::triangle::Flat`]).
use super::triangle::Flat;
use crate::error::Result;
use crate::technique::{Msaa, Setup, Technique, TechniqueInfo};
use crate::vk::VertexLayout;
use ash::vk;

/// 9.6's interleaved vertices: position then color.
pub const RGB_TRIANGLE: [[f32; 6]; 3] = [
    [-1.0, -1.0, 0.0, 1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0, 1.0, 0.0],
    [1.0, -1.0, 0.0, 0.0, 0.0, 1.0],
];

fn create_interpolation(setup: &Setup) -> Result<Box<dyn Technique>> {
    let layout = VertexLayout {
        stride: 24,
        attributes: vec![
            (0, vk::Format::R32G32B32_SFLOAT, 0),
            (1, vk::Format::R32G32B32_SFLOAT, 12),
        ],
    };
    Ok(Box::new(Flat::new(
        "interpolation",
        setup,
        ["ch09/interpolation.vert", "ch09/interpolation.frag"],
        layout,
        bytemuck::cast_slice(&RGB_TRIANGLE),
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "interpolation",
    section: "9.6",
    description:
        "RGB triangle: per-vertex colors from an interleaved buffer, interpolated by the rasterizer",
    params: &[],
    msaa: Msaa::Yes,
    features: &[],
    create: create_interpolation,
};
