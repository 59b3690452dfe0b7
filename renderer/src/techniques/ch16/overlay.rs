//! The frame shape `layered-fog` and `soft-particles` share: a scene pass that writes the
//! output and stores its depth, a copy of the depth into a sampled texture (the book's "copy
//! depth into a texture"), and an overlay pass that loads the output and binds the same depth
//! read-only (layout DEPTH_STENCIL_READ_ONLY_OPTIMAL) for its depth test while its fragment
//! shader samples the copy. Every seam between the three is derived by the tracker.
use crate::error::{Error, Result};
use crate::technique::{Frame, Setup};
use crate::techniques::kit::{depth_image, DEPTH_FORMAT};
use crate::vk::{
    Access, Attachment, Framebuffer, Image, ImageDesc, Pass, RenderPass, RenderPassDesc,
};
use ash::vk;

pub struct DepthOverlay {
    name: String,
    pub scene_pass: RenderPass,
    pub overlay_pass: RenderPass,
    scene_fbs: Vec<Framebuffer>,
    overlay_fbs: Vec<Framebuffer>,
    pub depth: Image,
    /// The sampled copy of the depth, for the overlay's fragment shader.
    pub depth_copy: Image,
    depth_output: bool,
}

impl DepthOverlay {
    /// The passes of `name` over the output, the scene cleared to `clear`.
    pub fn new(setup: &Setup, name: &str, clear: [f32; 4]) -> Result<DepthOverlay> {
        let ctx = setup.ctx;
        let out = setup.output_state;
        // The depth's state between frames: what the overlay pass leaves it in (the frame
        // loop's copy when depth is read back).
        let rest = if setup.depth_output {
            Access::TransferRead
        } else {
            Access::DepthStencilReadOnly
        };
        let scene_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                &format!("{name}.scene"),
                vec![
                    Attachment::color("output", setup.color_format, clear)
                        .before(out)
                        .after(Access::ColorAttachmentWrite),
                    Attachment::depth("depth", DEPTH_FORMAT)
                        .store(vk::AttachmentStoreOp::STORE)
                        .before(rest)
                        .after(Access::TransferRead),
                ],
            ),
        )?;
        let overlay_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                &format!("{name}.overlay"),
                vec![
                    Attachment::color("output", setup.color_format, [0.0; 4])
                        .load(vk::AttachmentLoadOp::LOAD)
                        .before(Access::ColorAttachmentWrite)
                        .after(out),
                    Attachment::depth("depth", DEPTH_FORMAT)
                        .load(vk::AttachmentLoadOp::LOAD)
                        .store(if setup.depth_output {
                            vk::AttachmentStoreOp::STORE
                        } else {
                            vk::AttachmentStoreOp::DONT_CARE
                        })
                        .read_only_in(0)
                        .before(Access::TransferRead)
                        .after(rest),
                ],
            ),
        )?;
        let depth = depth_image(setup, name)?;
        let depth_copy = Image::new(
            ctx,
            ImageDesc::new_2d(
                setup.extent.width,
                setup.extent.height,
                DEPTH_FORMAT,
                vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            ),
            &format!("{name}.depth-copy"),
        )?;
        let fbs = |rp: &RenderPass, label: &str| {
            setup
                .outputs
                .iter()
                .enumerate()
                .map(|(i, o)| {
                    rp.framebuffer(
                        &[o.view(), depth.view()],
                        setup.extent,
                        &format!("{name}.{label}{i}"),
                    )
                })
                .collect::<Result<Vec<_>>>()
        };
        let (scene_fbs, overlay_fbs) = (
            fbs(&scene_pass, "scene-fb")?,
            fbs(&overlay_pass, "overlay-fb")?,
        );
        Ok(DepthOverlay {
            name: name.to_string(),
            scene_pass,
            overlay_pass,
            scene_fbs,
            overlay_fbs,
            depth,
            depth_copy,
            depth_output: setup.depth_output,
        })
    }

    fn fb<'a>(&self, fbs: &'a [Framebuffer], slot: usize) -> Result<&'a Framebuffer> {
        fbs.get(slot).ok_or_else(|| {
            Error::Parameter(format!("{}: no framebuffer for slot {slot}", self.name))
        })
    }

    /// Opens the pass `scene` and its render pass.
    pub fn begin_scene(&self, frame: &mut Frame) -> Result<()> {
        let output = frame.output;
        frame.begin(Pass::new("scene").render_pass(&self.scene_pass, &[output, &self.depth]))?;
        self.scene_pass
            .begin(frame.cmd, self.fb(&self.scene_fbs, frame.slot)?);
        Ok(())
    }

    /// Ends the scene, records the pass `depth-copy` (`vkCmdCopyImage` of the depth aspect)
    /// and opens `pass` (its own declarations plus the copy's sampled read) on the overlay
    /// render pass.
    pub fn copy_and_begin_overlay(&self, frame: &mut Frame, pass: Pass) -> Result<()> {
        self.scene_pass.end(frame.cmd);
        frame.end_pass();
        frame.begin(
            Pass::new("depth-copy")
                .image(&self.depth, Access::TransferRead)
                .image(&self.depth_copy, Access::TransferWrite),
        )?;
        let layers = vk::ImageSubresourceLayers::default()
            .aspect_mask(vk::ImageAspectFlags::DEPTH)
            .layer_count(1);
        let e = frame.extent;
        // SAFETY: outside any render pass; both images are e-sized D32 in the layouts the seam
        // above put them in.
        unsafe {
            frame.ctx.device().cmd_copy_image(
                frame.cmd,
                self.depth.raw(),
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                self.depth_copy.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[vk::ImageCopy::default()
                    .src_subresource(layers)
                    .dst_subresource(layers)
                    .extent(vk::Extent3D {
                        width: e.width,
                        height: e.height,
                        depth: 1,
                    })],
            )
        };
        frame.end_pass();
        let output = frame.output;
        frame.begin(
            pass.image(&self.depth_copy, Access::FragmentShaderRead)
                .render_pass(&self.overlay_pass, &[output, &self.depth]),
        )?;
        self.overlay_pass
            .begin(frame.cmd, self.fb(&self.overlay_fbs, frame.slot)?);
        Ok(())
    }

    pub fn end_overlay(&self, frame: &mut Frame) {
        self.overlay_pass.end(frame.cmd);
        frame.end_pass();
    }

    /// The depth buffer, when the frame loop reads it back.
    pub fn depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }
}
