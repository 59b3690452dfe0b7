//! `hdr` (16.11): high-dynamic-range rendering. The scene (a lit knot and ground, three
//! emissive spheres of 6, 20 and 60 times their colour) renders into an RGBA16F target; a
//! compute reduction takes its log-average luminance (the book's weights 0.27, 0.67, 0.06), and
//! the eye adapts to it over time (exposure = key / L, [`crate::effects::tonemap::adapt`]); the
//! bloom is the book's bright pass (black below `threshold`) at half resolution, blurred by the
//! kit's separable Gaussian filter chain (ch. 15's, run over the frame's own image) and added
//! back with weight `bloom`; a tone-mapping operator maps the sum to the display: the book's
//! x/(x + 1), 1 − e^{−kx} and (16.25) (Hejl–Burgess-Dawson, gamma built in, decoded before the
//! sRGB output encodes it), or Narkowicz's ACES fit. `show=scene` writes the HDR target as is
//! (EXR keeps it), against which a test checks the GPU's average luminance.
//!
//! The Vulkan code: a float colour attachment sampled by later passes; two compute dispatches
//! (workgroup partial sums in shared memory, then one workgroup adding them and adapting the
//! state kept in a host-visible storage buffer from frame to frame); a half-resolution render
//! pass; the filter chain's ping-pong passes; the full-screen tone map reading two images and
//! the storage buffer. Every seam between them is derived by the tracker, the state buffer's
//! included (compute write → fragment read, → host read, → next frame's compute write).
use super::float;
use crate::effects::tonemap::Operator;
use crate::error::{Error, Result};
use crate::imgproc::Filter;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::compute::{dispatch, storage};
use crate::techniques::kit::filter_chain::{FilterChain, FilterPath};
use crate::techniques::kit::{
    nearest_sampler, uniform_buffer, MeshBuffers, OutputPass, Transform, DEPTH_FORMAT,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Buffer, BufferDesc, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc,
    MemoryLocation, Pass, Pipeline, RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};

pub const HDR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
const SHOWS: [&str; 3] = ["tonemapped", "scene", "bloom"];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct AdaptPush {
    count: u32,
    first: u32,
    dt: f32,
    tau: f32,
    key: f32,
    pixels: f32,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct TonemapPush {
    params: [f32; 4],
    extent: [f32; 4],
}

/// A model matrix at a time.
type ModelAt = fn(f32) -> Mat4;

struct Hdr {
    scene_pass: RenderPass,
    scene_fb: Framebuffer,
    scene: Image,
    depth: Image,
    scene_pipeline: (Pipeline, DescriptorSets),
    objects: Vec<(MeshBuffers, ModelAt)>,
    luminance: (Pipeline, DescriptorSets),
    adapt: (Pipeline, DescriptorSets),
    partials: Buffer,
    state: Buffer,
    groups: [u32; 2],
    bright_pass: RenderPass,
    bright_fb: Framebuffer,
    bright_pipeline: (Pipeline, DescriptorSets),
    bright: Image,
    bloom: FilterChain,
    tonemap: OutputPass,
    camera: Camera,
    aspect: f32,
    last_time: Option<f32>,
    push: TonemapPush,
    threshold: f32,
    tau: f32,
    key: f32,
    _samplers: [Sampler; 2],
    _uniform: Buffer,
}

/// The camera over the HDR scene.
pub fn hdr_camera() -> Camera {
    Camera {
        eye: Vec3::new(5.5, -5.5, 3.8),
        center: Vec3::new(0.0, 0.0, 0.8),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

fn scene_objects(ctx: &crate::vk::Context) -> Result<Vec<(MeshBuffers, ModelAt)>> {
    let list: [(Mesh, ModelAt); 5] = [
        (Mesh::quad(), |_| Mat4::from_scale(Vec3::new(8.0, 8.0, 1.0))),
        (Mesh::knot(1.0, 4.0, 120, 30), |t| {
            Mat4::from_translation(Vec3::new(0.0, 0.0, 1.3))
                * Mat4::from_rotation_z(0.4 * t)
                * Mat4::from_scale(Vec3::splat(0.25))
        }),
        (Mesh::sphere(0.35, 32, 16), |_| {
            Mat4::from_translation(Vec3::new(2.2, 1.0, 0.8))
        }),
        (Mesh::sphere(0.25, 32, 16), |_| {
            Mat4::from_translation(Vec3::new(-2.0, 1.6, 1.4))
        }),
        (Mesh::sphere(0.2, 32, 16), |_| {
            Mat4::from_translation(Vec3::new(0.6, -2.0, 0.5))
        }),
    ];
    list.into_iter()
        .enumerate()
        .map(|(i, (m, f))| Ok((MeshBuffers::new(ctx, &m, &format!("hdr.object{i}"))?, f)))
        .collect()
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "hdr";
    let ctx = setup.ctx;
    let p = setup.params;
    let (w, h) = (setup.extent.width, setup.extent.height);
    let image = |label: &str, w: u32, h: u32, format, usage| {
        Image::new(
            ctx,
            ImageDesc::new_2d(w, h, format, usage),
            &format!("{name}.{label}"),
        )
    };
    let color_sampled = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
    let scene = image("scene", w, h, HDR_FORMAT, color_sampled)?;
    let depth = image(
        "depth",
        w,
        h,
        DEPTH_FORMAT,
        vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
    )?;
    let scene_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.scene"),
            vec![
                Attachment::color("scene", HDR_FORMAT, [0.02, 0.025, 0.04, 1.0])
                    .before(Access::FragmentShaderRead)
                    .after(Access::ColorAttachmentWrite),
                Attachment::depth("depth", DEPTH_FORMAT).before(Access::DepthAttachmentWrite),
            ],
        ),
    )?;
    let scene_fb = scene_pass.framebuffer(
        &[scene.view(), depth.view()],
        setup.extent,
        &format!("{name}.scene-fb"),
    )?;
    let camera = hdr_camera();
    let light = camera.view() * Vec4::new(-3.0, -4.0, 6.0, 1.0);
    let mut block = vec![light.x, light.y, light.z, 2.5];
    for c in [
        [0.5, 0.5, 0.5, 0.0],
        [0.8, 0.3, 0.2, 0.0],
        [1.0, 0.9, 0.6, 6.0],
        [0.5, 0.7, 1.0, 20.0],
        [1.0, 0.4, 0.3, 60.0],
        [0.0; 4],
        [0.0; 4],
        [0.0; 4],
    ] {
        block.extend_from_slice(&c);
    }
    let uniform = uniform_buffer(ctx, &block, &format!("{name}.scene-uniform"))?;
    let sp = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.scene"),
            &["ch16/fog-scene.vert", "ch16/hdr-scene.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE)
        .depth(),
        scene_pass.raw,
        0,
    )?;
    let sp_sets = sp
        .layout
        .allocate_sets(0, 1, &format!("{name}.scene.set0"))?;
    sp.layout.write_buffer(sp_sets.first()?, 0, 0, &uniform)?;

    // The reduction.
    let nearest = nearest_sampler(ctx, name)?;
    let linear = Sampler::new(
        ctx,
        SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.linear"),
    )?;
    let groups = [w.div_ceil(16), h.div_ceil(16)];
    let partials = storage(
        ctx,
        &format!("{name}.partials"),
        u64::from(groups[0] * groups[1]) * 4,
    )?;
    let state = Buffer::new(
        ctx,
        BufferDesc::new(16, vk::BufferUsageFlags::STORAGE_BUFFER)
            .location(MemoryLocation::GpuToCpu),
        &format!("{name}.state"),
    )?;
    let lum = Pipeline::compute(ctx, &format!("{name}.luminance"), "ch16/hdr-luminance.comp")?;
    let lum_sets = lum
        .layout
        .allocate_sets(0, 1, &format!("{name}.luminance.set0"))?;
    lum.layout.write_image(
        lum_sets.first()?,
        0,
        0,
        scene.view(),
        Some(&nearest),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    lum.layout
        .write_buffer(lum_sets.first()?, 0, 1, &partials)?;
    let adapt = Pipeline::compute(ctx, &format!("{name}.adapt"), "ch16/hdr-adapt.comp")?;
    let adapt_sets = adapt
        .layout
        .allocate_sets(0, 1, &format!("{name}.adapt.set0"))?;
    adapt
        .layout
        .write_buffer(adapt_sets.first()?, 0, 0, &partials)?;
    adapt
        .layout
        .write_buffer(adapt_sets.first()?, 0, 1, &state)?;

    // The bright pass and the bloom.
    let (hw, hh) = ((w / 2).max(1), (h / 2).max(1));
    let bright = image("bright", hw, hh, HDR_FORMAT, color_sampled)?;
    let bright_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.bright"),
            vec![Attachment::color("bright", HDR_FORMAT, [0.0; 4])
                .load(vk::AttachmentLoadOp::DONT_CARE)
                .before(Access::FragmentShaderRead)
                .after(Access::FragmentShaderRead)],
        ),
    )?;
    let bright_fb = bright_pass.framebuffer(
        &[bright.view()],
        vk::Extent2D {
            width: hw,
            height: hh,
        },
        &format!("{name}.bright-fb"),
    )?;
    let bp = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.bright"),
            &["common/fullscreen.vert", "ch16/hdr-bright.frag"],
        ),
        bright_pass.raw,
        0,
    )?;
    let bp_sets = bp
        .layout
        .allocate_sets(0, 1, &format!("{name}.bright.set0"))?;
    bp.layout.write_image(
        bp_sets.first()?,
        0,
        0,
        scene.view(),
        Some(&linear),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    let sigma = p.f32("sigma");
    let bloom = FilterChain::over(
        ctx,
        &format!("{name}.bloom"),
        &[Filter::Gaussian {
            radius: (3.0 * sigma).ceil() as i32,
            sigma,
            separable: true,
        }],
        &bright,
        FilterPath::Fragment,
    )?;

    // The tone map.
    let op = Operator::from_name(p.text("operator")).ok_or_else(|| {
        Error::Parameter(format!("hdr: unknown operator '{}'", p.text("operator")))
    })?;
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let tonemap = OutputPass::new_specialized(
        setup,
        &format!("{name}.tonemap"),
        "ch16/hdr-tonemap.frag",
        &[&scene],
        &[(0, op.id()), (1, show)],
    )?;
    tonemap.bind_sampled(1, bloom.result(), &linear)?;
    tonemap.bind_buffer(2, &state)?;
    Ok(Box::new(Hdr {
        scene_pass,
        scene_fb,
        scene,
        depth,
        scene_pipeline: (sp, sp_sets),
        objects: scene_objects(ctx)?,
        luminance: (lum, lum_sets),
        adapt: (adapt, adapt_sets),
        partials,
        state,
        groups,
        bright_pass,
        bright_fb,
        bright_pipeline: (bp, bp_sets),
        bright,
        bloom,
        tonemap,
        camera,
        aspect: setup.aspect(),
        last_time: None,
        push: TonemapPush {
            params: [p.f32("bloom"), p.f32("k"), p.f32("exposure"), 0.0],
            extent: [w as f32, h as f32, 0.0, 0.0],
        },
        threshold: p.f32("threshold"),
        tau: p.f32("tau"),
        key: p.f32("key"),
        _samplers: [nearest, linear],
        _uniform: uniform,
    }))
}

impl Technique for Hdr {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        frame
            .begin(Pass::new("scene").render_pass(&self.scene_pass, &[&self.scene, &self.depth]))?;
        self.scene_pass.begin(frame.cmd, &self.scene_fb);
        self.scene_pipeline
            .0
            .bind(frame.cmd, &self.scene_pipeline.1.sets);
        for (i, (mesh, model)) in self.objects.iter().enumerate() {
            let mv = frame.view(&self.camera) * model(frame.time);
            let mvp = self.camera.projection_vulkan(self.aspect) * mv;
            self.scene_pipeline
                .0
                .push(frame.cmd, &Transform { mvp, mv })?;
            mesh.bind(d, frame.cmd);
            // firstInstance = the object's index: its colour and emission in the block.
            // SAFETY: inside the render pass with the pipeline and this mesh bound.
            unsafe { d.cmd_draw_indexed(frame.cmd, mesh.count, 1, 0, 0, i as u32) };
        }
        self.scene_pass.end(frame.cmd);
        frame.end_pass();

        frame.begin(
            Pass::new("luminance")
                .image(&self.scene, Access::ComputeShaderRead)
                .buffer(&self.partials, Access::ComputeShaderWrite),
        )?;
        self.luminance.0.bind(frame.cmd, &self.luminance.1.sets);
        // SAFETY: outside any render pass, the reduction's pipeline and set bound.
        unsafe { d.cmd_dispatch(frame.cmd, self.groups[0], self.groups[1], 1) };
        frame.end_pass();
        let dt = self.last_time.map_or(0.0, |t| (frame.time - t).max(0.0));
        let e = frame.extent;
        frame.begin(
            Pass::new("adapt")
                .buffer(&self.partials, Access::ComputeShaderRead)
                .buffer(&self.state, Access::ComputeShaderWrite),
        )?;
        dispatch(
            frame,
            &self.adapt.0,
            &self.adapt.1.sets,
            &AdaptPush {
                count: self.groups[0] * self.groups[1],
                first: u32::from(self.last_time.is_none()),
                dt,
                tau: self.tau,
                key: self.key,
                pixels: (e.width * e.height) as f32,
            },
            [1, 1, 1],
        )?;
        frame.end_pass();
        self.last_time = Some(frame.time);

        frame.begin(
            Pass::new("bright")
                .image(&self.scene, Access::FragmentShaderRead)
                .render_pass(&self.bright_pass, &[&self.bright]),
        )?;
        self.bright_pass.begin(frame.cmd, &self.bright_fb);
        self.bright_pipeline
            .0
            .bind(frame.cmd, &self.bright_pipeline.1.sets);
        self.bright_pipeline
            .0
            .push(frame.cmd, &[self.threshold, 0.0, 0.0, 0.0])?;
        // SAFETY: inside the render pass; one full-screen triangle.
        unsafe { d.cmd_draw(frame.cmd, 3, 1, 0, 0) };
        self.bright_pass.end(frame.cmd);
        frame.end_pass();

        self.bloom.record_over(frame, &self.bright)?;
        self.tonemap.record_with(
            frame,
            "tonemap",
            &[&self.scene, self.bloom.result()],
            &[&self.state],
            Some(&self.push),
        )?;
        frame.sync(Pass::new("state.host").buffer(&self.state, Access::HostRead))
    }

    fn results(&self) -> Option<serde_json::Value> {
        let bytes = self.state.mapped()?;
        let s: [f32; 4] = bytemuck::pod_read_unaligned(bytes.get(..16)?);
        Some(serde_json::json!({
            "log_average": s[0], "adapted": s[1], "exposure": s[2], "pixels": s[3],
        }))
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "hdr",
    section: "16.11",
    description: "HDR: an RGBA16F scene, log-average luminance by a compute reduction with eye adaptation, bright-pass bloom by the separable Gaussian chain, tone maps (the book's three, ACES fit)",
    params: &[
        ParamSpec {
            name: "operator",
            kind: ParamKind::Choice(&Operator::NAMES),
            default: "filmic",
            help: "x/(x+1), 1-exp(-kx), (16.25) filmic (the book's shader), or the ACES fit",
        },
        float("k", 0.01, 100.0, "1", "k of operator=exp"),
        float("exposure", 0.0, 1000.0, "0", "a fixed exposure; 0 adapts to the average luminance"),
        float("key", 0.01, 10.0, "0.18", "the key: exposure = key / adapted luminance"),
        float("tau", 0.0, 100.0, "1.5", "adaptation rate per second"),
        float("threshold", 0.0, 1000.0, "1.5", "the bright pass's luminance threshold"),
        float("bloom", 0.0, 10.0, "0.6", "weight of the bloom added back"),
        float("sigma", 0.5, 16.0, "4", "sigma of the bloom's Gaussian, in half-resolution pixels"),
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "tonemapped",
            help: "the tone-mapped frame, the HDR scene as is, or the bloom",
        },
    ],
    msaa: Msaa::No("the HDR scene is one single-sampled float target the later passes sample"),
    features: &[],
    create,
};
