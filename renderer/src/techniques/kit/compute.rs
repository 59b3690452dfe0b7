//! Scaffolding of the compute kernels: storage buffers in device memory, uploads, the copy that
//! brings a result to the host (its own pass, left out of the kernel's rates), workgroup counts
//! checked against the device's limits.
use crate::error::{Error, Result};
use crate::technique::Frame;
use crate::vk::{Access, Buffer, BufferDesc, Context, MemoryLocation, Pass, Pipeline};
use ash::vk;

/// A storage buffer in device memory that transfers may fill, read and write.
pub fn storage(ctx: &Context, name: &str, bytes: u64) -> Result<Buffer> {
    Buffer::new(
        ctx,
        BufferDesc::new(
            bytes.max(4),
            vk::BufferUsageFlags::STORAGE_BUFFER
                | vk::BufferUsageFlags::TRANSFER_SRC
                | vk::BufferUsageFlags::TRANSFER_DST,
        ),
        name,
    )
}

/// A storage buffer holding `data` (staged where device memory is not host-visible).
pub fn upload<T: bytemuck::Pod>(ctx: &Context, name: &str, data: &[T]) -> Result<Buffer> {
    let mut bytes = bytemuck::cast_slice::<T, u8>(data).to_vec();
    // Vulkan has no zero-sized buffers: an empty input is one unused word.
    bytes.resize(bytes.len().max(4), 0);
    Buffer::with_data(
        ctx,
        &bytes,
        vk::BufferUsageFlags::STORAGE_BUFFER
            | vk::BufferUsageFlags::TRANSFER_SRC
            | vk::BufferUsageFlags::TRANSFER_DST,
        name,
    )
}

/// Binds `pipeline` with `sets`, pushes `push` and dispatches `groups` workgroups (inside a
/// pass the caller has begun, outside any render pass).
pub fn dispatch<T: bytemuck::Pod>(
    frame: &mut Frame,
    pipeline: &Pipeline,
    sets: &[vk::DescriptorSet],
    push: &T,
    groups: [u32; 3],
) -> Result<()> {
    pipeline.bind(frame.cmd, sets);
    pipeline.push(frame.cmd, push)?;
    // SAFETY: recording outside a render pass (compute passes only); the caller keeps the
    // sets' resources alive while the command buffer runs.
    unsafe {
        frame
            .ctx
            .device()
            .cmd_dispatch(frame.cmd, groups[0], groups[1], groups[2])
    };
    Ok(())
}

/// Workgroups covering `items` at `per_group` each, checked against
/// maxComputeWorkGroupCount[axis].
pub fn groups(ctx: &Context, kernel: &str, items: u64, per_group: u64, axis: usize) -> Result<u32> {
    let g = items.div_ceil(per_group.max(1)).max(1);
    let limit = u64::from(ctx.limits().max_compute_work_group_count[axis.min(2)]);
    if g > limit {
        return Err(Error::Parameter(format!(
            "kernel '{kernel}': {g} workgroups on axis {axis} exceed this device's limit of \
             {limit}; use fewer elements or larger workgroups"
        )));
    }
    Ok(g as u32)
}

/// Checks a workgroup size against maxComputeWorkGroupInvocations.
pub fn check_local(ctx: &Context, kernel: &str, invocations: u32) -> Result<()> {
    let limit = ctx.limits().max_compute_work_group_invocations;
    if invocations == 0 || invocations > limit {
        return Err(Error::Parameter(format!(
            "kernel '{kernel}': a workgroup of {invocations} invocations; this device allows \
             1..={limit}"
        )));
    }
    Ok(())
}

/// A host-visible copy of a result buffer, filled by a `readback` pass after the kernel.
pub struct HostCopy {
    pub buffer: Buffer,
}

impl HostCopy {
    pub fn new(ctx: &Context, name: &str, bytes: u64) -> Result<HostCopy> {
        Ok(HostCopy {
            buffer: Buffer::new(
                ctx,
                BufferDesc::new(bytes.max(4), vk::BufferUsageFlags::TRANSFER_DST)
                    .location(MemoryLocation::GpuToCpu),
                &format!("{name}.host"),
            )?,
        })
    }

    /// The pass `readback`: copies the first `bytes` of `src` (after the kernel's writes: the
    /// tracker derives compute write → transfer read) and makes them visible to the host.
    pub fn record(&self, frame: &mut Frame, src: &Buffer, bytes: u64) -> Result<()> {
        frame.begin(
            Pass::new("readback")
                .buffer(src, Access::TransferRead)
                .buffer(&self.buffer, Access::TransferWrite),
        )?;
        let size = bytes.min(src.size()).min(self.buffer.size()).max(4);
        // SAFETY: both buffers are alive while the command buffer runs; size is within both.
        unsafe {
            frame.ctx.device().cmd_copy_buffer(
                frame.cmd,
                src.raw(),
                self.buffer.raw(),
                &[vk::BufferCopy::default().size(size)],
            )
        };
        frame.end_pass();
        frame.sync(Pass::new("readback.host").buffer(&self.buffer, Access::HostRead))
    }

    /// Value `i` of the copy, if it holds one.
    pub fn at<T: bytemuck::Pod>(&self, i: usize) -> Option<T> {
        let size = std::mem::size_of::<T>();
        let bytes = self.buffer.mapped()?.get(i * size..(i + 1) * size)?;
        Some(bytemuck::pod_read_unaligned(bytes))
    }

    /// The first `n` values of the copy (after the run completed).
    pub fn read<T: bytemuck::Pod>(&self, n: usize) -> Result<Vec<T>> {
        let bytes = self.buffer.mapped().ok_or_else(|| {
            Error::Allocation(format!("{} is not host-visible", self.buffer.name()))
        })?;
        let size = std::mem::size_of::<T>();
        if n * size > bytes.len() {
            return Err(Error::Parameter(format!(
                "{}: {n} values do not fit its {} bytes",
                self.buffer.name(),
                bytes.len()
            )));
        }
        Ok(bytemuck::pod_collect_to_vec(&bytes[..n * size]))
    }
}

/// Declares buffers filled at creation (uploads end with their own barrier) the first time a
/// kernel records; the frame loop's tracker then knows them.
pub fn assume_uploaded(frame: &mut Frame, buffers: &[&Buffer], done: &mut bool) {
    if !*done {
        for b in buffers {
            frame.tracker().assume_buffer(b, Access::AnyRead);
        }
        *done = true;
    }
}
