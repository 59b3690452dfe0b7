//! Per-slot render targets: the color target of a pass that writes the output (the slot's
//! output image, or with `--msaa` a multisampled image the render pass resolves into it), the
//! depth attachment and image of such a pass, and one framebuffer per frame slot.
use crate::error::{Error, Result};
use crate::technique::{Frame, Setup};
use crate::vk::{
    Access, Attachment, Framebuffer, Image, ImageDesc, Pass, RenderPass, RenderPassDesc,
};
use ash::vk;

pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// The depth buffer: discarded after the pass, or stored and left for the frame loop's copy
/// when depth is read back. Either way the previous frame's use (its depth writes, or the copy)
/// must finish before this frame's clear.
pub fn depth_attachment(setup: &Setup) -> Attachment {
    let a = Attachment::depth("depth", DEPTH_FORMAT).samples(setup.samples);
    if setup.depth_output {
        a.store(vk::AttachmentStoreOp::STORE)
            .before(Access::TransferRead)
            .after(Access::TransferRead)
    } else {
        a.before(Access::DepthAttachmentWrite)
    }
}

/// The depth image of a pass over the whole output (a copy source when depth is read back).
pub fn depth_image(setup: &Setup, name: &str) -> Result<Image> {
    Image::new(
        setup.ctx,
        ImageDesc::new_2d(
            setup.extent.width,
            setup.extent.height,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
        )
        .samples(setup.samples),
        &format!("{name}.depth"),
    )
}

/// The color target of a pass that writes the output. Single-sampled it is the slot's output
/// image itself; with `setup.samples` > 1 it is one multisampled image (shared by the slots:
/// every frame clears it) that the render pass resolves into the slot's output at the end of
/// the subpass, so the output never holds samples and the frame loop reads it as before.
pub struct ColorTarget {
    msaa: Option<Image>,
}

impl ColorTarget {
    pub fn new(setup: &Setup, name: &str) -> Result<ColorTarget> {
        let msaa = (setup.samples > 1)
            .then(|| {
                Image::new(
                    setup.ctx,
                    ImageDesc::new_2d(
                        setup.extent.width,
                        setup.extent.height,
                        setup.color_format,
                        vk::ImageUsageFlags::COLOR_ATTACHMENT
                            | vk::ImageUsageFlags::TRANSIENT_ATTACHMENT,
                    )
                    .samples(setup.samples),
                    &format!("{name}.msaa-color"),
                )
            })
            .transpose()?;
        Ok(ColorTarget { msaa })
    }

    /// The attachments: the color target cleared to `clear`, then `depth` if any, then (with
    /// MSAA) the output as the resolve target. Use with `RenderPassDesc::single`.
    pub fn attachments(
        &self,
        setup: &Setup,
        clear: [f32; 4],
        depth: Option<Attachment>,
    ) -> Vec<Attachment> {
        match &self.msaa {
            None => {
                let mut a = vec![setup.output_attachment(clear)];
                a.extend(depth);
                a
            }
            Some(m) => {
                let resolve_index = 1 + usize::from(depth.is_some());
                // The samples are never needed after the resolve: not stored.
                let color = Attachment::color("msaa-color", setup.color_format, clear)
                    .samples(setup.samples)
                    .store(vk::AttachmentStoreOp::DONT_CARE)
                    .before(Access::ColorAttachmentWrite)
                    .after(Access::ColorAttachmentWrite)
                    .resolve_to(resolve_index);
                debug_assert_eq!(m.samples().as_raw(), setup.samples);
                let mut a = vec![color];
                a.extend(depth);
                a.push(
                    setup
                        .output_attachment(clear)
                        .load(vk::AttachmentLoadOp::DONT_CARE),
                );
                a
            }
        }
    }

    /// The images of a framebuffer in attachment order (for `RenderPass::framebuffer` views and
    /// `Pass::render_pass` declarations).
    pub fn images<'a>(&'a self, output: &'a Image, depth: Option<&'a Image>) -> Vec<&'a Image> {
        match &self.msaa {
            None => std::iter::once(output).chain(depth).collect(),
            Some(m) => std::iter::once(m)
                .chain(depth)
                .chain(std::iter::once(output))
                .collect(),
        }
    }

    /// One framebuffer per output slot.
    pub fn framebuffers(
        &self,
        setup: &Setup,
        render_pass: &RenderPass,
        depth: Option<&Image>,
        name: &str,
    ) -> Result<Vec<Framebuffer>> {
        setup
            .outputs
            .iter()
            .enumerate()
            .map(|(i, out)| {
                let views: Vec<vk::ImageView> =
                    self.images(out, depth).iter().map(|i| i.view()).collect();
                render_pass.framebuffer(&views, setup.extent, &format!("{name}.fb{i}"))
            })
            .collect()
    }
}

/// One render pass writing the output and a depth buffer (cleared each frame), with a
/// framebuffer per output slot: the frame every chapter-14 technique draws into.
pub struct DepthPass {
    name: &'static str,
    pub render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    depth: Image,
    depth_output: bool,
}

impl DepthPass {
    pub fn new(setup: &Setup, name: &'static str, clear: [f32; 4]) -> Result<DepthPass> {
        let color = ColorTarget::new(setup, name)?;
        let render_pass = RenderPass::new(
            setup.ctx,
            RenderPassDesc::single(
                name,
                color.attachments(setup, clear, Some(depth_attachment(setup))),
            ),
        )?;
        let depth = depth_image(setup, name)?;
        let framebuffers = color.framebuffers(setup, &render_pass, Some(&depth), name)?;
        Ok(DepthPass {
            name,
            render_pass,
            framebuffers,
            color,
            depth,
            depth_output: setup.depth_output,
        })
    }

    /// Opens the timed pass `pass` (its barriers derived from the attachments) and begins the
    /// render pass on this slot's framebuffer.
    pub fn begin(&self, frame: &mut Frame, pass: &str) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        let images = self.color.images(output, Some(&self.depth));
        frame.begin(Pass::new(pass).render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        Ok(())
    }

    /// [`DepthPass::begin`] for a pass that declares buffers too (vertex input, transform
    /// feedback): the render pass is added to `pass`.
    pub fn begin_declared(&self, frame: &mut Frame, pass: Pass) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        let images = self.color.images(output, Some(&self.depth));
        frame.begin(pass.render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        Ok(())
    }

    pub fn end(&self, frame: &mut Frame) {
        self.render_pass.end(frame.cmd);
        frame.end_pass();
    }

    /// The depth buffer, when the frame loop reads it back.
    pub fn depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }
}
