//! Shared machinery of the mesh techniques: one render pass (output + depth), one pipeline,
//! the mesh's vertex and index buffers, a material uniform buffer and optional texture.
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Setup};
use crate::texture::Texture;
use crate::vk::{
    Access, Attachment, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pipeline,
    RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::Mat4;

pub(crate) const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Push constants of ch09/mesh.vert (common/transform.glsl).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Transform {
    pub mvp: Mat4,
    pub mv: Mat4,
}

/// The mesh a technique draws: `--set mesh=file.obj` replaces the built-in one.
pub(crate) fn mesh_or_obj(setup: &Setup, builtin: impl FnOnce() -> Mesh) -> Result<Mesh> {
    let path = setup.params.text("mesh");
    let mesh = if path.is_empty() {
        builtin()
    } else {
        Mesh::from_obj(std::path::Path::new(path))?
    };
    mesh.validate()?;
    Ok(mesh)
}

/// The texture a technique samples: `--set texture=file` replaces the procedural fieldstone.
pub(crate) fn texture_or_file(setup: &Setup) -> Result<Texture> {
    let path = setup.params.text("texture");
    if path.is_empty() {
        let img = crate::texture::procedural::fieldstone(256, 256, 7);
        Texture::from_rgba8(setup.ctx, &img, true, "fieldstone")
    } else {
        Texture::load(setup.ctx, std::path::Path::new(path), true)
    }
}

/// The object's rotation at `time` seconds: 1 rad/s about x (as 9.12's rotateX(getTime())),
/// and 0.5 rad/s about z so every side comes into view.
pub fn model_at(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.5 * time) * Mat4::from_rotation_x(time)
}

/// The depth buffer: discarded after the pass, or stored and left for the frame loop's copy
/// when depth is read back. Either way the previous frame's use (its depth writes, or the copy)
/// must finish before this frame's clear.
fn depth_attachment(setup: &Setup) -> Attachment {
    let a = Attachment::depth("depth", DEPTH_FORMAT);
    if setup.depth_output {
        a.store(vk::AttachmentStoreOp::STORE)
            .before(Access::TransferRead)
            .after(Access::TransferRead)
    } else {
        a.before(Access::DepthAttachmentWrite)
    }
}

pub(crate) struct MeshScene {
    pub name: &'static str,
    pub camera: Camera,
    aspect: f32,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    depth: Image,
    depth_output: bool,
    pipeline: Pipeline,
    sets: crate::vk::pipeline::DescriptorSets,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    _material: Buffer,
    _texture: Option<(Texture, Sampler)>,
}

impl MeshScene {
    /// `material` is the fragment shader's uniform block at set 0 binding 0; a texture, if
    /// given, goes to binding 1.
    pub fn new(
        name: &'static str,
        setup: &Setup,
        mesh: &Mesh,
        camera: Camera,
        frag: &str,
        material: &[u8],
        texture: Option<Texture>,
    ) -> Result<MeshScene> {
        let clear = [0.0, 0.0, 0.0, 1.0];
        let ctx = setup.ctx;
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                name,
                vec![setup.output_attachment(clear), depth_attachment(setup)],
            ),
        )?;
        let depth = Image::new(
            ctx,
            ImageDesc::new_2d(
                setup.extent.width,
                setup.extent.height,
                DEPTH_FORMAT,
                vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            ),
            &format!("{name}.depth"),
        )?;
        let framebuffers = setup
            .outputs
            .iter()
            .enumerate()
            .map(|(i, out)| {
                render_pass.framebuffer(
                    &[out.view(), depth.view()],
                    setup.extent,
                    &format!("{name}.fb{i}"),
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let desc = GraphicsPipelineDesc::new(name, &["ch09/mesh.vert", frag])
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth();
        let pipeline = Pipeline::graphics(ctx, &desc, render_pass.raw, 0)?;
        let vertices = Buffer::with_data(
            ctx,
            mesh.vertex_bytes(),
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &format!("{name}.vertices"),
        )?;
        let indices = Buffer::with_data(
            ctx,
            mesh.index_bytes(),
            vk::BufferUsageFlags::INDEX_BUFFER,
            &format!("{name}.indices"),
        )?;
        let material_buf = Buffer::with_data(
            ctx,
            material,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            &format!("{name}.material"),
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.set0"))?;
        let ds = sets.first()?;
        pipeline.layout.write_buffer(ds, 0, 0, &material_buf)?;
        let texture = match texture {
            Some(t) => {
                let sampler = Sampler::new(
                    ctx,
                    SamplerDesc::default().anisotropy(8),
                    &format!("{name}.sampler"),
                )?;
                pipeline.layout.write_image(
                    ds,
                    0,
                    1,
                    t.image.view(),
                    Some(&sampler),
                    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                )?;
                Some((t, sampler))
            }
            None => None,
        };
        let index_count = u32::try_from(mesh.indices.len())
            .map_err(|_| Error::Parameter(format!("mesh '{}' has too many indices", mesh.name)))?;
        Ok(MeshScene {
            name,
            camera,
            aspect: setup.aspect(),
            render_pass,
            framebuffers,
            depth,
            depth_output: setup.depth_output,
            pipeline,
            sets,
            vertices,
            indices,
            index_count,
            _material: material_buf,
            _texture: texture,
        })
    }

    /// The depth buffer, when the frame loop reads it back.
    pub fn depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }

    /// Model-view and model-view-projection at `time`.
    pub fn transform(&self, time: f32) -> Transform {
        let mv = self.camera.view() * model_at(time);
        Transform {
            mvp: self.camera.projection_vulkan(self.aspect) * mv,
            mv,
        }
    }

    pub fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        frame.begin_pass("shade")?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        self.pipeline.push(frame.cmd, &self.transform(frame.time))?;
        // SAFETY: buffers alive as long as self; inside the render pass.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, 0);
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}
