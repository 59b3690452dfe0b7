//! The pass list: each pass declares the images and buffers it uses with an [`Access`] state, and
//! a [`Tracker`] that knows every resource's last state derives the barriers at each seam — one
//! batched `vkCmdPipelineBarrier` per pass, holding every image and buffer barrier it needs.
//!
//! It is deliberately linear (the idea of kajiya's pass builder, without its graph): passes run
//! in the order they are recorded, nothing is reordered or aliased, no resource is hidden. The
//! raw commands stay in the technique. What the tracker derived can be printed
//! (`ashlar explain <technique>`), so the synchronization becomes something to read.
//!
//! The tracker persists across frames. Frames are recorded in submission order on one queue, and
//! a barrier's first synchronization scope covers every command submitted before it, so the state
//! a resource was left in by the previous frame — whatever its slot — is the right "before" for
//! this one. An explicit render pass synchronizes its attachments itself (its external subpass
//! dependencies come from each attachment's `before`/`after` state): for those the tracker only
//! checks that `before` is what it knows, and fails naming the pass and the image if not.
use super::buffer::Buffer;
use super::context::Context;
use super::image::Image;
use super::render_pass::RenderPass;
// The write bits come from the one table in `sync.rs` (transform-feedback writes included).
use super::sync::{Access, AccessInfo, WRITE_ACCESS};
use crate::error::{Error, Result};
use ash::vk;
use std::collections::HashMap;
use std::fmt::Write as _;

/// One resource a pass uses, and how.
#[derive(Clone, Copy)]
enum Use<'a> {
    Image(&'a Image, Access),
    Buffer(&'a Buffer, Access),
}

/// What one pass declares: its name, the resources it reads and writes outside render-pass
/// attachments, and the render pass (with the images of its framebuffer) it runs, if any.
pub struct Pass<'a> {
    pub(crate) name: &'a str,
    uses: Vec<Use<'a>>,
    attachments: Option<(&'a RenderPass, Vec<&'a Image>)>,
}

impl<'a> Pass<'a> {
    pub fn new(name: &'a str) -> Self {
        Pass {
            name,
            uses: Vec::new(),
            attachments: None,
        }
    }
    /// The pass uses `image` (all of it) in state `access`.
    pub fn image(mut self, image: &'a Image, access: Access) -> Self {
        self.uses.push(Use::Image(image, access));
        self
    }
    /// The pass uses `buffer` (all of it) in state `access`.
    pub fn buffer(mut self, buffer: &'a Buffer, access: Access) -> Self {
        self.uses.push(Use::Buffer(buffer, access));
        self
    }
    /// The pass runs `render_pass` on a framebuffer of `images` (in attachment order).
    pub fn render_pass(mut self, render_pass: &'a RenderPass, images: &[&'a Image]) -> Self {
        self.attachments = Some((render_pass, images.to_vec()));
        self
    }
}

/// What the tracker knows of one resource.
#[derive(Clone, Copy, Debug)]
struct State {
    /// The last access, as declared (for render-pass checks and explain).
    last: Access,
    layout: vk::ImageLayout,
    /// The last write not yet made visible to every later reader, with the stages and
    /// accesses it has been made visible to.
    write: Option<(vk::PipelineStageFlags, vk::AccessFlags)>,
    visible_stages: vk::PipelineStageFlags,
    visible_access: vk::AccessFlags,
    /// Stages that read since the last write (a later write must wait for them).
    readers: vk::PipelineStageFlags,
}

impl State {
    /// The state right after `access` completed with nothing else pending.
    fn after(access: Access, is_image: bool) -> State {
        State::after_info(access, access.info(), is_image)
    }

    /// The state right after a use with masks `i` (several declarations of one resource in a
    /// pass, merged), recorded as `access`.
    fn after_info(access: Access, i: AccessInfo, is_image: bool) -> State {
        let written = i.access & WRITE_ACCESS;
        State {
            last: access,
            layout: if is_image {
                i.layout
            } else {
                vk::ImageLayout::UNDEFINED
            },
            write: (!written.is_empty()).then_some((i.stage, written)),
            visible_stages: vk::PipelineStageFlags::empty(),
            visible_access: vk::AccessFlags::empty(),
            readers: if written.is_empty() {
                i.stage
            } else {
                vk::PipelineStageFlags::empty()
            },
        }
    }
}

/// One barrier the tracker derived, as `explain` prints it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DerivedBarrier {
    pub resource: String,
    pub from: Access,
    pub to: Access,
    pub src_stage: vk::PipelineStageFlags,
    pub src_access: vk::AccessFlags,
    pub dst_stage: vk::PipelineStageFlags,
    pub dst_access: vk::AccessFlags,
    /// (old, new) layout of an image barrier; `None` for a buffer.
    pub layouts: Option<(vk::ImageLayout, vk::ImageLayout)>,
}

/// What happened at one seam: the pass, what it declared, and the barriers recorded before it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Seam {
    pub frame: u64,
    pub pass: String,
    pub declared: Vec<(String, Access)>,
    /// Render-pass attachments: (image, before, after), checked against the tracker.
    pub attachments: Vec<(String, Access, Access)>,
    /// The render pass's description, the first time it is seen.
    pub render_pass: Option<String>,
    pub barriers: Vec<DerivedBarrier>,
}

/// Each resource's last state, across frames; derives and records the barriers of each seam.
#[derive(Default)]
pub struct Tracker {
    states: HashMap<u64, State>,
    frame: u64,
    log: Option<Vec<Seam>>,
}

fn key_image(i: &Image) -> u64 {
    vk::Handle::as_raw(i.raw())
}
fn key_buffer(b: &Buffer) -> u64 {
    vk::Handle::as_raw(b.raw())
}

/// The barrier (src stage, src access) needed before `to` given `s`, or `None`.
#[cfg(test)]
fn needed(
    s: &State,
    to: Access,
    is_image: bool,
) -> Option<(vk::PipelineStageFlags, vk::AccessFlags)> {
    needed_info(s, to.info(), is_image)
}

/// [`needed`] for the masks `t` of a (merged) use.
fn needed_info(
    s: &State,
    t: AccessInfo,
    is_image: bool,
) -> Option<(vk::PipelineStageFlags, vk::AccessFlags)> {
    let layout_change = is_image && s.layout != t.layout;
    let writes = !(t.access & WRITE_ACCESS).is_empty();
    let mut src_stage = vk::PipelineStageFlags::empty();
    let mut src_access = vk::AccessFlags::empty();
    if let Some((ws, wa)) = s.write {
        // Read-after-write not yet visible to this stage, or write-after-write.
        let visible =
            s.visible_stages.contains(t.stage) && s.visible_access.contains(t.access) && !writes;
        // An earlier barrier made the write available (it is visible to some stages, which are
        // among the readers): a later write or layout transition is ordered after it through
        // those readers (execution dependencies chain), and a transition's visibility operation
        // covers what is already available. Only a read that cannot see it yet names it again.
        let available = !s.visible_stages.is_empty();
        let needs_writer = if writes || layout_change {
            !available
        } else {
            !visible
        };
        if needs_writer {
            src_stage |= ws;
            src_access |= wa;
            // A layout transition in an earlier barrier made the write visible to other stages
            // only (a compute read, then a fragment read): chain through those stages, so this
            // barrier is also ordered after that transition.
            if !writes && available && is_image {
                src_stage |= s.visible_stages;
            }
        }
    }
    if (writes || layout_change) && !s.readers.is_empty() {
        // Write-after-read: an execution dependency on the readers.
        src_stage |= s.readers;
    }
    if src_stage.is_empty() && !layout_change {
        return None;
    }
    if src_stage.is_empty() {
        src_stage = vk::PipelineStageFlags::TOP_OF_PIPE;
    }
    Some((src_stage, src_access))
}

impl Tracker {
    pub fn new() -> Tracker {
        Tracker::default()
    }

    /// Declares the state `image` is in before any pass uses it (uploaded textures, the frame
    /// loop's outputs).
    pub fn assume_image(&mut self, image: &Image, access: Access) {
        let mut s = State::after(access, true);
        // Whoever put it there made it visible (uploads end with their own barrier).
        s.write = None;
        self.states.insert(key_image(image), s);
    }

    /// Declares the state `buffer` is in before any pass uses it.
    pub fn assume_buffer(&mut self, buffer: &Buffer, access: Access) {
        let mut s = State::after(access, false);
        s.write = None;
        self.states.insert(key_buffer(buffer), s);
    }

    /// Starts recording what is derived (for `ashlar explain`).
    pub fn start_log(&mut self) {
        self.log = Some(Vec::new());
    }
    pub fn take_log(&mut self) -> Vec<Seam> {
        self.log.take().unwrap_or_default()
    }

    pub(crate) fn next_frame(&mut self) {
        self.frame += 1;
    }

    /// Checks the pass's render-pass attachments, records the one batched barrier its other
    /// uses need, and updates the states.
    pub fn seam(&mut self, ctx: &Context, cmd: vk::CommandBuffer, pass: &Pass) -> Result<()> {
        let mut image_barriers = Vec::new();
        let mut buffer_barriers = Vec::new();
        let mut src_stages = vk::PipelineStageFlags::empty();
        let mut dst_stages = vk::PipelineStageFlags::empty();
        // What `explain` prints is only collected while logging: no per-frame allocations.
        let logging = self.log.is_some();
        let mut derived = Vec::new();
        let mut declared = Vec::new();
        // A resource declared several times in one pass (a storage buffer written by both the
        // geometry and the fragment shader) is one use: the union of the stages and accesses.
        let mut merged: Vec<(u64, Use, AccessInfo)> = Vec::new();
        for u in &pass.uses {
            let (key, name, to, is_image) = match *u {
                Use::Image(i, a) => (key_image(i), i.name(), a, true),
                Use::Buffer(b, a) => (key_buffer(b), b.name(), a, false),
            };
            if logging {
                declared.push((name.to_string(), to));
            }
            let t = to.info();
            if is_image && t.layout == vk::ImageLayout::UNDEFINED {
                return Err(Error::Pipeline(format!(
                    "pass '{}': image '{name}' declared as {to:?}, which is not an image state",
                    pass.name
                )));
            }
            match merged.iter_mut().find(|(k, _, _)| *k == key) {
                Some((_, first, m)) => {
                    if is_image && m.layout != t.layout {
                        let was = match *first {
                            Use::Image(_, a) | Use::Buffer(_, a) => a,
                        };
                        return Err(Error::Pipeline(format!(
                            "pass '{}': image '{name}' is declared as {was:?} and as {to:?}, \
                             which need different layouts",
                            pass.name
                        )));
                    }
                    m.stage |= t.stage;
                    m.access |= t.access;
                }
                None => merged.push((key, *u, t)),
            }
        }
        for &(key, u, t) in &merged {
            let (name, to, is_image) = match u {
                Use::Image(i, a) => (i.name(), a, true),
                Use::Buffer(b, a) => (b.name(), a, false),
            };
            let writes = t.access.intersects(WRITE_ACCESS);
            let s = match self.states.get(&key) {
                Some(s) => *s,
                None if writes || is_image && !matches!(to, Access::Nothing) => {
                    if !writes {
                        return Err(Error::Pipeline(format!(
                            "pass '{}' reads '{name}' ({to:?}) before anything wrote it; \
                             declare its state with Tracker::assume_image",
                            pass.name
                        )));
                    }
                    State {
                        last: Access::Nothing,
                        layout: vk::ImageLayout::UNDEFINED,
                        write: None,
                        visible_stages: vk::PipelineStageFlags::empty(),
                        visible_access: vk::AccessFlags::empty(),
                        readers: vk::PipelineStageFlags::empty(),
                    }
                }
                None => {
                    return Err(Error::Pipeline(format!(
                        "pass '{}' reads '{name}' ({to:?}) before anything wrote it; \
                         declare its state with Tracker::assume_buffer",
                        pass.name
                    )))
                }
            };
            let mut next = s;
            if let Some((src_stage, src_access)) = needed_info(&s, t, is_image) {
                src_stages |= src_stage;
                dst_stages |= t.stage;
                let old = if is_image {
                    s.layout
                } else {
                    vk::ImageLayout::UNDEFINED
                };
                match u {
                    Use::Image(i, _) => image_barriers.push(
                        vk::ImageMemoryBarrier::default()
                            .image(i.raw())
                            .subresource_range(i.desc().full_range())
                            .old_layout(old)
                            .new_layout(t.layout)
                            .src_access_mask(src_access)
                            .dst_access_mask(t.access)
                            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED),
                    ),
                    Use::Buffer(b, _) => buffer_barriers.push(
                        vk::BufferMemoryBarrier::default()
                            .buffer(b.raw())
                            .offset(0)
                            .size(vk::WHOLE_SIZE)
                            .src_access_mask(src_access)
                            .dst_access_mask(t.access)
                            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED),
                    ),
                }
                if logging {
                    derived.push(DerivedBarrier {
                        resource: name.to_string(),
                        from: s.last,
                        to,
                        src_stage,
                        src_access,
                        dst_stage: t.stage,
                        dst_access: t.access,
                        layouts: is_image.then_some((old, t.layout)),
                    });
                }
                if writes {
                    next = State::after_info(to, t, is_image);
                } else {
                    let layout_change = is_image && s.layout != t.layout;
                    // A layout transition waited for every earlier reader and made the write
                    // visible to this stage only; otherwise earlier readers stay outstanding.
                    if layout_change {
                        next.readers = t.stage;
                        next.visible_stages = t.stage;
                        next.visible_access = t.access;
                        next.layout = t.layout;
                    } else {
                        next.readers |= t.stage;
                        next.visible_stages |= t.stage;
                        next.visible_access |= t.access;
                    }
                    next.last = to;
                }
            } else if writes {
                next = State::after_info(to, t, is_image);
            } else {
                next.readers |= t.stage;
                next.last = to;
            }
            self.states.insert(key, next);
        }
        if !image_barriers.is_empty() || !buffer_barriers.is_empty() {
            // SAFETY: cmd is recording outside a render pass; the resources outlive it.
            unsafe {
                ctx.device().cmd_pipeline_barrier(
                    cmd,
                    src_stages,
                    dst_stages,
                    vk::DependencyFlags::empty(),
                    &[],
                    &buffer_barriers,
                    &image_barriers,
                )
            };
        }
        let mut attachments = Vec::new();
        if let Some((rp, images)) = &pass.attachments {
            let atts = &rp.desc.attachments;
            if images.len() != atts.len() {
                return Err(Error::Pipeline(format!(
                    "pass '{}': {} images for the {} attachments of render pass '{}'",
                    pass.name,
                    images.len(),
                    atts.len(),
                    rp.desc.name
                )));
            }
            for (a, img) in atts.iter().zip(images) {
                let key = key_image(img);
                let known = self.states.get(&key).map(|s| s.last);
                match known {
                    Some(k) if k != a.before => {
                        return Err(Error::Pipeline(format!(
                            "pass '{}': attachment '{}' (image '{}') of render pass '{}' is \
                             declared before = {:?}, but the tracker knows it is in {k:?}",
                            pass.name,
                            a.name,
                            img.name(),
                            rp.desc.name,
                            a.before
                        )))
                    }
                    None if a.load == vk::AttachmentLoadOp::LOAD => {
                        return Err(Error::Pipeline(format!(
                            "pass '{}': attachment '{}' (image '{}') is loaded, but nothing \
                             wrote it before",
                            pass.name,
                            a.name,
                            img.name()
                        )))
                    }
                    _ => {}
                }
                // The outgoing external dependency made the pass's writes visible to `after`.
                let mut s = State::after(a.after, true);
                if s.write.is_none() {
                    let i = a.after.info();
                    let depth = super::image::format_aspect(a.format)
                        .intersects(vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL);
                    let w = if depth {
                        Access::DepthAttachmentWrite
                    } else {
                        Access::ColorAttachmentWrite
                    }
                    .info();
                    s.write = Some((w.stage, w.access & WRITE_ACCESS));
                    s.visible_stages = i.stage;
                    s.visible_access = i.access;
                }
                self.states.insert(key, s);
                if logging {
                    attachments.push((img.name().to_string(), a.before, a.after));
                }
            }
        }
        if let Some(log) = &mut self.log {
            let render_pass = pass
                .attachments
                .as_ref()
                .map(|(rp, _)| rp.desc.describe())
                .filter(|d| !log.iter().any(|s| s.render_pass.as_ref() == Some(d)));
            log.push(Seam {
                frame: self.frame,
                pass: pass.name.to_string(),
                declared,
                attachments,
                render_pass,
                barriers: derived,
            });
        }
        Ok(())
    }
}

/// The seams as `ashlar explain` prints them.
pub fn explain(seams: &[Seam]) -> String {
    let mut out = String::new();
    let mut frame = None;
    for s in seams {
        if frame != Some(s.frame) {
            frame = Some(s.frame);
            let _ = writeln!(
                out,
                "frame {}{}",
                s.frame,
                if s.frame == 0 {
                    " (first use: layouts from UNDEFINED)"
                } else {
                    " (steady state)"
                }
            );
        }
        let _ = writeln!(out, "  pass '{}'", s.pass);
        if let Some(rp) = &s.render_pass {
            for line in rp.lines() {
                let _ = writeln!(out, "    {line}");
            }
        }
        for (name, a) in &s.declared {
            let _ = writeln!(out, "    uses {name}: {a:?}");
        }
        for (name, before, after) in &s.attachments {
            let _ = writeln!(
                out,
                "    attachment {name}: {before:?} -> {after:?} (render-pass dependencies)"
            );
        }
        if s.barriers.is_empty() {
            let _ = writeln!(out, "    no barrier");
        } else {
            let _ = writeln!(out, "    one vkCmdPipelineBarrier:");
        }
        for b in &s.barriers {
            let _ = writeln!(
                out,
                "      {}: {:?} -> {:?}\n        src {:?} / {:?}\n        dst {:?} / {:?}",
                b.resource, b.from, b.to, b.src_stage, b.src_access, b.dst_stage, b.dst_access
            );
            if let Some((old, new)) = b.layouts {
                let _ = writeln!(out, "        layout {old:?} -> {new:?}");
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn st(a: Access) -> State {
        State::after(a, true)
    }

    #[test]
    fn read_after_write_needs_the_writer_as_source() {
        let s = st(Access::ColorAttachmentWrite);
        let (ss, sa) = needed(&s, Access::FragmentShaderRead, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT);
        assert_eq!(sa, vk::AccessFlags::COLOR_ATTACHMENT_WRITE);
    }

    #[test]
    fn read_after_read_in_the_same_layout_needs_nothing() {
        let s = st(Access::FragmentShaderRead);
        assert_eq!(needed(&s, Access::FragmentShaderRead, true), None);
        // A buffer read by another stage: no layout, no write, nothing to wait for.
        let b = State::after(Access::VertexShaderRead, false);
        assert_eq!(needed(&b, Access::FragmentShaderRead, false), None);
    }

    #[test]
    fn write_after_read_is_an_execution_dependency() {
        let s = st(Access::FragmentShaderRead);
        let (ss, sa) = needed(&s, Access::ColorAttachmentWrite, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::FRAGMENT_SHADER);
        assert!(sa.is_empty(), "reads have nothing to make available");
    }

    #[test]
    fn layout_change_between_reads_is_a_barrier() {
        let s = st(Access::FragmentShaderRead);
        let (ss, _) = needed(&s, Access::TransferRead, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::FRAGMENT_SHADER);
    }

    #[test]
    fn compute_write_then_compute_read_of_a_buffer() {
        let s = State::after(Access::ComputeShaderWrite, false);
        let (ss, sa) = needed(&s, Access::ComputeShaderRead, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::COMPUTE_SHADER);
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
    }

    #[test]
    fn transform_feedback_capture_then_vertex_fetch() {
        let s = State::after(Access::TransformFeedbackWrite, false);
        assert_eq!(
            s.layout,
            vk::ImageLayout::UNDEFINED,
            "buffers have no layout"
        );
        let (ss, sa) = needed(&s, Access::VertexBufferRead, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::TRANSFORM_FEEDBACK_EXT);
        assert_eq!(sa, vk::AccessFlags::TRANSFORM_FEEDBACK_WRITE_EXT);
        // Capturing again over what was captured is write-after-write.
        let (ss, sa) = needed(&s, Access::TransformFeedbackWrite, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::TRANSFORM_FEEDBACK_EXT);
        assert_eq!(sa, vk::AccessFlags::TRANSFORM_FEEDBACK_WRITE_EXT);
        // Capturing over a buffer the vertex stage read: an execution dependency only.
        let r = State::after(Access::VertexBufferRead, false);
        let (ss, sa) = needed(&r, Access::TransformFeedbackWrite, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::VERTEX_INPUT);
        assert!(sa.is_empty());
    }

    #[test]
    fn transform_feedback_counter_written_then_read() {
        let s = State::after(Access::TransformFeedbackCounterWrite, false);
        let (ss, sa) = needed(&s, Access::TransformFeedbackCounterRead, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::TRANSFORM_FEEDBACK_EXT);
        assert_eq!(sa, vk::AccessFlags::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT);
    }

    #[test]
    fn storage_writes_in_graphics_stages() {
        // A fragment shader's storage image, then copied out: GENERAL -> TRANSFER_SRC.
        let s = st(Access::FragmentShaderWrite);
        assert_eq!(s.layout, vk::ImageLayout::GENERAL);
        let (ss, sa) = needed(&s, Access::TransferRead, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::FRAGMENT_SHADER);
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
        // A geometry shader's storage buffer read by the next compute pass.
        let b = State::after(Access::GeometryShaderWrite, false);
        let (ss, sa) = needed(&b, Access::ComputeShaderRead, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::GEOMETRY_SHADER);
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
        // A compute-written indirect command read by a draw.
        let c = State::after(Access::ComputeShaderWrite, false);
        let (ss, sa) = needed(&c, Access::IndirectRead, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::COMPUTE_SHADER);
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
    }

    #[test]
    fn read_only_depth_after_depth_writes() {
        let s = st(Access::DepthAttachmentWrite);
        let (ss, sa) = needed(&s, Access::DepthStencilReadOnly, true).expect("a barrier");
        assert_eq!(
            ss,
            vk::PipelineStageFlags::EARLY_FRAGMENT_TESTS
                | vk::PipelineStageFlags::LATE_FRAGMENT_TESTS
        );
        assert_eq!(sa, vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE);
        // Two read-only uses in the same layout need nothing between them.
        let r = st(Access::DepthStencilReadOnly);
        assert_eq!(needed(&r, Access::DepthStencilReadOnly, true), None);
        assert_eq!(needed(&r, Access::DepthAttachmentRead, true), None);
    }

    /// A write made available by a barrier to its readers, then overwritten: the new barrier
    /// waits for the readers only (the chain orders the old write before it), as in vk-sync.
    #[test]
    fn write_after_read_after_write_chains_through_the_readers() {
        let s = st(Access::ComputeShaderWrite);
        let (ss, sa) = needed(&s, Access::FragmentShaderRead, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::COMPUTE_SHADER);
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
        // What the seam records after that layout-changing read.
        let mut r = s;
        let t = Access::FragmentShaderRead.info();
        r.readers = t.stage;
        r.visible_stages = t.stage;
        r.visible_access = t.access;
        r.layout = t.layout;
        let (ss, sa) = needed(&r, Access::ComputeShaderWrite, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::FRAGMENT_SHADER);
        assert!(sa.is_empty());
        // A transition to another read layout chains the same way.
        let (ss, sa) = needed(&r, Access::TransferRead, true).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::FRAGMENT_SHADER);
        assert!(sa.is_empty());
        // A read by a stage the write was not made visible to still names the writer.
        let b = State {
            layout: vk::ImageLayout::UNDEFINED,
            ..r
        };
        let (ss, sa) = needed(&b, Access::VertexShaderRead, false).expect("a barrier");
        assert_eq!(ss, vk::PipelineStageFlags::COMPUTE_SHADER);
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
        // An image whose earlier barrier was a layout transition visible to the fragment stage
        // only: the new barrier chains through that stage too, so it follows the transition.
        let (ss, sa) = needed(&r, Access::VertexShaderRead, true).expect("a barrier");
        assert_eq!(
            ss,
            vk::PipelineStageFlags::COMPUTE_SHADER | vk::PipelineStageFlags::FRAGMENT_SHADER
        );
        assert_eq!(sa, vk::AccessFlags::SHADER_WRITE);
    }
}
