//! Chapter 17, "Basics of GPGPU", as Vulkan compute in place of OpenCL: the kernels of `ashlar
//! compute` (one file each) and the compute–graphics particle technique (17.5).
//!
//! OpenCL → Vulkan, as these files use it:
//!
//! | OpenCL (17.2)                         | Vulkan                                                       |
//! |---------------------------------------|--------------------------------------------------------------|
//! | platform, device, context             | instance, physical device, device (`vk::Context`)            |
//! | program from source, `clBuildProgram` | GLSL compiled to SPIR-V by glslang (build time), shader module |
//! | kernel, `clCreateKernel`              | compute pipeline (+ its layout, reflected from the SPIR-V)   |
//! | `-D MY_DEF` build options             | specialization constants (workgroup and tile sizes)          |
//! | work-item, `get_global_id(d)`         | invocation, `gl_GlobalInvocationID[d]`                        |
//! | work-group, `get_local_id`, `get_group_id` | workgroup, `gl_LocalInvocationID`, `gl_WorkGroupID`     |
//! | local size, ND-range global size      | `local_size_x/y/z`, `vkCmdDispatch` group counts (global = groups × local) |
//! | `__global` buffer, `clCreateBuffer`   | storage buffer (`buffer` block) in device memory             |
//! | `__constant`                          | uniform buffer / push constants                              |
//! | `__local`                             | `shared` variables (maxComputeSharedMemorySize)              |
//! | `__private`                           | the invocation's locals                                      |
//! | `barrier(CLK_LOCAL_MEM_FENCE)`        | `barrier()` (+ `memoryBarrierShared()`)                      |
//! | `clSetKernelArg`                      | descriptor writes, push constants                            |
//! | command queue, `clEnqueueNDRangeKernel` | command buffer, `vkCmdDispatch`, `vkQueueSubmit`           |
//! | `clEnqueueRead/WriteBuffer` (blocking) | `vkCmdCopyBuffer` to/from a host-visible buffer, then a wait |
//! | events, `clFinish`                    | pipeline barriers between passes (derived here), fences/timeline semaphores |
//! | `CL_QUEUE_PROFILING_ENABLE`           | timestamp queries around each pass                           |
//! | `clCreateFromGLBuffer`, acquire/release (17.5) | nothing: one device, one buffer used as storage by the compute pass and as vertex input by the draw, a barrier between |
//!
//! Every kernel checks its results against an independent CPU computation
//! ([`crate::gpgpu`]) and reports GFLOP/s or GB/s from its passes' timestamps.
mod histogram;
mod particles_interop;
mod reduce;
mod saxpy;
mod scan;
mod sgemm;
mod sine;
mod sort;

pub use particles_interop::{
    interop_frames, interop_initial, interop_mvp, interop_simulate_cpu, interop_step,
    interop_steps_at, INTEROP_DT,
};

use crate::kernel::KernelInfo;
use crate::technique::TechniqueInfo;

/// The kernels of chapter 17, in book order.
pub(crate) const KERNELS: &[KernelInfo] = &[
    sine::KERNEL,
    saxpy::KERNEL,
    sgemm::KERNEL,
    reduce::KERNEL,
    scan::KERNEL,
    histogram::KERNEL,
    sort::KERNEL,
];

/// The techniques of chapter 17.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[particles_interop::INFO];
