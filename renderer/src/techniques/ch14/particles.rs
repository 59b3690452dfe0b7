//! `particles-xfb` and `particles-compute` (14.3, Fig. 14.14): 5000 particles leaving the
//! origin with velocities uniform in [−0.1, 0.1]³ (seeded), falling under (0, −0.02, 0) and
//! bouncing off the walls of a box with damping 0.9 (the rule: `ch14/particle-rule.glsl`,
//! [`particle_step`] on the CPU).
//!
//! `particles-xfb` is the book's transform-feedback version (VK_EXT_transform_feedback): the
//! state ping-pongs between two pairs of buffers; one draw reads a pair as vertex attributes
//! (two bindings), draws the particles and captures their next state into the other pair
//! (`vkCmdBindTransformFeedbackBuffersEXT`, begin/end inside the render pass; separate
//! attributes, one transform-feedback buffer each). The draw shows the state it read, as the
//! book's (one step behind the captured one). `particles-compute` is the same rule in a
//! compute shader over storage buffers, then a draw from those buffers as vertex input.
//!
//! Time is simulated in fixed steps of 1/60 s: the frame at time t shows the state after
//! ⌊60 · speed · t⌋ steps (`speed`, default 10: the book's 0.1-unit velocities in real time
//! barely leave the origin in a second), whatever frames came before (a frame earlier than the last starts over from
//! the initial state), so a capture at any time is deterministic. Catching up several steps
//! takes one attachment-less render pass with rasterization discarded (or one dispatch) a step,
//! a barrier between each. [`simulate_gpu`] runs the steps alone and reads the state back
//! (with the transform-feedback stream query of the last step) for the CPU check.
use crate::error::{Error, Result};
use crate::technique::{
    Frame, Interaction, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo,
};
use crate::techniques::kit::{model_at, torus_camera};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::sync::Access;
use crate::vk::transform_feedback::TransformFeedback;
use crate::vk::{
    Buffer, BufferDesc, Context, Feature, Framebuffer, GraphicsPipelineDesc, Image, MemoryLocation,
    Pass, Pipeline, RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};

/// The book's particle count.
pub const PARTICLES: u32 = 5000;
/// The simulation step, seconds.
pub const PARTICLE_DT: f32 = 1.0 / 60.0;
/// Most steps a frame simulates (10 simulated minutes).
pub const MAX_PARTICLE_STEPS: u32 = 36_000;
const ACC: Vec3 = Vec3::new(0.0, -0.02, 0.0);
const DAMP: f32 = 0.9;

/// Push constants of ch14/particles.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(super) struct Push {
    mvp: Mat4,
    boxsize: Vec4,
    dt: f32,
    corner_fix: i32,
    count: u32,
    _pad: u32,
}

/// The initial state: every particle at the origin, velocities uniform in [−0.1, 0.1]³ from
/// a fixed seed (splitmix64).
pub fn initial_particles(n: u32) -> (Vec<Vec3>, Vec<Vec3>) {
    let mut rng = crate::util::SplitMix64::new(0x1405_2014);
    let mut uniform = || -0.1 + 0.2 * rng.unit();
    let vel = (0..n)
        .map(|_| Vec3::new(uniform(), uniform(), uniform()))
        .collect();
    (vec![Vec3::ZERO; n as usize], vel)
}

/// One step of the book's rule (see ch14/particle-rule.glsl), in the shader's operation order.
pub fn particle_step(
    pos: Vec3,
    vel: Vec3,
    dt: f32,
    boxsize: Vec3,
    corner_fix: bool,
) -> (Vec3, Vec3) {
    let step = vel * dt;
    let mut np = pos + step;
    let mut nv = vel + ACC * dt;
    let tentative = np;
    let mut refl = false;
    for c in 0..3 {
        let tested = if corner_fix { tentative[c] } else { np[c] };
        if tested.abs() >= boxsize[c] {
            if !corner_fix || !refl {
                np -= step;
            }
            nv[c] = -nv[c];
            refl = true;
        }
    }
    if refl {
        nv *= DAMP;
    }
    (np, nv)
}

/// The state after `steps` steps from [`initial_particles`], on the CPU.
pub fn simulate_cpu(n: u32, steps: u32, boxsize: Vec3, corner_fix: bool) -> (Vec<Vec3>, Vec<Vec3>) {
    let (mut pos, mut vel) = initial_particles(n);
    for _ in 0..steps {
        for (p, v) in pos.iter_mut().zip(vel.iter_mut()) {
            (*p, *v) = particle_step(*p, *v, PARTICLE_DT, boxsize, corner_fix);
        }
    }
    (pos, vel)
}

/// Steps simulated by time `t`.
pub fn steps_at(t: f32) -> Result<u32> {
    let steps = (f64::from(t.max(0.0)) * 60.0 + 1e-3).floor();
    if steps > f64::from(MAX_PARTICLE_STEPS) {
        return Err(Error::Parameter(format!(
            "particles: time {t} s needs {steps} steps of 1/60 s, more than {MAX_PARTICLE_STEPS}"
        )));
    }
    Ok(steps as u32)
}

fn bytes(v: &[Vec3]) -> Vec<u8> {
    v.iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect()
}

fn read_vec3s(b: &Buffer, n: usize) -> Result<Vec<Vec3>> {
    let m = b
        .mapped()
        .ok_or_else(|| Error::Pipeline(format!("{}: not host-visible", b.name())))?;
    Ok(m.chunks_exact(12)
        .take(n)
        .map(|c| {
            let f: [f32; 3] = bytemuck::pod_read_unaligned(c);
            Vec3::from(f)
        })
        .collect())
}

/// The two implementations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParticleKind {
    TransformFeedback,
    Compute,
}

/// The particle buffers: pairs (position, velocity) A and B, and the initial state to reset to.
pub(super) struct State {
    pub(super) pos: [Buffer; 2],
    pub(super) vel: [Buffer; 2],
    initial: [Buffer; 2],
    /// Which pair holds the state, and after how many steps.
    pub(super) current: usize,
    pub(super) steps: u32,
}

impl State {
    pub(super) fn new(
        ctx: &Context,
        name: &str,
        usage: vk::BufferUsageFlags,
        host: bool,
    ) -> Result<State> {
        let (p0, v0) = initial_particles(PARTICLES);
        let size = u64::from(PARTICLES) * 12;
        let location = if host {
            MemoryLocation::CpuToGpu
        } else {
            MemoryLocation::GpuOnly
        };
        let buffer = |label: &str| {
            Buffer::new(
                ctx,
                BufferDesc::new(size, usage | vk::BufferUsageFlags::TRANSFER_DST)
                    .location(location),
                &format!("{name}.{label}"),
            )
        };
        let initial = [
            Buffer::with_data(
                ctx,
                &bytes(&p0),
                vk::BufferUsageFlags::TRANSFER_SRC,
                &format!("{name}.initial-pos"),
            )?,
            Buffer::with_data(
                ctx,
                &bytes(&v0),
                vk::BufferUsageFlags::TRANSFER_SRC,
                &format!("{name}.initial-vel"),
            )?,
        ];
        Ok(State {
            pos: [buffer("pos-a")?, buffer("pos-b")?],
            vel: [buffer("vel-a")?, buffer("vel-b")?],
            initial,
            current: 0,
            // Not yet reset: the first frame copies the initial state in.
            steps: u32::MAX,
        })
    }

    /// Pair `current` ← the initial state (a timed pass of its own).
    pub(super) fn reset(&mut self, frame: &mut Frame) -> Result<()> {
        if self.steps == u32::MAX {
            // Filled (and waited for) at creation, by the host or an upload copy.
            for b in &self.initial {
                frame.tracker().assume_buffer(b, Access::HostWrite);
            }
        }
        frame.begin(
            Pass::new("reset")
                .buffer(&self.initial[0], Access::TransferRead)
                .buffer(&self.initial[1], Access::TransferRead)
                .buffer(&self.pos[0], Access::TransferWrite)
                .buffer(&self.vel[0], Access::TransferWrite),
        )?;
        self.copy_initial(frame.ctx, frame.cmd);
        frame.end_pass();
        self.current = 0;
        self.steps = 0;
        Ok(())
    }

    /// Records pair 0 ← the initial state (outside a render pass; the caller orders it).
    fn copy_initial(&self, ctx: &Context, cmd: vk::CommandBuffer) {
        let region = [vk::BufferCopy::default().size(u64::from(PARTICLES) * 12)];
        // SAFETY: outside a render pass; all buffers live as long as self.
        unsafe {
            let d = ctx.device();
            d.cmd_copy_buffer(cmd, self.initial[0].raw(), self.pos[0].raw(), &region);
            d.cmd_copy_buffer(cmd, self.initial[1].raw(), self.vel[0].raw(), &region);
        }
    }

    /// The step's declarations: the current pair read as `read`, the other written as `write`.
    pub(super) fn step_pass<'a>(&'a self, name: &'a str, read: Access, write: Access) -> Pass<'a> {
        let (s, d) = (self.current, 1 - self.current);
        Pass::new(name)
            .buffer(&self.pos[s], read)
            .buffer(&self.vel[s], read)
            .buffer(&self.pos[d], write)
            .buffer(&self.vel[d], write)
    }
}

fn particle_mvp(aspect: f32, time: f32, mouse: &Interaction) -> Mat4 {
    let camera = torus_camera();
    camera.projection_vulkan(aspect) * mouse.view(&camera) * model_at(0.2 * time)
}

pub(super) fn push(
    aspect: f32,
    time: f32,
    boxsize: f32,
    corner_fix: bool,
    mouse: &Interaction,
) -> Push {
    Push {
        mvp: particle_mvp(aspect, time, mouse),
        boxsize: Vec4::new(boxsize, boxsize, boxsize, 0.0),
        dt: PARTICLE_DT,
        corner_fix: i32::from(corner_fix),
        count: PARTICLES,
        _pad: 0,
    }
}

fn planar_layout() -> VertexLayout {
    VertexLayout {
        stride: 12,
        attributes: vec![
            (0, vk::Format::R32G32B32_SFLOAT, 0),
            (1, vk::Format::R32G32B32_SFLOAT, 0),
        ],
    }
}

/// The attachment-less render pass and discarding pipeline that advance the particles by
/// transform feedback without drawing.
fn xfb_stepper(ctx: &Context, name: &str) -> Result<(RenderPass, Framebuffer, Pipeline)> {
    let rp = RenderPass::new(
        ctx,
        RenderPassDesc::single(&format!("{name}.step"), Vec::new()),
    )?;
    let fb = rp.framebuffer(
        &[],
        vk::Extent2D {
            width: 1,
            height: 1,
        },
        &format!("{name}.step.fb"),
    )?;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.step"), &["ch14/particles-xfb.vert"])
            .vertex(planar_layout())
            .planar()
            .topology(vk::PrimitiveTopology::POINT_LIST)
            .rasterizer_discard()
            .blend(vec![]),
        rp.raw,
        0,
    )?;
    Ok((rp, fb, pipeline))
}

/// Records one transform-feedback step of `state` with `pipeline` (bound, inside a render
/// pass): reads the current pair, captures into the other.
fn xfb_step(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    xfb: &TransformFeedback,
    state: &State,
) -> Result<()> {
    let (s, d) = (state.current, 1 - state.current);
    let size = u64::from(PARTICLES) * 12;
    xfb.bind_buffers(
        cmd,
        0,
        &[(&state.pos[d], 0, size), (&state.vel[d], 0, size)],
    )?;
    // SAFETY: inside a render pass with a pipeline bound; buffers alive as long as state.
    unsafe {
        ctx.device().cmd_bind_vertex_buffers(
            cmd,
            0,
            &[state.pos[s].raw(), state.vel[s].raw()],
            &[0, 0],
        );
    }
    xfb.begin(cmd, 0, &[])?;
    // SAFETY: as above.
    unsafe { ctx.device().cmd_draw(cmd, PARTICLES, 1, 0, 0) };
    xfb.end(cmd, 0, &[])
}

struct ParticlesXfb {
    pass: super::DepthPass,
    draw: Pipeline,
    step_rp: RenderPass,
    step_fb: Framebuffer,
    step: Pipeline,
    state: State,
    aspect: f32,
    boxsize: f32,
    corner_fix: bool,
    speed: f32,
}

fn create_xfb(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "particles-xfb";
    let ctx = setup.ctx;
    TransformFeedback::new(ctx)?;
    let pass = super::DepthPass::new(setup, name, [0.05, 0.05, 0.08, 1.0])?;
    let draw = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch14/particles-xfb.vert", "ch14/particles.frag"])
            .vertex(planar_layout())
            .planar()
            .topology(vk::PrimitiveTopology::POINT_LIST)
            .samples(setup.samples)
            .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let (step_rp, step_fb, step) = xfb_stepper(ctx, name)?;
    let state = State::new(
        ctx,
        name,
        vk::BufferUsageFlags::VERTEX_BUFFER | vk::BufferUsageFlags::TRANSFORM_FEEDBACK_BUFFER_EXT,
        false,
    )?;
    Ok(Box::new(ParticlesXfb {
        pass,
        draw,
        step_rp,
        step_fb,
        step,
        state,
        aspect: setup.aspect(),
        boxsize: setup.params.f32("box"),
        corner_fix: setup.params.bool("corner-fix"),
        speed: setup.params.f32("speed"),
    }))
}

impl Technique for ParticlesXfb {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let xfb = TransformFeedback::new(frame.ctx)?;
        let target = steps_at(frame.time * self.speed)?;
        if self.state.steps == u32::MAX || target < self.state.steps {
            self.state.reset(frame)?;
        }
        let p = push(
            self.aspect,
            frame.time,
            self.boxsize,
            self.corner_fix,
            frame.interaction(),
        );
        // Catch up to one step short of the target; the draw does the last one.
        if self.state.steps + 1 < target {
            frame.begin(self.state.step_pass(
                "simulate",
                Access::VertexBufferRead,
                Access::TransformFeedbackWrite,
            ))?;
            let mut first = true;
            while self.state.steps + 1 < target {
                if !first {
                    frame.sync(self.state.step_pass(
                        "step",
                        Access::VertexBufferRead,
                        Access::TransformFeedbackWrite,
                    ))?;
                }
                first = false;
                self.step_rp.begin(frame.cmd, &self.step_fb);
                self.step.bind(frame.cmd, &[]);
                self.step.push(frame.cmd, &p)?;
                xfb_step(frame.ctx, frame.cmd, &xfb, &self.state)?;
                self.step_rp.end(frame.cmd);
                self.state.current = 1 - self.state.current;
                self.state.steps += 1;
            }
            frame.end_pass();
        }
        let stepping = self.state.steps < target;
        let decl = if stepping {
            self.state.step_pass(
                "draw",
                Access::VertexBufferRead,
                Access::TransformFeedbackWrite,
            )
        } else {
            let s = self.state.current;
            Pass::new("draw")
                .buffer(&self.state.pos[s], Access::VertexBufferRead)
                .buffer(&self.state.vel[s], Access::VertexBufferRead)
        };
        self.pass.begin_declared(frame, decl)?;
        self.draw.bind(frame.cmd, &[]);
        self.draw.push(frame.cmd, &p)?;
        if stepping {
            xfb_step(frame.ctx, frame.cmd, &xfb, &self.state)?;
            self.state.current = 1 - self.state.current;
            self.state.steps += 1;
        } else {
            let s = self.state.current;
            // SAFETY: inside the render pass; buffers alive as long as self.
            unsafe {
                let d = frame.ctx.device();
                d.cmd_bind_vertex_buffers(
                    frame.cmd,
                    0,
                    &[self.state.pos[s].raw(), self.state.vel[s].raw()],
                    &[0, 0],
                );
                d.cmd_draw(frame.cmd, PARTICLES, 1, 0, 0);
            }
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

/// The compute kernel and its two descriptor sets (A → B, B → A).
pub(super) fn compute_kernel(
    ctx: &Context,
    name: &str,
    state: &State,
) -> Result<(Pipeline, DescriptorSets)> {
    let kernel = Pipeline::compute(ctx, &format!("{name}.kernel"), "ch14/particles.comp")?;
    let sets = kernel.layout.allocate_sets(0, 2, &format!("{name}.sets"))?;
    for (k, &ds) in sets.sets.iter().enumerate() {
        let (s, d) = (k, 1 - k);
        kernel.layout.write_buffer(ds, 0, 0, &state.pos[s])?;
        kernel.layout.write_buffer(ds, 0, 1, &state.vel[s])?;
        kernel.layout.write_buffer(ds, 0, 2, &state.pos[d])?;
        kernel.layout.write_buffer(ds, 0, 3, &state.vel[d])?;
    }
    Ok((kernel, sets))
}

pub(super) fn dispatch_step(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    kernel: &Pipeline,
    sets: &DescriptorSets,
    state: &State,
) {
    kernel.bind(cmd, &[sets.sets[state.current]]);
    // SAFETY: outside a render pass, the compute pipeline and its set bound.
    unsafe { ctx.device().cmd_dispatch(cmd, PARTICLES.div_ceil(64), 1, 1) };
}

/// The state after `steps` steps computed on the GPU by `kind`, read back, and (transform
/// feedback) the last step's stream query: (primitives written, primitives needed).
#[allow(clippy::type_complexity)]
pub fn simulate_gpu(
    ctx: &Context,
    kind: ParticleKind,
    steps: u32,
    boxsize: f32,
    corner_fix: bool,
) -> Result<(Vec<Vec3>, Vec<Vec3>, Option<[u64; 2]>)> {
    let name = "particles.check";
    if steps == 0 || steps > MAX_PARTICLE_STEPS {
        return Err(Error::Parameter(format!(
            "{name}: steps must be 1..={MAX_PARTICLE_STEPS}"
        )));
    }
    let usage = match kind {
        ParticleKind::TransformFeedback => {
            vk::BufferUsageFlags::VERTEX_BUFFER
                | vk::BufferUsageFlags::TRANSFORM_FEEDBACK_BUFFER_EXT
        }
        ParticleKind::Compute => vk::BufferUsageFlags::STORAGE_BUFFER,
    };
    let mut state = State::new(ctx, name, usage, true)?;
    let p = push(1.0, 0.0, boxsize, corner_fix, &Interaction::default());
    let d = ctx.device();
    let mut query = None;
    match kind {
        ParticleKind::TransformFeedback => {
            let xfb = TransformFeedback::new(ctx)?;
            let (rp, fb, pipeline) = xfb_stepper(ctx, name)?;
            let info = vk::QueryPoolCreateInfo::default()
                .query_type(vk::QueryType::TRANSFORM_FEEDBACK_STREAM_EXT)
                .query_count(1);
            // SAFETY: valid create info; destroyed below on every path.
            let pool = unsafe { d.create_query_pool(&info, None) }
                .map_err(|e| Error::Pipeline(format!("{name}: vkCreateQueryPool: {e}")))?;
            ctx.set_name(pool, &format!("{name}.stream-query"));
            let recorded = ctx.one_shot(name, |cmd| {
                // SAFETY: outside a render pass; the pool outlives the submission.
                unsafe { d.cmd_reset_query_pool(cmd, pool, 0, 1) };
                state.copy_initial(ctx, cmd);
                crate::vk::sync::global_barrier(
                    ctx,
                    cmd,
                    Access::TransferWrite,
                    Access::VertexBufferRead,
                );
                for i in 0..steps {
                    rp.begin(cmd, &fb);
                    pipeline.bind(cmd, &[]);
                    pipeline.push(cmd, &p)?;
                    let last = i + 1 == steps;
                    if last {
                        xfb.begin_query_indexed(cmd, pool, 0, vk::QueryControlFlags::empty(), 0);
                    }
                    xfb_step(ctx, cmd, &xfb, &state)?;
                    if last {
                        xfb.end_query_indexed(cmd, pool, 0, 0);
                    }
                    rp.end(cmd);
                    state.current = 1 - state.current;
                    // The captured state is the next step's vertex input (and the last's,
                    // the host's read).
                    crate::vk::sync::global_barrier(
                        ctx,
                        cmd,
                        Access::TransformFeedbackWrite,
                        Access::General,
                    );
                }
                crate::vk::sync::global_barrier(ctx, cmd, Access::General, Access::HostRead);
                Ok(())
            });
            // One query of two values (written, needed): ash takes one element per query.
            let mut counts = [[0u64; 2]; 1];
            let read = recorded.and_then(|_| {
                // SAFETY: the submission has completed (one_shot waits); two 64-bit values.
                unsafe {
                    d.get_query_pool_results(
                        pool,
                        0,
                        &mut counts,
                        vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                    )
                }
                .map_err(|e| Error::Pipeline(format!("{name}: vkGetQueryPoolResults: {e}")))
            });
            // SAFETY: no command buffer uses the pool any more.
            unsafe { d.destroy_query_pool(pool, None) };
            read?;
            query = Some(counts[0]);
        }
        ParticleKind::Compute => {
            let (kernel, sets) = compute_kernel(ctx, name, &state)?;
            ctx.one_shot(name, |cmd| {
                state.copy_initial(ctx, cmd);
                crate::vk::sync::global_barrier(
                    ctx,
                    cmd,
                    Access::TransferWrite,
                    Access::ComputeShaderRead,
                );
                for _ in 0..steps {
                    kernel.push(cmd, &p)?;
                    dispatch_step(ctx, cmd, &kernel, &sets, &state);
                    state.current = 1 - state.current;
                    crate::vk::sync::global_barrier(
                        ctx,
                        cmd,
                        Access::ComputeShaderWrite,
                        Access::General,
                    );
                }
                crate::vk::sync::global_barrier(ctx, cmd, Access::General, Access::HostRead);
                Ok(())
            })?;
        }
    }
    let s = state.current;
    Ok((
        read_vec3s(&state.pos[s], PARTICLES as usize)?,
        read_vec3s(&state.vel[s], PARTICLES as usize)?,
        query,
    ))
}

pub(super) const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "box",
        kind: ParamKind::Float { min: 0.01, max: 10.0 },
        default: "0.3",
        help: "half size of the box the particles bounce in (the book's boxSize, all axes)",
    },
    ParamSpec {
        name: "speed",
        kind: ParamKind::Float { min: 0.1, max: 100.0 },
        default: "10",
        help: "simulated seconds per second of --time (the book runs in real time: 1)",
    },
    ParamSpec {
        name: "corner-fix",
        kind: ParamKind::Bool,
        default: "false",
        help: "test every axis at the tentative position and undo the move once (the book tests each axis after the previous one's undo)",
    },
];

pub(crate) const XFB_INFO: TechniqueInfo = TechniqueInfo {
    name: "particles-xfb",
    section: "14.3 (Fig. 14.14)",
    description: "5000 particles under gravity in a box, advanced by transform feedback into ping-pong buffers while the same draw shows them",
    params: PARAMS,
    msaa: Msaa::Yes,
    features: &[Feature::TransformFeedback],
    create: create_xfb,
};
