//! The mesh pass of the kit, shared by the mesh techniques: one render pass (output + depth), one pipeline,
//! the mesh's vertex and index buffers, a material uniform buffer and optional texture;
//! optionally a per-slot uniform buffer the technique rewrites each frame (bone matrices) and
//! a line overlay drawn in the same pass over the depth-tested surface (wireframes, paths).
use super::fixtures::model_at;
use super::targets::{depth_attachment, depth_image, ColorTarget};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Setup, Technique};
use crate::texture::Texture;
use crate::vk::Pass;
use crate::vk::{
    Buffer, Framebuffer, GraphicsPipelineDesc, Image, Pipeline, RenderPass, RenderPassDesc,
    Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::Mat4;

/// Push constants of ch09/mesh.vert (common/transform.glsl).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Transform {
    pub mvp: Mat4,
    pub mv: Mat4,
}

/// The material block of common/lit.frag: eye-space light, (k_a, k_d, k_s, p), front and back
/// colours.
pub fn lit_material(
    camera: &Camera,
    light_world: glam::Vec3,
    coeffs: [f32; 4],
    front: [f32; 3],
    back: [f32; 3],
) -> [f32; 16] {
    let l = camera.view() * light_world.extend(1.0);
    [
        l.x, l.y, l.z, 1.0, // light
        coeffs[0], coeffs[1], coeffs[2], coeffs[3], // ka, kd, ks, p
        front[0], front[1], front[2], 1.0, // front
        back[0], back[1], back[2], 1.0, // back
    ]
}

/// A line-list vertex of the overlay (ch11/lines3d.vert): object-space position and color.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    pub pos: [f32; 3],
    pub color: [f32; 3],
}

/// A mesh's vertex and index buffers (`{name}.vertices`, `{name}.indices`) and its index
/// count, for an indexed draw.
pub fn index_buffers(
    ctx: &crate::vk::Context,
    vertices: &[u8],
    indices: &[u32],
    name: &str,
) -> Result<(Buffer, Buffer, u32)> {
    let count = u32::try_from(indices.len())
        .map_err(|_| Error::Parameter(format!("{name}: too many indices")))?;
    let vertex_buffer = Buffer::with_data(
        ctx,
        vertices,
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.vertices"),
    )?;
    let index_buffer = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(indices),
        vk::BufferUsageFlags::INDEX_BUFFER,
        &format!("{name}.indices"),
    )?;
    Ok((vertex_buffer, index_buffer, count))
}

/// A mesh's vertex and index buffers and its index count, ready to bind and draw.
pub struct MeshBuffers {
    pub vertices: Buffer,
    pub indices: Buffer,
    pub count: u32,
}

impl MeshBuffers {
    pub fn new(ctx: &crate::vk::Context, mesh: &Mesh, name: &str) -> Result<MeshBuffers> {
        let (vertices, indices, count) =
            index_buffers(ctx, mesh.vertex_bytes(), &mesh.indices, name)?;
        Ok(MeshBuffers {
            vertices,
            indices,
            count,
        })
    }

    /// Binds both buffers (binding 0, 32-bit indices).
    pub fn bind(&self, d: &ash::Device, cmd: vk::CommandBuffer) {
        // SAFETY: cmd is recording; the buffers outlive the command buffer's use of them.
        unsafe {
            d.cmd_bind_vertex_buffers(cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
        }
    }

    /// One indexed draw of the whole mesh (bound by [`Self::bind`], inside a render pass).
    pub fn draw(&self, d: &ash::Device, cmd: vk::CommandBuffer) {
        // SAFETY: inside a render pass with a graphics pipeline and these buffers bound.
        unsafe { d.cmd_draw_indexed(cmd, self.count, 1, 0, 0, 0) };
    }
}

/// A host-visible uniform buffer holding `values` (a material block).
pub fn uniform_buffer(ctx: &crate::vk::Context, values: &[f32], name: &str) -> Result<Buffer> {
    let b = Buffer::new(
        ctx,
        crate::vk::BufferDesc::new(
            (values.len() * 4).max(16) as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
        )
        .location(crate::vk::MemoryLocation::CpuToGpu),
        name,
    )?;
    b.write(0, bytemuck::cast_slice(values))?;
    Ok(b)
}

/// What the vertex stage draws: the book's mesh by default, or other vertex data and shader.
pub struct Geometry<'a> {
    pub label: &'a str,
    pub vertices: &'a [u8],
    pub indices: &'a [u32],
    pub layout: VertexLayout,
    pub vert: &'static str,
}

impl<'a> From<&'a Mesh> for Geometry<'a> {
    fn from(m: &'a Mesh) -> Self {
        Geometry {
            label: &m.name,
            vertices: m.vertex_bytes(),
            indices: &m.indices,
            layout: VertexLayout::mesh(),
            vert: "common/mesh.vert",
        }
    }
}

/// The choices a mesh technique makes beyond its mesh, camera and material.
pub struct SceneOptions {
    pub cull: vk::CullModeFlags,
    /// The model matrix at `time`.
    pub model: fn(f32) -> Mat4,
    /// Line-list overlay (pairs of vertices), in the model's object space.
    pub overlay: Vec<LineVertex>,
    /// Bytes of a per-slot uniform buffer at set 0 binding 2 (0: none).
    pub slot_uniform: u64,
    /// Depth bias (constant, slope) of the surface, so that an overlay of its own edges,
    /// drawn with LESS_OR_EQUAL, wins over it.
    pub depth_bias: Option<(f32, f32)>,
    /// Specialization constants `(constant_id, value)` of the surface pipeline.
    pub specialization: Vec<(u32, u32)>,
    /// A geometry shader between the vertex and fragment stages of the surface pipeline
    /// (it forwards the vertex shader's outputs at their locations).
    pub geometry: Option<&'static str>,
    /// Tessellation stages (control, evaluation) and control points a patch: the draw is a
    /// `PATCH_LIST` of the geometry's indexed vertices.
    pub tessellation: Option<(&'static str, &'static str, u32)>,
    /// Instances of the surface (`gl_InstanceIndex` 0..n), by one instanced draw or, with
    /// `separate_draws`, by n draws of one instance each (`firstInstance` = i).
    pub instances: u32,
    pub separate_draws: bool,
    /// The colour the output is cleared to.
    pub clear: [f32; 4],
    /// How the texture (if any) is sampled.
    pub sampler: SamplerDesc,
    /// The texture is an image an earlier pass of the same frame rendered: the surface pass
    /// declares its fragment-shader read, so the tracker derives the seam (render-to-texture).
    pub texture_rendered: bool,
    /// Non-interleaved vertices: attribute i of the layout from binding i, at byte offset
    /// `streams[i]` of the geometry's vertex bytes (empty: one interleaved binding).
    pub streams: Vec<u64>,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions {
            cull: vk::CullModeFlags::BACK,
            model: model_at,
            overlay: Vec::new(),
            slot_uniform: 0,
            depth_bias: None,
            specialization: Vec::new(),
            geometry: None,
            tessellation: None,
            instances: 1,
            separate_draws: false,
            clear: [0.0, 0.0, 0.0, 1.0],
            sampler: SamplerDesc::default().anisotropy(8),
            texture_rendered: false,
            streams: Vec::new(),
        }
    }
}

struct Overlay {
    pipeline: Pipeline,
    vertices: Buffer,
    count: u32,
}

pub struct MeshScene {
    pub name: &'static str,
    pub camera: Camera,
    model: fn(f32) -> Mat4,
    aspect: f32,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    depth: Image,
    depth_output: bool,
    pipeline: Pipeline,
    sets: crate::vk::pipeline::DescriptorSets,
    slot_uniforms: Vec<Buffer>,
    overlay: Option<Overlay>,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    instances: u32,
    separate_draws: bool,
    texture_rendered: bool,
    streams: Vec<u64>,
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
        Self::with_options(
            name,
            setup,
            mesh.into(),
            camera,
            frag,
            material,
            texture,
            SceneOptions::default(),
        )
    }

    #[allow(clippy::too_many_arguments)]
    pub fn with_options(
        name: &'static str,
        setup: &Setup,
        geometry: Geometry,
        camera: Camera,
        frag: &str,
        material: &[u8],
        texture: Option<Texture>,
        opts: SceneOptions,
    ) -> Result<MeshScene> {
        let clear = opts.clear;
        let ctx = setup.ctx;
        // The output (or, with --msaa, a multisampled target resolved into it) and the depth.
        let color = ColorTarget::new(setup, name)?;
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                name,
                color.attachments(setup, clear, Some(depth_attachment(setup))),
            ),
        )?;
        let depth = depth_image(setup, name)?;
        let framebuffers = color.framebuffers(setup, &render_pass, Some(&depth), name)?;
        let stages: Vec<&str> = std::iter::once(geometry.vert)
            .chain(opts.tessellation.iter().flat_map(|t| [t.0, t.1]))
            .chain(opts.geometry)
            .chain(std::iter::once(frag))
            .collect();
        let mut desc = GraphicsPipelineDesc::new(name, &stages)
            .samples(setup.samples)
            .vertex(geometry.layout)
            .cull(opts.cull)
            .depth();
        if let Some((_, _, points)) = opts.tessellation {
            desc = desc.patches(points);
        }
        if let Some((constant, slope)) = opts.depth_bias {
            desc = desc.depth_bias(constant, slope);
        }
        for &(id, value) in &opts.specialization {
            desc = desc.specialize(id, value);
        }
        if !opts.streams.is_empty() {
            if opts.streams.len() != desc.vertex.attributes.len()
                || opts
                    .streams
                    .iter()
                    .any(|&o| o > geometry.vertices.len() as u64)
            {
                return Err(Error::Parameter(format!(
                    "{name}: {} vertex streams for {} attributes (or past the vertex bytes)",
                    opts.streams.len(),
                    desc.vertex.attributes.len()
                )));
            }
            desc = desc.planar();
        }
        let pipeline = Pipeline::graphics(ctx, &desc, render_pass.raw, 0)?;
        if u32::try_from(geometry.indices.len()).is_err() {
            return Err(Error::Parameter(format!(
                "mesh '{}' has too many indices",
                geometry.label
            )));
        }
        let (vertices, indices, index_count) =
            index_buffers(ctx, geometry.vertices, geometry.indices, name)?;
        let overlay = if opts.overlay.is_empty() {
            None
        } else {
            let layout = VertexLayout {
                stride: std::mem::size_of::<LineVertex>() as u32,
                attributes: vec![
                    (0, vk::Format::R32G32B32_SFLOAT, 0),
                    (1, vk::Format::R32G32B32_SFLOAT, 12),
                ],
            };
            let pipeline = Pipeline::graphics(
                ctx,
                &GraphicsPipelineDesc::new(
                    &format!("{name}.overlay"),
                    &["common/lines3d.vert", "common/lines.frag"],
                )
                .samples(setup.samples)
                .vertex(layout)
                .topology(vk::PrimitiveTopology::LINE_LIST)
                .depth_test_only(vk::CompareOp::LESS_OR_EQUAL),
                render_pass.raw,
                0,
            )?;
            let count = u32::try_from(opts.overlay.len())
                .map_err(|_| Error::Parameter(format!("{name}: overlay too large")))?;
            Some(Overlay {
                pipeline,
                vertices: Buffer::with_data(
                    ctx,
                    bytemuck::cast_slice(&opts.overlay),
                    vk::BufferUsageFlags::VERTEX_BUFFER,
                    &format!("{name}.overlay.vertices"),
                )?,
                count,
            })
        };
        // Host-visible, so a technique can rewrite it once its set-up work has computed the
        // values (see `MeshScene::write_material`).
        let material_buf = Buffer::new(
            ctx,
            crate::vk::BufferDesc::new(
                material.len().max(16) as u64,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
            )
            .location(crate::vk::MemoryLocation::CpuToGpu),
            &format!("{name}.material"),
        )?;
        material_buf.write(0, material)?;
        // One descriptor set per slot when each slot has its own uniform buffer.
        let slots = if opts.slot_uniform > 0 {
            setup.outputs.len().max(1)
        } else {
            1
        };
        let sets = pipeline
            .layout
            .allocate_sets(0, slots as u32, &format!("{name}.set0"))?;
        let mut slot_uniforms = Vec::new();
        for (i, &ds) in sets.sets.iter().enumerate() {
            pipeline.layout.write_buffer(ds, 0, 0, &material_buf)?;
            if opts.slot_uniform > 0 {
                let b = Buffer::new(
                    ctx,
                    crate::vk::BufferDesc::new(
                        opts.slot_uniform,
                        vk::BufferUsageFlags::UNIFORM_BUFFER,
                    )
                    .location(crate::vk::MemoryLocation::CpuToGpu),
                    &format!("{name}.slot{i}.uniform"),
                )?;
                pipeline.layout.write_buffer(ds, 0, 2, &b)?;
                slot_uniforms.push(b);
            }
        }
        let ds = sets.first()?;
        let texture = match texture {
            Some(t) => {
                let sampler = Sampler::new(ctx, opts.sampler, &format!("{name}.sampler"))?;
                for &ds in &sets.sets {
                    pipeline.layout.write_image(
                        ds,
                        0,
                        1,
                        t.image.view(),
                        Some(&sampler),
                        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                    )?;
                }
                Some((t, sampler))
            }
            None => None,
        };
        let _ = ds;
        Ok(MeshScene {
            name,
            camera,
            model: opts.model,
            aspect: setup.aspect(),
            render_pass,
            framebuffers,
            color,
            depth,
            depth_output: setup.depth_output,
            pipeline,
            sets,
            slot_uniforms,
            overlay,
            vertices,
            indices,
            index_count,
            instances: opts.instances.max(1),
            separate_draws: opts.separate_draws,
            texture_rendered: opts.texture_rendered,
            streams: opts.streams,
            _material: material_buf,
            _texture: texture,
        })
    }

    /// Rewrites the material block; only between frames (no frame in flight reads it), e.g.
    /// from `Technique::prepared`.
    pub fn write_material(&self, bytes: &[u8]) -> Result<()> {
        self._material.write(0, bytes)
    }

    /// The sampled texture's image, if any.
    pub fn texture_image(&self) -> Option<&Image> {
        self._texture.as_ref().map(|(t, _)| &t.image)
    }

    /// The depth buffer, when the frame loop reads it back.
    pub fn depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }

    /// The per-slot uniform buffer of `slot` (see [`SceneOptions::slot_uniform`]). The frame
    /// loop has waited for the slot's previous frame, so the host may rewrite it.
    pub fn slot_uniform(&self, slot: usize) -> Result<&Buffer> {
        self.slot_uniforms
            .get(slot)
            .ok_or_else(|| Error::Parameter(format!("{}: no uniform for slot {slot}", self.name)))
    }

    /// Model-view and model-view-projection of `frame` (its time, the viewer's mouse).
    pub fn transform(&self, frame: &Frame) -> Transform {
        let mv = frame.view(&self.camera) * (self.model)(frame.time);
        Transform {
            mvp: self.camera.projection_vulkan(self.aspect) * mv,
            mv,
        }
    }

    pub fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.record_pushing(frame, |t| *t)
    }

    /// [`MeshScene::record`] with the technique's own push constants, made from the frame's
    /// transforms (a block of other per-frame values, e.g. morph weights beside a packed mv).
    pub fn record_pushing<P: bytemuck::Pod>(
        &mut self,
        frame: &mut Frame,
        push: impl FnOnce(&Transform) -> P,
    ) -> Result<()> {
        let d = frame.ctx.device();
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        let images = self.color.images(output, Some(&self.depth));
        let mut pass = Pass::new("shade");
        if let (true, Some((t, _))) = (self.texture_rendered, &self._texture) {
            pass = pass.image(&t.image, crate::vk::Access::FragmentShaderRead);
        }
        frame.begin(pass.render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        let set = if self.slot_uniforms.is_empty() {
            self.sets.first()?
        } else {
            *self.sets.sets.get(frame.slot).ok_or_else(|| {
                Error::Parameter(format!(
                    "{}: no descriptor set for slot {}",
                    self.name, frame.slot
                ))
            })?
        };
        let transform = self.transform(frame);
        self.pipeline.bind(frame.cmd, &[set]);
        self.pipeline.push(frame.cmd, &push(&transform))?;
        // SAFETY: buffers alive as long as self; inside the render pass.
        unsafe {
            if self.streams.is_empty() {
                d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            } else {
                let raw = vec![self.vertices.raw(); self.streams.len()];
                d.cmd_bind_vertex_buffers(frame.cmd, 0, &raw, &self.streams);
            }
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
            if self.separate_draws {
                for i in 0..self.instances {
                    d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, i);
                }
            } else {
                d.cmd_draw_indexed(frame.cmd, self.index_count, self.instances, 0, 0, 0);
            }
        }
        if let Some(o) = &self.overlay {
            o.pipeline.bind(frame.cmd, &[]);
            o.pipeline.push(frame.cmd, &transform)?;
            // SAFETY: as above; the overlay's pipeline shares the render pass.
            unsafe {
                d.cmd_bind_vertex_buffers(frame.cmd, 0, &[o.vertices.raw()], &[0]);
                d.cmd_draw(frame.cmd, o.count, 1, 0, 0);
            }
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

impl MeshScene {
    /// Binds the storage (or uniform) buffer `buffer` at set 0 `binding` of every slot's set
    /// (a lookup table the fragment shader indexes); the caller keeps it alive. For buffers
    /// filled at creation: a pass does not declare them.
    pub fn bind_buffer(&self, binding: u32, buffer: &Buffer) -> Result<()> {
        for &ds in &self.sets.sets {
            self.pipeline.layout.write_buffer(ds, 0, binding, buffer)?;
        }
        Ok(())
    }
}

impl Technique for MeshScene {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        MeshScene::record(self, frame)
    }
    fn depth(&self) -> Option<&Image> {
        MeshScene::depth(self)
    }
    fn draws_per_frame(&self) -> Option<u64> {
        (self.instances > 1).then_some(u64::from(self.instances))
    }
}
