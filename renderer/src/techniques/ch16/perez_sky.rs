//! `perez-sky` (16.8): the Perez all-weather sky model, (16.12)–(16.19), with the shader's
//! coefficients, evaluated per texel into a cube map by a compute shader whenever the sun has moved (`--set hour=`,
//! and `speed` hours per second of frame time; with speed 0 once), then seen
//! through a full-screen pass. The sun's direction comes from the time of day, latitude and day
//! of the year ([`crate::effects::sky::sun_direction`]); below the horizon the sky goes dark as
//! the book's smoothstep(0, 0.1, cos θ_S) says.
//!
//! The Vulkan code: a CUBE_COMPATIBLE R16G16B16A16_SFLOAT image written through a 2D_ARRAY
//! storage view by ch16/perez-sky.comp (GENERAL), sampled through its CUBE view by
//! ch16/perez-sky.frag (SHADER_READ_ONLY_OPTIMAL). Both seams are derived by the pass tracker:
//! compute write → fragment read inside a frame, and fragment read → compute write (a
//! write-after-read) into a later frame that rewrites the cube. The check of the
//! GLSL against the CPU model is the `effects-check` kernel (`--set function=perez`).
use super::float;
use crate::effects::sky::sun_direction;
use crate::error::Result;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::compute::dispatch;
use crate::techniques::kit::OutputPass;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Image, ImageDesc, Pass, Pipeline, Sampler, SamplerDesc};
use ash::vk;
use glam::{Mat3, Mat4, Vec3, Vec4};

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SkyPush {
    sun: [f32; 4],
    face_size: u32,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewPush {
    clip_to_world_dir: [f32; 16],
    extent: [f32; 4],
}

struct PerezSky {
    cube: Image,
    pipeline: Pipeline,
    sets: DescriptorSets,
    view: OutputPass,
    _sampler: Sampler,
    size: u32,
    hour: f64,
    speed: f64,
    latitude: f64,
    day: f64,
    turbidity: f32,
    clip_to_world_dir: Mat4,
    /// The hour the cube holds: it is recomputed only when the sun has moved.
    computed: Option<f64>,
}

/// The clip-to-world-direction matrix of the camera: at the origin, 90° vertical field, looking along the horizontal azimuth of
/// `look` raised by 12°, z up.
pub fn perez_sky_view(look: Vec3, aspect: f32) -> Mat4 {
    let flat = Vec3::new(look.x, look.y, 0.0)
        .try_normalize()
        .unwrap_or(Vec3::Y);
    let dir = (flat * 12f32.to_radians().cos() + Vec3::Z * 12f32.to_radians().sin()).normalize();
    let camera = crate::scene::Camera {
        eye: Vec3::ZERO,
        center: dir,
        up: Vec3::Z,
        fovy_degrees: 90.0,
        near: 0.1,
        far: 100.0,
    };
    let rotation = Mat4::from_mat3(Mat3::from_mat4(camera.view()));
    (camera.projection_vulkan(aspect) * rotation).inverse()
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "perez-sky";
    let ctx = setup.ctx;
    let p = setup.params;
    let size = p.int("size") as u32;
    let cube = Image::new(
        ctx,
        ImageDesc::new_cube(
            size,
            vk::Format::R16G16B16A16_SFLOAT,
            vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED,
        ),
        &format!("{name}.cube"),
    )?;
    let pipeline = Pipeline::compute(ctx, &format!("{name}.model"), "ch16/perez-sky.comp")?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.model.set0"))?;
    pipeline.layout.write_image(
        sets.first()?,
        0,
        0,
        cube.array_view()?,
        None,
        vk::ImageLayout::GENERAL,
    )?;
    let view = OutputPass::new(setup, name, "ch16/perez-sky.frag", &[])?;
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )?;
    view.bind_sampled(0, &cube, &sampler)?;
    let (hour, latitude, day) = (
        f64::from(p.f32("hour")),
        f64::from(p.f32("latitude")),
        f64::from(p.f32("day")),
    );
    // The view faces the sun of the hour given (so the glow is in frame as it moves).
    let look = sun_direction(hour, latitude, day).as_vec3();
    Ok(Box::new(PerezSky {
        cube,
        pipeline,
        sets,
        view,
        _sampler: sampler,
        size,
        hour,
        speed: f64::from(p.f32("speed")),
        latitude,
        day,
        turbidity: p.f32("turbidity"),
        clip_to_world_dir: perez_sky_view(look, setup.aspect()),
        computed: None,
    }))
}

impl PerezSky {
    /// The pass `perez`: the sky at `hour` into every texel of the cube.
    fn compute_sky(&mut self, frame: &mut Frame, hour: f64) -> Result<()> {
        let sun = sun_direction(hour, self.latitude, self.day).as_vec3();
        frame.begin(Pass::new("perez").image(&self.cube, Access::ComputeShaderWrite))?;
        let g = self.size.div_ceil(8);
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &SkyPush {
                sun: [sun.x, sun.y, sun.z, self.turbidity],
                face_size: self.size,
            },
            [g, g, 6],
        )?;
        frame.end_pass();
        self.computed = Some(hour);
        Ok(())
    }
}

impl Technique for PerezSky {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let hour = (self.hour + self.speed * f64::from(frame.time)).rem_euclid(24.0);
        if self.computed != Some(hour) {
            self.compute_sky(frame, hour)?;
        }
        let push = ViewPush {
            clip_to_world_dir: self.clip_to_world_dir.to_cols_array(),
            extent: Vec4::new(
                frame.extent.width as f32,
                frame.extent.height as f32,
                0.0,
                0.0,
            )
            .to_array(),
        };
        self.view.record(frame, "sky", &[&self.cube], Some(&push))
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "perez-sky",
    section: "16.8",
    description: "the Perez all-weather sky (16.12)-(16.19) into a cube map by a compute shader (again whenever the sun moves), the sun placed by time of day",
    params: &[
        float("hour", 0.0, 24.0, "17.5", "local solar time (12 = noon)"),
        float("speed", 0.0, 24.0, "0", "hours the sun moves per second of frame time"),
        float("latitude", -89.0, 89.0, "45", "latitude in degrees"),
        float("day", 1.0, 365.0, "172", "day of the year (172: the June solstice)"),
        float("turbidity", 1.7, 10.0, "3", "turbidity T (2 clear .. 10 hazy)"),
        ParamSpec {
            name: "size",
            kind: ParamKind::Int { min: 16, max: 1024 },
            default: "128",
            help: "cube map face size in texels",
        },
    ],
    msaa: Msaa::No("a full-screen pass: every pixel is one cube lookup"),
    features: &[],
    create,
};
