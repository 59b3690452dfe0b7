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

/// Runs `shader` over `count` vertices as points with rasterizer discard (a render pass
/// without attachments hosts the draw) and returns what it stored: one vec4 a vertex in the
/// storage buffer at set 0 `out_binding`, read back as positions. `desc` adds the vertex
/// layout; `prepare` writes the other descriptors of set 0; `bind` binds the vertex buffers
/// and pushes constants before the draw. The tests compare the result with the CPU's.
#[allow(clippy::too_many_arguments)]
pub(super) fn capture_vertices(
    ctx: &crate::vk::Context,
    name: &str,
    shader: &str,
    count: u32,
    out_binding: u32,
    desc: impl FnOnce(crate::vk::GraphicsPipelineDesc) -> crate::vk::GraphicsPipelineDesc,
    prepare: impl FnOnce(&crate::vk::Pipeline, ash::vk::DescriptorSet) -> crate::error::Result<()>,
    bind: impl FnOnce(ash::vk::CommandBuffer, &crate::vk::Pipeline) -> crate::error::Result<()>,
) -> crate::error::Result<Vec<glam::Vec3>> {
    use crate::vk::{
        Access, Buffer, BufferDesc, GraphicsPipelineDesc, MemoryLocation, Pipeline, RenderPass,
        RenderPassDesc,
    };
    use ash::vk;
    let render_pass = RenderPass::new(ctx, RenderPassDesc::single(name, Vec::new()))?;
    let extent = vk::Extent2D {
        width: 1,
        height: 1,
    };
    let fb = render_pass.framebuffer(&[], extent, &format!("{name}.fb"))?;
    let pipeline = Pipeline::graphics(
        ctx,
        &desc(GraphicsPipelineDesc::new(name, &[shader]))
            .topology(vk::PrimitiveTopology::POINT_LIST)
            .rasterizer_discard(),
        render_pass.raw,
        0,
    )?;
    let out = Buffer::new(
        ctx,
        BufferDesc::new(u64::from(count) * 16, vk::BufferUsageFlags::STORAGE_BUFFER)
            .location(MemoryLocation::GpuToCpu),
        &format!("{name}.out"),
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let ds = sets.first()?;
    pipeline.layout.write_buffer(ds, 0, out_binding, &out)?;
    prepare(&pipeline, ds)?;
    ctx.one_shot(name, |cmd| {
        render_pass.begin(cmd, &fb);
        pipeline.bind(cmd, &sets.sets);
        bind(cmd, &pipeline)?;
        // SAFETY: inside the render pass; the buffers outlive the submission (one_shot waits).
        unsafe { ctx.device().cmd_draw(cmd, count, 1, 0, 0) };
        render_pass.end(cmd);
        // The shader's writes must be visible to the host's read of the mapped buffer.
        crate::vk::sync::global_barrier(ctx, cmd, Access::VertexShaderWrite, Access::HostRead);
        Ok(())
    })?;
    let bytes = out
        .mapped()
        .ok_or_else(|| Error::Pipeline(format!("{name}: output buffer is not host-visible")))?;
    Ok(bytes
        .chunks_exact(16)
        .map(|c| {
            let v: [f32; 4] = bytemuck::pod_read_unaligned(c);
            glam::Vec3::new(v[0], v[1], v[2])
        })
        .collect())
}
