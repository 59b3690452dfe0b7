//! `particles-compute` (14.3): the transform-feedback particle system's rule as a compute
//! shader. One dispatch a step over two pairs of storage buffers (ping-pong, a barrier between
//! steps), then a draw of the current positions as vertex input; the state, steps and rule are
//! [`super::particles`]'.
use super::particles::{compute_kernel, dispatch_step, push, steps_at, State, PARAMS, PARTICLES};
use crate::error::Result;
use crate::technique::{Frame, Msaa, Setup, Technique, TechniqueInfo};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::sync::Access;
use crate::vk::{GraphicsPipelineDesc, Image, Pass, Pipeline, VertexLayout};
use ash::vk;

struct ParticlesCompute {
    pass: super::DepthPass,
    draw: Pipeline,
    kernel: Pipeline,
    sets: DescriptorSets,
    state: State,
    aspect: f32,
    boxsize: f32,
    corner_fix: bool,
    speed: f32,
}

fn create_compute(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "particles-compute";
    let ctx = setup.ctx;
    let pass = super::DepthPass::new(setup, name, [0.05, 0.05, 0.08, 1.0])?;
    let draw = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch14/particles-draw.vert", "ch14/particles.frag"])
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
    let state = State::new(
        ctx,
        name,
        vk::BufferUsageFlags::VERTEX_BUFFER | vk::BufferUsageFlags::STORAGE_BUFFER,
        false,
    )?;
    let (kernel, sets) = compute_kernel(ctx, name, &state)?;
    Ok(Box::new(ParticlesCompute {
        pass,
        draw,
        kernel,
        sets,
        state,
        aspect: setup.aspect(),
        boxsize: setup.params.f32("box"),
        corner_fix: setup.params.bool("corner-fix"),
        speed: setup.params.f32("speed"),
    }))
}

impl Technique for ParticlesCompute {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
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
        if self.state.steps < target {
            frame.begin(self.state.step_pass(
                "simulate",
                Access::ComputeShaderRead,
                Access::ComputeShaderWrite,
            ))?;
            let mut first = true;
            while self.state.steps < target {
                if !first {
                    frame.sync(self.state.step_pass(
                        "step",
                        Access::ComputeShaderRead,
                        Access::ComputeShaderWrite,
                    ))?;
                }
                first = false;
                self.kernel.push(frame.cmd, &p)?;
                dispatch_step(frame.ctx, frame.cmd, &self.kernel, &self.sets, &self.state);
                self.state.current = 1 - self.state.current;
                self.state.steps += 1;
            }
            frame.end_pass();
        }
        let s = self.state.current;
        self.pass.begin_declared(
            frame,
            Pass::new("draw").buffer(&self.state.pos[s], Access::VertexBufferRead),
        )?;
        self.draw.bind(frame.cmd, &[]);
        self.draw.push(frame.cmd, &p)?;
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.state.pos[s].raw()], &[0]);
            d.cmd_draw(frame.cmd, PARTICLES, 1, 0, 0);
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

pub(crate) const COMPUTE_INFO: TechniqueInfo = TechniqueInfo {
    name: "particles-compute",
    section: "14.3",
    description: "the transform-feedback particle system's rule as a compute shader over storage buffers, drawn from them as vertex input",
    params: PARAMS,
    msaa: Msaa::Yes,
    features: &[],
    create: create_compute,
};
