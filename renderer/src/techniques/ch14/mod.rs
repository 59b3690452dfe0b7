//! Chapter 14, "Advanced OpenGL", the programmable stages past vertex and fragment shaders, as
//! Vulkan: geometry shaders (14.2), transform feedback (14.3), multiple render targets (14.4), uniform blocks (14.5) and tessellation (14.6). Each technique is a worked example of one stage, with a
//! numerical check of what the stage computed against a CPU evaluation of the same equations.
mod bezier_patch;
mod billboards;
mod contour_fins;
mod curved_triangles;
mod gs_passthrough;
mod mrt;
mod particles;
mod particles_compute;
mod phong_tessellation;
mod pn_triangles;
mod sun_quads;
mod teapot_gpu;
mod tessellation;
mod uniform_blocks;

pub use bezier_patch::{bezier_camera, bezier_mvp, capture_bezier, TessPoint, BEZIER_CONTROL};
pub use billboards::{billboard_quads, sprite_mvp, BILLBOARDS, BILLBOARD_EYE};
pub use contour_fins::{
    capture_fins, contour_points, contour_points_of, fins_mv, FinRecord, FIN_EPS,
};
pub use curved_triangles::{capture_curved, curved_mesh, Curved, CurvedPoint, CURVED_SHAPES};
pub use mrt::{mrt_light, MRT_BASE, MRT_KA_KD};
pub use particles::{
    initial_particles, particle_step, simulate_cpu, simulate_gpu, steps_at, ParticleKind,
    PARTICLES, PARTICLE_DT,
};
pub use sun_quads::{sun_direction, sun_quads};
pub use teapot_gpu::{
    adaptive_levels, capture_teapot, teapot_control_points, teapot_gpu_mvp, TeapotPoint,
};
pub use tessellation::TESS_TRIANGLE;
pub use uniform_blocks::{UNIFORM_BLOCK_PROGRAMS, UNIFORM_BLOCK_READERS};

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::technique::TechniqueInfo;
use crate::vk::sync::{global_barrier, Access};
use crate::vk::{
    Buffer, BufferDesc, Context, GraphicsPipelineDesc, MemoryLocation, Pipeline, RenderPass,
    RenderPassDesc,
};
use ash::vk;

/// The techniques of chapter 14, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    gs_passthrough::INFO,
    billboards::BILLBOARDS_INFO,
    sun_quads::SUN_QUADS_INFO,
    contour_fins::INFO,
    particles::XFB_INFO,
    particles_compute::COMPUTE_INFO,
    mrt::INFO,
    uniform_blocks::INFO,
    tessellation::TRIANGLE_INFO,
    bezier_patch::BEZIER_INFO,
    teapot_gpu::INFO,
    phong_tessellation::PHONG_INFO,
    pn_triangles::PN_INFO,
];

pub(super) use crate::techniques::kit::DepthPass;

/// A mesh's vertex and index buffers and its index count (the kit's, from a [`Mesh`]).
pub(super) fn mesh_buffers(
    ctx: &Context,
    mesh: &Mesh,
    name: &str,
) -> Result<(Buffer, Buffer, u32)> {
    crate::techniques::kit::index_buffers(ctx, mesh.vertex_bytes(), &mesh.indices, name)
}

/// Bytes before the records of an appending capture: (count, capacity, 0, 0) as u32.
pub(super) const CAPTURE_HEADER: u64 = 16;

/// Runs one draw whose shaders store what they computed instead of drawing it, the CPU
/// checks' way into a stage: an attachment-less render pass, the pipeline of `desc`
/// (rasterization discarded), `bytes` of host-visible storage at set 0 binding 0, `draw`
/// binding its inputs and drawing. With `capacity`, the buffer starts with
/// [`CAPTURE_HEADER`] = (count, capacity, 0, 0) and the shaders append records after it
/// (atomic count; records past the capacity are dropped). Returns the buffer's contents.
pub(super) fn capture(
    ctx: &Context,
    name: &str,
    desc: GraphicsPipelineDesc,
    bytes: u64,
    capacity: Option<u32>,
    draw: impl FnOnce(vk::CommandBuffer, &Pipeline) -> Result<()>,
) -> Result<Vec<u8>> {
    let render_pass = RenderPass::new(ctx, RenderPassDesc::single(name, Vec::new()))?;
    let fb = render_pass.framebuffer(
        &[],
        vk::Extent2D {
            width: 1,
            height: 1,
        },
        &format!("{name}.fb"),
    )?;
    let pipeline = Pipeline::graphics(ctx, &desc.rasterizer_discard(), render_pass.raw, 0)?;
    let out = Buffer::new(
        ctx,
        BufferDesc::new(bytes, vk::BufferUsageFlags::STORAGE_BUFFER)
            .location(MemoryLocation::CpuToGpu),
        &format!("{name}.captured"),
    )?;
    if let Some(c) = capacity {
        out.write(0, bytemuck::cast_slice(&[0u32, c, 0, 0]))?;
    }
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    pipeline.layout.write_buffer(sets.first()?, 0, 0, &out)?;
    ctx.one_shot(name, |cmd| {
        render_pass.begin(cmd, &fb);
        pipeline.bind(cmd, &sets.sets);
        draw(cmd, &pipeline)?;
        render_pass.end(cmd);
        // The shaders' stores must be visible to the host's read of the mapping.
        global_barrier(ctx, cmd, Access::General, Access::HostRead);
        Ok(())
    })?;
    out.mapped()
        .map(<[u8]>::to_vec)
        .ok_or_else(|| Error::Pipeline(format!("{name}: the capture buffer is not host-visible")))
}

/// The records an appending [`capture`] holds: the shaders' count, and each record's bytes.
pub(super) fn appended(bytes: &[u8], stride: usize) -> (u32, Vec<&[u8]>) {
    let head = CAPTURE_HEADER as usize;
    if bytes.len() < head || stride == 0 {
        return (0, Vec::new());
    }
    let h: [u32; 4] = bytemuck::pod_read_unaligned(&bytes[..head]);
    let records = bytes[head..]
        .chunks_exact(stride)
        .take(h[0].min(h[1]) as usize)
        .collect();
    (h[0], records)
}
