//! `scan`: inclusive or exclusive prefix sums of N u32 (wrapping), work-efficient and
//! multi-level. Level 0 scans blocks of 512 in shared memory (Blelloch's up-sweep and
//! down-sweep, `ch17/scan-block.comp`) and writes each block's total; the totals are scanned
//! the same way (exclusive) until one block holds them all; then `scan-add.comp` adds each
//! level's scanned totals back into the level below. O(N) additions, ⌈log₅₁₂ N⌉ levels: a
//! pass each way a level (`scan.block0`, … , `scan.add0`), the derived compute → compute
//! barriers between them.
//!
//! Checked exactly against the CPU scan on the chosen input (random, all equal, sorted,
//! reverse; any N including 1 and non-powers of two).
use crate::error::Result;
use crate::gpgpu::{keys, scan_reference, Pattern, PATTERNS};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline};
use ash::vk;

const BLOCK: u64 = 512;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "n",
        kind: ParamKind::Int {
            min: 1,
            max: 1 << 24,
        },
        default: "4194304",
        help: "elements",
    },
    ParamSpec {
        name: "kind",
        kind: ParamKind::Choice(&["exclusive", "inclusive"]),
        default: "exclusive",
        help: "out[i] = Σ_{j<i} x[j] (exclusive) or Σ_{j≤i} (inclusive)",
    },
    ParamSpec {
        name: "input",
        kind: ParamKind::Choice(PATTERNS),
        default: "random",
        help: "keys below 1024: random (seeded), all equal, sorted or reverse ramps",
    },
];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BlockPush {
    n: u32,
    inclusive: u32,
}

struct Level {
    n: u32,
    groups: u32,
    /// This level's data is the previous level's sums (level 0: the output).
    sums: Buffer,
}

struct Scan {
    block: Pipeline,
    add: Pipeline,
    block_sets: DescriptorSets,
    add_sets: DescriptorSets,
    input: Buffer,
    data: Buffer,
    levels: Vec<Level>,
    names: Vec<(String, String)>,
    host: HostCopy,
    inclusive: bool,
    xs: Vec<u32>,
    uploaded: bool,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as u32;
    let inclusive = setup.params.text("kind") == "inclusive";
    let xs = keys(
        n as usize,
        Pattern::parse(setup.params.text("input"))?,
        1024,
        0x5CA7,
    );
    let block = Pipeline::compute(ctx, "scan.block", "ch17/scan-block.comp")?;
    let add = Pipeline::compute(ctx, "scan.add", "ch17/scan-add.comp")?;
    let input = upload(ctx, "scan.x", &xs)?;
    let data = storage(ctx, "scan.out", u64::from(n) * 4)?;
    let mut levels: Vec<Level> = Vec::new();
    let mut m = u64::from(n);
    loop {
        let g = groups(ctx, "scan", m, BLOCK, 0)?;
        let sums = storage(ctx, &format!("scan.sums{}", levels.len()), u64::from(g) * 4)?;
        levels.push(Level {
            n: m as u32,
            groups: g,
            sums,
        });
        if g == 1 {
            break;
        }
        m = u64::from(g);
    }
    let count = levels.len() as u32;
    let block_sets = block.layout.allocate_sets(0, count, "scan.block.set0")?;
    let add_sets = add.layout.allocate_sets(0, count, "scan.add.set0")?;
    for i in 0..levels.len() {
        let d = if i == 0 { &data } else { &levels[i - 1].sums };
        block.layout.write_buffer(block_sets.sets[i], 0, 0, d)?;
        block
            .layout
            .write_buffer(block_sets.sets[i], 0, 1, &levels[i].sums)?;
        add.layout.write_buffer(add_sets.sets[i], 0, 0, d)?;
        add.layout
            .write_buffer(add_sets.sets[i], 0, 1, &levels[i].sums)?;
    }
    let names = (0..levels.len())
        .map(|i| (format!("scan.block{i}"), format!("scan.add{i}")))
        .collect();
    Ok(Box::new(Scan {
        host: HostCopy::new(ctx, "scan.out", u64::from(n) * 4)?,
        block,
        add,
        block_sets,
        add_sets,
        input,
        data,
        levels,
        names,
        inclusive,
        xs,
        uploaded: false,
    }))
}

impl Scan {
    /// Level i's data: the output at level 0, the totals of level i − 1 above.
    fn data(&self, i: usize) -> &Buffer {
        if i == 0 {
            &self.data
        } else {
            &self.levels[i - 1].sums
        }
    }
}

impl Kernel for Scan {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        assume_uploaded(frame, &[&self.input], &mut self.uploaded);
        let bytes = self.xs.len() as u64 * 4;
        frame.begin(
            Pass::new("scan.reset")
                .buffer(&self.input, Access::TransferRead)
                .buffer(&self.data, Access::TransferWrite),
        )?;
        // SAFETY: recording outside a render pass; both buffers hold `bytes`.
        unsafe {
            frame.ctx.device().cmd_copy_buffer(
                frame.cmd,
                self.input.raw(),
                self.data.raw(),
                &[vk::BufferCopy::default().size(bytes.max(4))],
            )
        };
        frame.end_pass();
        for (i, level) in self.levels.iter().enumerate() {
            frame.begin(
                Pass::new(&self.names[i].0)
                    .buffer(self.data(i), Access::ComputeShaderWrite)
                    .buffer(&level.sums, Access::ComputeShaderWrite),
            )?;
            let push = BlockPush {
                n: level.n,
                // Upper levels scan block totals: always exclusive.
                inclusive: u32::from(self.inclusive && i == 0),
            };
            dispatch(
                frame,
                &self.block,
                &[self.block_sets.sets[i]],
                &push,
                [level.groups, 1, 1],
            )?;
            frame.end_pass();
        }
        // The top level is one block: its data is complete. Add back downwards.
        for i in (0..self.levels.len().saturating_sub(1)).rev() {
            let level = &self.levels[i];
            frame.begin(
                Pass::new(&self.names[i].1)
                    .buffer(self.data(i), Access::ComputeShaderWrite)
                    .buffer(&level.sums, Access::ComputeShaderRead),
            )?;
            dispatch(
                frame,
                &self.add,
                &[self.add_sets.sets[i]],
                &level.n,
                [level.groups, 1, 1],
            )?;
            frame.end_pass();
        }
        self.host.record(frame, &self.data, bytes)
    }

    fn work(&self) -> Work {
        let n = self.xs.len() as f64;
        Work {
            flops: 0.0,
            bytes: 8.0 * n,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let got: Vec<u32> = self.host.read(self.xs.len())?;
        let want = scan_reference(&self.xs, self.inclusive);
        let bad: Vec<usize> = (0..want.len()).filter(|i| got[*i] != want[*i]).collect();
        let kind = if self.inclusive {
            "inclusive"
        } else {
            "exclusive"
        };
        let detail = match bad.first() {
            Some(i) => format!(
                "{} elements, {kind}, {} level(s); first mismatch at {i}: {} (want {})",
                want.len(),
                self.levels.len(),
                got[*i],
                want[*i]
            ),
            None => format!(
                "{} elements, {kind}, {} level(s); last = {}",
                want.len(),
                self.levels.len(),
                want.last().copied().unwrap_or(0)
            ),
        };
        Ok(Check::exact("elements ≠ the CPU scan", bad.len(), detail))
    }

    fn results(&self) -> serde_json::Value {
        let n = self.xs.len();
        serde_json::json!({
            "levels": self.levels.len(),
            "out[n-1]": self.host.at::<u32>(n - 1),
        })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "scan",
    section: "17",
    description:
        "inclusive/exclusive prefix sum of N u32: work-efficient (Blelloch) blocks, multi-level",
    params: PARAMS,
    features: &[],
    create,
};
