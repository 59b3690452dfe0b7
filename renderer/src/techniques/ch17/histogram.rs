//! `histogram`: counts of N u32 keys in B bins with atomics. `mode=shared` (the default) gives
//! each workgroup a private histogram in shared memory (its size a specialization constant)
//! and merges its non-zero bins into the global one with one atomicAdd each; `mode=global`
//! does one global atomicAdd a key — the baseline the privatisation is measured against, worst
//! on `input=equal`, where every invocation hits one address.
//!
//! The Vulkan code shows `vkCmdFillBuffer` clearing the histogram in a pass of its own
//! (`histogram.reset`, transfer write → compute read/write, derived), atomics on `shared` and
//! on storage buffers, and a shared array sized by a specialization constant. Checked exactly
//! against the CPU count.
use crate::error::{Error, Result};
use crate::gpgpu::{histogram_reference, keys, Pattern, PATTERNS};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline};

/// Keys an invocation counts (the grid is ⌈N / (256 · 16)⌉ workgroups, striding).
const PER_INVOCATION: u64 = 16;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "n",
        kind: ParamKind::Int {
            min: 1,
            max: 1 << 26,
        },
        default: "16777216",
        help: "keys",
    },
    ParamSpec {
        name: "bins",
        kind: ParamKind::Int { min: 1, max: 4096 },
        default: "256",
        help: "bins (keys are drawn below it)",
    },
    ParamSpec {
        name: "mode",
        kind: ParamKind::Choice(&["shared", "global"]),
        default: "shared",
        help: "privatised in shared memory, or one global atomic a key",
    },
    ParamSpec {
        name: "input",
        kind: ParamKind::Choice(PATTERNS),
        default: "random",
        help: "keys: random (seeded), all equal, sorted or reverse ramps",
    },
];

struct Histogram {
    pipeline: Pipeline,
    sets: DescriptorSets,
    keys: Buffer,
    hist: Buffer,
    host: HostCopy,
    bins: u32,
    groups: u32,
    xs: Vec<u32>,
    uploaded: bool,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as u32;
    let bins = setup.params.int("bins") as u32;
    let private = setup.params.text("mode") == "shared";
    let shared = ctx.limits().max_compute_shared_memory_size;
    if private && bins * 4 > shared {
        return Err(Error::Parameter(format!(
            "kernel 'histogram': {bins} bins need {} bytes of shared memory; this device has {shared}",
            bins * 4
        )));
    }
    let xs = keys(
        n as usize,
        Pattern::parse(setup.params.text("input"))?,
        u64::from(bins),
        0x4157,
    );
    let pipeline = Pipeline::compute_specialized(
        ctx,
        "histogram",
        "ch17/histogram.comp",
        &[(0, bins), (1, u32::from(private))],
    )?;
    let sets = pipeline.layout.allocate_sets(0, 1, "histogram.set0")?;
    let keys = upload(ctx, "histogram.keys", &xs)?;
    let hist = storage(ctx, "histogram.bins", u64::from(bins) * 4)?;
    pipeline.layout.write_buffer(sets.first()?, 0, 0, &keys)?;
    pipeline.layout.write_buffer(sets.first()?, 0, 1, &hist)?;
    Ok(Box::new(Histogram {
        groups: groups(ctx, "histogram", n.into(), 256 * PER_INVOCATION, 0)?,
        host: HostCopy::new(ctx, "histogram.bins", u64::from(bins) * 4)?,
        pipeline,
        sets,
        keys,
        hist,
        bins,
        xs,
        uploaded: false,
    }))
}

impl Kernel for Histogram {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        assume_uploaded(frame, &[&self.keys], &mut self.uploaded);
        let bytes = u64::from(self.bins) * 4;
        frame.begin(Pass::new("histogram.reset").buffer(&self.hist, Access::TransferWrite))?;
        // SAFETY: recording outside a render pass; the buffer holds `bytes` (a multiple of 4).
        unsafe {
            frame
                .ctx
                .device()
                .cmd_fill_buffer(frame.cmd, self.hist.raw(), 0, bytes, 0)
        };
        frame.end_pass();
        frame.begin(
            Pass::new("histogram")
                .buffer(&self.keys, Access::ComputeShaderRead)
                .buffer(&self.hist, Access::ComputeShaderWrite),
        )?;
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &(self.xs.len() as u32),
            [self.groups, 1, 1],
        )?;
        frame.end_pass();
        self.host.record(frame, &self.hist, bytes)
    }

    fn work(&self) -> Work {
        Work {
            flops: 0.0,
            bytes: 4.0 * (self.xs.len() as f64 + f64::from(self.bins)),
        }
    }

    fn check(&mut self) -> Result<Check> {
        let got: Vec<u32> = self.host.read(self.bins as usize)?;
        let want = histogram_reference(&self.xs, self.bins as usize);
        let bad: Vec<usize> = (0..want.len()).filter(|i| got[*i] != want[*i]).collect();
        let detail = match bad.first() {
            Some(i) => format!(
                "{} keys, {} bins; first wrong bin {i}: {} (want {})",
                self.xs.len(),
                self.bins,
                got[*i],
                want[*i]
            ),
            None => format!(
                "{} keys, {} bins; counts sum to {}",
                self.xs.len(),
                self.bins,
                got.iter().map(|c| u64::from(*c)).sum::<u64>()
            ),
        };
        Ok(Check::exact("bins ≠ the CPU count", bad.len(), detail))
    }

    fn results(&self) -> serde_json::Value {
        let h: Vec<u32> = self
            .host
            .read(self.bins.min(8) as usize)
            .unwrap_or_default();
        serde_json::json!({ "bins[0..8]": h })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "histogram",
    section: "17",
    description:
        "counts of N u32 keys in B bins: atomics on a shared-memory copy per workgroup, or global",
    params: PARAMS,
    features: &[],
    create,
};
