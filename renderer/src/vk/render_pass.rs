//! Explicit `VkRenderPass`es with named attachments, load/store ops, subpasses (input
//! attachments included) and dependencies. The external dependencies and the initial/final
//! layouts follow from each attachment's access state before and after the pass.
use super::context::{Context, Deferred};
use super::sync::{src_masks, Access};
use crate::error::{Error, Result, VkCall};
use ash::vk;

/// One attachment of a render pass.
#[derive(Clone, Copy)]
pub struct Attachment {
    pub name: &'static str,
    pub format: vk::Format,
    pub load: vk::AttachmentLoadOp,
    pub store: vk::AttachmentStoreOp,
    /// The state the image is in before the pass (the source of the external dependency).
    pub before: Access,
    /// The state the pass leaves it in (its final layout and the outgoing dependency).
    pub after: Access,
    pub clear: vk::ClearValue,
    /// Load/store of the stencil aspect (formats with stencil only).
    pub stencil_load: vk::AttachmentLoadOp,
    pub stencil_store: vk::AttachmentStoreOp,
}

impl Attachment {
    /// A color target cleared to `rgba` and stored.
    pub fn color(name: &'static str, format: vk::Format, rgba: [f32; 4]) -> Self {
        Self {
            name,
            format,
            load: vk::AttachmentLoadOp::CLEAR,
            store: vk::AttachmentStoreOp::STORE,
            before: Access::Nothing,
            after: Access::ColorAttachmentWrite,
            clear: vk::ClearValue {
                color: vk::ClearColorValue { float32: rgba },
            },
            stencil_load: vk::AttachmentLoadOp::DONT_CARE,
            stencil_store: vk::AttachmentStoreOp::DONT_CARE,
        }
    }
    /// A depth buffer cleared to 1 (far) and discarded after the pass.
    pub fn depth(name: &'static str, format: vk::Format) -> Self {
        Self {
            name,
            format,
            load: vk::AttachmentLoadOp::CLEAR,
            store: vk::AttachmentStoreOp::DONT_CARE,
            before: Access::Nothing,
            after: Access::DepthAttachmentWrite,
            clear: vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            },
            stencil_load: vk::AttachmentLoadOp::DONT_CARE,
            stencil_store: vk::AttachmentStoreOp::DONT_CARE,
        }
    }
    pub fn before(mut self, a: Access) -> Self {
        self.before = a;
        self
    }
    pub fn after(mut self, a: Access) -> Self {
        self.after = a;
        self
    }
    pub fn store(mut self, s: vk::AttachmentStoreOp) -> Self {
        self.store = s;
        self
    }
    pub fn load(mut self, l: vk::AttachmentLoadOp) -> Self {
        self.load = l;
        self
    }
    /// Load/store ops of the stencil aspect.
    pub fn stencil(mut self, load: vk::AttachmentLoadOp, store: vk::AttachmentStoreOp) -> Self {
        self.stencil_load = load;
        self.stencil_store = store;
        self
    }
    fn is_depth(&self) -> bool {
        super::image::format_aspect(self.format).contains(vk::ImageAspectFlags::DEPTH)
    }
}

/// Attachment indices a subpass uses.
#[derive(Clone, Debug, Default)]
pub struct Subpass {
    pub colors: Vec<usize>,
    pub depth: Option<usize>,
    pub inputs: Vec<usize>,
}

/// A dependency between two subpasses, by access state.
#[derive(Clone, Copy, Debug)]
pub struct SubpassDependency {
    pub src: u32,
    pub dst: u32,
    pub from: Access,
    pub to: Access,
}

#[derive(Clone)]
pub struct RenderPassDesc {
    pub name: String,
    pub attachments: Vec<Attachment>,
    pub subpasses: Vec<Subpass>,
    pub dependencies: Vec<SubpassDependency>,
}

impl RenderPassDesc {
    /// One subpass writing every color attachment and the depth attachment, if any.
    pub fn single(name: &str, attachments: Vec<Attachment>) -> Self {
        let colors = (0..attachments.len())
            .filter(|&i| !attachments[i].is_depth())
            .collect();
        let depth = (0..attachments.len()).find(|&i| attachments[i].is_depth());
        Self {
            name: name.into(),
            attachments,
            subpasses: vec![Subpass {
                colors,
                depth,
                inputs: Vec::new(),
            }],
            dependencies: Vec::new(),
        }
    }
}

impl RenderPassDesc {
    /// The attachments, subpasses and dependencies as text (for `ashlar explain`).
    pub fn describe(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let _ = writeln!(out, "render pass '{}':", self.name);
        for (i, a) in self.attachments.iter().enumerate() {
            let _ = writeln!(
                out,
                "  attachment {i} {}: {:?}, load {:?} store {:?}, {:?} -> {:?} (final layout {:?})",
                a.name,
                a.format,
                a.load,
                a.store,
                a.before,
                a.after,
                a.after.layout()
            );
        }
        for (i, sp) in self.subpasses.iter().enumerate() {
            let _ = writeln!(
                out,
                "  subpass {i}: colors {:?}, depth {:?}, inputs {:?}",
                sp.colors, sp.depth, sp.inputs
            );
        }
        for d in &self.dependencies {
            let _ = writeln!(
                out,
                "  dependency subpass {} -> {}: {:?} -> {:?} (BY_REGION)",
                d.src, d.dst, d.from, d.to
            );
        }
        out
    }
}

pub struct RenderPass {
    ctx: Context,
    pub raw: vk::RenderPass,
    pub desc: RenderPassDesc,
}

fn dst_masks(a: Access) -> (vk::PipelineStageFlags, vk::AccessFlags) {
    let i = a.info();
    (i.stage, i.access)
}

impl RenderPass {
    pub fn new(ctx: &Context, desc: RenderPassDesc) -> Result<RenderPass> {
        if desc.subpasses.is_empty() {
            return Err(Error::Pipeline(format!(
                "render pass '{}' has no subpass",
                desc.name
            )));
        }
        let n = desc.attachments.len();
        let bad = |i: &usize| *i >= n;
        if desc.subpasses.iter().any(|s| {
            s.colors.iter().any(bad)
                || s.inputs.iter().any(bad)
                || s.depth.as_ref().is_some_and(bad)
        }) {
            return Err(Error::Pipeline(format!(
                "render pass '{}': attachment index out of range",
                desc.name
            )));
        }
        let attachments: Vec<vk::AttachmentDescription> = desc
            .attachments
            .iter()
            .map(|a| {
                // Cleared or don't-care contents: the old layout may be discarded.
                let initial = if a.load == vk::AttachmentLoadOp::LOAD
                    || a.stencil_load == vk::AttachmentLoadOp::LOAD
                {
                    a.before.layout()
                } else {
                    vk::ImageLayout::UNDEFINED
                };
                vk::AttachmentDescription::default()
                    .format(a.format)
                    .samples(vk::SampleCountFlags::TYPE_1)
                    .load_op(a.load)
                    .store_op(a.store)
                    .stencil_load_op(a.stencil_load)
                    .stencil_store_op(a.stencil_store)
                    .initial_layout(initial)
                    .final_layout(a.after.layout())
            })
            .collect();
        let refs: Vec<(
            Vec<vk::AttachmentReference>,
            Option<vk::AttachmentReference>,
            Vec<vk::AttachmentReference>,
        )> = desc
            .subpasses
            .iter()
            .map(|s| {
                let colors = s
                    .colors
                    .iter()
                    .map(|&i| vk::AttachmentReference {
                        attachment: i as u32,
                        layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    })
                    .collect();
                let depth = s.depth.map(|i| vk::AttachmentReference {
                    attachment: i as u32,
                    layout: vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                });
                let inputs = s
                    .inputs
                    .iter()
                    .map(|&i| vk::AttachmentReference {
                        attachment: i as u32,
                        layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                    })
                    .collect();
                (colors, depth, inputs)
            })
            .collect();
        let subpasses: Vec<vk::SubpassDescription> = refs
            .iter()
            .map(|(c, d, i)| {
                let mut s = vk::SubpassDescription::default()
                    .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
                    .color_attachments(c)
                    .input_attachments(i);
                if let Some(d) = d {
                    s = s.depth_stencil_attachment(d);
                }
                s
            })
            .collect();
        // External dependencies from the attachments' before/after states.
        let use_state = |a: &Attachment| {
            if a.is_depth() {
                Access::DepthAttachmentWrite
            } else {
                Access::ColorAttachmentWrite
            }
        };
        // External dependencies from the attachments' before/after states, one into the first
        // subpass that uses each attachment and one out of the last (their layout transitions
        // happen there).
        let uses = |i: usize, s: &Subpass| {
            s.colors.contains(&i) || s.inputs.contains(&i) || s.depth == Some(i)
        };
        let mut deps: Vec<vk::SubpassDependency> = Vec::new();
        let mut merge = |src: u32,
                         dst: u32,
                         m: (
            vk::PipelineStageFlags,
            vk::AccessFlags,
            vk::PipelineStageFlags,
            vk::AccessFlags,
        )| {
            if let Some(d) = deps
                .iter_mut()
                .find(|d| d.src_subpass == src && d.dst_subpass == dst)
            {
                d.src_stage_mask |= m.0;
                d.src_access_mask |= m.1;
                d.dst_stage_mask |= m.2;
                d.dst_access_mask |= m.3;
            } else {
                deps.push(
                    vk::SubpassDependency::default()
                        .src_subpass(src)
                        .dst_subpass(dst)
                        .src_stage_mask(m.0)
                        .src_access_mask(m.1)
                        .dst_stage_mask(m.2)
                        .dst_access_mask(m.3),
                );
            }
        };
        for (i, a) in desc.attachments.iter().enumerate() {
            let first = desc.subpasses.iter().position(|s| uses(i, s)).unwrap_or(0) as u32;
            let last = desc
                .subpasses
                .iter()
                .rposition(|s| uses(i, s))
                .unwrap_or(desc.subpasses.len() - 1) as u32;
            // The full source stage also orders earlier reads before the new writes
            // (write-after-read).
            let (s, ac) = src_masks(a.before);
            let (ds, da) = dst_masks(use_state(a));
            merge(vk::SUBPASS_EXTERNAL, first, (s, ac, ds, da));
            let (s, ac) = src_masks(use_state(a));
            let (ds, da) = dst_masks(a.after);
            merge(last, vk::SUBPASS_EXTERNAL, (s, ac, ds, da));
        }
        for d in &desc.dependencies {
            let (ss, sa) = src_masks(d.from);
            let (ds, da) = dst_masks(d.to);
            deps.push(
                vk::SubpassDependency::default()
                    .src_subpass(d.src)
                    .dst_subpass(d.dst)
                    .src_stage_mask(ss)
                    .src_access_mask(sa)
                    .dst_stage_mask(ds)
                    .dst_access_mask(da)
                    .dependency_flags(vk::DependencyFlags::BY_REGION),
            );
        }
        let info = vk::RenderPassCreateInfo::default()
            .attachments(&attachments)
            .subpasses(&subpasses)
            .dependencies(&deps);
        // SAFETY: all arrays are locals alive for the call.
        let raw =
            unsafe { ctx.device().create_render_pass(&info, None) }.call("vkCreateRenderPass")?;
        ctx.set_name(raw, &desc.name);
        Ok(RenderPass {
            ctx: ctx.clone(),
            raw,
            desc,
        })
    }

    /// A framebuffer over `views` (in attachment order).
    pub fn framebuffer(
        &self,
        views: &[vk::ImageView],
        extent: vk::Extent2D,
        name: &str,
    ) -> Result<Framebuffer> {
        if views.len() != self.desc.attachments.len() {
            return Err(Error::Pipeline(format!(
                "framebuffer '{name}': {} views for {} attachments",
                views.len(),
                self.desc.attachments.len()
            )));
        }
        let info = vk::FramebufferCreateInfo::default()
            .render_pass(self.raw)
            .attachments(views)
            .width(extent.width)
            .height(extent.height)
            .layers(1);
        // SAFETY: views are alive and match the attachments.
        let raw = unsafe { self.ctx.device().create_framebuffer(&info, None) }
            .call("vkCreateFramebuffer")?;
        self.ctx.set_name(raw, name);
        Ok(Framebuffer {
            ctx: self.ctx.clone(),
            raw,
            extent,
        })
    }

    /// Begins the pass with each attachment's clear value, and sets a full-size viewport/scissor.
    pub fn begin(&self, cmd: vk::CommandBuffer, fb: &Framebuffer) {
        let clears: Vec<vk::ClearValue> = self.desc.attachments.iter().map(|a| a.clear).collect();
        let area = vk::Rect2D {
            offset: vk::Offset2D { x: 0, y: 0 },
            extent: fb.extent,
        };
        let info = vk::RenderPassBeginInfo::default()
            .render_pass(self.raw)
            .framebuffer(fb.raw)
            .render_area(area)
            .clear_values(&clears);
        let d = self.ctx.device();
        let viewport = [vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: fb.extent.width as f32,
            height: fb.extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        }];
        // SAFETY: cmd is recording outside a render pass.
        unsafe {
            d.cmd_begin_render_pass(cmd, &info, vk::SubpassContents::INLINE);
            d.cmd_set_viewport(cmd, 0, &viewport);
            d.cmd_set_scissor(cmd, 0, &[area]);
        }
    }

    pub fn end(&self, cmd: vk::CommandBuffer) {
        // SAFETY: paired with begin.
        unsafe { self.ctx.device().cmd_end_render_pass(cmd) };
    }
}

impl Drop for RenderPass {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::RenderPass(self.raw));
    }
}

pub struct Framebuffer {
    ctx: Context,
    pub raw: vk::Framebuffer,
    pub extent: vk::Extent2D,
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::Framebuffer(self.raw));
    }
}
