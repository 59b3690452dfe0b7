//! Per-slot render targets: the depth attachment and image of a pass over the whole output, and
//! one framebuffer per frame slot (the slot's output image plus the technique's own images).
use crate::error::Result;
use crate::technique::Setup;
use crate::vk::{Access, Attachment, Framebuffer, Image, ImageDesc, RenderPass};
use ash::vk;

pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// The depth buffer: discarded after the pass, or stored and left for the frame loop's copy
/// when depth is read back. Either way the previous frame's use (its depth writes, or the copy)
/// must finish before this frame's clear.
pub fn depth_attachment(setup: &Setup) -> Attachment {
    let a = Attachment::depth("depth", DEPTH_FORMAT);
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
        ),
        &format!("{name}.depth"),
    )
}

/// One framebuffer per output slot: the slot's output image, then `depth` if any.
pub fn slot_framebuffers(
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
            let mut views = vec![out.view()];
            views.extend(depth.map(|d| d.view()));
            render_pass.framebuffer(&views, setup.extent, &format!("{name}.fb{i}"))
        })
        .collect()
}
