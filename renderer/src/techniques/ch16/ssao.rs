//! `ssao` (16.9, figs. 16.25–16.27): screen-space ambient occlusion of the corner scene, the
//! book's estimator ([`crate::effects::ssao`] is its CPU twin) from the G-buffer's depth, blurred
//! to hide the pattern of its per-pixel random rotation, then the ambient term of the lit
//! G-buffer scaled by it. The book's constants (zNear 0.1, zFar 100, radius 40 pixels,
//! distScale 0.25, bias 0.45, attScale 1, the 8 cube corners) are the defaults; `samples=16`
//! adds the corners at half distance, `blur=N` is the N×N box (4 averages exactly one period of
//! the 4×4 plane-vector tile; 0 shows the raw estimate), `resolution=half` estimates AO on a
//! quarter of the pixels (each at the centre of its 2×2 block of the full-resolution depth)
//! and the composite upsamples it bilinearly.
//!
//! The Vulkan code: four render passes with derived barriers between them — the kit's G-buffer
//! (kit/gbuffer.rs: normal + z_eye RGBA16F, albedo RGBA8, D32 depth, all stored and sampled),
//! the AO pass into an R16F image of its own extent reading the depth as a sampled D32 image
//! (DEPTH aspect, SHADER_READ_ONLY_OPTIMAL), the blur into a second R16F image, and the
//! composite into the output reading the G-buffer and the blurred AO (linear sampler for the
//! upsample). The sample table and the 4×4 tile of plane vectors (the book's rotateMap) live in
//! a uniform block; the blur size and the view are specialization constants.
use crate::effects::ssao::{rotate_tile, sample_table, BOOK};
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::gbuffer::{
    corner_camera, corner_scene, tan_half, GBuffer, GReads, SceneObject, CORNER_MATERIALS,
};
use crate::techniques::kit::{uniform_buffer, ImagePass, ImagePassDesc, OutputPass};
use crate::vk::{Access, Buffer, Image, Sampler, SamplerDesc};
use ash::vk;
use glam::Vec3;

/// The AO buffer's format: 2 bytes, half-float steps of 2^-11 over the estimate's 0.45..1.
pub const AO_FORMAT: vk::Format = vk::Format::R16_SFLOAT;
/// The seed of the 4×4 plane-vector tile.
pub const ROTATE_SEED: u32 = 169;
/// The point light (world) and its intensity, and the ambient light.
pub const LIGHT: Vec3 = Vec3::new(1.8, 2.9, 2.2);
const LIGHT_INTENSITY: f32 = 0.55;
pub const AMBIENT: f32 = 0.6;

const SHOWS: [&str; 3] = ["lit", "ao", "no-ao"];
const RESOLUTIONS: [&str; 2] = ["full", "half"];

struct Ssao {
    gbuffer: GBuffer,
    objects: Vec<SceneObject>,
    ao: ImagePass,
    blur: ImagePass,
    composite: OutputPass,
    camera: Camera,
    aspect: f32,
    _uniforms: [Buffer; 2],
    _linear: Sampler,
}

/// The Ssao block of ch16/ssao.frag.
/// The clip planes are the camera's, which are the book's (kit::gbuffer::corner_camera).
fn ssao_block(camera: &Camera, samples: usize, radius: f32, scale: f32) -> Vec<f32> {
    let mut block = Vec::with_capacity(4 * 34);
    for v in rotate_tile(ROTATE_SEED) {
        block.extend_from_slice(&[v.x as f32, v.y as f32, v.z as f32, 0.0]);
    }
    let table = sample_table(samples);
    for i in 0..16 {
        let v = table.get(i).copied().unwrap_or_default();
        block.extend_from_slice(&[v.x as f32, v.y as f32, v.z as f32, 0.0]);
    }
    let p = BOOK;
    block.extend_from_slice(&[
        radius,
        p.dist_scale as f32,
        p.bias as f32,
        p.att_scale as f32,
    ]);
    block.extend_from_slice(&[camera.near, camera.far, scale, samples as f32]);
    block
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "ssao";
    let ctx = setup.ctx;
    let p = setup.params;
    let samples = match p.int("samples") {
        8 => 8,
        16 => 16,
        n => {
            return Err(Error::Parameter(format!(
                "{name}: samples must be 8 or 16, not {n}"
            )))
        }
    };
    let blur = u32::try_from(p.int("blur"))
        .ok()
        .filter(|b| *b <= 8)
        .ok_or_else(|| Error::Parameter(format!("{name}: blur must be 0..=8")))?;
    let half = p.text("resolution") == "half";
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let camera = corner_camera();

    // --- The G-buffer: its colour targets sampled by the composite, its depth by the AO pass.
    let gbuffer = GBuffer::new(setup, name, &CORNER_MATERIALS, GReads::SAMPLED)?;

    // --- The AO pass at full or half resolution, then the blur at the same extent.
    let scale = if half { 2 } else { 1 };
    let ao_extent = vk::Extent2D {
        width: setup.extent.width.div_ceil(scale),
        height: setup.extent.height.div_ceil(scale),
    };
    let ao = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.ao"),
            frag: "ch16/ssao.frag",
            format: AO_FORMAT,
            extent: ao_extent,
            inputs: &[&gbuffer.depth],
            specialization: &[],
            read_as: Access::FragmentShaderRead,
        },
    )?;
    let ssao_uniform = uniform_buffer(
        ctx,
        &ssao_block(&camera, samples, p.f32("radius"), scale as f32),
        &format!("{name}.ssao-uniform"),
    )?;
    ao.bind_buffer(1, &ssao_uniform)?;
    let blur = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.blur"),
            frag: "ch16/ssao-blur.frag",
            format: AO_FORMAT,
            extent: ao_extent,
            inputs: &[&ao.target],
            specialization: &[(0, blur)],
            read_as: Access::FragmentShaderRead,
        },
    )?;

    // --- The composite: the G-buffer lit, its ambient scaled by the AO (upsampled linearly).
    let composite = OutputPass::new_specialized(
        setup,
        &format!("{name}.composite"),
        "ch16/ssao-composite.frag",
        &[&gbuffer.normal_depth, &gbuffer.albedo],
        &[(0, show)],
    )?;
    let linear = Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::LINEAR)
            .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.linear"),
    )?;
    composite.bind_sampled(2, &blur.target, &linear)?;
    let aspect = setup.aspect();
    let light = camera.view() * LIGHT.extend(1.0);
    let t = tan_half(&camera, aspect);
    let view_uniform = uniform_buffer(
        ctx,
        &[
            light.x,
            light.y,
            light.z,
            LIGHT_INTENSITY,
            t[0],
            t[1],
            setup.extent.width as f32,
            setup.extent.height as f32,
            AMBIENT,
            AMBIENT,
            AMBIENT,
            0.0,
        ],
        &format!("{name}.view-uniform"),
    )?;
    composite.bind_buffer(3, &view_uniform)?;
    Ok(Box::new(Ssao {
        objects: corner_scene(ctx, name)?,
        gbuffer,
        ao,
        blur,
        composite,
        camera,
        aspect,
        _uniforms: [ssao_uniform, view_uniform],
        _linear: linear,
    }))
}

impl Technique for Ssao {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let g = &self.gbuffer;
        g.record(
            frame,
            &self.objects,
            frame.view(&self.camera),
            self.camera.projection_vulkan(self.aspect),
        )?;
        self.ao.record::<u32>(frame, "ao", &[&g.depth], &[], None)?;
        self.blur
            .record::<u32>(frame, "blur", &[&self.ao.target], &[], None)?;
        self.composite.record::<u32>(
            frame,
            "composite",
            &[&g.normal_depth, &g.albedo, &self.blur.target],
            None,
        )?;
        g.finish(frame)
    }

    fn depth(&self) -> Option<&Image> {
        self.gbuffer.readback_depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "ssao",
    section: "16.9",
    description: "screen-space ambient occlusion: the book's 8-corner estimator with a 4x4 tile of random reflections from the G-buffer's depth, a box blur, the lit G-buffer's ambient scaled by it; full or half resolution",
    params: &[
        ParamSpec {
            name: "samples",
            kind: ParamKind::Int { min: 8, max: 16 },
            default: "8",
            help: "8 (the book's cube corners) or 16 (plus the corners at half distance)",
        },
        ParamSpec {
            name: "blur",
            kind: ParamKind::Int { min: 0, max: 8 },
            default: "4",
            help: "box blur size in AO texels (4: one period of the rotation tile; 0: raw)",
        },
        super::float(
            "radius",
            1.0,
            200.0,
            "40",
            "sample radius in pixels at unit depth (the book's 40)",
        ),
        ParamSpec {
            name: "resolution",
            kind: ParamKind::Choice(&RESOLUTIONS),
            default: "full",
            help: "estimate AO at every pixel, or at half width and height and upsample",
        },
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "lit",
            help: "the lit scene, the AO alone, or the lit scene without AO",
        },
    ],
    msaa: Msaa::No("the G-buffer is single-sampled"),
    features: &[],
    create,
};
