//! GPU timing per named pass (timestamp queries, in nanoseconds via `timestampPeriod`) and
//! pipeline statistics per pass.
//!
//! Results are copied into a host-visible buffer by the frame's own command buffer
//! (`vkCmdCopyQueryPoolResults`), so reading them after the frame's timeline value is reached is
//! a plain memory read. Calling `vkGetQueryPoolResults` instead would be simpler, but some
//! drivers (lavapipe) serialize it with the queue, so it would wait for the *next* frame too.
use super::buffer::{Buffer, BufferDesc};
use super::context::{Context, Deferred};
use super::memory::MemoryLocation;
use super::sync::{global_barrier, Access};
use crate::error::{Error, Result, VkCall};
use ash::vk;

/// Most passes one frame may time.
pub const MAX_PASSES: u32 = 64;

/// Pipeline statistics of one pass. The geometry and tessellation counters exist only on a
/// device with those stages (`None` elsewhere: Vulkan forbids asking for them there).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PipelineStats {
    pub input_assembly_vertices: u64,
    pub input_assembly_primitives: u64,
    pub vertex_shader_invocations: u64,
    pub geometry_shader_invocations: Option<u64>,
    pub geometry_shader_primitives: Option<u64>,
    pub clipping_invocations: u64,
    pub clipping_primitives: u64,
    pub fragment_shader_invocations: u64,
    pub tessellation_control_patches: Option<u64>,
    pub tessellation_evaluation_invocations: Option<u64>,
    pub compute_shader_invocations: u64,
}

type Stat = vk::QueryPipelineStatisticFlags;

/// Every counter, in the order of their bits (the order a query writes its enabled ones in).
const STATS_IN_ORDER: [Stat; 11] = [
    Stat::INPUT_ASSEMBLY_VERTICES,
    Stat::INPUT_ASSEMBLY_PRIMITIVES,
    Stat::VERTEX_SHADER_INVOCATIONS,
    Stat::GEOMETRY_SHADER_INVOCATIONS,
    Stat::GEOMETRY_SHADER_PRIMITIVES,
    Stat::CLIPPING_INVOCATIONS,
    Stat::CLIPPING_PRIMITIVES,
    Stat::FRAGMENT_SHADER_INVOCATIONS,
    Stat::TESSELLATION_CONTROL_SHADER_PATCHES,
    Stat::TESSELLATION_EVALUATION_SHADER_INVOCATIONS,
    Stat::COMPUTE_SHADER_INVOCATIONS,
];
/// Most counters one pass writes.
const STAT_COUNT: usize = STATS_IN_ORDER.len();

/// The counters this device may be asked for.
fn stat_flags(f: &super::context::Features) -> Stat {
    let mut flags = Stat::empty();
    for s in STATS_IN_ORDER {
        let geometry =
            s == Stat::GEOMETRY_SHADER_INVOCATIONS || s == Stat::GEOMETRY_SHADER_PRIMITIVES;
        let tess = s == Stat::TESSELLATION_CONTROL_SHADER_PATCHES
            || s == Stat::TESSELLATION_EVALUATION_SHADER_INVOCATIONS;
        if (!geometry || f.geometry_shader) && (!tess || f.tessellation_shader) {
            flags |= s;
        }
    }
    flags
}

/// Decodes one pass's words (the enabled counters, in bit order).
fn decode_stats(flags: Stat, words: &[u64]) -> PipelineStats {
    let mut next = words.iter().copied();
    let mut get = |s: Stat| {
        if flags.contains(s) {
            Some(next.next().unwrap_or(0))
        } else {
            None
        }
    };
    let mut v = [None; STAT_COUNT];
    for (slot, s) in v.iter_mut().zip(STATS_IN_ORDER) {
        *slot = get(s);
    }
    PipelineStats {
        input_assembly_vertices: v[0].unwrap_or(0),
        input_assembly_primitives: v[1].unwrap_or(0),
        vertex_shader_invocations: v[2].unwrap_or(0),
        geometry_shader_invocations: v[3],
        geometry_shader_primitives: v[4],
        clipping_invocations: v[5].unwrap_or(0),
        clipping_primitives: v[6].unwrap_or(0),
        fragment_shader_invocations: v[7].unwrap_or(0),
        tessellation_control_patches: v[8],
        tessellation_evaluation_invocations: v[9],
        compute_shader_invocations: v[10].unwrap_or(0),
    }
}

/// Timing of one pass of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTiming {
    pub name: String,
    pub gpu_ns: f64,
    pub stats: Option<PipelineStats>,
}

/// Query pools of one frame slot.
pub struct GpuTimer {
    ctx: Context,
    timestamps: vk::QueryPool,
    stats: Option<vk::QueryPool>,
    /// The counters `stats` counts, and how many.
    stat_flags: vk::QueryPipelineStatisticFlags,
    stat_count: usize,
    /// Host-visible copy of the results: 2 timestamps per pass, then 7 statistics per pass.
    results: Buffer,
    names: Vec<String>,
    open: Option<u32>,
    resolved: bool,
    period_ns: f64,
    /// Crash markers: per pass, (begun, ended) words the GPU sets to `stamp` with
    /// `vkCmdFillBuffer` as it reaches the start and the end of the pass (see `running_pass`).
    markers: Buffer,
    stamp: u32,
    /// The pass whose crash markers cover the open pass (see `split`), and that of every pass.
    group: u32,
    groups: Vec<u32>,
}

const STATS_OFFSET: u64 = MAX_PASSES as u64 * 2 * 8;

impl GpuTimer {
    pub fn new(ctx: &Context, name: &str) -> Result<GpuTimer> {
        let d = ctx.device();
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(MAX_PASSES * 2);
        // SAFETY: valid create info.
        let timestamps = unsafe { d.create_query_pool(&info, None) }.call("vkCreateQueryPool")?;
        ctx.set_name(timestamps, &format!("{name}.timestamps"));
        let results = match Buffer::new(
            ctx,
            BufferDesc::new(
                STATS_OFFSET + MAX_PASSES as u64 * STAT_COUNT as u64 * 8,
                vk::BufferUsageFlags::TRANSFER_DST,
            )
            .location(MemoryLocation::GpuToCpu),
            &format!("{name}.query-results"),
        ) {
            Ok(b) => b,
            Err(e) => {
                ctx.defer(Deferred::QueryPool(timestamps));
                return Err(e);
            }
        };
        let markers = match Buffer::new(
            ctx,
            BufferDesc::new(MAX_PASSES as u64 * 8, vk::BufferUsageFlags::TRANSFER_DST)
                .location(MemoryLocation::GpuToCpu),
            &format!("{name}.crash-markers"),
        ) {
            Ok(b) => b,
            Err(e) => {
                ctx.defer(Deferred::QueryPool(timestamps));
                return Err(e);
            }
        };
        let mut timer = GpuTimer {
            ctx: ctx.clone(),
            timestamps,
            stats: None,
            stat_flags: stat_flags(&ctx.features()),
            stat_count: 0,
            results,
            markers,
            stamp: 0,
            group: 0,
            groups: Vec::new(),
            names: Vec::new(),
            open: None,
            resolved: false,
            period_ns: ctx.limits().timestamp_period as f64,
        };
        if ctx.features().pipeline_statistics_query {
            let info = vk::QueryPoolCreateInfo::default()
                .query_type(vk::QueryType::PIPELINE_STATISTICS)
                .pipeline_statistics(timer.stat_flags)
                .query_count(MAX_PASSES);
            let pool = unsafe { d.create_query_pool(&info, None) }.call("vkCreateQueryPool")?;
            ctx.set_name(pool, &format!("{name}.statistics"));
            timer.stats = Some(pool);
            timer.stat_count = timer.stat_flags.as_raw().count_ones() as usize;
        }
        Ok(timer)
    }

    /// Resets the pools; recorded at the start of the frame's command buffer.
    pub fn reset(&mut self, cmd: vk::CommandBuffer) {
        let d = self.ctx.device();
        // SAFETY: cmd is recording outside a render pass.
        unsafe {
            d.cmd_reset_query_pool(cmd, self.timestamps, 0, MAX_PASSES * 2);
            if let Some(s) = self.stats {
                d.cmd_reset_query_pool(cmd, s, 0, MAX_PASSES);
            }
        }
        self.names.clear();
        self.groups.clear();
        self.open = None;
        self.resolved = false;
        // A new stamp per frame: no reset of the markers is needed (and none races them).
        self.stamp = self.stamp.wrapping_add(1).max(1);
    }

    fn mark(&self, cmd: vk::CommandBuffer, word: u32) {
        // SAFETY: outside a render pass; the buffer holds two words per pass.
        unsafe {
            self.ctx.device().cmd_fill_buffer(
                cmd,
                self.markers.raw(),
                u64::from(word) * 4,
                4,
                self.stamp,
            )
        };
    }

    /// After a lost device: the pass of the last recorded frame that the GPU began but did not
    /// finish, read from the crash markers. The markers are written by transfer commands that
    /// are not ordered with the pass's own work, so this names where the GPU had got to, not a
    /// proof of which command faulted.
    pub fn running_pass(&self) -> String {
        let Some(bytes) = self.markers.mapped() else {
            return "unknown (crash markers not mapped)".into();
        };
        let word = |i: usize| {
            let mut b = [0u8; 4];
            b.copy_from_slice(&bytes[4 * i..4 * i + 4]);
            u32::from_le_bytes(b)
        };
        let mut last_done = None;
        for (i, name) in self.names.iter().enumerate() {
            if self.groups.get(i) != Some(&(i as u32)) {
                // A later subpass: covered by its render pass's first pass.
                continue;
            }
            let members: Vec<&str> = self
                .names
                .iter()
                .zip(&self.groups)
                .filter(|(_, g)| **g == i as u32)
                .map(|(n, _)| n.as_str())
                .collect();
            let (begun, ended) = (word(2 * i) == self.stamp, word(2 * i + 1) == self.stamp);
            if begun && !ended {
                return members.join(" or ");
            }
            if ended {
                last_done = members.last().copied().or(Some(name.as_str()));
            }
        }
        match last_done {
            Some(n) => format!("after '{n}'"),
            None => "before the first pass".into(),
        }
    }

    /// Records the copy of this frame's query results into the host-visible buffer; the last
    /// thing in the frame's command buffer, outside any render pass.
    pub fn resolve(&mut self, cmd: vk::CommandBuffer) {
        let n = self.names.len() as u32;
        self.resolved = true;
        if n == 0 {
            return;
        }
        let d = self.ctx.device();
        let flags = vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT;
        // SAFETY: the queries were written this frame; the buffer holds MAX_PASSES of each.
        unsafe {
            d.cmd_copy_query_pool_results(
                cmd,
                self.timestamps,
                0,
                2 * n,
                self.results.raw(),
                0,
                8,
                flags,
            );
            if let Some(s) = self.stats {
                d.cmd_copy_query_pool_results(
                    cmd,
                    s,
                    0,
                    n,
                    self.results.raw(),
                    STATS_OFFSET,
                    self.stat_count as u64 * 8,
                    flags,
                );
            }
        }
        global_barrier(&self.ctx, cmd, Access::TransferWrite, Access::HostRead);
    }

    /// Opens a timed, labelled pass. Passes do not nest; call outside a render pass.
    pub fn begin(&mut self, cmd: vk::CommandBuffer, name: &str) -> Result<()> {
        if self.open.is_some() {
            return Err(crate::Error::Pipeline(format!(
                "pass '{name}' begun inside another pass"
            )));
        }
        self.group = self.names.len() as u32;
        let i = self.open_pass(cmd, name)?;
        self.mark(cmd, 2 * i);
        self.start_queries(cmd, i);
        Ok(())
    }

    /// Ends the open pass and opens `name` around `between` (e.g. `vkCmdNextSubpass`), inside
    /// a render pass: each subpass gets its own label and timestamps. A query must begin and
    /// end in the same subpass or both outside the render pass, so the pipeline statistics of
    /// the whole render pass are counted on the pass that began it (the later subpasses report
    /// none); the crash markers (transfer commands, not allowed inside a render pass) are
    /// likewise those of the pass that began the render pass.
    pub fn split(
        &mut self,
        cmd: vk::CommandBuffer,
        name: &str,
        between: impl FnOnce(),
    ) -> Result<()> {
        let Some(i) = self.open.take() else {
            return Err(crate::Error::Pipeline(format!(
                "subpass '{name}' split from no open pass"
            )));
        };
        self.end_timestamp(cmd, i);
        self.ctx.end_label(cmd);
        between();
        let j = self.open_pass(cmd, name)?;
        self.begin_timestamp(cmd, j);
        Ok(())
    }

    fn begin_timestamp(&self, cmd: vk::CommandBuffer, i: u32) {
        // SAFETY: queries were reset this frame.
        unsafe {
            self.ctx.device().cmd_write_timestamp(
                cmd,
                vk::PipelineStageFlags::TOP_OF_PIPE,
                self.timestamps,
                2 * i,
            )
        };
    }

    fn end_timestamp(&self, cmd: vk::CommandBuffer, i: u32) {
        // SAFETY: paired with begin_timestamp.
        unsafe {
            self.ctx.device().cmd_write_timestamp(
                cmd,
                vk::PipelineStageFlags::BOTTOM_OF_PIPE,
                self.timestamps,
                2 * i + 1,
            )
        };
    }

    fn open_pass(&mut self, cmd: vk::CommandBuffer, name: &str) -> Result<u32> {
        let i = self.names.len() as u32;
        if i >= MAX_PASSES {
            return Err(crate::Error::Pipeline(format!(
                "more than {MAX_PASSES} passes in one frame"
            )));
        }
        self.names.push(name.to_string());
        self.groups.push(self.group);
        self.open = Some(i);
        self.ctx.begin_label(cmd, name);
        Ok(i)
    }

    fn start_queries(&self, cmd: vk::CommandBuffer, i: u32) {
        self.begin_timestamp(cmd, i);
        if let Some(s) = self.stats {
            // SAFETY: queries were reset this frame; outside a render pass.
            unsafe {
                self.ctx
                    .device()
                    .cmd_begin_query(cmd, s, i, vk::QueryControlFlags::empty())
            };
        }
    }

    pub fn end(&mut self, cmd: vk::CommandBuffer) {
        let Some(i) = self.open.take() else { return };
        let g = self.group;
        self.end_timestamp(cmd, i);
        if let Some(s) = self.stats {
            let d = self.ctx.device();
            // SAFETY: outside the render pass again; the statistics of the group's first pass
            // were begun outside it. The later subpasses' queries are made available, empty,
            // so the frame's results can be copied in one go (they are reported as none).
            unsafe {
                d.cmd_end_query(cmd, s, g);
                for k in g + 1..=i {
                    d.cmd_begin_query(cmd, s, k, vk::QueryControlFlags::empty());
                    d.cmd_end_query(cmd, s, k);
                }
            }
        }
        // The end marker of the pass that began this group (itself, or the render pass's first
        // subpass).
        self.mark(cmd, 2 * g + 1);
        self.ctx.end_label(cmd);
    }

    /// Results of the frame last recorded; call after its submission completed.
    pub fn results(&self) -> Result<Vec<PassTiming>> {
        let n = self.names.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        if !self.resolved {
            return Err(Error::Pipeline(
                "query results read before GpuTimer::resolve was recorded".into(),
            ));
        }
        let bytes = self
            .results
            .mapped()
            .ok_or_else(|| Error::Allocation("query result buffer is not mapped".into()))?;
        let word = |offset: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[offset..offset + 8]);
            u64::from_le_bytes(b)
        };
        let ts: Vec<u64> = (0..2 * n).map(|i| word(i * 8)).collect();
        let per = self.stat_count;
        let stats: Vec<PipelineStats> = (0..n)
            .map(|i| {
                let words: Vec<u64> = (0..per)
                    .map(|k| word(STATS_OFFSET as usize + (i * per + k) * 8))
                    .collect();
                decode_stats(self.stat_flags, &words)
            })
            .collect();
        Ok((0..n)
            .map(|i| PassTiming {
                name: self.names[i].clone(),
                gpu_ns: ts[2 * i + 1].saturating_sub(ts[2 * i]) as f64 * self.period_ns,
                // A later subpass of a render pass reports none: its render pass's statistics
                // are counted on the pass that began it (see `split`).
                stats: self
                    .stats
                    .filter(|_| self.groups.get(i).map_or(true, |g| *g == i as u32))
                    .map(|_| stats[i]),
            })
            .collect())
    }
}

impl Drop for GpuTimer {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::QueryPool(self.timestamps));
        if let Some(s) = self.stats {
            self.ctx.defer(Deferred::QueryPool(s));
        }
    }
}

/// A pool of occlusion queries (8.8) whose results the command buffer itself copies into a
/// host-visible buffer, one `u64` sample count per query: after the frame's fence a plain
/// memory read, no `vkGetQueryPoolResults` round trip.
pub struct OcclusionQueries {
    ctx: Context,
    pool: vk::QueryPool,
    count: u32,
    results: Buffer,
}

impl OcclusionQueries {
    pub fn new(ctx: &Context, count: u32, name: &str) -> Result<OcclusionQueries> {
        let count = count.max(1);
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::OCCLUSION)
            .query_count(count);
        // SAFETY: valid create info.
        let pool =
            unsafe { ctx.device().create_query_pool(&info, None) }.call("vkCreateQueryPool")?;
        ctx.set_name(pool, &format!("{name}.occlusion"));
        let results = match Buffer::new(
            ctx,
            BufferDesc::new(u64::from(count) * 8, vk::BufferUsageFlags::TRANSFER_DST)
                .location(MemoryLocation::GpuToCpu),
            &format!("{name}.samples"),
        ) {
            Ok(b) => b,
            Err(e) => {
                ctx.defer(Deferred::QueryPool(pool));
                return Err(e);
            }
        };
        Ok(OcclusionQueries {
            ctx: ctx.clone(),
            pool,
            count,
            results,
        })
    }

    pub fn count(&self) -> u32 {
        self.count
    }

    /// Resets every query; outside a render pass, before the first `begin`.
    pub fn reset(&self, cmd: vk::CommandBuffer) {
        // SAFETY: cmd is recording outside a render pass.
        unsafe {
            self.ctx
                .device()
                .cmd_reset_query_pool(cmd, self.pool, 0, self.count)
        };
    }

    /// Starts query `i`: samples passing the depth test from here to [`Self::end`] are counted,
    /// exactly with `precise` (occlusionQueryPrecise), else any non-zero value means "some".
    pub fn begin(&self, cmd: vk::CommandBuffer, i: u32, precise: bool) -> Result<()> {
        if i >= self.count {
            return Err(Error::Parameter(format!(
                "occlusion query {i} of {}",
                self.count
            )));
        }
        let flags = if precise {
            vk::QueryControlFlags::PRECISE
        } else {
            vk::QueryControlFlags::empty()
        };
        // SAFETY: the query was reset this frame and is not active.
        unsafe { self.ctx.device().cmd_begin_query(cmd, self.pool, i, flags) };
        Ok(())
    }

    pub fn end(&self, cmd: vk::CommandBuffer, i: u32) {
        // SAFETY: query i is active (begin checked the index).
        unsafe { self.ctx.device().cmd_end_query(cmd, self.pool, i) };
    }

    /// The host-visible buffer the results land in (declare its transfer write).
    pub fn buffer(&self) -> &Buffer {
        &self.results
    }

    /// Copies every result into [`Self::buffer`] (waiting for them on the GPU timeline) and
    /// makes the copy visible to the host; outside a render pass, after every `end`. Queries
    /// that were not used this frame must not be copied: `used` is how many from 0 were.
    pub fn copy(&self, cmd: vk::CommandBuffer, used: u32) {
        let n = used.min(self.count);
        if n == 0 {
            return;
        }
        let flags = vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT;
        // SAFETY: queries 0..n were written this frame; the buffer holds `count` u64s.
        unsafe {
            self.ctx.device().cmd_copy_query_pool_results(
                cmd,
                self.pool,
                0,
                n,
                self.results.raw(),
                0,
                8,
                flags,
            )
        };
        global_barrier(&self.ctx, cmd, Access::TransferWrite, Access::HostRead);
    }

    /// The samples each query counted, as of the last completed copy.
    pub fn samples(&self) -> Result<Vec<u64>> {
        let bytes = self
            .results
            .mapped()
            .ok_or_else(|| Error::Parameter("occlusion results are not host-visible".into()))?;
        Ok(bytes
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect())
    }
}

impl Drop for OcclusionQueries {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::QueryPool(self.pool));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counters_decode_in_bit_order_and_absent_stages_are_none() {
        let all = STATS_IN_ORDER.iter().fold(Stat::empty(), |a, &s| a | s);
        let words: Vec<u64> = (1..=11).collect();
        let s = decode_stats(all, &words);
        assert_eq!(s.input_assembly_vertices, 1);
        assert_eq!(s.geometry_shader_invocations, Some(4));
        assert_eq!(s.geometry_shader_primitives, Some(5));
        assert_eq!(s.clipping_invocations, 6);
        assert_eq!(s.fragment_shader_invocations, 8);
        assert_eq!(s.tessellation_control_patches, Some(9));
        assert_eq!(s.tessellation_evaluation_invocations, Some(10));
        assert_eq!(s.compute_shader_invocations, 11);
        // Without geometry and tessellation the remaining counters close up.
        let f = crate::vk::Features::default();
        let flags = stat_flags(&f);
        assert_eq!(flags.as_raw().count_ones(), 7);
        let s = decode_stats(flags, &[1, 2, 3, 6, 7, 8, 11]);
        assert_eq!(s.geometry_shader_invocations, None);
        assert_eq!(s.tessellation_evaluation_invocations, None);
        assert_eq!(s.clipping_invocations, 6);
        assert_eq!(s.compute_shader_invocations, 11);
    }
}
