//! `sine` (17.2): the book's first OpenCL kernel, `test`, as a Vulkan compute shader
//! (`ch17/sine.comp`): a[idx] = sin(idx·3.1415926/1024) for idx < n, N = 1024·1024 floats,
//! localSize 512, the result read back and buf[0] and buf[1024] printed (0 and ≈ 0).
//!
//! The Vulkan code shows the whole host side of an OpenCL program in Vulkan terms: the
//! program/kernel is a compute pipeline (its workgroup size a specialization constant), the
//! `CL_MEM_WRITE_ONLY` buffer a storage buffer in device memory, `clSetKernelArg` a
//! descriptor write plus a push constant, `clEnqueueNDRangeKernel` `vkCmdDispatch` with
//! ⌈N / 512⌉ workgroups (the guard `idx < n` covers the rounding up), and the blocking
//! `clEnqueueReadBuffer` a copy into a host-visible buffer after a compute → transfer barrier
//! (derived by the pass tracker), then a wait on the submission.
//!
//! Book erratum (17.2's device query): the LOCAL_MEM_SIZE query writes into `sizGlobal`; ashlar
//! reads maxComputeSharedMemorySize into its own field (`ashlar info`).
use crate::error::Result;
use crate::gpgpu::{sine_reference, U32};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{check_local, dispatch, groups, storage, HostCopy};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Pass, Pipeline};

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "n",
        kind: ParamKind::Int {
            min: 1,
            max: 1 << 26,
        },
        default: "1048576",
        help: "elements (the book's N = 1024·1024)",
    },
    ParamSpec {
        name: "local",
        kind: ParamKind::Int { min: 1, max: 1024 },
        default: "512",
        help: "workgroup size (the book's localSize)",
    },
];

struct Sine {
    pipeline: Pipeline,
    sets: DescriptorSets,
    out: Buffer,
    host: HostCopy,
    n: u32,
    groups: u32,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as u32;
    let local = setup.params.int("local") as u32;
    check_local(ctx, "sine", local)?;
    let groups = groups(ctx, "sine", n.into(), local.into(), 0)?;
    let pipeline = Pipeline::compute_specialized(ctx, "sine", "ch17/sine.comp", &[(0, local)])?;
    let sets = pipeline.layout.allocate_sets(0, 1, "sine.set0")?;
    let bytes = u64::from(n) * 4;
    let out = storage(ctx, "sine.a", bytes)?;
    pipeline.layout.write_buffer(sets.first()?, 0, 0, &out)?;
    let host = HostCopy::new(ctx, "sine.a", bytes)?;
    Ok(Box::new(Sine {
        pipeline,
        sets,
        out,
        host,
        n,
        groups,
    }))
}

impl Kernel for Sine {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        frame.begin(Pass::new("sine").buffer(&self.out, Access::ComputeShaderWrite))?;
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &self.n,
            [self.groups, 1, 1],
        )?;
        frame.end_pass();
        self.host.record(frame, &self.out, u64::from(self.n) * 4)
    }

    fn work(&self) -> Work {
        Work {
            flops: 0.0,
            bytes: f64::from(self.n) * 4.0,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let a: Vec<f32> = self.host.read(self.n as usize)?;
        // Vulkan bounds sin's absolute error by 2⁻¹¹ on [−π, π] only; the book's arguments
        // reach 1024π, and reducing them costs a few ulps of the argument: 8u·|x| more.
        let mut worst = (0.0f64, 0usize, 0.0f64);
        for (i, v) in a.iter().enumerate() {
            let x = f64::from((i as f32 * crate::gpgpu::BOOK_PI) / 1024.0);
            let err = (f64::from(*v) - sine_reference(i as u32)).abs();
            let bound = 2f64.powi(-11) + 8.0 * U32 * x.abs();
            let r = err / bound;
            if r.is_nan() || r > worst.0 {
                worst = (r, i, err);
            }
        }
        Ok(Check::within(
            "max |a[i] − sin(x_i)| / (2⁻¹¹ + 8u|x_i|)",
            worst.0,
            1.0,
            format!(
                "{} elements; worst at i = {} (|error| {:.3e})",
                self.n, worst.1, worst.2
            ),
        ))
    }

    fn results(&self) -> serde_json::Value {
        let a: Vec<f32> = self
            .host
            .read(self.n.min(1025) as usize)
            .unwrap_or_default();
        serde_json::json!({
            "buf[0]": a.first(),
            "buf[1024]": a.get(1024),
        })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "sine",
    section: "17.2",
    description: "the book's first kernel: a[i] = sin(i·π/1024) over N floats, read back",
    params: PARAMS,
    features: &[],
    create,
};
