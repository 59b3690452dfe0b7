//! A full-screen pass over the output: one render pass writing only the output (not loaded:
//! every pixel is written), a framebuffer per frame slot, a pipeline of common/fullscreen.vert
//! (one triangle, no vertex buffer) and a fragment shader whose set 0 binding `k` samples the
//! `k`-th input image texel for texel (nearest, clamped). The pass declares each input as a
//! fragment-shader read, so the seam after the pass that rendered it is a derived barrier.
use crate::error::{Error, Result};
use crate::technique::{Frame, Setup};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Framebuffer, GraphicsPipelineDesc, Image, Pass, Pipeline, RenderPass, RenderPassDesc,
    Sampler, SamplerDesc,
};
use ash::vk;

/// The nearest, clamped sampler of texel-for-texel reads.
pub fn nearest_sampler(ctx: &crate::vk::Context, name: &str) -> Result<Sampler> {
    Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::NEAREST)
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )
}

pub struct OutputPass {
    name: String,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    pipeline: Pipeline,
    sets: DescriptorSets,
    _sampler: Sampler,
}

impl OutputPass {
    pub fn new(setup: &Setup, name: &str, frag: &str, inputs: &[&Image]) -> Result<OutputPass> {
        Self::new_specialized(setup, name, frag, inputs, &[])
    }

    /// [`OutputPass::new`] with specialization constants `(constant_id, value)` of the
    /// fragment shader.
    pub fn new_specialized(
        setup: &Setup,
        name: &str,
        frag: &str,
        inputs: &[&Image],
        specialization: &[(u32, u32)],
    ) -> Result<OutputPass> {
        let ctx = setup.ctx;
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                name,
                vec![setup
                    .output_attachment([0.0, 0.0, 0.0, 1.0])
                    .load(vk::AttachmentLoadOp::DONT_CARE)],
            ),
        )?;
        let framebuffers = setup
            .outputs
            .iter()
            .enumerate()
            .map(|(i, out)| {
                render_pass.framebuffer(&[out.view()], setup.extent, &format!("{name}.fb{i}"))
            })
            .collect::<Result<Vec<_>>>()?;
        let mut desc = GraphicsPipelineDesc::new(name, &["common/fullscreen.vert", frag]);
        for &(id, value) in specialization {
            desc = desc.specialize(id, value);
        }
        let pipeline = Pipeline::graphics(ctx, &desc, render_pass.raw, 0)?;
        let sampler = nearest_sampler(ctx, name)?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.set0"))?;
        for (k, image) in inputs.iter().enumerate() {
            pipeline.layout.write_image(
                sets.first()?,
                0,
                k as u32,
                image.view(),
                Some(&sampler),
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )?;
        }
        Ok(OutputPass {
            name: name.to_string(),
            render_pass,
            framebuffers,
            pipeline,
            sets,
            _sampler: sampler,
        })
    }

    /// Binds `image` with `sampler` at set 0 `binding` (a second sampler of an input, a lookup
    /// texture), sampled in SHADER_READ_ONLY_OPTIMAL; the caller keeps both alive.
    pub fn bind_sampled(&self, binding: u32, image: &Image, sampler: &Sampler) -> Result<()> {
        self.pipeline.layout.write_image(
            self.sets.first()?,
            0,
            binding,
            image.view(),
            Some(sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )
    }

    /// Binds the storage (or uniform) buffer `buffer` at set 0 `binding`; the caller keeps it
    /// alive and declares it with [`OutputPass::record_with`].
    pub fn bind_buffer(&self, binding: u32, buffer: &crate::vk::Buffer) -> Result<()> {
        self.pipeline
            .layout
            .write_buffer(self.sets.first()?, 0, binding, buffer)
    }

    /// Records the pass `pass` reading `inputs` (the images given to `new`), with `push` as
    /// the fragment shader's push constants if any.
    pub fn record<T: bytemuck::Pod>(
        &self,
        frame: &mut Frame,
        pass: &str,
        inputs: &[&Image],
        push: Option<&T>,
    ) -> Result<()> {
        self.record_with(frame, pass, inputs, &[], push)
    }

    /// [`OutputPass::record`] that also declares `buffers` as fragment-shader reads.
    pub fn record_with<T: bytemuck::Pod>(
        &self,
        frame: &mut Frame,
        pass: &str,
        inputs: &[&Image],
        buffers: &[&crate::vk::Buffer],
        push: Option<&T>,
    ) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        let mut p = Pass::new(pass);
        for &image in inputs {
            p = p.image(image, Access::FragmentShaderRead);
        }
        for &buffer in buffers {
            p = p.buffer(buffer, Access::FragmentShaderRead);
        }
        frame.begin(p.render_pass(&self.render_pass, &[output]))?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        if let Some(v) = push {
            self.pipeline.push(frame.cmd, v)?;
        }
        // SAFETY: inside the render pass; one full-screen triangle, no vertex buffer.
        unsafe { frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0) };
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

/// A full-screen pass into an image of its own (an intermediate: an AO buffer, a downsampled
/// copy, a light buffer) of any format and extent: one render pass (the target not loaded:
/// every pixel is written), one framebuffer, a pipeline of common/fullscreen.vert and `frag`
/// whose set 0 binding `k` samples input `k` (nearest, clamped). The target is left as a color
/// attachment write; `read_as` is how its reader declares it (the state the next frame's pass
/// finds it in), so both seams are derived barriers.
pub struct ImagePass {
    pub target: Image,
    render_pass: RenderPass,
    framebuffer: Framebuffer,
    pipeline: Pipeline,
    sets: DescriptorSets,
    _sampler: Sampler,
}

/// What an [`ImagePass`] renders: its target's format and extent, the fragment shader, its
/// sampled inputs and specialization constants, and how the target is read afterwards.
pub struct ImagePassDesc<'a> {
    pub name: &'a str,
    pub frag: &'a str,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub inputs: &'a [&'a Image],
    pub specialization: &'a [(u32, u32)],
    pub read_as: Access,
}

impl ImagePass {
    pub fn new(setup: &Setup, desc: &ImagePassDesc) -> Result<ImagePass> {
        let ctx = setup.ctx;
        let name = desc.name;
        let target = Image::new(
            ctx,
            crate::vk::ImageDesc::new_2d(
                desc.extent.width,
                desc.extent.height,
                desc.format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
            ),
            &format!("{name}.target"),
        )?;
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                name,
                vec![
                    crate::vk::Attachment::color("target", desc.format, [0.0; 4])
                        .load(vk::AttachmentLoadOp::DONT_CARE)
                        .before(desc.read_as),
                ],
            ),
        )?;
        let framebuffer =
            render_pass.framebuffer(&[target.view()], desc.extent, &format!("{name}.fb"))?;
        let mut pdesc = GraphicsPipelineDesc::new(name, &["common/fullscreen.vert", desc.frag]);
        for &(id, value) in desc.specialization {
            pdesc = pdesc.specialize(id, value);
        }
        let pipeline = Pipeline::graphics(ctx, &pdesc, render_pass.raw, 0)?;
        let sampler = nearest_sampler(ctx, name)?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.set0"))?;
        for (k, image) in desc.inputs.iter().enumerate() {
            pipeline.layout.write_image(
                sets.first()?,
                0,
                k as u32,
                image.view(),
                Some(&sampler),
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )?;
        }
        Ok(ImagePass {
            target,
            render_pass,
            framebuffer,
            pipeline,
            sets,
            _sampler: sampler,
        })
    }

    /// See [`OutputPass::bind_sampled`].
    pub fn bind_sampled(&self, binding: u32, image: &Image, sampler: &Sampler) -> Result<()> {
        self.pipeline.layout.write_image(
            self.sets.first()?,
            0,
            binding,
            image.view(),
            Some(sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )
    }

    /// See [`OutputPass::bind_buffer`].
    pub fn bind_buffer(&self, binding: u32, buffer: &crate::vk::Buffer) -> Result<()> {
        self.pipeline
            .layout
            .write_buffer(self.sets.first()?, 0, binding, buffer)
    }

    /// Records the pass `pass` reading `inputs` and `buffers` (declared as fragment-shader
    /// reads), with `push` as the fragment shader's push constants if any.
    pub fn record<T: bytemuck::Pod>(
        &self,
        frame: &mut Frame,
        pass: &str,
        inputs: &[&Image],
        buffers: &[&crate::vk::Buffer],
        push: Option<&T>,
    ) -> Result<()> {
        let mut p = Pass::new(pass);
        for &image in inputs {
            p = p.image(image, Access::FragmentShaderRead);
        }
        for &buffer in buffers {
            p = p.buffer(buffer, Access::FragmentShaderRead);
        }
        frame.begin(p.render_pass(&self.render_pass, &[&self.target]))?;
        self.render_pass.begin(frame.cmd, &self.framebuffer);
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        if let Some(v) = push {
            self.pipeline.push(frame.cmd, v)?;
        }
        // SAFETY: inside the render pass; one full-screen triangle, no vertex buffer.
        unsafe { frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0) };
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}
