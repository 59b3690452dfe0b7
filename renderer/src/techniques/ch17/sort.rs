//! `sort`: bitonic sort (Batcher) of N u32 keys, padded with u32::MAX to a power of two ≥ 512.
//! `sort-local.comp` sorts each block of 512 in shared memory (stages k = 2 … 512, one
//! dispatch); each later stage k runs its steps j ≥ 512, whose pairs span blocks, as one
//! dispatch each straight on the buffer (`sort-global.comp`), then its steps j ≤ 256 in shared
//! memory again (`sort-local.comp` with k). O(N log² N) compares in log₂(len/512)·(log₂ len −
//! 9)/2 + … dispatches, all in one pass (`sort`) with a derived compute → compute barrier
//! between dispatches (`frame.sync`). The network is [`crate::gpgpu::sort`]'s.
//!
//! Checked exactly against the CPU's sort (std's sort_unstable) on the chosen input.
use crate::error::Result;
use crate::gpgpu::sort::padded_len;
use crate::gpgpu::{keys, Pattern, PATTERNS};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline};
use ash::vk;

/// Keys a workgroup of sort-local.comp holds.
const BLOCK: usize = 512;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "n",
        kind: ParamKind::Int {
            min: 1,
            max: 1 << 24,
        },
        default: "1048576",
        help: "keys",
    },
    ParamSpec {
        name: "input",
        kind: ParamKind::Choice(PATTERNS),
        default: "random",
        help: "keys: random u32 (seeded), all equal, sorted or reverse",
    },
];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GlobalPush {
    k: u32,
    j: u32,
}

/// One dispatch of the schedule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    /// sort-local.comp with this k (0: the whole network up to 512).
    Local(u32),
    /// sort-global.comp's (k, j).
    Global(u32, u32),
}

/// The dispatches that sort `len` keys (a power of two ≥ 512).
fn schedule(len: usize) -> Vec<Step> {
    let mut s = vec![Step::Local(0)];
    let mut k = 2 * BLOCK;
    while k <= len {
        let mut j = k / 2;
        while j >= BLOCK {
            s.push(Step::Global(k as u32, j as u32));
            j /= 2;
        }
        s.push(Step::Local(k as u32));
        k *= 2;
    }
    s
}

struct Sort {
    local: Pipeline,
    global: Pipeline,
    local_sets: DescriptorSets,
    global_sets: DescriptorSets,
    input: Buffer,
    data: Buffer,
    host: HostCopy,
    len: usize,
    steps: Vec<Step>,
    blocks: u32,
    pair_groups: u32,
    xs: Vec<u32>,
    uploaded: bool,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as usize;
    let xs = keys(
        n,
        Pattern::parse(setup.params.text("input"))?,
        1 << 32,
        0x5087,
    );
    let len = padded_len(n).max(BLOCK);
    let mut padded = xs.clone();
    padded.resize(len, u32::MAX);
    let local = Pipeline::compute(ctx, "sort.local", "ch17/sort-local.comp")?;
    let global = Pipeline::compute(ctx, "sort.global", "ch17/sort-global.comp")?;
    let local_sets = local.layout.allocate_sets(0, 1, "sort.local.set0")?;
    let global_sets = global.layout.allocate_sets(0, 1, "sort.global.set0")?;
    let input = upload(ctx, "sort.keys", &padded)?;
    let data = storage(ctx, "sort.data", len as u64 * 4)?;
    local
        .layout
        .write_buffer(local_sets.first()?, 0, 0, &data)?;
    global
        .layout
        .write_buffer(global_sets.first()?, 0, 0, &data)?;
    Ok(Box::new(Sort {
        blocks: groups(ctx, "sort", len as u64, BLOCK as u64, 0)?,
        pair_groups: groups(ctx, "sort", len as u64 / 2, 256, 0)?,
        host: HostCopy::new(ctx, "sort.data", n as u64 * 4)?,
        local,
        global,
        local_sets,
        global_sets,
        input,
        data,
        len,
        steps: schedule(len),
        xs,
        uploaded: false,
    }))
}

impl Kernel for Sort {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        assume_uploaded(frame, &[&self.input], &mut self.uploaded);
        let bytes = self.len as u64 * 4;
        frame.begin(
            Pass::new("sort.reset")
                .buffer(&self.input, Access::TransferRead)
                .buffer(&self.data, Access::TransferWrite),
        )?;
        let d = frame.ctx.device().clone();
        // SAFETY: recording outside a render pass; both buffers hold `bytes`.
        unsafe {
            d.cmd_copy_buffer(
                frame.cmd,
                self.input.raw(),
                self.data.raw(),
                &[vk::BufferCopy::default().size(bytes)],
            )
        };
        frame.end_pass();
        frame.begin(Pass::new("sort").buffer(&self.data, Access::ComputeShaderWrite))?;
        for (i, step) in self.steps.iter().enumerate() {
            if i > 0 {
                // Every step reads what the one before wrote.
                frame
                    .sync(Pass::new("sort.step").buffer(&self.data, Access::ComputeShaderWrite))?;
            }
            match *step {
                Step::Local(k) => {
                    dispatch(
                        frame,
                        &self.local,
                        &self.local_sets.sets,
                        &k,
                        [self.blocks, 1, 1],
                    )?;
                }
                Step::Global(k, j) => {
                    dispatch(
                        frame,
                        &self.global,
                        &self.global_sets.sets,
                        &GlobalPush { k, j },
                        [self.pair_groups, 1, 1],
                    )?;
                }
            }
        }
        frame.end_pass();
        self.host
            .record(frame, &self.data, self.xs.len() as u64 * 4)
    }

    fn work(&self) -> Work {
        // The effective bandwidth of a sort: every key read and written once.
        Work {
            flops: 0.0,
            bytes: 8.0 * self.xs.len() as f64,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let got: Vec<u32> = self.host.read(self.xs.len())?;
        let mut want = self.xs.clone();
        want.sort_unstable();
        let bad: Vec<usize> = (0..want.len()).filter(|i| got[*i] != want[*i]).collect();
        let detail = match bad.first() {
            Some(i) => format!(
                "{} keys (padded to {}), {} dispatches; first mismatch at {i}: {} (want {})",
                want.len(),
                self.len,
                self.steps.len(),
                got[*i],
                want[*i]
            ),
            None => format!(
                "{} keys (padded to {}), {} dispatches",
                want.len(),
                self.len,
                self.steps.len()
            ),
        };
        Ok(Check::exact("keys ≠ the CPU sort", bad.len(), detail))
    }

    fn results(&self) -> serde_json::Value {
        serde_json::json!({
            "dispatches": self.steps.len(),
            "padded": self.len,
            "min": self.host.at::<u32>(0),
            "max": self.host.at::<u32>(self.xs.len() - 1),
        })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "sort",
    section: "17",
    description:
        "bitonic sort of N u32 keys: 512-key blocks in shared memory, cross-block steps from memory",
    params: PARAMS,
    features: &[],
    create,
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpgpu::sort::{pair, stages};

    /// The GPU schedule, run on the CPU with the shaders' index arithmetic, is the network of
    /// `gpgpu::sort` (the same (k, j) steps in the same order) and sorts.
    #[test]
    fn the_schedule_is_the_network() {
        for len in [512usize, 1024, 8192] {
            let mut expanded = Vec::new();
            for s in schedule(len) {
                match s {
                    Step::Local(0) => {
                        let mut k = 2;
                        while k <= BLOCK {
                            let mut j = k / 2;
                            while j >= 1 {
                                expanded.push((k, j));
                                j /= 2;
                            }
                            k *= 2;
                        }
                    }
                    Step::Local(k) => {
                        let mut j = BLOCK / 2;
                        while j >= 1 {
                            expanded.push((k as usize, j));
                            j /= 2;
                        }
                    }
                    Step::Global(k, j) => expanded.push((k as usize, j as usize)),
                }
            }
            assert_eq!(expanded, stages(len), "len {len}");
        }
        // Pair indices cover every element once a step.
        let mut seen = [false; 16];
        for t in 0..8 {
            let lo = pair(t, 4);
            seen[lo] = true;
            seen[lo + 4] = true;
        }
        assert!(seen.iter().all(|s| *s));
    }
}
