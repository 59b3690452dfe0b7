//! Presenting to a window: the swapchain, its images as ordinary [`Image`]s, and the two kinds
//! of binary semaphore a frame needs.
//!
//! One frame through the swapchain:
//! 1. `vkAcquireNextImageKHR` names the image to render and signals an *acquire* semaphore when
//!    the presentation engine has let go of it. The image index is only known afterwards, so
//!    these semaphores form a ring of their own (one more than the images), and one is reused
//!    only once the submission that waited for it has completed (the context's timeline).
//! 2. The frame's submission waits for that semaphore at COLOR_ATTACHMENT_OUTPUT (the stage of
//!    [`Access::Present`](super::Access::Present), so every barrier out of the present state
//!    chains after the wait) and signals the image's *present* semaphore. Those are one per
//!    image: a present semaphore is waited on by `vkQueuePresentKHR`, which has no completion
//!    signal of its own, and the next acquisition of the same image is what proves the wait
//!    is over.
//! 3. `vkQueuePresentKHR` waits for the present semaphore and queues the image for display.
//!
//! OUT_OF_DATE (from either call) means the surface changed under the swapchain (a resize):
//! nothing can be presented until it is recreated; SUBOPTIMAL still presents but asks for the
//! same. [`Swapchain::recreate`] passes the old swapchain as `oldSwapchain` so the presentation
//! engine can hand its resources over.
use super::context::Context;
use super::image::{Image, ImageDesc};
use super::memory::MemoryLocation;
use crate::error::{Error, Result, VkCall};
use crate::util::lock;
use ash::vk;
use std::sync::Arc;

/// How presented images reach the screen (`--present-mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentMode {
    /// Wait for vertical blank, queue every frame (always supported; capped at the refresh).
    Fifo,
    /// Wait for vertical blank, the newest frame replaces a queued one (no tearing, no cap).
    Mailbox,
    /// No waiting: may tear.
    Immediate,
}

impl PresentMode {
    pub const ALL: [PresentMode; 3] = [
        PresentMode::Fifo,
        PresentMode::Mailbox,
        PresentMode::Immediate,
    ];
    pub fn name(self) -> &'static str {
        match self {
            PresentMode::Fifo => "fifo",
            PresentMode::Mailbox => "mailbox",
            PresentMode::Immediate => "immediate",
        }
    }
    pub fn raw(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

impl std::str::FromStr for PresentMode {
    type Err = Error;
    fn from_str(s: &str) -> Result<PresentMode> {
        PresentMode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                Error::Parameter(format!(
                    "--present-mode {s}: expected fifo, mailbox or immediate"
                ))
            })
    }
}

/// What [`Swapchain::acquire`] got.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acquired {
    /// Render into image `index`; the submission must wait for `semaphore`. `suboptimal`: it
    /// can be presented, but the swapchain should be recreated.
    Image {
        index: u32,
        semaphore: vk::Semaphore,
        suboptimal: bool,
    },
    /// The swapchain no longer matches the surface: recreate it.
    OutOfDate,
}

/// What [`Swapchain::present`] reported.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presented {
    Optimal,
    /// Presented, but the swapchain should be recreated.
    Suboptimal,
    /// Not presented: recreate the swapchain.
    OutOfDate,
}

pub struct Swapchain {
    ctx: Context,
    raw: vk::SwapchainKHR,
    images: Vec<Arc<Image>>,
    format: vk::SurfaceFormatKHR,
    extent: vk::Extent2D,
    mode: PresentMode,
    /// Acquire semaphores and the timeline value of the submission that last waited for each.
    acquire: Vec<(vk::Semaphore, u64)>,
    next_acquire: usize,
    /// The ring entry the last successful acquisition used.
    last_acquire: Option<usize>,
    /// One per image (indexed by image).
    present: Vec<vk::Semaphore>,
    /// How many times the swapchain was (re)created.
    generation: u32,
    name: String,
}

fn semaphore(ctx: &Context, name: &str) -> Result<vk::Semaphore> {
    // SAFETY: plain create info; destroyed by the swapchain's Drop.
    let s = unsafe {
        ctx.device()
            .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
    }
    .call("vkCreateSemaphore")?;
    ctx.set_name(s, name);
    Ok(s)
}

impl Swapchain {
    /// Creates a swapchain for the context's surface (see `ContextOptions::window`): `extent`
    /// is used where the surface lets the application choose (Wayland), else the surface's.
    pub fn new(ctx: &Context, extent: vk::Extent2D, mode: PresentMode, name: &str) -> Result<Self> {
        let mut s = Swapchain {
            ctx: ctx.clone(),
            raw: vk::SwapchainKHR::null(),
            images: Vec::new(),
            format: vk::SurfaceFormatKHR::default(),
            extent,
            mode,
            acquire: Vec::new(),
            next_acquire: 0,
            last_acquire: None,
            present: Vec::new(),
            generation: 0,
            name: name.to_string(),
        };
        s.create(extent)?;
        Ok(s)
    }

    fn create(&mut self, want: vk::Extent2D) -> Result<()> {
        let ctx = self.ctx.clone();
        let p = presentation(&ctx)?;
        let pd = ctx.physical_device();
        // SAFETY: valid physical device and surface.
        let (caps, formats, modes) = unsafe {
            (
                p.surface_fn
                    .get_physical_device_surface_capabilities(pd, p.surface)
                    .call("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?,
                p.surface_fn
                    .get_physical_device_surface_formats(pd, p.surface)
                    .call("vkGetPhysicalDeviceSurfaceFormatsKHR")?,
                p.surface_fn
                    .get_physical_device_surface_present_modes(pd, p.surface)
                    .call("vkGetPhysicalDeviceSurfacePresentModesKHR")?,
            )
        };
        // The surface fixes the extent unless it says 0xFFFFFFFF (the window follows the
        // swapchain, as on Wayland).
        let extent = if caps.current_extent.width == u32::MAX {
            vk::Extent2D {
                width: want
                    .width
                    .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: want
                    .height
                    .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        } else {
            caps.current_extent
        };
        if extent.width == 0 || extent.height == 0 {
            return Err(Error::Size(
                "the window has no area (minimized): nothing to present".into(),
            ));
        }
        // sRGB, as the PNG captures: the techniques write linear colour and the hardware
        // encodes it. B8G8R8A8 is what most window systems offer; R8G8B8A8 where they do.
        let srgb = vk::ColorSpaceKHR::SRGB_NONLINEAR;
        let format = [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB]
            .iter()
            .find_map(|f| {
                formats
                    .iter()
                    .find(|s| s.format == *f && s.color_space == srgb)
            })
            .copied()
            .ok_or_else(|| {
                Error::Unsupported(format!(
                    "the surface offers no 8-bit sRGB format (it offers {:?})",
                    formats.iter().map(|f| f.format).collect::<Vec<_>>()
                ))
            })?;
        if !modes.contains(&self.mode.raw()) {
            let offered: Vec<&str> = PresentMode::ALL
                .iter()
                .filter(|m| modes.contains(&m.raw()))
                .map(|m| m.name())
                .collect();
            return Err(Error::Unsupported(format!(
                "--present-mode {}: this surface offers {}",
                self.mode.name(),
                offered.join(", ")
            )));
        }
        // One image more than the minimum, so one can be rendered while the engine holds the
        // rest; each image is a frame slot of its own.
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        // COLOR_ATTACHMENT to render, TRANSFER_DST for techniques that clear or copy into their
        // output, TRANSFER_SRC for screenshots.
        let wanted = vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::TRANSFER_DST
            | vk::ImageUsageFlags::TRANSFER_SRC;
        let usage = wanted & caps.supported_usage_flags;
        if !usage.contains(vk::ImageUsageFlags::COLOR_ATTACHMENT) {
            return Err(Error::Unsupported(
                "the surface's images cannot be color attachments".into(),
            ));
        }
        let alpha = if caps
            .supported_composite_alpha
            .contains(vk::CompositeAlphaFlagsKHR::OPAQUE)
        {
            vk::CompositeAlphaFlagsKHR::OPAQUE
        } else {
            vk::CompositeAlphaFlagsKHR::INHERIT
        };
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(p.surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(usage)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(alpha)
            .present_mode(self.mode.raw())
            .clipped(true)
            .old_swapchain(self.raw);
        // SAFETY: valid create info; the old swapchain (if any) is retired by this call and
        // destroyed below, after the device is idle.
        let raw =
            unsafe { p.swapchain_fn.create_swapchain(&info, None) }.call("vkCreateSwapchainKHR")?;
        let old = std::mem::replace(&mut self.raw, raw);
        if old != vk::SwapchainKHR::null() {
            // SAFETY: the caller dropped every use of the old images and waited (recreate).
            unsafe { p.swapchain_fn.destroy_swapchain(old, None) };
        }
        self.generation += 1;
        ctx.set_name(raw, &format!("{}.gen{}", self.name, self.generation));
        // SAFETY: valid swapchain.
        let raws =
            unsafe { p.swapchain_fn.get_swapchain_images(raw) }.call("vkGetSwapchainImagesKHR")?;
        let mut desc = ImageDesc::new_2d(extent.width, extent.height, format.format, usage);
        desc.location = MemoryLocation::GpuOnly;
        self.images = raws
            .iter()
            .enumerate()
            .map(|(i, &r)| {
                Image::from_swapchain(
                    &ctx,
                    r,
                    desc,
                    &format!("{}.gen{}.image{i}", self.name, self.generation),
                )
                .map(Arc::new)
            })
            .collect::<Result<_>>()?;
        while self.present.len() < self.images.len() {
            let i = self.present.len();
            self.present
                .push(semaphore(&ctx, &format!("{}.present{i}", self.name))?);
        }
        while self.acquire.len() < self.images.len() + 1 {
            let i = self.acquire.len();
            self.acquire
                .push((semaphore(&ctx, &format!("{}.acquire{i}", self.name))?, 0));
        }
        self.format = format;
        self.extent = extent;
        Ok(())
    }

    /// Recreates the swapchain for the surface as it is now (after a resize or OUT_OF_DATE).
    /// Whoever rendered into the old images (the frame loop) must have been dropped.
    pub fn recreate(&mut self, want: vk::Extent2D) -> Result<()> {
        if self.images.iter().any(|i| Arc::strong_count(i) > 1) {
            return Err(Error::Pipeline(
                "swapchain recreated while its images are still in use".into(),
            ));
        }
        self.images.clear();
        // Presentation's waits on the present semaphores are over (the timeline does not say
        // so), and the old images' views go before the old swapchain.
        self.ctx.device_wait_idle()?;
        self.ctx.collect_all()?;
        self.last_acquire = None;
        self.create(want)
    }

    /// Acquires the next image (waits until the presentation engine releases one).
    pub fn acquire(&mut self) -> Result<Acquired> {
        let p = presentation(&self.ctx)?;
        let k = self.next_acquire;
        let (sem, used_by) = self.acquire[k];
        // The submission that waited for this semaphore last has completed: it is unsignaled
        // and no wait on it is pending.
        self.ctx.wait(used_by)?;
        // SAFETY: valid swapchain; the semaphore has no pending signal or wait (above).
        match unsafe {
            p.swapchain_fn
                .acquire_next_image(self.raw, u64::MAX, sem, vk::Fence::null())
        } {
            Ok((index, suboptimal)) => {
                self.next_acquire = (k + 1) % self.acquire.len();
                self.last_acquire = Some(k);
                Ok(Acquired::Image {
                    index,
                    semaphore: sem,
                    suboptimal,
                })
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(result) => Err(Error::Vulkan {
                call: "vkAcquireNextImageKHR",
                result,
            }),
        }
    }

    /// Tells the swapchain which submission waited for the last acquired image's semaphore.
    pub fn waited_by(&mut self, timeline_value: u64) {
        if let Some(k) = self.last_acquire.take() {
            self.acquire[k].1 = timeline_value;
        }
    }

    /// The semaphore the frame rendering image `index` signals and presentation waits for.
    pub fn present_semaphore(&self, index: u32) -> vk::Semaphore {
        self.present[index as usize]
    }

    /// Queues image `index` for presentation once its present semaphore is signalled.
    pub fn present(&mut self, index: u32) -> Result<Presented> {
        let p = presentation(&self.ctx)?;
        let waits = [self.present[index as usize]];
        let chains = [self.raw];
        let indices = [index];
        let info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&chains)
            .image_indices(&indices);
        let queue = lock(&self.ctx.shared.queue);
        // SAFETY: the queue is externally synchronised by its mutex; the image was acquired
        // and the submission that renders it signals `waits`.
        let r = unsafe { p.swapchain_fn.queue_present(*queue, &info) };
        drop(queue);
        match r {
            Ok(false) => Ok(Presented::Optimal),
            Ok(true) => Ok(Presented::Suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Presented::OutOfDate),
            Err(vk::Result::ERROR_DEVICE_LOST) => Err(Error::DeviceLost {
                pass: "present".into(),
            }),
            Err(result) => Err(Error::Vulkan {
                call: "vkQueuePresentKHR",
                result,
            }),
        }
    }

    pub fn images(&self) -> &[Arc<Image>] {
        &self.images
    }
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }
    pub fn format(&self) -> vk::Format {
        self.format.format
    }
    pub fn present_mode(&self) -> PresentMode {
        self.mode
    }
    /// 1 for the first swapchain, +1 for every recreation.
    pub fn generation(&self) -> u32 {
        self.generation
    }
}

fn presentation(ctx: &Context) -> Result<&super::context::Presentation> {
    ctx.shared.presentation.as_ref().ok_or_else(|| {
        Error::Unsupported("this context was made without a window to present to".into())
    })
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        self.images.clear();
        // Views first, then the swapchain; semaphores once nothing waits on them (presentation
        // included: vkDeviceWaitIdle).
        let _ = self.ctx.device_wait_idle();
        let _ = self.ctx.collect_all();
        if let Some(p) = self.ctx.shared.presentation.as_ref() {
            // SAFETY: the device is idle (collect_all) and no image of it is in use.
            unsafe {
                if self.raw != vk::SwapchainKHR::null() {
                    p.swapchain_fn.destroy_swapchain(self.raw, None);
                }
            }
        }
        let d = self.ctx.device();
        for s in self
            .present
            .drain(..)
            .chain(self.acquire.drain(..).map(|a| a.0))
        {
            // SAFETY: idle device; the semaphores belong to this swapchain.
            unsafe { d.destroy_semaphore(s, None) };
        }
    }
}
