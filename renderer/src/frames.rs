//! The frame loop both drivers share: a few frame *slots* in flight, each with its own command
//! buffer, output image, query pools and (when copying) readback buffer, so that reading back and
//! encoding frame N overlaps rendering frame N+1. Completion is tracked with the context's
//! timeline semaphore.
//!
//! Two ways to get a frame to the host ([`Readout`]):
//! - **Copy**: the output is an optimal-tiled image; each frame ends with a copy into a
//!   host-visible buffer (`vkCmdCopyImageToBuffer`). Right for discrete GPUs.
//! - **InPlace**: where device memory *is* host memory (lavapipe, integrated GPUs) the output is
//!   a linear, host-visible image left in GENERAL for the host. No copy is recorded and nothing
//!   is duplicated on the host: the encoder reads the texels where the GPU wrote them, and the
//!   slot is not rendered into again until the [`HostFrame`] handed out for it is dropped.
use crate::error::{Error, Result, VkCall};
use crate::technique::{Frame, Interaction, Msaa, Params, Setup, Technique, TechniqueInfo};
use crate::util::lock;
use crate::vk::readback::pixels_from_bytes;
use crate::vk::{
    Access, Context, GpuTimer, Image, ImageDesc, PassTiming, Pixels, Readback, Seam, Tracker,
};
use ash::vk;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Instant;

/// Frames in flight when copying out (or not reading back at all).
pub const SLOTS: usize = 2;
/// Frames in flight when the host reads in place: one being recorded, one on the GPU and two
/// the host may hold (two encoder threads). Holding more makes [`FrameLoop::submit`] wait.
pub const SLOTS_IN_PLACE: usize = 6;

/// How (and whether) frames come back to the host.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Readout {
    /// Frames stay on the GPU (benchmarks).
    Off,
    /// Copy each frame into a host-visible buffer.
    Copy,
    /// Render into linear host-visible images and read them in place.
    InPlace,
    /// `InPlace` where the device supports it for the format and size, else `Copy`.
    Auto,
}

/// What one finished frame produced.
#[derive(Debug)]
pub struct FrameResult {
    pub index: u64,
    pub time: f32,
    pub image: Option<FrameImage>,
    /// Depth values (0..1), when the loop reads depth back.
    pub depth: Option<Pixels>,
    pub passes: Vec<PassTiming>,
    /// CPU time spent recording the frame's commands.
    pub record_ns: u64,
}

/// A frame's pixels on the host.
#[derive(Debug)]
pub enum FrameImage {
    /// Copied out of the readback buffer.
    Pixels(Pixels),
    /// Still in the slot's output image, which stays reserved while this lives.
    InPlace(HostFrame),
}

impl FrameImage {
    /// The pixels as an owned image (copies an in-place frame).
    pub fn into_pixels(self) -> Result<Pixels> {
        match self {
            FrameImage::Pixels(p) => Ok(p),
            FrameImage::InPlace(h) => h.to_pixels(),
        }
    }
}

/// A slot reserved by the host: set while a [`HostFrame`] of it is alive.
#[derive(Default)]
struct Gate {
    busy: Mutex<bool>,
    free: Condvar,
}

impl Gate {
    fn wait_free(&self) {
        let mut busy = lock(&self.busy);
        while *busy {
            busy = self.free.wait(busy).unwrap_or_else(|e| e.into_inner());
        }
    }
}

/// A finished frame read where the GPU wrote it. Send it to another thread to encode it; the
/// slot is rendered into again only after this is dropped, so a caller that holds more than
/// `SLOTS_IN_PLACE - 2` of them on the submitting thread waits forever.
pub struct HostFrame {
    image: Arc<Image>,
    gate: Arc<Gate>,
}

impl std::fmt::Debug for HostFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HostFrame")
            .field("extent", &self.image.extent())
            .field("format", &self.image.format())
            .finish()
    }
}

impl HostFrame {
    /// The texels of the frame and the row pitch in bytes.
    pub fn texels(&self) -> Result<(&[u8], usize)> {
        self.image
            .mapped_texels()
            .ok_or_else(|| Error::Allocation("in-place output image is not mapped".into()))
    }
    pub fn extent(&self) -> vk::Extent2D {
        self.image.extent()
    }
    pub fn format(&self) -> vk::Format {
        self.image.format()
    }
    /// Copies the frame into an owned image.
    pub fn to_pixels(&self) -> Result<Pixels> {
        let (bytes, pitch) = self.texels()?;
        let e = self.extent();
        pixels_from_bytes(bytes, pitch, e.width, e.height, self.format())
    }
}

impl Drop for HostFrame {
    fn drop(&mut self) {
        *lock(&self.gate.busy) = false;
        self.gate.free.notify_all();
    }
}

/// A command pool that destroys itself (only once its command buffers are no longer in use:
/// `FrameLoop` waits for the device before its slots drop).
struct CommandPool {
    ctx: Context,
    raw: vk::CommandPool,
}

impl Drop for CommandPool {
    fn drop(&mut self) {
        // SAFETY: no command buffer of the pool is pending (see above).
        unsafe { self.ctx.device().destroy_command_pool(self.raw, None) };
    }
}

/// A submitted frame not yet harvested.
#[derive(Clone, Copy)]
struct Pending {
    value: u64,
    index: u64,
    time: f32,
    record_ns: u64,
    /// The frame copied its color output into the slot's readback buffer.
    copied: bool,
}

struct Slot {
    pool: CommandPool,
    cmd: vk::CommandBuffer,
    timer: GpuTimer,
    readback: Option<Readback>,
    depth_readback: Option<Readback>,
    gate: Arc<Gate>,
    pending: Option<Pending>,
}

impl Slot {
    /// Resets the slot's pool and begins its command buffer with the timer's queries reset.
    /// The caller guarantees no submission of this slot is pending.
    fn begin(&mut self, d: &ash::Device) -> Result<()> {
        // SAFETY: no command buffer of the pool is pending (the caller's guarantee).
        unsafe {
            d.reset_command_pool(self.pool.raw, vk::CommandPoolResetFlags::empty())
                .call("vkResetCommandPool")?;
            d.begin_command_buffer(
                self.cmd,
                &vk::CommandBufferBeginInfo::default()
                    .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
            )
            .call("vkBeginCommandBuffer")?;
        }
        self.timer.reset(self.cmd);
        Ok(())
    }
}

/// Whether the device can render `format` into a linear image of `extent`.
fn in_place_supported(ctx: &Context, format: vk::Format, extent: vk::Extent2D) -> bool {
    if !ctx.unified_host_memory() {
        return false;
    }
    let usage = vk::ImageUsageFlags::COLOR_ATTACHMENT;
    // SAFETY: plain queries on a valid physical device.
    let (props, limits) = unsafe {
        let i = ctx.instance();
        (
            i.get_physical_device_format_properties(ctx.physical_device(), format),
            i.get_physical_device_image_format_properties(
                ctx.physical_device(),
                format,
                vk::ImageType::TYPE_2D,
                vk::ImageTiling::LINEAR,
                usage,
                vk::ImageCreateFlags::empty(),
            ),
        )
    };
    props
        .linear_tiling_features
        .contains(vk::FormatFeatureFlags::COLOR_ATTACHMENT)
        && limits.is_ok_and(|l| {
            l.max_extent.width >= extent.width && l.max_extent.height >= extent.height
        })
}

pub struct FrameLoop {
    ctx: Context,
    technique: Box<dyn Technique>,
    slots: Vec<Slot>,
    outputs: Vec<Arc<Image>>,
    readout: Readout,
    extent: vk::Extent2D,
    next_index: u64,
    /// Every resource's last state, across frames (the outputs start in the readout's state).
    tracker: Tracker,
    /// Samples per pixel of the technique's output pass.
    samples: u32,
    /// Timings of the technique's `prepare` work, recorded before the first frame.
    setup_passes: Vec<PassTiming>,
    /// The outputs are swapchain images (`FrameLoop::presenting`): slot i renders image i.
    presenting: bool,
    /// Per output: not rendered into yet (a swapchain image is UNDEFINED until then).
    fresh: Vec<bool>,
    /// Frames harvested early (a slot reused) that `poll` has not handed out yet.
    ready: Vec<FrameResult>,
    /// What the viewer's mouse did (identity offscreen).
    interaction: Interaction,
}

/// `--msaa`'s value, before any device work: 1, 2, 4 or 8 samples per pixel.
pub fn check_samples(samples: u32) -> Result<()> {
    if [1, 2, 4, 8].contains(&samples) {
        Ok(())
    } else {
        Err(Error::Parameter(format!(
            "--msaa {samples}: expected 1, 2, 4 or 8"
        )))
    }
}

impl FrameLoop {
    /// Creates the technique and its slots. `depth`: also read back the depth buffer of
    /// techniques that have one (copied, whatever the readout; not with `Readout::Off`).
    pub fn new(
        ctx: &Context,
        info: &TechniqueInfo,
        params: &Params,
        extent: vk::Extent2D,
        color_format: vk::Format,
        readout: Readout,
        depth: bool,
    ) -> Result<FrameLoop> {
        Self::new_msaa(ctx, info, params, extent, color_format, readout, depth, 1)
    }

    /// [`FrameLoop::new`] with `samples` per pixel in the technique's output pass (`--msaa`:
    /// 1, 2, 4 or 8, supported by the device for color and depth). A technique whose
    /// `TechniqueInfo::msaa` is `Msaa::No` renders single-sampled (see [`FrameLoop::samples`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new_msaa(
        ctx: &Context,
        info: &TechniqueInfo,
        params: &Params,
        extent: vk::Extent2D,
        color_format: vk::Format,
        readout: Readout,
        depth: bool,
        samples: u32,
    ) -> Result<FrameLoop> {
        let samples = Self::check(ctx, info, extent, depth, samples)?;
        let readout = match readout {
            Readout::Auto if in_place_supported(ctx, color_format, extent) => Readout::InPlace,
            Readout::Auto => Readout::Copy,
            Readout::InPlace if !in_place_supported(ctx, color_format, extent) => {
                return Err(Error::Unsupported(format!(
                    "in-place readback of {color_format:?} at {}x{} on this device",
                    extent.width, extent.height
                )))
            }
            r => r,
        };
        let (n, output_state) = match readout {
            Readout::InPlace => (SLOTS_IN_PLACE, Access::HostRead),
            _ => (SLOTS, Access::TransferRead),
        };
        let outputs = Self::offscreen_outputs(ctx, info, extent, color_format, readout, n)?;
        Self::build(
            ctx,
            info,
            params,
            extent,
            color_format,
            readout,
            depth,
            samples,
            outputs,
            output_state,
        )
    }

    /// The checks every frame loop makes before any device work; the samples the technique's
    /// output pass gets.
    fn check(
        ctx: &Context,
        info: &TechniqueInfo,
        extent: vk::Extent2D,
        depth: bool,
        samples: u32,
    ) -> Result<u32> {
        info.check_device(ctx)?;
        check_samples(samples)?;
        let supported = ctx.framebuffer_sample_counts().as_raw();
        if supported & samples == 0 {
            return Err(Error::Unsupported(format!(
                "--msaa {samples}: this device ({}) supports {} samples for color and depth",
                ctx.device_name(),
                [1u32, 2, 4, 8, 16, 32, 64]
                    .iter()
                    .filter(|n| supported & **n != 0)
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let samples = match info.msaa {
            Msaa::Yes => samples,
            Msaa::No(_) => 1,
        };
        if samples > 1 && depth {
            return Err(Error::Unsupported(format!(
                "--depth with --msaa {samples}: a multisampled depth buffer is not resolved (that needs VK_KHR_depth_stencil_resolve)"
            )));
        }
        let max = ctx
            .limits()
            .max_image_dimension2_d
            .min(ctx.limits().max_framebuffer_width);
        if extent.width == 0 || extent.height == 0 || extent.width > max || extent.height > max {
            return Err(Error::Size(format!(
                "{}x{}: width and height must be 1..={max} on this device",
                extent.width, extent.height
            )));
        }
        Ok(samples)
    }

    /// A frame loop rendering into swapchain images (their extent and format): image i is frame
    /// slot i, so the technique's per-slot framebuffers and buffers follow the acquired image.
    /// Every output's before and after state is [`Access::Present`]. Frames are submitted with
    /// [`FrameLoop::submit_presenting`] and come back from [`FrameLoop::poll`].
    pub fn presenting(
        ctx: &Context,
        info: &TechniqueInfo,
        params: &Params,
        images: &[Arc<Image>],
        samples: u32,
    ) -> Result<FrameLoop> {
        let first = images
            .first()
            .ok_or_else(|| Error::Pipeline("a swapchain without images".into()))?;
        let (extent, format) = (first.extent(), first.format());
        let samples = Self::check(ctx, info, extent, false, samples)?;
        let mut fl = Self::build(
            ctx,
            info,
            params,
            extent,
            format,
            Readout::Off,
            false,
            samples,
            images.to_vec(),
            Access::Present,
        )?;
        fl.presenting = true;
        Ok(fl)
    }

    fn offscreen_outputs(
        ctx: &Context,
        info: &TechniqueInfo,
        extent: vk::Extent2D,
        color_format: vk::Format,
        readout: Readout,
        n: usize,
    ) -> Result<Vec<Arc<Image>>> {
        let mut outputs = Vec::new();
        for i in 0..n {
            let mut desc = ImageDesc::new_2d(
                extent.width,
                extent.height,
                color_format,
                // TRANSFER_DST: a technique may clear its output with vkCmdClearColorImage.
                vk::ImageUsageFlags::COLOR_ATTACHMENT
                    | vk::ImageUsageFlags::TRANSFER_SRC
                    | vk::ImageUsageFlags::TRANSFER_DST,
            );
            if readout == Readout::InPlace {
                desc = desc.host_readable();
            }
            let image = Image::new(ctx, desc, &format!("{}.output{i}", info.name))?;
            image.prefault();
            outputs.push(Arc::new(image));
        }
        Ok(outputs)
    }

    /// Creates the technique and one slot per output.
    #[allow(clippy::too_many_arguments)]
    fn build(
        ctx: &Context,
        info: &TechniqueInfo,
        params: &Params,
        extent: vk::Extent2D,
        color_format: vk::Format,
        readout: Readout,
        depth: bool,
        samples: u32,
        outputs: Vec<Arc<Image>>,
        output_state: Access,
    ) -> Result<FrameLoop> {
        let n = outputs.len();
        let refs: Vec<&Image> = outputs.iter().map(|o| o.as_ref()).collect();
        let setup = Setup {
            ctx,
            extent,
            color_format,
            outputs: &refs,
            output_state,
            depth_output: depth && readout != Readout::Off,
            samples,
            params,
        };
        let technique = (info.create)(&setup)?;
        let depth_format = technique.depth().map(|d| d.format());
        let mut slots = Vec::new();
        for i in 0..n {
            let timer = GpuTimer::new(ctx, &format!("{}.slot{i}", info.name))?;
            let readback = (readout == Readout::Copy)
                .then(|| {
                    Readback::new(
                        ctx,
                        extent.width,
                        extent.height,
                        color_format,
                        &format!("{}.readback{i}", info.name),
                    )
                })
                .transpose()?;
            let depth_readback = depth_format
                .map(|f| {
                    Readback::new(
                        ctx,
                        extent.width,
                        extent.height,
                        f,
                        &format!("{}.depth-readback{i}", info.name),
                    )
                })
                .transpose()?;
            let d = ctx.device();
            let pinfo = vk::CommandPoolCreateInfo::default().queue_family_index(ctx.queue_family());
            // SAFETY: valid create info; the pool destroys itself on drop.
            let pool = CommandPool {
                ctx: ctx.clone(),
                raw: unsafe { d.create_command_pool(&pinfo, None) }.call("vkCreateCommandPool")?,
            };
            ctx.set_name(pool.raw, &format!("{}.slot{i}.pool", info.name));
            let ainfo = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool.raw)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            // SAFETY: valid pool.
            let cmd =
                unsafe { d.allocate_command_buffers(&ainfo) }.call("vkAllocateCommandBuffers")?[0];
            ctx.set_name(cmd, &format!("{}.slot{i}.cmd", info.name));
            slots.push(Slot {
                pool,
                cmd,
                timer,
                readback,
                depth_readback,
                gate: Arc::default(),
                pending: None,
            });
        }
        let mut tracker = Tracker::new();
        for o in &outputs {
            tracker.assume_image(o, output_state);
        }
        let mut fl = FrameLoop {
            ctx: ctx.clone(),
            technique,
            slots,
            outputs,
            readout,
            extent,
            next_index: 0,
            tracker,
            samples,
            setup_passes: Vec::new(),
            presenting: false,
            fresh: vec![true; n],
            ready: Vec::new(),
            interaction: Interaction::default(),
        };
        fl.prepare(output_state)?;
        Ok(fl)
    }

    /// Records the technique's `prepare` work in slot 0's command buffer, runs it to
    /// completion and hands the timings to `prepared`.
    /// Offscreen, the outputs are first moved from UNDEFINED to `output_state`, the state the
    /// tracker assumes them in (a swapchain image can only be moved once it is acquired: see
    /// `submit_presenting`).
    fn prepare(&mut self, output_state: Access) -> Result<()> {
        let d = self.ctx.device();
        let s = &mut self.slots[0];
        // Nothing was submitted from this slot yet.
        s.begin(d)?;
        let move_outputs = output_state != Access::Present;
        if move_outputs {
            for o in &self.outputs {
                o.barrier(s.cmd, Access::Nothing, output_state);
            }
            self.fresh.iter_mut().for_each(|f| *f = false);
        }
        let mut frame = Frame {
            ctx: &self.ctx,
            cmd: s.cmd,
            slot: 0,
            time: 0.0,
            extent: self.extent,
            output: &self.outputs[0],
            timer: &mut s.timer,
            tracker: &mut self.tracker,
            interaction: &self.interaction,
        };
        let recorded = self.technique.prepare(&mut frame)?;
        s.timer.resolve(s.cmd);
        // SAFETY: recording began above.
        unsafe { d.end_command_buffer(s.cmd) }.call("vkEndCommandBuffer")?;
        if !recorded && !move_outputs {
            // Never submitted: the first frame resets the pool.
            return Ok(());
        }
        let value = self.ctx.submit(&[s.cmd])?;
        self.ctx.wait(value).map_err(|e| match e {
            Error::DeviceLost { .. } => Error::DeviceLost {
                pass: format!("{} of the set-up work", s.timer.running_pass()),
            },
            e => e,
        })?;
        if !recorded {
            return Ok(());
        }
        self.setup_passes = s.timer.results()?;
        self.technique.prepared(&self.setup_passes)
    }

    /// Where the GPU got to in the last frame recorded in `slot`, from its crash markers (what
    /// a lost device reports; after a completed frame, "after '<last pass>'").
    pub fn pass_reached(&self, slot: usize) -> String {
        self.slots
            .get(slot)
            .map(|s| s.timer.running_pass())
            .unwrap_or_else(|| format!("no slot {slot}"))
    }

    /// Timings of the technique's set-up work (`Technique::prepare`), if it had any.
    pub fn setup_passes(&self) -> &[PassTiming] {
        &self.setup_passes
    }

    /// The technique's [`Technique::results`]; call after [`FrameLoop::finish`].
    pub fn results(&self) -> Option<serde_json::Value> {
        self.technique.results()
    }

    /// [`Technique::draws_per_frame`].
    pub fn draws_per_frame(&self) -> Option<u64> {
        self.technique.draws_per_frame()
    }

    /// Samples per pixel the technique's output pass uses (1 where `--msaa` does not apply).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Whether frames come back with depth.
    pub fn has_depth(&self) -> bool {
        self.slots.iter().any(|s| s.depth_readback.is_some())
    }

    /// The readout this loop uses (`Auto` resolved).
    pub fn readout(&self) -> Readout {
        self.readout
    }

    fn harvest(&mut self, slot: usize) -> Result<Option<FrameResult>> {
        let Some(Pending {
            value,
            index,
            time,
            record_ns,
            copied,
        }) = self.slots[slot].pending.take()
        else {
            return Ok(None);
        };
        let s = &self.slots[slot];
        // A lost device names the pass the GPU had reached (the slot's crash markers).
        self.ctx.wait(value).map_err(|e| match e {
            Error::DeviceLost { .. } => Error::DeviceLost {
                pass: format!("{} of frame {index}", s.timer.running_pass()),
            },
            e => e,
        })?;
        let image = match (&s.readback, self.readout) {
            (Some(r), _) if copied => Some(FrameImage::Pixels(r.pixels()?)),
            (Some(_), _) => None,
            (None, Readout::InPlace) => {
                *lock(&s.gate.busy) = true;
                Some(FrameImage::InPlace(HostFrame {
                    image: self.outputs[slot].clone(),
                    gate: s.gate.clone(),
                }))
            }
            _ => None,
        };
        let depth = s.depth_readback.as_ref().map(|r| r.pixels()).transpose()?;
        Ok(Some(FrameResult {
            index,
            time,
            image,
            depth,
            passes: s.timer.results()?,
            record_ns,
        }))
    }

    /// Records and submits a frame at `time`, then waits for the frame before it and returns
    /// that one (so results come back in submission order, one frame late, while the GPU always
    /// has the next frame queued).
    pub fn submit(&mut self, time: f32) -> Result<Option<FrameResult>> {
        let n = self.slots.len() as u64;
        let slot = (self.next_index % n) as usize;
        if self.slots[slot].pending.is_some() {
            // Not reached: the previous call harvested it. Dropping the result frees the gate.
            drop(self.harvest(slot)?);
        }
        self.slots[slot].gate.wait_free();
        let index = self.next_index;
        self.next_index += 1;
        let t0 = Instant::now();
        let d = self.ctx.device();
        let s = &mut self.slots[slot];
        // The slot's previous submission has completed (harvested) and the host has released
        // its output (gate).
        s.begin(d)?;
        let mut frame = Frame {
            ctx: &self.ctx,
            cmd: s.cmd,
            slot,
            time,
            extent: self.extent,
            output: &self.outputs[slot],
            timer: &mut s.timer,
            tracker: &mut self.tracker,
            interaction: &self.interaction,
        };
        self.technique.record(&mut frame)?;
        self.tracker.next_frame();
        let depth = self.technique.depth();
        if s.readback.is_some() || s.depth_readback.is_some() {
            // Timed like any pass, so captures show what the copy to the host costs.
            s.timer.begin(s.cmd, "readback")?;
            if let Some(rb) = &s.readback {
                rb.record(&self.ctx, s.cmd, &self.outputs[slot]);
            }
            if let (Some(rb), Some(depth)) = (&s.depth_readback, depth) {
                rb.record(&self.ctx, s.cmd, depth);
            }
            s.timer.end(s.cmd);
        }
        s.timer.resolve(s.cmd);
        unsafe { d.end_command_buffer(s.cmd) }.call("vkEndCommandBuffer")?;
        let record_ns = t0.elapsed().as_nanos() as u64;
        let value = self.ctx.submit(&[s.cmd])?;
        s.pending = Some(Pending {
            value,
            index,
            time,
            record_ns,
            copied: s.readback.is_some(),
        });
        if index == 0 {
            return Ok(None);
        }
        self.harvest(((index - 1) % n) as usize)
    }

    /// Renders `frames` frames (t = i/60) recording what the tracker derives at every seam:
    /// the first frame (layouts from UNDEFINED) and the steady state after it.
    /// Also returns every pass name of the last frame (passes that declared nothing have no
    /// seam: they record their own barriers).
    pub fn explain(&mut self, frames: u32) -> Result<(Vec<Seam>, Vec<String>)> {
        self.tracker.start_log();
        let mut last = None;
        for i in 0..frames {
            if let Some(r) = self.submit(i as f32 / 60.0)? {
                last = Some(r);
            }
        }
        last = self.finish()?.pop().or(last);
        let names = last
            .map(|r| r.passes.into_iter().map(|p| p.name).collect())
            .unwrap_or_default();
        Ok((self.tracker.take_log(), names))
    }

    /// The technique's [`Technique::report`]; call after [`FrameLoop::finish`].
    pub fn report(&self) -> Option<String> {
        self.technique.report()
    }

    /// Waits for and returns every frame still in flight, oldest first.
    pub fn finish(&mut self) -> Result<Vec<FrameResult>> {
        let n = self.slots.len() as u64;
        let mut out = Vec::new();
        for k in 0..n {
            let slot = ((self.next_index + k) % n) as usize;
            if let Some(r) = self.harvest(slot)? {
                out.push(r);
            }
        }
        out.append(&mut self.ready);
        out.sort_by_key(|r| r.index);
        Ok(out)
    }

    /// Presenting: records a frame at `time` into swapchain image `image` (its slot), submitted
    /// to wait for `acquire` at COLOR_ATTACHMENT_OUTPUT and to signal `present`. With
    /// `screenshot` the frame also copies the image out (its [`FrameResult`] has the pixels).
    /// Returns the submission's timeline value; results come back from [`FrameLoop::poll`].
    pub fn submit_presenting(
        &mut self,
        image: u32,
        time: f32,
        acquire: vk::Semaphore,
        present: vk::Semaphore,
        screenshot: bool,
    ) -> Result<u64> {
        let slot = image as usize;
        if !self.presenting || slot >= self.slots.len() {
            return Err(Error::Pipeline(format!(
                "submit_presenting: image {image} is not one of this loop's {} swapchain images",
                if self.presenting { self.slots.len() } else { 0 }
            )));
        }
        // The image's previous frame has completed (the acquisition says the presentation
        // engine is done with it, not that the GPU is): keep its results for `poll`.
        if let Some(r) = self.harvest(slot)? {
            self.ready.push(r);
        }
        if screenshot && self.slots[slot].readback.is_none() {
            let out = &self.outputs[slot];
            if !out.desc().usage.contains(vk::ImageUsageFlags::TRANSFER_SRC) {
                return Err(Error::Unsupported(
                    "screenshot: this surface's swapchain images cannot be copied (no TRANSFER_SRC usage)".into(),
                ));
            }
            let rb = Readback::new(
                &self.ctx,
                self.extent.width,
                self.extent.height,
                out.format(),
                &format!("{}.screenshot", out.name()),
            )?;
            self.slots[slot].readback = Some(rb);
        }
        let index = self.next_index;
        self.next_index += 1;
        let t0 = Instant::now();
        let d = self.ctx.device();
        let s = &mut self.slots[slot];
        s.begin(d)?;
        let output = &self.outputs[slot];
        if std::mem::take(&mut self.fresh[slot]) {
            // First use of this image: UNDEFINED to the PRESENT_SRC the tracker assumes, after
            // the acquisition (COLOR_ATTACHMENT_OUTPUT, the stage the submission waits at).
            let barrier = [vk::ImageMemoryBarrier::default()
                .image(output.raw())
                .subresource_range(output.desc().full_range())
                .old_layout(vk::ImageLayout::UNDEFINED)
                .new_layout(vk::ImageLayout::PRESENT_SRC_KHR)
                .src_access_mask(vk::AccessFlags::empty())
                .dst_access_mask(vk::AccessFlags::empty())
                .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)];
            // SAFETY: recording; the image is this slot's, acquired for this submission.
            unsafe {
                d.cmd_pipeline_barrier(
                    s.cmd,
                    vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
                    vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT,
                    vk::DependencyFlags::empty(),
                    &[],
                    &[],
                    &barrier,
                )
            };
        }
        let mut frame = Frame {
            ctx: &self.ctx,
            cmd: s.cmd,
            slot,
            time,
            extent: self.extent,
            output,
            timer: &mut s.timer,
            tracker: &mut self.tracker,
            interaction: &self.interaction,
        };
        self.technique.record(&mut frame)?;
        self.tracker.next_frame();
        if screenshot {
            if let Some(rb) = &s.readback {
                s.timer.begin(s.cmd, "screenshot")?;
                self.tracker.seam(
                    &self.ctx,
                    s.cmd,
                    &crate::vk::Pass::new("screenshot").image(output, Access::TransferRead),
                )?;
                rb.record(&self.ctx, s.cmd, output);
                self.tracker.seam(
                    &self.ctx,
                    s.cmd,
                    &crate::vk::Pass::new("present").image(output, Access::Present),
                )?;
                s.timer.end(s.cmd);
            }
        }
        s.timer.resolve(s.cmd);
        // SAFETY: recording began above.
        unsafe { d.end_command_buffer(s.cmd) }.call("vkEndCommandBuffer")?;
        let record_ns = t0.elapsed().as_nanos() as u64;
        let value = self.ctx.submit_with(
            &[s.cmd],
            &[(acquire, vk::PipelineStageFlags::COLOR_ATTACHMENT_OUTPUT)],
            &[present],
        )?;
        s.pending = Some(Pending {
            value,
            index,
            time,
            record_ns,
            copied: screenshot,
        });
        Ok(value)
    }

    /// Presenting: every frame whose GPU work has completed, oldest first (never waits).
    pub fn poll(&mut self) -> Result<Vec<FrameResult>> {
        let done = self.ctx.completed();
        let mut out = std::mem::take(&mut self.ready);
        for slot in 0..self.slots.len() {
            if self.slots[slot].pending.is_some_and(|p| p.value <= done) {
                if let Some(r) = self.harvest(slot)? {
                    out.push(r);
                }
            }
        }
        out.sort_by_key(|r| r.index);
        Ok(out)
    }

    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The viewer's mouse for the next frames.
    pub fn set_interaction(&mut self, rotation: glam::Mat4, zoom_steps: f32) {
        self.interaction = Interaction::new(rotation, zoom_steps);
    }

    /// Whether the technique applied the interaction to a frame since it was set.
    pub fn interaction_used(&self) -> bool {
        self.interaction.used.get()
    }
}

impl Drop for FrameLoop {
    fn drop(&mut self) {
        // The slots' command pools and the outputs go only after the GPU is done with them.
        let _ = self.ctx.wait_idle();
    }
}

/// Renders one frame at `time` and reads it back: the simplest use of the frame loop.
pub fn render_once(
    ctx: &Context,
    info: &TechniqueInfo,
    params: &Params,
    extent: vk::Extent2D,
    color_format: vk::Format,
    time: f32,
    readout: Readout,
) -> Result<Pixels> {
    let mut fl = FrameLoop::new(ctx, info, params, extent, color_format, readout, false)?;
    fl.submit(time)?;
    fl.finish()?
        .pop()
        .and_then(|r| r.image)
        .ok_or_else(|| Error::Pipeline("no frame came back".into()))?
        .into_pixels()
}
