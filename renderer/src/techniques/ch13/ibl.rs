//! `ibl` (13.16): image-based lighting. A procedural sky cube map, its irradiance map, SH
//! projection and GGX pre-filtered mips are computed by compute shaders (the kit's environment);
//! the frame draws the lit mesh, then the skybox at the far plane, in one render pass.
use super::{env_camera, env_size, lit_mesh, model_for, ENV_SIZE, EXPOSURE, MESH_CHOICE};
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::environment::Environment;
use crate::techniques::kit::{depth_attachment, depth_image, ColorTarget};
use crate::vk::{
    Buffer, Framebuffer, GraphicsPipelineDesc, Image, Pipeline, RenderPass, RenderPassDesc,
};
use crate::vk::{BufferDesc, MemoryLocation, Pass, PassTiming};
use ash::vk;
use glam::{Mat4, Vec4};

/// The uniform block of ch13/ibl.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct IblBlock {
    sh: [Vec4; 9],
    eye_to_world: Mat4,
    albedo: Vec4,
    params: Vec4,
    f0: Vec4,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SkyPush {
    clip_to_world_dir: Mat4,
    exposure: Vec4,
}

struct Ibl {
    scene: IblScene,
    env: Environment,
    block: IblBlock,
}

/// The `ibl` frame: the lit mesh, then the skybox behind it, in one render pass.
struct IblScene {
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    depth: Image,
    depth_output: bool,
    mesh_pipeline: Pipeline,
    sky_pipeline: Pipeline,
    mesh_sets: crate::vk::pipeline::DescriptorSets,
    sky_sets: crate::vk::pipeline::DescriptorSets,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    _block: Buffer,
    camera: Camera,
    aspect: f32,
    model: fn(f32) -> Mat4,
    exposure: f32,
}

fn create_ibl(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "ibl";
    let ctx = setup.ctx;
    let env = Environment::new(ctx, env_size(setup, name)?, 3)?;
    let mesh = lit_mesh(setup, name)?;
    let source: u32 = u32::from(setup.params.text("diffuse") == "sh");
    let (kd, ks) = match setup.params.text("show") {
        "diffuse" => (1.0, 0.0),
        "specular" => (0.0, 1.0),
        _ => (1.0, 1.0),
    };
    let camera = env_camera();
    let exposure = setup.params.f32("exposure");
    // The SH coefficients are written once the environment has been computed (`prepared`).
    let sh = [Vec4::ZERO; 9];
    let block = IblBlock {
        sh,
        eye_to_world: camera.view().inverse(),
        albedo: Vec4::new(0.8, 0.8, 0.8, ks),
        params: Vec4::new(
            source as f32,
            setup.params.f32("roughness"),
            crate::techniques::kit::environment::PREFILTER_LEVELS as f32,
            exposure,
        ),
        f0: Vec4::new(0.04, 0.04, 0.04, kd),
    };
    // The output (or, with --msaa, a multisampled target resolved into it) and the depth.
    let color = ColorTarget::new(setup, name)?;
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            name,
            color.attachments(setup, [0.0, 0.0, 0.0, 1.0], Some(depth_attachment(setup))),
        ),
    )?;
    let depth = depth_image(setup, name)?;
    let framebuffers = color.framebuffers(setup, &render_pass, Some(&depth), name)?;
    let mesh_pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["common/mesh.vert", "ch13/ibl.frag"])
            .vertex(crate::vk::VertexLayout::mesh())
            .samples(setup.samples)
            // constant_id 0 of ibl.frag: the diffuse source, fixed for the pipeline's life.
            .specialize(0, source)
            .depth(),
        render_pass.raw,
        0,
    )?;
    let sky_pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.skybox"),
            &["ch13/skybox.vert", "ch13/skybox.frag"],
        )
        .samples(setup.samples)
        .depth_test_only(vk::CompareOp::LESS_OR_EQUAL),
        render_pass.raw,
        0,
    )?;
    // Host-visible: rewritten with the SH coefficients once the set-up work completed.
    let block_buf = Buffer::new(
        ctx,
        BufferDesc::new(
            std::mem::size_of::<IblBlock>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
        )
        .location(MemoryLocation::CpuToGpu),
        &format!("{name}.block"),
    )?;
    block_buf.write(0, bytemuck::bytes_of(&block))?;
    let read = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
    let mesh_sets = mesh_pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let ds = mesh_sets.first()?;
    mesh_pipeline.layout.write_buffer(ds, 0, 0, &block_buf)?;
    mesh_pipeline
        .layout
        .write_image(ds, 0, 1, env.irradiance.view(), Some(&env.sampler), read)?;
    mesh_pipeline
        .layout
        .write_image(ds, 0, 2, env.prefiltered.view(), Some(&env.sampler), read)?;
    let sky_sets = sky_pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.skybox.set0"))?;
    sky_pipeline.layout.write_image(
        sky_sets.first()?,
        0,
        0,
        env.environment.view(),
        Some(&env.sampler),
        read,
    )?;
    let vertices = Buffer::with_data(
        ctx,
        mesh.vertex_bytes(),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.vertices"),
    )?;
    let indices = Buffer::with_data(
        ctx,
        mesh.index_bytes(),
        vk::BufferUsageFlags::INDEX_BUFFER,
        &format!("{name}.indices"),
    )?;
    let index_count = u32::try_from(mesh.indices.len())
        .map_err(|_| Error::Parameter(format!("{name}: too many indices")))?;
    Ok(Box::new(Ibl {
        scene: IblScene {
            render_pass,
            framebuffers,
            color,
            depth,
            depth_output: setup.depth_output,
            mesh_pipeline,
            sky_pipeline,
            mesh_sets,
            sky_sets,
            vertices,
            indices,
            index_count,
            _block: block_buf,
            camera,
            aspect: setup.aspect(),
            model: model_for(setup),
            exposure,
        },
        env,
        block,
    }))
}

impl Technique for Ibl {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let s = &self.scene;
        let fb = s.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!("ibl: no framebuffer for slot {}", frame.slot))
        })?;
        let view = frame.view(&s.camera);
        let proj = s.camera.projection_vulkan(s.aspect);
        let mv = view * (s.model)(frame.time);
        let transform = crate::techniques::kit::Transform { mvp: proj * mv, mv };
        // The skybox ignores the camera's position: only the rotation of the view matters.
        let rotation = Mat4::from_mat3(glam::Mat3::from_mat4(view));
        let sky = SkyPush {
            clip_to_world_dir: (proj * rotation).inverse(),
            exposure: Vec4::new(s.exposure, 0.0, 0.0, 0.0),
        };
        let d = frame.ctx.device();
        let output = frame.output;
        let images = s.color.images(output, Some(&s.depth));
        frame.begin(Pass::new("shade").render_pass(&s.render_pass, &images))?;
        s.render_pass.begin(frame.cmd, fb);
        s.mesh_pipeline.bind(frame.cmd, &s.mesh_sets.sets);
        s.mesh_pipeline.push(frame.cmd, &transform)?;
        // SAFETY: buffers alive as long as self; inside the render pass.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[s.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, s.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, s.index_count, 1, 0, 0, 0);
        }
        // The sky last, at the far plane: only where no surface wrote depth.
        s.sky_pipeline.bind(frame.cmd, &s.sky_sets.sets);
        s.sky_pipeline.push(frame.cmd, &sky)?;
        // SAFETY: inside the render pass; three vertices from gl_VertexIndex.
        unsafe { d.cmd_draw(frame.cmd, 3, 1, 0, 0) };
        s.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
    fn depth(&self) -> Option<&Image> {
        self.scene.depth_output.then_some(&self.scene.depth)
    }
    fn report(&self) -> Option<String> {
        Some(format!(
            "{}{}",
            self.env.timing_report(),
            self.env.sh_report()
        ))
    }
    /// The environment is computed in the frame loop's set-up submission.
    fn prepare(&mut self, frame: &mut Frame) -> Result<bool> {
        self.env.record(frame)?;
        Ok(true)
    }
    /// Its first 9 SH coefficients go into the uniform block before the first frame.
    fn prepared(&mut self, passes: &[PassTiming]) -> Result<()> {
        self.env.finish(passes)?;
        for (i, c) in self.env.sh.iter().take(9).enumerate() {
            self.block.sh[i] = c.extend(0.0);
        }
        self.scene._block.write(0, bytemuck::bytes_of(&self.block))
    }
    fn results(&self) -> Option<serde_json::Value> {
        Some(self.env.results())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "ibl",
    section: "13.16",
    description: "image-based lighting: a procedural sky cube map as skybox, lighting the teapot by an irradiance map or 9 SH coefficients plus GGX pre-filtered specular, all precomputed by compute shaders (costs in NAME.txt)",
    params: &[
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&["all", "diffuse", "specular"]),
            default: "all",
            help: "diffuse + specular, or one of them",
        },
        ParamSpec {
            name: "diffuse",
            kind: ParamKind::Choice(&["irradiance-map", "sh"]),
            default: "irradiance-map",
            help: "(a) the irradiance cube map or (b) 9 SH coefficients",
        },
        ParamSpec {
            name: "roughness",
            kind: ParamKind::Float { min: 0.0, max: 1.0 },
            default: "0.3",
            help: "specular roughness: the pre-filtered mip read",
        },
        MESH_CHOICE,
        ENV_SIZE,
        EXPOSURE,
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_ibl,
};
