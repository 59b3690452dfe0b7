//! `triangle` (9.4): the smallest complete pipeline: one vertex buffer, a render pass with one
//! cleared color attachment, a graphics pipeline with no descriptors, one draw. [`Flat`] is that
//! whole technique; `interpolation` (9.6) reuses it with another vertex layout.
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::ColorTarget;
use crate::vk::Pass;
use crate::vk::{
    Buffer, Framebuffer, GraphicsPipelineDesc, Pipeline, RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;

/// 9.4's vertices, in OpenGL NDC (y up).
pub const TRIANGLE: [[f32; 3]; 3] = [[-1.0, -1.0, 0.0], [0.0, 1.0, 0.0], [1.0, -1.0, 0.0]];

/// A single-pass technique drawing 3 vertices with no descriptors.
pub(super) struct Flat {
    name: &'static str,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    pipeline: Pipeline,
    vertices: Buffer,
}

impl Flat {
    pub(super) fn new(
        name: &'static str,
        setup: &Setup,
        shaders: [&str; 2],
        vertex: VertexLayout,
        data: &[u8],
    ) -> Result<Flat> {
        let ctx = setup.ctx;
        // The output, or with --msaa a multisampled target the render pass resolves into it.
        let color = ColorTarget::new(setup, name)?;
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(name, color.attachments(setup, [0.0, 0.0, 0.0, 1.0], None)),
        )?;
        let framebuffers = color.framebuffers(setup, &render_pass, None, name)?;
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(name, &shaders)
                .vertex(vertex)
                .samples(setup.samples),
            render_pass.raw,
            0,
        )?;
        let vertices = Buffer::with_data(
            ctx,
            data,
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &format!("{name}.vertices"),
        )?;
        Ok(Flat {
            name,
            render_pass,
            framebuffers,
            color,
            pipeline,
            vertices,
        })
    }
}

impl Technique for Flat {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        let images = self.color.images(output, None);
        frame.begin(Pass::new("draw").render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &[]);
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe {
            frame
                .ctx
                .device()
                .cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0);
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

fn create_triangle(setup: &Setup) -> Result<Box<dyn Technique>> {
    let layout = VertexLayout {
        stride: 12,
        attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
    };
    Ok(Box::new(Flat::new(
        "triangle",
        setup,
        ["ch09/triangle.vert", "ch09/triangle.frag"],
        layout,
        bytemuck::cast_slice(&TRIANGLE),
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "triangle",
    section: "9.4",
    description: "the first program: a red triangle given in normalized device coordinates",
    params: &[],
    msaa: Msaa::Yes,
    features: &[],
    create: create_triangle,
};
