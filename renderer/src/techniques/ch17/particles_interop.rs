//! `particles-compute-interop` (17.5): the book's OpenCL–OpenGL particle animation as one
//! Vulkan frame. A compute pass runs the kernel `animate` (`ch17/particles-animate.comp`) over
//! the particles' positions and velocities in place, and the graphics pass draws the positions
//! as points straight from the same buffer. OpenCL's interop machinery (a shared context,
//! `clCreateFromGLBuffer`, acquire/release around the kernel, glFinish/clFinish) becomes one
//! `VkBuffer` with `STORAGE_BUFFER | VERTEX_BUFFER` usage and one pipeline barrier — compute
//! shader write → vertex attribute read, derived by the pass tracker from the two passes'
//! declarations (`ashlar explain particles-compute-interop` prints it) — and, on the next
//! frame, vertex read → compute write for the write-after-read hazard.
//!
//! The book's rule and constants (box 0.7, acceleration (0, −0.07, 0), damping 0.7; particles
//! start at the origin with velocities uniform in [−0.1, 0.1]³, seeded). An axis that leaves
//! the box restores the whole old position, so the axes after it are tested at the restored
//! position — the book's code, kept (its ch. 14 twin's `corner-fix` shows the difference).
//!
//! Book erratum: `redisplay` passes `dt = lastTime − t`, which is negative (time runs
//! backwards). Time here advances in fixed steps of 1/60 s, and the frame at time t shows the
//! state after ⌊60 · (start + speed · t)⌋ steps (`start`, default 5 simulated seconds, so that
//! the frame at t = 0 shows the particles falling rather than all at the origin) (catching up with one dispatch a step, a barrier between
//! them), so any frame is deterministic; an earlier time than the last frame's starts over.
use crate::error::{Error, Result};
use crate::technique::{
    Frame, Interaction, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo,
};
use crate::techniques::kit::compute::{check_local, groups};
use crate::techniques::kit::{model_at, torus_camera, DepthPass};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Buffer, BufferDesc, Context, GraphicsPipelineDesc, Image, MemoryLocation, Pass,
    Pipeline, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// The simulation step, seconds (fixed: the book's dt is negative).
pub const INTEROP_DT: f32 = 1.0 / 60.0;
/// Most steps one frame may need (10 simulated minutes).
pub const INTEROP_MAX_STEPS: u32 = 36_000;
const BOX: f32 = 0.7;
const ACC: Vec3 = Vec3::new(0.0, -0.07, 0.0);
const DAMP: f32 = 0.7;
/// The kernel's workgroup size (the book's localSize).
const LOCAL: u32 = 512;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "count",
        kind: ParamKind::Int {
            min: 1,
            max: 1 << 20,
        },
        default: "8192",
        help: "particles (the book leaves NUM_PARTICLES open; 8192: 16 of its 512-wide groups)",
    },
    ParamSpec {
        name: "start",
        kind: ParamKind::Float {
            min: 0.0,
            max: 60.0,
        },
        default: "5",
        help: "simulated seconds before t = 0 (0: the book's start, every particle at the origin)",
    },
    ParamSpec {
        name: "speed",
        kind: ParamKind::Float {
            min: 0.0,
            max: 100.0,
        },
        default: "10",
        help:
            "simulated seconds a second (the book's 0.1-unit velocities barely move in real time)",
    },
];

/// The initial state: every particle at the origin, velocities uniform in [−0.1, 0.1]³ from a
/// fixed seed (splitmix64), as the book's initParticles.
pub fn interop_initial(n: u32) -> (Vec<Vec3>, Vec<Vec3>) {
    let mut rng = crate::util::SplitMix64::new(0x1705_2017);
    let mut uniform = || -0.1 + 0.2 * rng.unit();
    let vel = (0..n)
        .map(|_| Vec3::new(uniform(), uniform(), uniform()))
        .collect();
    (vec![Vec3::ZERO; n as usize], vel)
}

/// One step of the kernel `animate` on the CPU, in its operation order and f32 roundings.
pub fn interop_step(pos: Vec3, vel: Vec3, dt: f32) -> (Vec3, Vec3) {
    let mut np = pos + Vec3::splat(dt) * vel;
    let mut nv = vel + Vec3::splat(dt) * ACC;
    let mut refl = false;
    for c in 0..3 {
        if np[c].abs() >= BOX {
            // The book restores every axis, not only this one.
            np = pos;
            nv[c] = -nv[c];
            refl = true;
        }
    }
    if refl {
        nv *= DAMP;
    }
    (np, nv)
}

/// The state after `steps` steps of `n` particles, on the CPU.
pub fn interop_simulate_cpu(n: u32, steps: u32) -> (Vec<Vec3>, Vec<Vec3>) {
    let (mut pos, mut vel) = interop_initial(n);
    for _ in 0..steps {
        for (p, v) in pos.iter_mut().zip(vel.iter_mut()) {
            (*p, *v) = interop_step(*p, *v, INTEROP_DT);
        }
    }
    (pos, vel)
}

/// Steps simulated by time `t` at `speed`, `start` simulated seconds before t = 0.
pub fn interop_steps_at(t: f32, start: f32, speed: f32) -> Result<u32> {
    let simulated = f64::from(start) + f64::from(t.max(0.0)) * f64::from(speed);
    let steps = (simulated * 60.0 + 1e-3).floor();
    if steps > f64::from(INTEROP_MAX_STEPS) {
        return Err(Error::Parameter(format!(
            "particles-compute-interop: time {t} s at speed {speed} needs {steps} steps of \
             1/60 s, more than {INTEROP_MAX_STEPS}"
        )));
    }
    Ok(steps as u32)
}

/// The draw's model-view-projection at `time`: the ch. 14 camera, the box turning slowly,
/// scaled ×2 so that the 1.4-unit box fills the view.
pub fn interop_mvp(aspect: f32, time: f32) -> Mat4 {
    interop_mvp_in(aspect, time, &Interaction::default())
}

/// [`interop_mvp`] with the viewer's mouse.
fn interop_mvp_in(aspect: f32, time: f32, mouse: &Interaction) -> Mat4 {
    let camera = torus_camera();
    camera.projection_vulkan(aspect)
        * mouse.view(&camera)
        * model_at(0.2 * time)
        * Mat4::from_scale(Vec3::splat(2.0))
}

fn vec3_bytes(v: &[Vec3]) -> Vec<u8> {
    v.iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect()
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct AnimatePush {
    dt: f32,
    n: u32,
}

/// The simulation: the kernel, the particle buffers it animates in place (also the vertex
/// buffer), and the initial state they are reset from.
struct Simulation {
    kernel: Pipeline,
    sets: DescriptorSets,
    pos: Buffer,
    vel: Buffer,
    initial: [Buffer; 2],
    n: u32,
    groups: u32,
    /// Steps the buffers hold (u32::MAX: not reset yet).
    steps: u32,
}

impl Simulation {
    fn new(ctx: &Context, name: &str, n: u32) -> Result<Simulation> {
        check_local(ctx, name, LOCAL)?;
        let kernel = Pipeline::compute(
            ctx,
            &format!("{name}.animate"),
            "ch17/particles-animate.comp",
        )?;
        let sets = kernel
            .layout
            .allocate_sets(0, 1, &format!("{name}.animate.set0"))?;
        let (p0, v0) = interop_initial(n);
        let size = u64::from(n) * 12;
        let buffer = |label: &str, usage: vk::BufferUsageFlags| {
            Buffer::new(
                ctx,
                BufferDesc::new(
                    size,
                    usage
                        | vk::BufferUsageFlags::STORAGE_BUFFER
                        | vk::BufferUsageFlags::TRANSFER_DST
                        | vk::BufferUsageFlags::TRANSFER_SRC,
                )
                .location(MemoryLocation::GpuOnly),
                &format!("{name}.{label}"),
            )
        };
        let pos = buffer("pos", vk::BufferUsageFlags::VERTEX_BUFFER)?;
        let vel = buffer("vel", vk::BufferUsageFlags::empty())?;
        kernel.layout.write_buffer(sets.first()?, 0, 0, &pos)?;
        kernel.layout.write_buffer(sets.first()?, 0, 1, &vel)?;
        let initial = [
            Buffer::with_data(
                ctx,
                &vec3_bytes(&p0),
                vk::BufferUsageFlags::TRANSFER_SRC,
                &format!("{name}.initial-pos"),
            )?,
            Buffer::with_data(
                ctx,
                &vec3_bytes(&v0),
                vk::BufferUsageFlags::TRANSFER_SRC,
                &format!("{name}.initial-vel"),
            )?,
        ];
        Ok(Simulation {
            groups: groups(ctx, name, n.into(), LOCAL.into(), 0)?,
            kernel,
            sets,
            pos,
            vel,
            initial,
            n,
            steps: u32::MAX,
        })
    }

    /// Brings the buffers to `target` steps: a reset pass when going back (or first), then
    /// the pass `animate` with one dispatch a step.
    fn advance(&mut self, frame: &mut Frame, target: u32) -> Result<()> {
        if self.steps == u32::MAX || target < self.steps {
            if self.steps == u32::MAX {
                for b in &self.initial {
                    frame.tracker().assume_buffer(b, Access::HostWrite);
                }
            }
            frame.begin(
                Pass::new("reset")
                    .buffer(&self.initial[0], Access::TransferRead)
                    .buffer(&self.initial[1], Access::TransferRead)
                    .buffer(&self.pos, Access::TransferWrite)
                    .buffer(&self.vel, Access::TransferWrite),
            )?;
            let region = [vk::BufferCopy::default().size(u64::from(self.n) * 12)];
            // SAFETY: outside a render pass; all four buffers hold n·12 bytes.
            unsafe {
                let d = frame.ctx.device();
                d.cmd_copy_buffer(frame.cmd, self.initial[0].raw(), self.pos.raw(), &region);
                d.cmd_copy_buffer(frame.cmd, self.initial[1].raw(), self.vel.raw(), &region);
            }
            frame.end_pass();
            self.steps = 0;
        }
        if self.steps == target {
            return Ok(());
        }
        let state = |name| {
            Pass::new(name)
                .buffer(&self.pos, Access::ComputeShaderWrite)
                .buffer(&self.vel, Access::ComputeShaderWrite)
        };
        frame.begin(state("animate"))?;
        let push = AnimatePush {
            dt: INTEROP_DT,
            n: self.n,
        };
        self.kernel.bind(frame.cmd, &self.sets.sets);
        self.kernel.push(frame.cmd, &push)?;
        let mut steps = self.steps;
        while steps < target {
            if steps > self.steps {
                // In place: each step reads what the last one wrote.
                frame.sync(state("animate.step"))?;
            }
            // SAFETY: outside a render pass; the set's buffers live as long as self.
            unsafe {
                frame
                    .ctx
                    .device()
                    .cmd_dispatch(frame.cmd, self.groups, 1, 1)
            };
            steps += 1;
        }
        frame.end_pass();
        self.steps = target;
        Ok(())
    }
}

struct ParticlesInterop {
    pass: DepthPass,
    draw: Pipeline,
    sim: Simulation,
    aspect: f32,
    start: f32,
    speed: f32,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "particles-compute-interop";
    let ctx = setup.ctx;
    let pass = DepthPass::new(setup, name, [0.03, 0.03, 0.06, 1.0])?;
    let draw = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            name,
            &["ch17/particles-interop.vert", "ch17/particles-interop.frag"],
        )
        .vertex(VertexLayout {
            stride: 12,
            attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
        })
        .topology(vk::PrimitiveTopology::POINT_LIST)
        .samples(setup.samples)
        .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let sim = Simulation::new(ctx, name, setup.params.int("count") as u32)?;
    Ok(Box::new(ParticlesInterop {
        pass,
        draw,
        sim,
        aspect: setup.aspect(),
        start: setup.params.f32("start"),
        speed: setup.params.f32("speed"),
    }))
}

impl Technique for ParticlesInterop {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let target = interop_steps_at(frame.time, self.start, self.speed)?;
        self.sim.advance(frame, target)?;
        // The interop seam: the draw declares the particle buffer as vertex input, so the
        // tracker puts compute write → vertex attribute read between the passes.
        self.pass.begin_declared(
            frame,
            Pass::new("draw").buffer(&self.sim.pos, Access::VertexBufferRead),
        )?;
        self.draw.bind(frame.cmd, &[]);
        self.draw.push(
            frame.cmd,
            &interop_mvp_in(self.aspect, frame.time, frame.interaction()),
        )?;
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.sim.pos.raw()], &[0]);
            d.cmd_draw(frame.cmd, self.sim.n, 1, 0, 0);
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

/// Runs the technique's simulation alone for `frames` frames of `per_frame` steps each (the
/// passes and barriers a frame records before its draw), reading positions and velocities
/// back after every frame: the states after per_frame, 2·per_frame, … steps.
#[allow(clippy::type_complexity)]
pub fn interop_frames(
    ctx: &Context,
    n: u32,
    frames: u32,
    per_frame: u32,
) -> Result<Vec<(Vec<Vec3>, Vec<Vec3>)>> {
    let name = "particles-compute-interop";
    let mut sim = Simulation::new(ctx, name, n)?;
    let host = [
        crate::techniques::kit::compute::HostCopy::new(ctx, "interop.pos", u64::from(n) * 12)?,
        crate::techniques::kit::compute::HostCopy::new(ctx, "interop.vel", u64::from(n) * 12)?,
    ];
    let mut runner = crate::compute::KernelRunner::new(ctx, name)?;
    let mut out = Vec::new();
    for frame in 1..=frames {
        let mut k = StepKernel {
            sim: &mut sim,
            host: &host,
            target: frame.saturating_mul(per_frame).min(INTEROP_MAX_STEPS),
        };
        runner.run(&mut k)?;
        let read = |h: &crate::techniques::kit::compute::HostCopy| -> Result<Vec<Vec3>> {
            let f: Vec<f32> = h.read(n as usize * 3)?;
            Ok(f.chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2]))
                .collect())
        };
        out.push((read(&host[0])?, read(&host[1])?));
    }
    Ok(out)
}

/// One frame's simulation as a kernel run (for [`interop_frames`]).
struct StepKernel<'a> {
    sim: &'a mut Simulation,
    host: &'a [crate::techniques::kit::compute::HostCopy; 2],
    target: u32,
}

impl crate::kernel::Kernel for StepKernel<'_> {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.sim.advance(frame, self.target)?;
        let bytes = u64::from(self.sim.n) * 12;
        self.host[0].record(frame, &self.sim.pos, bytes)?;
        self.host[1].record(frame, &self.sim.vel, bytes)
    }
    fn work(&self) -> crate::kernel::Work {
        crate::kernel::Work::default()
    }
    /// The caller compares the states with the CPU itself.
    fn check(&mut self) -> Result<crate::kernel::Check> {
        Ok(crate::kernel::Check::exact(
            "steps simulated ≠ steps asked for",
            usize::from(self.sim.steps != self.target),
            format!("{} steps", self.sim.steps),
        ))
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "particles-compute-interop",
    section: "17.5",
    description: "the book's OpenCL–GL particles: a compute pass animates the vertex buffer in place, the draw reads it in the same frame",
    params: PARAMS,
    msaa: Msaa::Yes,
    features: &[],
    create,
};
