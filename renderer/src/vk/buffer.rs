//! Buffers: a plain-data [`BufferDesc`] and an owning [`Buffer`] whose `Drop` defers destruction.
use super::context::{Context, Deferred};
use super::memory::{Allocation, MemoryLocation};
use crate::error::{Error, Result};
use ash::vk;

/// What a buffer is; `Copy + Hash + Eq`, so it can key caches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BufferDesc {
    pub size: u64,
    pub usage: vk::BufferUsageFlags,
    pub location: MemoryLocation,
}

impl BufferDesc {
    pub fn new(size: u64, usage: vk::BufferUsageFlags) -> Self {
        Self {
            size,
            usage,
            location: MemoryLocation::GpuOnly,
        }
    }
    pub fn location(mut self, l: MemoryLocation) -> Self {
        self.location = l;
        self
    }
    pub fn usage(mut self, u: vk::BufferUsageFlags) -> Self {
        self.usage |= u;
        self
    }
}

pub struct Buffer {
    ctx: Context,
    raw: vk::Buffer,
    allocation: Option<Allocation>,
    desc: BufferDesc,
    name: String,
}

impl Buffer {
    pub fn new(ctx: &Context, desc: BufferDesc, name: &str) -> Result<Buffer> {
        if desc.size == 0 {
            return Err(Error::Parameter(format!("buffer '{name}' has size 0")));
        }
        let info = vk::BufferCreateInfo::default()
            .size(desc.size)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        let (raw, allocation) =
            ctx.shared
                .allocator
                .create_buffer(ctx.device(), &info, desc.location, name)?;
        ctx.set_name(raw, name);
        Ok(Buffer {
            ctx: ctx.clone(),
            raw,
            allocation: Some(allocation),
            desc,
            name: name.to_string(),
        })
    }

    /// A buffer holding `data`: mapped directly where device memory is host-visible, through a
    /// staging copy otherwise.
    pub fn with_data(
        ctx: &Context,
        data: &[u8],
        usage: vk::BufferUsageFlags,
        name: &str,
    ) -> Result<Buffer> {
        if ctx.unified_host_memory() {
            let b = Buffer::new(
                ctx,
                BufferDesc::new(data.len() as u64, usage).location(MemoryLocation::CpuToGpu),
                name,
            )?;
            b.write(0, data)?;
            return Ok(b);
        }
        let staging = Buffer::new(
            ctx,
            BufferDesc::new(data.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC)
                .location(MemoryLocation::CpuToGpu),
            &format!("{name}.staging"),
        )?;
        staging.write(0, data)?;
        let b = Buffer::new(
            ctx,
            BufferDesc::new(
                data.len() as u64,
                usage | vk::BufferUsageFlags::TRANSFER_DST,
            ),
            name,
        )?;
        ctx.one_shot(&format!("upload {name}"), |cmd| {
            let region = [vk::BufferCopy::default().size(data.len() as u64)];
            // SAFETY: both buffers are alive until one_shot has waited.
            unsafe {
                ctx.device()
                    .cmd_copy_buffer(cmd, staging.raw, b.raw, &region)
            };
            // The first use after the upload waits on transfer writes.
            super::sync::global_barrier(
                ctx,
                cmd,
                super::sync::Access::TransferWrite,
                super::sync::Access::AnyRead,
            );
            Ok(())
        })?;
        Ok(b)
    }

    /// The debug name given at creation.
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }
    pub fn desc(&self) -> &BufferDesc {
        &self.desc
    }
    pub fn size(&self) -> u64 {
        self.desc.size
    }

    /// The mapped bytes of a host-visible buffer.
    pub fn mapped(&self) -> Option<&[u8]> {
        let p = self.allocation.as_ref()?.mapped_ptr()?;
        // SAFETY: the mapping covers the buffer's size and lives as long as the allocation.
        Some(unsafe { std::slice::from_raw_parts(p, self.desc.size as usize) })
    }

    /// Copies bytes into a host-visible buffer (coherent memory: no flush needed).
    pub fn write(&self, offset: u64, data: &[u8]) -> Result<()> {
        let p = self
            .allocation
            .as_ref()
            .and_then(|a| a.mapped_ptr())
            .ok_or_else(|| Error::Allocation("buffer is not host-visible".into()))?;
        if offset + data.len() as u64 > self.desc.size {
            return Err(Error::Parameter(format!(
                "write of {} bytes at {offset} overflows a {}-byte buffer",
                data.len(),
                self.desc.size
            )));
        }
        // SAFETY: bounds checked above; the caller guarantees the GPU is not reading this range.
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), p.add(offset as usize), data.len()) };
        Ok(())
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if let Some(a) = self.allocation.take() {
            self.ctx.defer(Deferred::Buffer(self.raw, a));
        }
    }
}
