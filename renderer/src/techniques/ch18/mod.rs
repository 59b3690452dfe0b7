//! Chapter 18, procedural texturing and modelling, on the GPU: one file per technique over
//! the CPU references of [`crate::procedural`].
mod cellular;
mod clouds;
mod fractal;
mod lsystem;
mod mountains;
mod noise;
mod solid;
mod water;

pub use fractal::{palette, DEFAULT_JULIA_C};
pub use lsystem::lsystem_segments;
pub use mountains::terrain_mesh;
pub use solid::VOLUME_PERIOD;

/// The background of the lit ch. 18 techniques.
pub const PAPER_GREY: [f32; 4] = [0.9, 0.9, 0.88, 1.0];

use crate::error::Result;
use crate::procedural::cellular::Cellular;
use crate::procedural::noise::Perlin;
use crate::technique::{float, Frame, Setup, TechniqueInfo};
use crate::vk::Buffer;
use ash::vk;

/// The storage buffers of shaders-glsl/ch18/tables.glsl: Perlin's tables and the feature
/// points of a `cells`² cellular texture (seeded by the tables' first word, so one seed fixes
/// both).
pub(super) struct ProceduralBuffers {
    pub tables: Buffer,
    pub points: Buffer,
}

pub(super) fn procedural_buffers(
    setup: &Setup,
    name: &str,
    perlin: &Perlin,
    cells: u32,
) -> Result<ProceduralBuffers> {
    let bytes = |w: Vec<u32>| -> Vec<u8> { w.into_iter().flat_map(u32::to_le_bytes).collect() };
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let tables = Buffer::with_data(
        setup.ctx,
        &bytes(perlin.table_words()),
        storage,
        &format!("{name}.noise-tables"),
    )?;
    let points = Buffer::with_data(
        setup.ctx,
        &bytes(Cellular::new(cells, perlin.perm[0] as u64).buffer_words()),
        storage,
        &format!("{name}.cell-points"),
    )?;
    Ok(ProceduralBuffers { tables, points })
}

/// The push constants of the full-screen ch. 18 passes: time, window width and height.
pub(super) fn time_push(frame: &Frame) -> [f32; 4] {
    let e = frame.extent;
    [frame.time, e.width as f32, e.height as f32, 0.0]
}

/// The techniques of chapter 18, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    fractal::MANDELBROT,
    fractal::JULIA,
    mountains::INFO,
    lsystem::INFO,
    noise::INFO,
    solid::MARBLE,
    solid::WOOD,
    solid::EROSION,
    clouds::INFO,
    water::INFO,
    cellular::CELLULAR,
    cellular::ORGANIC,
];
