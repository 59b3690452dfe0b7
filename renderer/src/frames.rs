//! The frame loop both drivers share: a few frame *slots* in flight, each with its own command
//! buffer, output image, query pools and readback buffer, so that reading back and encoding
//! frame N overlaps rendering frame N+1. Completion is tracked with the context's timeline
//! semaphore.
use crate::error::{Error, Result, VkCall};
use crate::technique::{Frame, Params, Setup, Technique, TechniqueInfo};
use crate::vk::{Context, GpuTimer, Image, ImageDesc, PassTiming, Pixels, Readback};
use ash::vk;
use std::time::Instant;

/// Frames in flight.
pub const SLOTS: usize = 2;

/// What one finished frame produced.
#[derive(Debug)]
pub struct FrameResult {
    pub index: u64,
    pub time: f32,
    pub pixels: Option<Pixels>,
    pub passes: Vec<PassTiming>,
    /// CPU time spent recording the frame's commands.
    pub record_ns: u64,
}

struct Slot {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    timer: GpuTimer,
    readback: Option<Readback>,
    pending: Option<(u64, u64, f32, u64)>, // (timeline value, frame index, time, record ns)
}

pub struct FrameLoop {
    ctx: Context,
    technique: Box<dyn Technique>,
    slots: Vec<Slot>,
    outputs: Vec<Image>,
    extent: vk::Extent2D,
    next_index: u64,
}

impl FrameLoop {
    /// Creates the technique and its slots. `readback`: copy each frame to the host.
    pub fn new(
        ctx: &Context,
        info: &TechniqueInfo,
        params: &Params,
        extent: vk::Extent2D,
        color_format: vk::Format,
        readback: bool,
    ) -> Result<FrameLoop> {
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
        let mut outputs = Vec::new();
        for i in 0..SLOTS {
            outputs.push(Image::new(
                ctx,
                ImageDesc::new_2d(
                    extent.width,
                    extent.height,
                    color_format,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
                ),
                &format!("{}.output{i}", info.name),
            )?);
        }
        let refs: Vec<&Image> = outputs.iter().collect();
        let setup = Setup {
            ctx,
            extent,
            color_format,
            outputs: &refs,
            params,
        };
        let technique = (info.create)(&setup)?;
        let mut slots = Vec::new();
        for i in 0..SLOTS {
            // Fallible objects first: they clean up after themselves, the raw pool does not.
            let timer = GpuTimer::new(ctx, &format!("{}.slot{i}", info.name))?;
            let readback = readback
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
            let d = ctx.device();
            let pinfo = vk::CommandPoolCreateInfo::default().queue_family_index(ctx.queue_family());
            // SAFETY: valid create info; the pool is destroyed in Drop.
            let pool =
                unsafe { d.create_command_pool(&pinfo, None) }.call("vkCreateCommandPool")?;
            ctx.set_name(pool, &format!("{}.slot{i}.pool", info.name));
            let ainfo = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            let cmd = match unsafe { d.allocate_command_buffers(&ainfo) } {
                Ok(c) => c[0],
                Err(result) => {
                    unsafe { d.destroy_command_pool(pool, None) };
                    return Err(Error::Vulkan {
                        call: "vkAllocateCommandBuffers",
                        result,
                    });
                }
            };
            ctx.set_name(cmd, &format!("{}.slot{i}.cmd", info.name));
            slots.push(Slot {
                pool,
                cmd,
                timer,
                readback,
                pending: None,
            });
        }
        Ok(FrameLoop {
            ctx: ctx.clone(),
            technique,
            slots,
            outputs,
            extent,
            next_index: 0,
        })
    }

    fn harvest(&mut self, slot: usize) -> Result<Option<FrameResult>> {
        let Some((value, index, time, record_ns)) = self.slots[slot].pending.take() else {
            return Ok(None);
        };
        self.ctx.wait(value)?;
        let s = &self.slots[slot];
        let pixels = s.readback.as_ref().map(|r| r.pixels()).transpose()?;
        Ok(Some(FrameResult {
            index,
            time,
            pixels,
            passes: s.timer.results()?,
            record_ns,
        }))
    }

    /// Records and submits a frame at `time`; returns the frame that previously used the same
    /// slot, once finished (so results come back in submission order, `SLOTS − 1` frames late).
    pub fn submit(&mut self, time: f32) -> Result<Option<FrameResult>> {
        let slot = (self.next_index % SLOTS as u64) as usize;
        let done = self.harvest(slot)?;
        let index = self.next_index;
        self.next_index += 1;
        let t0 = Instant::now();
        let d = self.ctx.device();
        let s = &mut self.slots[slot];
        // SAFETY: the slot's previous submission has completed (harvested above).
        unsafe {
            d.reset_command_pool(s.pool, vk::CommandPoolResetFlags::empty())
                .call("vkResetCommandPool")?;
            d.begin_command_buffer(
                s.cmd,
                &vk::CommandBufferBeginInfo::default()
                    .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
            )
            .call("vkBeginCommandBuffer")?;
        }
        s.timer.reset(s.cmd);
        let mut frame = Frame {
            ctx: &self.ctx,
            cmd: s.cmd,
            slot,
            time,
            extent: self.extent,
            timer: &mut s.timer,
        };
        self.technique.record(&mut frame)?;
        if let Some(rb) = &s.readback {
            // Timed like any pass, so captures show what the copy to the host costs.
            s.timer.begin(s.cmd, "readback")?;
            rb.record(&self.ctx, s.cmd, &self.outputs[slot]);
            s.timer.end(s.cmd);
        }
        unsafe { d.end_command_buffer(s.cmd) }.call("vkEndCommandBuffer")?;
        let record_ns = t0.elapsed().as_nanos() as u64;
        let value = self.ctx.submit(&[s.cmd])?;
        s.pending = Some((value, index, time, record_ns));
        Ok(done)
    }

    /// Waits for and returns every frame still in flight, oldest first.
    pub fn finish(&mut self) -> Result<Vec<FrameResult>> {
        let mut out = Vec::new();
        for k in 0..SLOTS as u64 {
            let slot = ((self.next_index + k) % SLOTS as u64) as usize;
            if let Some(r) = self.harvest(slot)? {
                out.push(r);
            }
        }
        Ok(out)
    }

    pub fn context(&self) -> &Context {
        &self.ctx
    }
}

impl Drop for FrameLoop {
    fn drop(&mut self) {
        let _ = self.ctx.wait_idle();
        for s in &self.slots {
            // SAFETY: all work has completed.
            unsafe { self.ctx.device().destroy_command_pool(s.pool, None) };
        }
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
) -> Result<FrameResult> {
    let mut fl = FrameLoop::new(ctx, info, params, extent, color_format, true)?;
    fl.submit(time)?;
    fl.finish()?
        .pop()
        .ok_or_else(|| Error::Pipeline("no frame came back".into()))
}
