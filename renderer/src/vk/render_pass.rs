//! Explicit `VkRenderPass`es with named attachments, load/store ops, subpasses (input
//! attachments included) and dependencies. The external dependencies and the initial/final
//! layouts follow from each attachment's access state before and after the pass.
//!
//! Multisampling: an attachment has a sample count ([`Attachment::samples`]) and may name the
//! single-sampled attachment it is resolved into ([`Attachment::resolve_to`]); the resolve
//! happens at the end of the last subpass that writes it as a color attachment.
//!
//! Read-only depth: a subpass's depth reference is DEPTH_STENCIL_READ_ONLY_OPTIMAL (tests
//! without writes) where the depth attachment says so ([`Attachment::read_only_in`]) or where the
//! same subpass also reads it as an input attachment (the only way both uses are valid at once).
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
    /// Samples per texel; the framebuffer's image must have the same count.
    pub samples: vk::SampleCountFlags,
    /// The attachment (by index) this multisampled color attachment is resolved into.
    pub resolve: Option<usize>,
    /// Bit `i` set: in subpass `i` this depth attachment is bound read-only.
    pub read_only_subpasses: u32,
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
            samples: vk::SampleCountFlags::TYPE_1,
            resolve: None,
            read_only_subpasses: 0,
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
            samples: vk::SampleCountFlags::TYPE_1,
            resolve: None,
            read_only_subpasses: 0,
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
    /// Multisampled with `n` samples (the image must be created with `ImageDesc::samples(n)`).
    pub fn samples(mut self, n: u32) -> Self {
        self.samples = vk::SampleCountFlags::from_raw(n);
        self
    }
    /// Resolves this multisampled color attachment into attachment `target` (single-sampled,
    /// same format) at the end of the last subpass that writes it. The target is usually
    /// `load(DONT_CARE)`; this attachment itself can then be `store(DONT_CARE)`.
    pub fn resolve_to(mut self, target: usize) -> Self {
        self.resolve = Some(target);
        self
    }
    /// In subpass `subpass` this depth attachment is bound read-only (depth tests without
    /// writes, layout DEPTH_STENCIL_READ_ONLY_OPTIMAL), so it can be sampled or read as an
    /// input attachment at the same time. May be called for several subpasses (0..32).
    pub fn read_only_in(mut self, subpass: u32) -> Self {
        if subpass < 32 {
            self.read_only_subpasses |= 1 << subpass;
        }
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
    /// One subpass writing every color attachment and the depth attachment, if any; an
    /// attachment another one resolves into is written by that resolve, not as a color.
    pub fn single(name: &str, attachments: Vec<Attachment>) -> Self {
        let colors = (0..attachments.len())
            .filter(|&i| !attachments[i].is_depth())
            .filter(|&i| !attachments.iter().any(|a| a.resolve == Some(i)))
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
    /// Whether subpass `subpass` binds its depth attachment read-only: the attachment says so
    /// ([`Attachment::read_only_in`]) or the subpass also reads it as an input attachment.
    pub fn depth_read_only(&self, subpass: usize) -> bool {
        let Some(sp) = self.subpasses.get(subpass) else {
            return false;
        };
        let Some(d) = sp.depth else {
            return false;
        };
        let flagged = subpass < 32
            && self
                .attachments
                .get(d)
                .is_some_and(|a| a.read_only_subpasses & (1 << subpass) != 0);
        flagged || sp.inputs.contains(&d)
    }

    /// The layout of subpass `subpass`'s depth reference.
    pub fn depth_layout(&self, subpass: usize) -> vk::ImageLayout {
        if self.depth_read_only(subpass) {
            vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL
        } else {
            vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL
        }
    }

    /// The subpass whose end resolves attachment `i` (the last that uses it as a color
    /// attachment), if it has a resolve target.
    pub fn resolve_subpass(&self, i: usize) -> Option<usize> {
        self.attachments.get(i)?.resolve?;
        self.subpasses.iter().rposition(|s| s.colors.contains(&i))
    }

    /// The resolve references of subpass `subpass`: one per color attachment (UNUSED where
    /// none is resolved there), or empty when it resolves nothing.
    pub fn resolve_refs(&self, subpass: usize) -> Vec<vk::AttachmentReference> {
        let Some(sp) = self.subpasses.get(subpass) else {
            return Vec::new();
        };
        let refs: Vec<vk::AttachmentReference> = sp
            .colors
            .iter()
            .map(|&c| match self.attachments[c].resolve {
                Some(t) if self.resolve_subpass(c) == Some(subpass) => vk::AttachmentReference {
                    attachment: t as u32,
                    layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                },
                _ => vk::AttachmentReference {
                    attachment: vk::ATTACHMENT_UNUSED,
                    layout: vk::ImageLayout::UNDEFINED,
                },
            })
            .collect();
        if refs.iter().all(|r| r.attachment == vk::ATTACHMENT_UNUSED) {
            Vec::new()
        } else {
            refs
        }
    }

    /// Attachment indices subpass `subpass` resolves into.
    fn resolve_targets(&self, subpass: usize) -> Vec<usize> {
        self.resolve_refs(subpass)
            .iter()
            .filter(|r| r.attachment != vk::ATTACHMENT_UNUSED)
            .map(|r| r.attachment as usize)
            .collect()
    }

    /// Checks the description against Vulkan's rules for attachments and subpasses.
    pub fn validate(&self) -> Result<()> {
        let name = &self.name;
        let err = |m: String| Err(Error::Pipeline(format!("render pass '{name}': {m}")));
        if self.subpasses.is_empty() {
            return err("it has no subpass".into());
        }
        let n = self.attachments.len();
        let bad = |i: &usize| *i >= n;
        if self.subpasses.iter().any(|s| {
            s.colors.iter().any(bad)
                || s.inputs.iter().any(bad)
                || s.depth.as_ref().is_some_and(bad)
        }) {
            return err("attachment index out of range".into());
        }
        for (i, a) in self.attachments.iter().enumerate() {
            let s = a.samples.as_raw();
            if !s.is_power_of_two() || s > 64 {
                return err(format!(
                    "attachment {i} '{}' has {s} samples (1, 2, 4, ..., 64)",
                    a.name
                ));
            }
            if a.read_only_subpasses != 0 {
                if !a.is_depth() {
                    return err(format!(
                        "attachment {i} '{}' is not a depth attachment: it cannot be read-only depth",
                        a.name
                    ));
                }
                let beyond = a.read_only_subpasses >> self.subpasses.len().min(31);
                if self.subpasses.len() < 32 && beyond != 0 {
                    return err(format!(
                        "attachment {i} '{}' is read-only in a subpass the pass does not have",
                        a.name
                    ));
                }
            }
            let Some(t) = a.resolve else { continue };
            let Some(target) = self.attachments.get(t) else {
                return err(format!(
                    "attachment {i} '{}' resolves into attachment {t}, which does not exist",
                    a.name
                ));
            };
            if a.is_depth() {
                return Err(Error::Unsupported(format!(
                    "render pass '{name}': attachment {i} '{}': depth resolves need \
                     VK_KHR_depth_stencil_resolve (render pass 2), which ashlar does not use",
                    a.name
                )));
            }
            if t == i || a.samples == vk::SampleCountFlags::TYPE_1 {
                return err(format!(
                    "attachment {i} '{}' is resolved but is not multisampled",
                    a.name
                ));
            }
            if target.samples != vk::SampleCountFlags::TYPE_1 || target.format != a.format {
                return err(format!(
                    "attachment {i} '{}' resolves into '{}', which must be single-sampled and \
                     of the same format ({:?})",
                    a.name, target.name, a.format
                ));
            }
            let Some(sp) = self.resolve_subpass(i) else {
                return err(format!(
                    "attachment {i} '{}' has a resolve target but no subpass writes it as color",
                    a.name
                ));
            };
            let s = &self.subpasses[sp];
            if s.colors.contains(&t) || s.inputs.contains(&t) || s.depth == Some(t) {
                return err(format!(
                    "subpass {sp} resolves into '{}' and uses it too",
                    target.name
                ));
            }
        }
        for (k, s) in self.subpasses.iter().enumerate() {
            let mut counts = s
                .colors
                .iter()
                .chain(s.depth.iter())
                .map(|&i| self.attachments[i].samples);
            if let Some(first) = counts.next() {
                if counts.any(|c| c != first) {
                    return err(format!(
                        "subpass {k}: its color and depth attachments have different sample \
                         counts"
                    ));
                }
            }
        }
        Ok(())
    }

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
            if a.samples != vk::SampleCountFlags::TYPE_1 || a.resolve.is_some() {
                let resolve = a
                    .resolve
                    .and_then(|t| self.attachments.get(t))
                    .map(|t| format!(", resolved into {}", t.name))
                    .unwrap_or_default();
                let _ = writeln!(out, "    {} samples{resolve}", a.samples.as_raw());
            }
        }
        for (i, sp) in self.subpasses.iter().enumerate() {
            let _ = writeln!(
                out,
                "  subpass {i}: colors {:?}, depth {:?}{}, inputs {:?}",
                sp.colors,
                sp.depth,
                if self.depth_read_only(i) {
                    " (read-only)"
                } else {
                    ""
                },
                sp.inputs
            );
            let resolves = self.resolve_targets(i);
            if !resolves.is_empty() {
                let _ = writeln!(out, "    resolves into {resolves:?}");
            }
        }
        for d in &self.dependencies {
            let _ = writeln!(
                out,
                "  dependency subpass {} -> {}: {:?} -> {:?} (BY_REGION)",
                d.src, d.dst, d.from, d.to
            );
        }
        let _ = writeln!(out, "  {}", self.bandwidth());
        out
    }

    /// Attachment memory traffic per pixel: bytes loaded from memory (LOAD), stored to it
    /// (STORE) and kept on chip (neither: a tiler never writes them out), summed over
    /// attachments and samples; formats of unknown size are named instead.
    pub fn bandwidth(&self) -> String {
        let (mut loaded, mut stored, mut on_chip) = (0u32, 0u32, 0u32);
        let mut unknown = Vec::new();
        for a in &self.attachments {
            let Some(b) = super::image::format_texel_size(a.format) else {
                unknown.push(format!("{:?}", a.format));
                continue;
            };
            let b = b * a.samples.as_raw();
            let load = a.load == vk::AttachmentLoadOp::LOAD
                || a.stencil_load == vk::AttachmentLoadOp::LOAD;
            let store = a.store == vk::AttachmentStoreOp::STORE
                || a.stencil_store == vk::AttachmentStoreOp::STORE;
            if load {
                loaded += b;
            }
            if store {
                stored += b;
            }
            if !load && !store {
                on_chip += b;
            }
        }
        let mut s = format!(
            "attachment bytes per pixel: {loaded} loaded, {stored} stored, {on_chip} on chip only"
        );
        if !unknown.is_empty() {
            s.push_str(&format!(" (sizes unknown: {})", unknown.join(", ")));
        }
        s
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
        desc.validate()?;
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
                    .samples(a.samples)
                    .load_op(a.load)
                    .store_op(a.store)
                    .stencil_load_op(a.stencil_load)
                    .stencil_store_op(a.stencil_store)
                    .initial_layout(initial)
                    .final_layout(a.after.layout())
            })
            .collect();
        struct Refs {
            colors: Vec<vk::AttachmentReference>,
            resolves: Vec<vk::AttachmentReference>,
            depth: Option<vk::AttachmentReference>,
            inputs: Vec<vk::AttachmentReference>,
        }
        let refs: Vec<Refs> = desc
            .subpasses
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let colors = s
                    .colors
                    .iter()
                    .map(|&i| vk::AttachmentReference {
                        attachment: i as u32,
                        layout: vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
                    })
                    .collect();
                let depth_layout = desc.depth_layout(k);
                let depth = s.depth.map(|i| vk::AttachmentReference {
                    attachment: i as u32,
                    layout: depth_layout,
                });
                // Every reference to one attachment in a subpass has one layout: the depth
                // attachment read as an input keeps its read-only depth layout.
                let inputs = s
                    .inputs
                    .iter()
                    .map(|&i| vk::AttachmentReference {
                        attachment: i as u32,
                        layout: if s.depth == Some(i) {
                            depth_layout
                        } else {
                            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL
                        },
                    })
                    .collect();
                Refs {
                    colors,
                    resolves: desc.resolve_refs(k),
                    depth,
                    inputs,
                }
            })
            .collect();
        let subpasses: Vec<vk::SubpassDescription> = refs
            .iter()
            .map(|r| {
                let mut s = vk::SubpassDescription::default()
                    .pipeline_bind_point(vk::PipelineBindPoint::GRAPHICS)
                    .color_attachments(&r.colors)
                    .input_attachments(&r.inputs);
                if !r.resolves.is_empty() {
                    s = s.resolve_attachments(&r.resolves);
                }
                if let Some(d) = &r.depth {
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
        // happen there). A resolve target is written (as a color attachment) by its subpass.
        let resolve_targets: Vec<Vec<usize>> = (0..desc.subpasses.len())
            .map(|k| desc.resolve_targets(k))
            .collect();
        let uses = |i: usize, k: usize| {
            let s = &desc.subpasses[k];
            s.colors.contains(&i)
                || s.inputs.contains(&i)
                || s.depth == Some(i)
                || resolve_targets[k].contains(&i)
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
        let count = desc.subpasses.len();
        for (i, a) in desc.attachments.iter().enumerate() {
            let first = (0..count).find(|&k| uses(i, k)).unwrap_or(0);
            let last = (0..count).rev().find(|&k| uses(i, k)).unwrap_or(count - 1);
            // The full source stage also orders earlier reads before the new writes
            // (write-after-read).
            let (s, ac) = src_masks(a.before);
            let (mut ds, mut da) = dst_masks(use_state(a));
            if desc.subpasses[first].inputs.contains(&i) {
                // Read as an input attachment by the fragment shader of its first subpass.
                let (is, ia) = dst_masks(Access::InputAttachmentRead);
                ds |= is;
                da |= ia;
            }
            merge(vk::SUBPASS_EXTERNAL, first as u32, (s, ac, ds, da));
            let (mut s, ac) = src_masks(use_state(a));
            if desc.subpasses[last].inputs.contains(&i) {
                // Its last readers (the fragment shader) finish before the final transition.
                s |= Access::InputAttachmentRead.info().stage;
            }
            let (ds, da) = dst_masks(a.after);
            merge(last as u32, vk::SUBPASS_EXTERNAL, (s, ac, ds, da));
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
        self.framebuffer_layered(views, extent, 1, name)
    }

    /// A framebuffer of `layers` layers over array views (`Image::view` of a 2D array or cube
    /// map, with at least `layers` layers): a geometry shader picks the layer each primitive is
    /// rendered into with `gl_Layer` (layered rendering, e.g. a cube map in one pass).
    pub fn framebuffer_layered(
        &self,
        views: &[vk::ImageView],
        extent: vk::Extent2D,
        layers: u32,
        name: &str,
    ) -> Result<Framebuffer> {
        let max = self.ctx.limits().max_framebuffer_layers;
        if layers == 0 || layers > max {
            return Err(Error::Size(format!(
                "framebuffer '{name}': {layers} layers (the device allows 1..={max})"
            )));
        }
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
            .layers(layers);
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

#[cfg(test)]
mod tests {
    use super::*;

    const COLOR: vk::Format = vk::Format::R8G8B8A8_UNORM;
    const DEPTH: vk::Format = vk::Format::D32_SFLOAT;

    fn two_subpasses(depth: Attachment, inputs: Vec<usize>) -> RenderPassDesc {
        RenderPassDesc {
            name: "t".into(),
            attachments: vec![Attachment::color("c", COLOR, [0.0; 4]), depth],
            subpasses: vec![
                Subpass {
                    colors: vec![],
                    depth: Some(1),
                    inputs: vec![],
                },
                Subpass {
                    colors: vec![0],
                    depth: Some(1),
                    inputs,
                },
            ],
            dependencies: Vec::new(),
        }
    }

    #[test]
    fn depth_is_writable_unless_said_or_read_as_input() {
        let d = two_subpasses(Attachment::depth("d", DEPTH), vec![]);
        assert!(d.validate().is_ok());
        for k in 0..2 {
            assert!(!d.depth_read_only(k));
            assert_eq!(
                d.depth_layout(k),
                vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL
            );
        }
        // Explicitly read-only in subpass 1 only.
        let d = two_subpasses(Attachment::depth("d", DEPTH).read_only_in(1), vec![]);
        assert!(d.validate().is_ok());
        assert!(!d.depth_read_only(0));
        assert_eq!(
            d.depth_layout(1),
            vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL
        );
        // Bound as depth and read as an input attachment in the same subpass: read-only.
        let d = two_subpasses(Attachment::depth("d", DEPTH), vec![1]);
        assert!(d.validate().is_ok());
        assert!(!d.depth_read_only(0));
        assert!(d.depth_read_only(1));
        assert!(d.describe().contains("depth Some(1) (read-only)"));
    }

    #[test]
    fn bandwidth_counts_loads_stores_and_on_chip_bytes() {
        // Colour RGBA8 cleared and stored (4 B out); depth D32 cleared and discarded (4 B on
        // chip); a 4x RGBA16F attachment loaded and stored (32 B in and out).
        let mut d = two_subpasses(Attachment::depth("d", DEPTH), vec![]);
        d.attachments.push(
            Attachment::color("m", vk::Format::R16G16B16A16_SFLOAT, [0.0; 4])
                .samples(4)
                .load(vk::AttachmentLoadOp::LOAD),
        );
        assert_eq!(
            d.bandwidth(),
            "attachment bytes per pixel: 32 loaded, 36 stored, 4 on chip only"
        );
        assert!(d.describe().contains("36 stored"));
    }

    #[test]
    fn read_only_needs_a_depth_attachment_and_a_subpass() {
        let mut d = two_subpasses(Attachment::depth("d", DEPTH).read_only_in(2), vec![]);
        assert!(d.validate().is_err(), "there is no subpass 2");
        d.attachments[0] = Attachment::color("c", COLOR, [0.0; 4]).read_only_in(0);
        d.attachments[1] = Attachment::depth("d", DEPTH);
        assert!(
            d.validate().is_err(),
            "a color attachment is never read-only depth"
        );
    }

    fn msaa(samples: u32) -> RenderPassDesc {
        RenderPassDesc::single(
            "msaa",
            vec![
                Attachment::color("ms", COLOR, [0.0; 4])
                    .samples(samples)
                    .resolve_to(2)
                    .store(vk::AttachmentStoreOp::DONT_CARE),
                Attachment::depth("d", DEPTH).samples(samples),
                Attachment::color("resolved", COLOR, [0.0; 4])
                    .load(vk::AttachmentLoadOp::DONT_CARE),
            ],
        )
    }

    #[test]
    fn resolve_references_follow_the_color_attachments() {
        let mut d = msaa(4);
        // `single` leaves the resolve target out of the colors: the resolve writes it.
        assert_eq!(d.subpasses[0].colors, vec![0]);
        assert_eq!(d.subpasses[0].depth, Some(1));
        assert!(d.validate().is_ok(), "{}", d.describe());
        let r = d.resolve_refs(0);
        assert_eq!(r.len(), 1, "one resolve reference per color attachment");
        assert_eq!(r[0].attachment, 2);
        assert_eq!(r[0].layout, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL);
        assert_eq!(d.resolve_subpass(0), Some(0));
        assert!(d.describe().contains("4 samples, resolved into resolved"));
        // Two colors, the second not resolved: UNUSED in its slot.
        d.attachments
            .push(Attachment::color("ms2", COLOR, [0.0; 4]).samples(4));
        d.subpasses[0].colors = vec![0, 3];
        let r = d.resolve_refs(0);
        assert_eq!(r.len(), 2);
        assert_eq!(r[1].attachment, vk::ATTACHMENT_UNUSED);
    }

    #[test]
    fn resolves_happen_in_the_last_subpass_writing_the_color() {
        let mut d = msaa(4);
        d.subpasses = vec![
            Subpass {
                colors: vec![0],
                depth: Some(1),
                inputs: vec![],
            },
            Subpass {
                colors: vec![0],
                depth: Some(1),
                inputs: vec![],
            },
        ];
        assert!(d.validate().is_ok());
        assert!(d.resolve_refs(0).is_empty());
        assert_eq!(d.resolve_refs(1).len(), 1);
    }

    #[test]
    fn invalid_multisampling_is_refused() {
        // Using the resolve target as a color of the resolving subpass.
        let mut d = msaa(4);
        d.subpasses[0].colors = vec![0, 2];
        assert!(d.validate().is_err());
        let mut d = msaa(4);
        // Color and depth sample counts differ.
        d.attachments[1] = Attachment::depth("d", DEPTH).samples(2);
        assert!(d.validate().is_err());
        // A single-sampled attachment resolved.
        let d = msaa(1);
        assert!(d.validate().is_err());
        // Not a power of two.
        let d = msaa(3);
        assert!(d.validate().is_err());
        // A resolve target of another format.
        let mut d = msaa(4);
        d.attachments[2] = Attachment::color("resolved", vk::Format::R16G16B16A16_SFLOAT, [0.0; 4]);
        assert!(d.validate().is_err());
        // Depth resolves are not available in render pass 1.
        let mut d = msaa(4);
        d.attachments[1] = Attachment::depth("d", DEPTH).samples(4).resolve_to(2);
        assert!(matches!(d.validate(), Err(Error::Unsupported(_))));
    }
}
