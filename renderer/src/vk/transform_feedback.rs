//! Transform feedback (VK_EXT_transform_feedback): vertex-stage outputs decorated with
//! `xfb_buffer`/`xfb_offset`/`xfb_stride` are captured into buffers, a counter buffer records how
//! many bytes were written, and `vkCmdDrawIndirectByteCountEXT` draws what was captured without
//! the host reading the count back.
//!
//! ash 0.38 only loads the extension's function table (`Context::transform_feedback`); these are
//! its commands with slices instead of pointers, checked against the buffers' usages.
//! Synchronization is by access state, as everywhere: captured buffers are
//! `Access::TransformFeedbackWrite`, counters `TransformFeedbackCounterWrite` (end) and
//! `TransformFeedbackCounterRead` (begin with resume, byte-count draws).
use super::buffer::Buffer;
use super::context::Context;
use crate::error::{Error, Result};
use ash::vk;

/// The recording commands of VK_EXT_transform_feedback on one device.
#[derive(Clone, Copy)]
pub struct TransformFeedback<'a> {
    fns: &'a ash::ext::transform_feedback::Device,
    properties: vk::PhysicalDeviceTransformFeedbackPropertiesEXT<'static>,
}

fn check_usage(buffer: &Buffer, usage: vk::BufferUsageFlags, what: &str) -> Result<()> {
    if buffer.desc().usage.contains(usage) {
        Ok(())
    } else {
        Err(Error::Parameter(format!(
            "buffer '{}' is used as a {what} but was not created with {usage:?}",
            buffer.name()
        )))
    }
}

/// Raw handles and offsets of optional counter buffers (`None`: start at 0 / do not store).
fn counters(
    counters: &[Option<(&Buffer, u64)>],
    what: &str,
) -> Result<(Vec<vk::Buffer>, Vec<vk::DeviceSize>)> {
    let mut raw = Vec::with_capacity(counters.len());
    let mut offsets = Vec::with_capacity(counters.len());
    for c in counters {
        match c {
            Some((b, offset)) => {
                check_usage(
                    b,
                    vk::BufferUsageFlags::TRANSFORM_FEEDBACK_COUNTER_BUFFER_EXT,
                    what,
                )?;
                if offset + 4 > b.size() {
                    return Err(Error::Parameter(format!(
                        "counter at {offset} overflows the {}-byte buffer '{}'",
                        b.size(),
                        b.name()
                    )));
                }
                raw.push(b.raw());
                offsets.push(*offset);
            }
            None => {
                raw.push(vk::Buffer::null());
                offsets.push(0);
            }
        }
    }
    Ok((raw, offsets))
}

impl<'a> TransformFeedback<'a> {
    /// The extension's commands, or `Error::Unsupported` where the device lacks it.
    pub fn new(ctx: &'a Context) -> Result<Self> {
        match (
            ctx.transform_feedback(),
            ctx.transform_feedback_properties(),
        ) {
            (Some(fns), Some(properties)) => Ok(Self { fns, properties }),
            _ => Err(Error::Unsupported(
                "the device has no VK_EXT_transform_feedback".into(),
            )),
        }
    }

    /// Its limits (buffers, streams, strides, `transformFeedbackDraw`).
    pub fn properties(&self) -> &vk::PhysicalDeviceTransformFeedbackPropertiesEXT<'static> {
        &self.properties
    }

    /// `vkCmdBindTransformFeedbackBuffersEXT`: binds `(buffer, offset, size)` ranges to
    /// transform-feedback bindings `first..` (size `vk::WHOLE_SIZE` for the rest of the buffer).
    pub fn bind_buffers(
        &self,
        cmd: vk::CommandBuffer,
        first: u32,
        ranges: &[(&Buffer, u64, u64)],
    ) -> Result<()> {
        let max = self.properties.max_transform_feedback_buffers;
        if first as usize + ranges.len() > max as usize {
            return Err(Error::Parameter(format!(
                "transform-feedback bindings {first}..{} exceed the device's {max}",
                first as usize + ranges.len()
            )));
        }
        let mut buffers = Vec::with_capacity(ranges.len());
        let mut offsets = Vec::with_capacity(ranges.len());
        let mut sizes = Vec::with_capacity(ranges.len());
        for (b, offset, size) in ranges {
            check_usage(
                b,
                vk::BufferUsageFlags::TRANSFORM_FEEDBACK_BUFFER_EXT,
                "transform-feedback buffer",
            )?;
            if *offset >= b.size() || (*size != vk::WHOLE_SIZE && offset + size > b.size()) {
                return Err(Error::Parameter(format!(
                    "range {offset}+{size} lies outside the {}-byte buffer '{}'",
                    b.size(),
                    b.name()
                )));
            }
            buffers.push(b.raw());
            offsets.push(*offset);
            sizes.push(*size);
        }
        // SAFETY: cmd is recording; the arrays hold `ranges.len()` elements each and the
        // buffers outlive the command buffer (the caller keeps them).
        unsafe {
            (self.fns.fp().cmd_bind_transform_feedback_buffers_ext)(
                cmd,
                first,
                buffers.len() as u32,
                buffers.as_ptr(),
                offsets.as_ptr(),
                sizes.as_ptr(),
            )
        };
        Ok(())
    }

    /// `vkCmdBeginTransformFeedbackEXT` inside a render pass: capture starts at byte 0 of each
    /// bound buffer, or where the counter at `(buffer, offset)` says (resuming an earlier capture).
    pub fn begin(
        &self,
        cmd: vk::CommandBuffer,
        first_counter: u32,
        counter_buffers: &[Option<(&Buffer, u64)>],
    ) -> Result<()> {
        let (raw, offsets) = counters(counter_buffers, "transform-feedback counter")?;
        // SAFETY: cmd is recording inside a render pass; arrays of equal length (or empty).
        unsafe {
            (self.fns.fp().cmd_begin_transform_feedback_ext)(
                cmd,
                first_counter,
                raw.len() as u32,
                ptr_or_null(&raw),
                ptr_or_null(&offsets),
            )
        };
        Ok(())
    }

    /// `vkCmdEndTransformFeedbackEXT`: stops capturing and stores each buffer's byte position
    /// into its counter (where one is given).
    pub fn end(
        &self,
        cmd: vk::CommandBuffer,
        first_counter: u32,
        counter_buffers: &[Option<(&Buffer, u64)>],
    ) -> Result<()> {
        let (raw, offsets) = counters(counter_buffers, "transform-feedback counter")?;
        // SAFETY: as for begin.
        unsafe {
            (self.fns.fp().cmd_end_transform_feedback_ext)(
                cmd,
                first_counter,
                raw.len() as u32,
                ptr_or_null(&raw),
                ptr_or_null(&offsets),
            )
        };
        Ok(())
    }

    /// `vkCmdDrawIndirectByteCountEXT`: draws `(counter - counter_offset) / vertex_stride`
    /// vertices, the count read on the GPU from the counter at `(counter, offset)` (which needs
    /// INDIRECT_BUFFER usage too; the device must have `transformFeedbackDraw`).
    #[allow(clippy::too_many_arguments)]
    pub fn draw_indirect_byte_count(
        &self,
        cmd: vk::CommandBuffer,
        instance_count: u32,
        first_instance: u32,
        counter: &Buffer,
        offset: u64,
        counter_offset: u32,
        vertex_stride: u32,
    ) -> Result<()> {
        if self.properties.transform_feedback_draw != vk::TRUE {
            return Err(Error::Unsupported(
                "the device cannot draw a transform-feedback byte count (transformFeedbackDraw)"
                    .into(),
            ));
        }
        check_usage(
            counter,
            vk::BufferUsageFlags::INDIRECT_BUFFER,
            "byte-count draw's counter",
        )?;
        counters(&[Some((counter, offset))], "byte-count draw's counter")?;
        let max = self.properties.max_transform_feedback_buffer_data_stride;
        if vertex_stride == 0 || vertex_stride > max || vertex_stride % 4 != 0 {
            return Err(Error::Parameter(format!(
                "vertex stride {vertex_stride}: must be a multiple of 4 in 4..={max}"
            )));
        }
        // SAFETY: cmd is recording inside a render pass; the counter outlives it.
        unsafe {
            (self.fns.fp().cmd_draw_indirect_byte_count_ext)(
                cmd,
                instance_count,
                first_instance,
                counter.raw(),
                offset,
                counter_offset,
                vertex_stride,
            )
        };
        Ok(())
    }

    /// `vkCmdBeginQueryIndexedEXT`: a query (e.g. TRANSFORM_FEEDBACK_STREAM_EXT) of vertex
    /// stream `index`.
    pub fn begin_query_indexed(
        &self,
        cmd: vk::CommandBuffer,
        pool: vk::QueryPool,
        query: u32,
        flags: vk::QueryControlFlags,
        index: u32,
    ) {
        // SAFETY: cmd is recording; pool is alive.
        unsafe { (self.fns.fp().cmd_begin_query_indexed_ext)(cmd, pool, query, flags, index) };
    }

    /// `vkCmdEndQueryIndexedEXT`.
    pub fn end_query_indexed(
        &self,
        cmd: vk::CommandBuffer,
        pool: vk::QueryPool,
        query: u32,
        index: u32,
    ) {
        // SAFETY: paired with begin_query_indexed.
        unsafe { (self.fns.fp().cmd_end_query_indexed_ext)(cmd, pool, query, index) };
    }
}

/// The array's pointer, or null for an empty one (Vulkan's convention for optional arrays).
fn ptr_or_null<T>(v: &[T]) -> *const T {
    if v.is_empty() {
        std::ptr::null()
    } else {
        v.as_ptr()
    }
}
