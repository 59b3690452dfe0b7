//! `dof` (16.10, fig. 16.29): depth of field over the lit G-buffer of the corner scene. The
//! scene pass stores the lit colour and, in alpha, the book's signed and biased blur factor
//! (16.24) computed from z_eye (0.5 in focus; |a − 0.5| is the circle of confusion (16.23),
//! [`crate::effects::dof`] the CPU twin); a low map is that image 4×4-downsampled and blurred;
//! the blur pass gathers 8 Poisson taps in a disc of |a − 0.5|·radiusScale, each mixing the
//! sharp and low maps by its own blurriness, with the book's leak reduction (a tap in front of
//! the centre gets full weight). `show=coc` writes the blur factor, which a test checks against
//! the CPU formula applied to the depth buffer read back.
//!
//! The Vulkan code: five render passes, each a derived barrier from the last — the kit's
//! G-buffer (kit/gbuffer.rs), the scene pass into an RGBA16F image (colour + blur factor:
//! half floats keep the HDR-ish lit colour and the factor to 2^-11), the 4×4 mean into an
//! RGBA16F image of a sixteenth of the pixels, the tent blur into a second one, and the blur
//! pass into the output sampling both with a linear sampler (the taps fall between texels).
//! The view is a specialization constant; focal distance, range and disc scale a uniform block.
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

/// The scene pass's and the low map's format.
pub const DOF_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The point light (world), its intensity and the ambient light.
const LIGHT: Vec3 = Vec3::new(1.8, 2.9, 2.2);
const LIGHT_INTENSITY: f32 = 0.55;
const AMBIENT: f32 = 0.45;
/// The low map's downsampling factor per axis (the book's 4×4).
pub const LOW_FACTOR: u32 = 4;

const SHOWS: [&str; 4] = ["image", "coc", "sharp", "low"];

struct Dof {
    gbuffer: GBuffer,
    objects: Vec<SceneObject>,
    scene: ImagePass,
    down: ImagePass,
    low: ImagePass,
    blur: OutputPass,
    camera: Camera,
    aspect: f32,
    _uniforms: [Buffer; 2],
    _linear: Sampler,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "dof";
    let ctx = setup.ctx;
    let p = setup.params;
    let (focal, range) = (p.f32("focal"), p.f32("range"));
    if range <= 0.0 {
        return Err(Error::Parameter(format!("{name}: range must be > 0")));
    }
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let camera = corner_camera();
    let aspect = setup.aspect();

    // --- The G-buffer: its colour targets sampled by the scene pass; nothing reads its depth
    // (but the frame loop's copy when depth is read back).
    let gbuffer = GBuffer::new(
        setup,
        name,
        &CORNER_MATERIALS,
        GReads {
            color: Access::FragmentShaderRead,
            depth: Access::DepthAttachmentWrite,
        },
    )?;

    // --- The scene pass: lit colour and the blur factor.
    let scene = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.scene"),
            frag: "ch16/dof-scene.frag",
            format: DOF_FORMAT,
            extent: setup.extent,
            inputs: &[&gbuffer.normal_depth, &gbuffer.albedo],
            specialization: &[],
            read_as: Access::FragmentShaderRead,
        },
    )?;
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
            focal,
            range,
            0.0,
            0.0,
        ],
        &format!("{name}.view-uniform"),
    )?;
    scene.bind_buffer(2, &view_uniform)?;

    // --- The low map: 4×4 means, then a tent blur.
    let low_extent = vk::Extent2D {
        width: setup.extent.width.div_ceil(LOW_FACTOR),
        height: setup.extent.height.div_ceil(LOW_FACTOR),
    };
    let down = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.down"),
            frag: "ch16/dof-down.frag",
            format: DOF_FORMAT,
            extent: low_extent,
            inputs: &[&scene.target],
            specialization: &[],
            read_as: Access::FragmentShaderRead,
        },
    )?;
    let low = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.low"),
            frag: "ch16/dof-low-blur.frag",
            format: DOF_FORMAT,
            extent: low_extent,
            inputs: &[&down.target],
            specialization: &[],
            read_as: Access::FragmentShaderRead,
        },
    )?;

    // --- The blur pass into the output: both maps through a linear sampler.
    let blur = OutputPass::new_specialized(
        setup,
        &format!("{name}.blur"),
        "ch16/dof.frag",
        &[&scene.target, &low.target],
        &[(0, show)],
    )?;
    let linear = Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::LINEAR)
            .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.linear"),
    )?;
    blur.bind_sampled(0, &scene.target, &linear)?;
    blur.bind_sampled(1, &low.target, &linear)?;
    let dof_uniform = uniform_buffer(
        ctx,
        &[p.f32("radius-scale"), 0.0, 0.0, 0.0],
        &format!("{name}.dof-uniform"),
    )?;
    blur.bind_buffer(2, &dof_uniform)?;
    Ok(Box::new(Dof {
        objects: corner_scene(ctx, name)?,
        gbuffer,
        scene,
        down,
        low,
        blur,
        camera,
        aspect,
        _uniforms: [view_uniform, dof_uniform],
        _linear: linear,
    }))
}

impl Technique for Dof {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let g = &self.gbuffer;
        g.record(
            frame,
            &self.objects,
            frame.view(&self.camera),
            self.camera.projection_vulkan(self.aspect),
        )?;
        self.scene
            .record::<u32>(frame, "scene", &[&g.normal_depth, &g.albedo], &[], None)?;
        self.down
            .record::<u32>(frame, "downsample", &[&self.scene.target], &[], None)?;
        self.low
            .record::<u32>(frame, "low-blur", &[&self.down.target], &[], None)?;
        self.blur
            .record::<u32>(frame, "blur", &[&self.scene.target, &self.low.target], None)?;
        g.finish(frame)
    }

    fn depth(&self) -> Option<&Image> {
        self.gbuffer.readback_depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "dof",
    section: "16.10",
    description: "depth of field: the book's signed blur factor from z_eye in the scene pass's alpha, a 4x4-downsampled blurred low map, 8 Poisson taps mixing sharp and low maps with leak reduction",
    params: &[
        super::float(
            "focal",
            0.1,
            100.0,
            "6.6",
            "focal distance (eye-space units; the box is at about 6.6)",
        ),
        super::float(
            "range",
            0.01,
            100.0,
            "2.5",
            "focal range: the distance from the focal plane at which the CoC reaches 1",
        ),
        super::float(
            "radius-scale",
            0.0,
            0.2,
            "0.02",
            "the disc radius is |a - 0.5| times this, as a fraction of the image height (the book's 0.02)",
        ),
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "image",
            help: "the blurred image, the blur factor (grey), the sharp scene or the low map",
        },
    ],
    msaa: Msaa::No("the G-buffer is single-sampled"),
    features: &[],
    create,
};
