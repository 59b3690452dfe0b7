//! GPU timing per named pass (timestamp queries, in nanoseconds via `timestampPeriod`) and
//! pipeline statistics per pass.
use super::context::{Context, Deferred};
use crate::error::{Result, VkCall};
use ash::vk;

/// Most passes one frame may time.
pub const MAX_PASSES: u32 = 16;

/// Pipeline statistics of one pass.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PipelineStats {
    pub input_assembly_vertices: u64,
    pub input_assembly_primitives: u64,
    pub vertex_shader_invocations: u64,
    pub clipping_invocations: u64,
    pub clipping_primitives: u64,
    pub fragment_shader_invocations: u64,
    pub compute_shader_invocations: u64,
}

const STAT_FLAGS: vk::QueryPipelineStatisticFlags = vk::QueryPipelineStatisticFlags::from_raw(
    vk::QueryPipelineStatisticFlags::INPUT_ASSEMBLY_VERTICES.as_raw()
        | vk::QueryPipelineStatisticFlags::INPUT_ASSEMBLY_PRIMITIVES.as_raw()
        | vk::QueryPipelineStatisticFlags::VERTEX_SHADER_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::CLIPPING_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::CLIPPING_PRIMITIVES.as_raw()
        | vk::QueryPipelineStatisticFlags::FRAGMENT_SHADER_INVOCATIONS.as_raw()
        | vk::QueryPipelineStatisticFlags::COMPUTE_SHADER_INVOCATIONS.as_raw(),
);
const STAT_COUNT: usize = 7;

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
    names: Vec<String>,
    open: Option<u32>,
    period_ns: f64,
}

impl GpuTimer {
    pub fn new(ctx: &Context, name: &str) -> Result<GpuTimer> {
        let d = ctx.device();
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(MAX_PASSES * 2);
        // SAFETY: valid create info.
        let timestamps = unsafe { d.create_query_pool(&info, None) }.call("vkCreateQueryPool")?;
        ctx.set_name(timestamps, &format!("{name}.timestamps"));
        let mut timer = GpuTimer {
            ctx: ctx.clone(),
            timestamps,
            stats: None,
            names: Vec::new(),
            open: None,
            period_ns: ctx.limits().timestamp_period as f64,
        };
        if ctx.features().pipeline_statistics_query {
            let info = vk::QueryPoolCreateInfo::default()
                .query_type(vk::QueryType::PIPELINE_STATISTICS)
                .pipeline_statistics(STAT_FLAGS)
                .query_count(MAX_PASSES);
            let pool = unsafe { d.create_query_pool(&info, None) }.call("vkCreateQueryPool")?;
            ctx.set_name(pool, &format!("{name}.statistics"));
            timer.stats = Some(pool);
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
        self.open = None;
    }

    /// Opens a timed, labelled pass. Passes do not nest; call outside a render pass.
    pub fn begin(&mut self, cmd: vk::CommandBuffer, name: &str) -> Result<()> {
        if self.open.is_some() {
            return Err(crate::Error::Pipeline(format!(
                "pass '{name}' begun inside another pass"
            )));
        }
        let i = self.names.len() as u32;
        if i >= MAX_PASSES {
            return Err(crate::Error::Pipeline(format!(
                "more than {MAX_PASSES} passes in one frame"
            )));
        }
        self.names.push(name.to_string());
        self.open = Some(i);
        self.ctx.begin_label(cmd, name);
        let d = self.ctx.device();
        // SAFETY: queries were reset this frame.
        unsafe {
            d.cmd_write_timestamp(
                cmd,
                vk::PipelineStageFlags::TOP_OF_PIPE,
                self.timestamps,
                2 * i,
            );
            if let Some(s) = self.stats {
                d.cmd_begin_query(cmd, s, i, vk::QueryControlFlags::empty());
            }
        }
        Ok(())
    }

    pub fn end(&mut self, cmd: vk::CommandBuffer) {
        let Some(i) = self.open.take() else { return };
        let d = self.ctx.device();
        // SAFETY: paired with begin.
        unsafe {
            if let Some(s) = self.stats {
                d.cmd_end_query(cmd, s, i);
            }
            d.cmd_write_timestamp(
                cmd,
                vk::PipelineStageFlags::BOTTOM_OF_PIPE,
                self.timestamps,
                2 * i + 1,
            );
        }
        self.ctx.end_label(cmd);
    }

    /// Results of the frame last recorded; call after its submission completed.
    pub fn results(&self) -> Result<Vec<PassTiming>> {
        let n = self.names.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let d = self.ctx.device();
        let mut ts = vec![0u64; 2 * n];
        // SAFETY: the submission completed; WAIT is then immediate.
        unsafe {
            d.get_query_pool_results(
                self.timestamps,
                0,
                &mut ts,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .call("vkGetQueryPoolResults")?;
        let mut stats = vec![[0u64; STAT_COUNT]; n];
        if let Some(s) = self.stats {
            unsafe {
                d.get_query_pool_results(
                    s,
                    0,
                    &mut stats,
                    vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                )
            }
            .call("vkGetQueryPoolResults")?;
        }
        Ok((0..n)
            .map(|i| PassTiming {
                name: self.names[i].clone(),
                gpu_ns: ts[2 * i + 1].saturating_sub(ts[2 * i]) as f64 * self.period_ns,
                stats: self.stats.map(|_| {
                    let s = stats[i];
                    PipelineStats {
                        input_assembly_vertices: s[0],
                        input_assembly_primitives: s[1],
                        vertex_shader_invocations: s[2],
                        clipping_invocations: s[3],
                        clipping_primitives: s[4],
                        fragment_shader_invocations: s[5],
                        compute_shader_invocations: s[6],
                    }
                }),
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
