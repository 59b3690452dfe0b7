//! `reduce`: the sum, minimum or maximum of N floats, the first of the data-parallel
//! primitives a GPGPU study needs after 17.4. Each level's workgroups reduce 2048 elements to
//! one (8 sequentially an invocation, then a tree); the host repeats on the partials — a pass
//! a level, `reduce.level0`, `reduce.level1`, … — until one value is left. Two trees: in shared
//! memory (`mode=tree`, 8 halving steps with a barrier each) or with subgroup operations
//! (`mode=subgroup`, `subgroupAdd/Min/Max` in registers, one barrier), where the device has
//! subgroup arithmetic in compute (`mode=auto`, the default, picks it then).
//!
//! The check: min and max are exact; the sum is within γ_d Σ|xᵢ| of the exact sum (computed
//! in f64) for a summation tree of depth d: K + log2(L) = 16 a level for the shared tree,
//! K + L = 264 (any tree over a workgroup's partials) for subgroups, whose order the device
//! chooses.
//!
//! The Vulkan code shows a specialization constant choosing the operation, multi-level
//! dispatches over buffers of shrinking size with the derived compute write → compute read
//! barrier between them, and the subgroup path chosen from VkPhysicalDeviceSubgroupProperties.
use crate::error::{Error, Result};
use crate::gpgpu::{floats, gamma, reduce_reference, Pattern, ReduceOp, PATTERNS};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline};

/// Elements a workgroup reduces: invocations × elements each (reduce.glsl's L and K).
const PER_GROUP: u64 = 256 * 8;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "n",
        kind: ParamKind::Int {
            min: 1,
            max: 1 << 26,
        },
        default: "16777216",
        help: "elements",
    },
    ParamSpec {
        name: "op",
        kind: ParamKind::Choice(&["sum", "min", "max"]),
        default: "sum",
        help: "the reduction",
    },
    ParamSpec {
        name: "mode",
        kind: ParamKind::Choice(&["auto", "tree", "subgroup"]),
        default: "auto",
        help:
            "shared-memory tree or subgroup operations (auto: subgroups where the device has them)",
    },
    ParamSpec {
        name: "input",
        kind: ParamKind::Choice(PATTERNS),
        default: "random",
        help: "random in [-1, 1] (seeded), all equal, sorted or reverse ramps",
    },
];

struct Level {
    n: u32,
    groups: u32,
    out: Buffer,
    set: usize,
}

struct Reduce {
    pipeline: Pipeline,
    sets: DescriptorSets,
    input: Buffer,
    levels: Vec<Level>,
    names: Vec<String>,
    host: HostCopy,
    op: ReduceOp,
    subgroup: bool,
    xs: Vec<f32>,
    uploaded: bool,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as u32;
    let op = match setup.params.text("op") {
        "min" => ReduceOp::Min,
        "max" => ReduceOp::Max,
        _ => ReduceOp::Sum,
    };
    let has = ctx.subgroup().compute_arithmetic();
    let subgroup = match setup.params.text("mode") {
        "tree" => false,
        "subgroup" if !has => {
            return Err(Error::Unsupported(format!(
                "kernel 'reduce': mode=subgroup needs subgroup arithmetic in compute shaders, \
                 which this device ({}) lacks",
                ctx.device_name()
            )))
        }
        "subgroup" => true,
        _ => has,
    };
    let xs = floats(
        n as usize,
        Pattern::parse(setup.params.text("input"))?,
        0x4ED_0CE,
    );
    let shader = if subgroup {
        "ch17/reduce-subgroup.comp"
    } else {
        "ch17/reduce-tree.comp"
    };
    let spec = match op {
        ReduceOp::Sum => 0,
        ReduceOp::Min => 1,
        ReduceOp::Max => 2,
    };
    let pipeline = Pipeline::compute_specialized(ctx, "reduce", shader, &[(0, spec)])?;
    let input = upload(ctx, "reduce.x", &xs)?;
    let mut sizes = Vec::new();
    let mut m = u64::from(n);
    loop {
        let g = groups(ctx, "reduce", m, PER_GROUP, 0)?;
        sizes.push((m as u32, g));
        if g == 1 {
            break;
        }
        m = u64::from(g);
    }
    let sets = pipeline
        .layout
        .allocate_sets(0, sizes.len() as u32, "reduce.set0")?;
    let mut levels: Vec<Level> = Vec::new();
    for (i, (m, g)) in sizes.into_iter().enumerate() {
        let out = storage(ctx, &format!("reduce.partials{i}"), u64::from(g) * 4)?;
        let src = levels.last().map_or(&input, |l| &l.out);
        let set = sets.sets[i];
        pipeline.layout.write_buffer(set, 0, 0, src)?;
        pipeline.layout.write_buffer(set, 0, 1, &out)?;
        levels.push(Level {
            n: m,
            groups: g,
            out,
            set: i,
        });
    }
    let names = (0..levels.len())
        .map(|i| format!("reduce.level{i}"))
        .collect();
    Ok(Box::new(Reduce {
        host: HostCopy::new(ctx, "reduce.result", 4)?,
        pipeline,
        sets,
        input,
        levels,
        names,
        op,
        subgroup,
        xs,
        uploaded: false,
    }))
}

impl Kernel for Reduce {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        assume_uploaded(frame, &[&self.input], &mut self.uploaded);
        for (i, level) in self.levels.iter().enumerate() {
            let src = if i == 0 {
                &self.input
            } else {
                &self.levels[i - 1].out
            };
            frame.begin(
                Pass::new(&self.names[i])
                    .buffer(src, Access::ComputeShaderRead)
                    .buffer(&level.out, Access::ComputeShaderWrite),
            )?;
            dispatch(
                frame,
                &self.pipeline,
                &[self.sets.sets[level.set]],
                &level.n,
                [level.groups, 1, 1],
            )?;
            frame.end_pass();
        }
        let last = self.levels.last().map_or(&self.input, |l| &l.out);
        self.host.record(frame, last, 4)
    }

    fn work(&self) -> Work {
        let n = self.xs.len() as f64;
        Work {
            flops: if self.op == ReduceOp::Sum { n } else { 0.0 },
            bytes: 4.0 * n,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let got = f64::from(self.host.at::<f32>(0).unwrap_or(f32::NAN));
        let want = reduce_reference(&self.xs, self.op);
        let mode = if self.subgroup {
            "subgroup"
        } else {
            "shared tree"
        };
        let detail = format!(
            "{} elements, {} level(s), {mode}; got {got:e}, want {want:e}",
            self.xs.len(),
            self.levels.len()
        );
        if self.op != ReduceOp::Sum {
            return Ok(Check::exact(
                "result ≠ the exact extremum",
                usize::from(got != want),
                detail,
            ));
        }
        let magnitude: f64 = self.xs.iter().map(|v| f64::from(*v).abs()).sum();
        let depth_a_level = if self.subgroup { 8 + 256 } else { 8 + 8 };
        let bound = gamma(depth_a_level * self.levels.len() as u64);
        let error = if magnitude > 0.0 {
            (got - want).abs() / magnitude
        } else if got == want {
            0.0
        } else {
            f64::INFINITY
        };
        Ok(Check::within("|sum − exact| / Σ|xᵢ|", error, bound, detail))
    }

    fn results(&self) -> serde_json::Value {
        serde_json::json!({
            "value": self.host.at::<f32>(0),
            "subgroup": self.subgroup,
            "levels": self.levels.len(),
        })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "reduce",
    section: "17",
    description: "sum/min/max of N floats, multi-level: shared-memory tree or subgroup operations",
    params: PARAMS,
    features: &[],
    create,
};
