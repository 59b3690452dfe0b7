//! `saxpy` (17.2): y = a·x + y over N floats (BLAS level 1), the "hello world" of a bandwidth
//! measurement: 12 bytes moved for 2 flops, so GB/s is its figure of merit.
//!
//! The Vulkan code shows a read-only and a read-write storage buffer in one descriptor set,
//! the scalar `a` and `n` as push constants (OpenCL's by-value kernel arguments), and a reset
//! pass before the kernel — `vkCmdCopyBuffer` of the initial y over y, so every run starts from
//! the same input — whose transfer write → compute read/write barrier the tracker derives.
use crate::error::Result;
use crate::gpgpu::{floats, Pattern, PATTERNS};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline};
use ash::vk;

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
        name: "a",
        kind: ParamKind::Float {
            min: -1e6,
            max: 1e6,
        },
        default: "2.5",
        help: "the scalar a",
    },
    ParamSpec {
        name: "input",
        kind: ParamKind::Choice(PATTERNS),
        default: "random",
        help: "x and y: random in [-1, 1] (seeded), equal, sorted or reverse ramps",
    },
];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    n: u32,
    a: f32,
}

struct Saxpy {
    pipeline: Pipeline,
    sets: DescriptorSets,
    x: Buffer,
    y0: Buffer,
    y: Buffer,
    host: HostCopy,
    xs: Vec<f32>,
    ys: Vec<f32>,
    push: Push,
    groups: u32,
    uploaded: bool,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as u32;
    let a = setup.params.f32("a");
    let pattern = Pattern::parse(setup.params.text("input"))?;
    let xs = floats(n as usize, pattern, 0x5A_7001);
    let ys = floats(n as usize, pattern, 0x5A_7002);
    let pipeline = Pipeline::compute(ctx, "saxpy", "ch17/saxpy.comp")?;
    let sets = pipeline.layout.allocate_sets(0, 1, "saxpy.set0")?;
    let x = upload(ctx, "saxpy.x", &xs)?;
    let y0 = upload(ctx, "saxpy.y0", &ys)?;
    let y = storage(ctx, "saxpy.y", u64::from(n) * 4)?;
    pipeline.layout.write_buffer(sets.first()?, 0, 0, &x)?;
    pipeline.layout.write_buffer(sets.first()?, 0, 1, &y)?;
    Ok(Box::new(Saxpy {
        groups: groups(ctx, "saxpy", n.into(), 256, 0)?,
        host: HostCopy::new(ctx, "saxpy.y", u64::from(n) * 4)?,
        pipeline,
        sets,
        x,
        y0,
        y,
        xs,
        ys,
        push: Push { n, a },
        uploaded: false,
    }))
}

impl Kernel for Saxpy {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        assume_uploaded(frame, &[&self.x, &self.y0], &mut self.uploaded);
        let bytes = u64::from(self.push.n) * 4;
        frame.begin(
            Pass::new("saxpy.reset")
                .buffer(&self.y0, Access::TransferRead)
                .buffer(&self.y, Access::TransferWrite),
        )?;
        // SAFETY: recording outside a render pass; both buffers hold `bytes`.
        unsafe {
            frame.ctx.device().cmd_copy_buffer(
                frame.cmd,
                self.y0.raw(),
                self.y.raw(),
                &[vk::BufferCopy::default().size(bytes)],
            )
        };
        frame.end_pass();
        frame.begin(
            Pass::new("saxpy")
                .buffer(&self.x, Access::ComputeShaderRead)
                .buffer(&self.y, Access::ComputeShaderWrite),
        )?;
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &self.push,
            [self.groups, 1, 1],
        )?;
        frame.end_pass();
        self.host.record(frame, &self.y, bytes)
    }

    fn work(&self) -> Work {
        let n = f64::from(self.push.n);
        Work {
            flops: 2.0 * n,
            bytes: 12.0 * n,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let y: Vec<f32> = self.host.read(self.push.n as usize)?;
        let a = f64::from(self.push.a);
        // a·x + y rounded twice (or once, fused): within 2u(|a·x| + |y|) of the exact value.
        let mut worst = (0.0f64, 0usize);
        for (i, v) in y.iter().enumerate() {
            let (x, y0) = (f64::from(self.xs[i]), f64::from(self.ys[i]));
            let exact = a * x + y0;
            let scale = (a * x).abs() + y0.abs();
            let err = (f64::from(*v) - exact).abs();
            let r = if scale > 0.0 {
                err / scale
            } else if err == 0.0 {
                0.0
            } else {
                f64::INFINITY
            };
            if r.is_nan() || r > worst.0 {
                worst = (r, i);
            }
        }
        Ok(Check::within(
            "max |y − (a·x + y₀)| / (|a·x| + |y₀|)",
            worst.0,
            2.0 * crate::gpgpu::U32 * (1.0 + crate::gpgpu::U32),
            format!("{} elements; worst at i = {}", self.push.n, worst.1),
        ))
    }

    fn results(&self) -> serde_json::Value {
        let y: Vec<f32> = self
            .host
            .read(self.push.n.min(4) as usize)
            .unwrap_or_default();
        serde_json::json!({ "y[0..4]": y })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "saxpy",
    section: "17.2",
    description:
        "y = a·x + y over N floats (bandwidth: 12 bytes a element), reset from a copy each run",
    params: PARAMS,
    features: &[],
    create,
};
