//! A technique rendered into a window's swapchain (`ashlar view`, `ashlar bench --present`):
//! the frame loop of the offscreen path with swapchain images as its outputs, and the
//! swapchain's life around it — acquire, submit, present, and recreation when the surface
//! changes (a resize, OUT_OF_DATE, SUBOPTIMAL).
//!
//! It knows nothing of the window system: the context was made for a window
//! (`ContextOptions::window`), and the caller reports the window's size with
//! [`Presenter::resized`].
use crate::error::{Error, Result};
use crate::frames::{FrameLoop, FrameResult};
use crate::technique::{Params, TechniqueInfo};
use crate::vk::swapchain::{Acquired, PresentMode, Presented, Swapchain};
use crate::vk::{vk, Context, PassTiming};

/// Why the swapchain was last recreated (printed by the viewer, counted by the tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recreate {
    /// The window reported a new size.
    Resized,
    /// vkAcquireNextImageKHR or vkQueuePresentKHR returned ERROR_OUT_OF_DATE_KHR.
    OutOfDate,
    /// Either returned SUBOPTIMAL_KHR.
    Suboptimal,
}

impl Recreate {
    pub fn name(self) -> &'static str {
        match self {
            Recreate::Resized => "resized",
            Recreate::OutOfDate => "out of date",
            Recreate::Suboptimal => "suboptimal",
        }
    }
}

/// What one call of [`Presenter::frame`] did.
#[derive(Debug, Default)]
pub struct Step {
    /// A frame was submitted and queued for presentation.
    pub presented: bool,
    /// The swapchain was recreated first, and why.
    pub recreated: Option<Recreate>,
    /// Frames whose GPU work completed meanwhile, oldest first.
    pub finished: Vec<FrameResult>,
}

pub struct Presenter {
    // The frame loop renders into the swapchain's images: it goes first.
    frames: Option<FrameLoop>,
    swapchain: Swapchain,
    ctx: Context,
    info: &'static TechniqueInfo,
    params: Params,
    samples: u32,
    window: vk::Extent2D,
    pending: Option<Recreate>,
    rotation: glam::Mat4,
    zoom_steps: f32,
    /// Results of a frame loop torn down by a recreation, handed out by the next step.
    carried: Vec<FrameResult>,
}

impl Presenter {
    /// A swapchain for the context's window of size `window` and `info` rendering into it.
    pub fn new(
        ctx: &Context,
        info: &'static TechniqueInfo,
        params: Params,
        window: vk::Extent2D,
        mode: PresentMode,
        samples: u32,
    ) -> Result<Presenter> {
        let swapchain = Swapchain::new(ctx, window, mode, "view.swapchain")?;
        let frames = FrameLoop::presenting(ctx, info, &params, swapchain.images(), samples)?;
        Ok(Presenter {
            frames: Some(frames),
            swapchain,
            ctx: ctx.clone(),
            info,
            params,
            samples,
            window,
            pending: None,
            rotation: glam::Mat4::IDENTITY,
            zoom_steps: 0.0,
            carried: Vec::new(),
        })
    }

    /// The window's new size: the swapchain is recreated before the next frame.
    pub fn resized(&mut self, window: vk::Extent2D) {
        if window != self.window || window != self.swapchain.extent() {
            self.window = window;
            self.pending = Some(Recreate::Resized);
        }
    }

    /// Another technique (or other parameters) on the same swapchain: the frame loop is
    /// rebuilt now (its frames in flight are finished and carried into the next step).
    pub fn set_technique(&mut self, info: &'static TechniqueInfo, params: Params) -> Result<()> {
        self.teardown()?;
        self.info = info;
        self.params = params;
        self.build()
    }

    /// The drag rotation and wheel notches for the next frames.
    pub fn set_interaction(&mut self, rotation: glam::Mat4, zoom_steps: f32) {
        self.rotation = rotation;
        self.zoom_steps = zoom_steps;
        if let Some(f) = &mut self.frames {
            f.set_interaction(rotation, zoom_steps);
        }
    }

    /// Whether the technique applies the mouse (3D techniques do; 2D and image-processing ones
    /// ignore it). Known after a frame was recorded.
    pub fn interaction_used(&self) -> bool {
        self.frames.as_ref().is_some_and(|f| f.interaction_used())
    }

    pub fn info(&self) -> &'static TechniqueInfo {
        self.info
    }
    pub fn params(&self) -> &Params {
        &self.params
    }
    pub fn swapchain(&self) -> &Swapchain {
        &self.swapchain
    }
    pub fn context(&self) -> &Context {
        &self.ctx
    }
    /// The technique's set-up timings, for the bench.
    pub fn setup_passes(&self) -> Vec<PassTiming> {
        self.frames
            .as_ref()
            .map(|f| f.setup_passes().to_vec())
            .unwrap_or_default()
    }
    pub fn samples(&self) -> u32 {
        self.frames.as_ref().map_or(1, |f| f.samples())
    }
    pub fn draws_per_frame(&self) -> Option<u64> {
        self.frames.as_ref().and_then(|f| f.draws_per_frame())
    }

    fn teardown(&mut self) -> Result<()> {
        if let Some(mut f) = self.frames.take() {
            self.carried.extend(f.finish()?);
        }
        Ok(())
    }

    fn build(&mut self) -> Result<()> {
        let mut f = FrameLoop::presenting(
            &self.ctx,
            self.info,
            &self.params,
            self.swapchain.images(),
            self.samples,
        )?;
        f.set_interaction(self.rotation, self.zoom_steps);
        self.frames = Some(f);
        Ok(())
    }

    fn recreate(&mut self) -> Result<()> {
        self.teardown()?;
        self.swapchain.recreate(self.window)?;
        self.build()
    }

    /// Renders the frame at `time` into the next swapchain image and queues it for
    /// presentation, recreating the swapchain first where needed. A minimized window (no
    /// area) presents nothing. With `screenshot` the frame's pixels come back in its result.
    pub fn frame(&mut self, time: f32, screenshot: bool) -> Result<Step> {
        let mut step = Step::default();
        if self.window.width == 0 || self.window.height == 0 {
            step.finished = self.poll()?;
            return Ok(step);
        }
        // Out of date at acquisition: recreate and try again, once.
        for _ in 0..2 {
            if let Some(why) = self.pending.take() {
                match self.recreate() {
                    Ok(()) => step.recreated = Some(why),
                    // Minimized between the resize and now: nothing to present yet.
                    Err(Error::Size(_)) => {
                        self.pending = Some(why);
                        step.finished = self.poll()?;
                        return Ok(step);
                    }
                    Err(e) => return Err(e),
                }
            }
            match self.swapchain.acquire()? {
                Acquired::OutOfDate => self.pending = Some(Recreate::OutOfDate),
                Acquired::Image {
                    index,
                    semaphore,
                    suboptimal,
                } => {
                    let present = self.swapchain.present_semaphore(index);
                    let frames = self
                        .frames
                        .as_mut()
                        .ok_or_else(|| Error::Pipeline("no frame loop".into()))?;
                    // Presented even when suboptimal: the acquire semaphore is signalled and
                    // must be waited for.
                    let value =
                        frames.submit_presenting(index, time, semaphore, present, screenshot)?;
                    self.swapchain.waited_by(value);
                    match self.swapchain.present(index)? {
                        Presented::Optimal if suboptimal => {
                            self.pending = Some(Recreate::Suboptimal)
                        }
                        Presented::Optimal => {}
                        Presented::Suboptimal => self.pending = Some(Recreate::Suboptimal),
                        Presented::OutOfDate => self.pending = Some(Recreate::OutOfDate),
                    }
                    step.presented = true;
                    break;
                }
            }
        }
        step.finished = self.poll()?;
        Ok(step)
    }

    fn poll(&mut self) -> Result<Vec<FrameResult>> {
        let mut out = std::mem::take(&mut self.carried);
        if let Some(f) = &mut self.frames {
            out.extend(f.poll()?);
        }
        Ok(out)
    }

    /// Waits for every frame in flight and returns them, oldest first.
    pub fn finish(&mut self) -> Result<Vec<FrameResult>> {
        let mut out = std::mem::take(&mut self.carried);
        if let Some(f) = &mut self.frames {
            out.extend(f.finish()?);
        }
        Ok(out)
    }
}

impl Drop for Presenter {
    fn drop(&mut self) {
        // Frames in flight finish before the swapchain and its images go.
        self.frames = None;
        let _ = self.ctx.wait_idle();
    }
}
