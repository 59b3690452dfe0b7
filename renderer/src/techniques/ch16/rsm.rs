//! `rsm` (16.16): reflective shadow maps — one bounce of indirect light in the corner scene.
//! A directional light renders the kit's reflective shadow map (kit/shadow.rs): depth, world
//! normal and the flux each texel reflects (albedo·E·texel area), every texel a secondary
//! light; the camera renders the kit's G-buffer. Indirect irradiance is gathered by (16.35)
//! ([`crate::effects::rsm`] the CPU twin) from `samples` texels around each point's projection
//! into the map, in the polar pattern of the RSM paper the book follows, on a `low`×`low` image
//! (the book's 32² or 64²); the composite interpolates it where 3 or 4 of the 4 nearest low
//! texels lie within `distance` and have a normal within `normal` (cosine) of the pixel's, and
//! gathers the rest in full (`show=marked` paints them). Direct light is shadowed by the same
//! map's depth with the kit's PCF (`pcf` radius, `bias`), looked up 1.5 texels along the normal
//! (normal offset: no acne where the light grazes a wall). The red wall bleeds onto the floor,
//! the box and the sphere.
//!
//! The Vulkan code: four render passes — the map (two RGBA16F colour targets and a D32 depth
//! in one subpass, all stored and sampled: 16 bytes a texel), the G-buffer, the low-resolution
//! gather and the composite — every seam a barrier the tracker derives from the declared
//! reads (`ashlar explain rsm` prints them, with the layouts of the sampled depth images); the
//! sample pattern is a storage buffer, the light and thresholds a uniform block.
use crate::effects::rsm::sample_pattern;
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::gbuffer::{
    corner_camera, corner_scene, material_block, tan_half, GBuffer, GReads, SceneObject,
    CORNER_MATERIALS,
};
use crate::techniques::kit::shadow::{LightView, ShadowDesc, ShadowMap};
use crate::techniques::kit::{
    nearest_sampler, uniform_buffer, ImagePass, ImagePassDesc, OutputPass,
};
use crate::vk::{Access, Buffer, Image, Sampler};
use ash::vk;
use glam::Vec3;

/// The map's colour targets: world normal and flux.
pub const RSM_FORMATS: [vk::Format; 2] = [
    vk::Format::R16G16B16A16_SFLOAT,
    vk::Format::R16G16B16A16_SFLOAT,
];
pub const INDIRECT_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The seed of the sample pattern.
pub const PATTERN_SEED: u32 = 1616;
/// The light's irradiance on a surface facing it, and the ambient light.
pub const LIGHT_E: f32 = 1.0;
const AMBIENT: f32 = 0.06;

const SHOWS: [&str; 5] = ["image", "indirect", "irradiance", "marked", "direct"];

/// The corner scene's directional light: from the upper right front, the map covering the room.
pub fn rsm_light() -> Result<LightView> {
    LightView::directional(
        Vec3::new(0.5, 1.0, 0.35),
        Vec3::new(0.0, 1.0, 0.0),
        5.2,
        10.0,
    )
}

/// The Rsm block of ch16/rsm-common.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct RsmBlock {
    light_view_proj: [f32; 16],
    inv_light_view_proj: [f32; 16],
    inv_view: [f32; 16],
    frustum: [f32; 4],
    light: [f32; 4],
    gather: [f32; 4],
    check: [f32; 4],
    shading: [f32; 4],
    low: [f32; 4],
}

/// What the gather needs to know, shared with the `rsm` check: the map's size, the disc radius
/// (map uv) and the squared-distance clamp (one texel's area).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gather {
    pub map: u32,
    pub radius: f32,
    pub min_d2: f32,
}

impl Gather {
    pub fn new(light: &LightView, map: u32, radius: f32) -> Gather {
        Gather {
            map,
            radius,
            min_d2: light.texel_area(map),
        }
    }

    /// The disc's area in texels, R² (the factor of the weighted sum).
    pub fn disc_texels(&self) -> f32 {
        let r = self.radius * self.map as f32;
        r * r
    }
}

struct Rsm {
    map: ShadowMap,
    gbuffer: GBuffer,
    objects: Vec<SceneObject>,
    low: ImagePass,
    composite: OutputPass,
    light: LightView,
    camera: Camera,
    aspect: f32,
    _buffers: [Buffer; 4],
    _sampler: Sampler,
}

/// The reflective shadow map of the corner scene from `light` (world normal and reflected
/// flux albedo·E·texel area beside the D32 depth), its colour targets read later as
/// `read_as`, its depth by fragment shaders; with the two uniform buffers it reads
/// (materials, light), which the caller keeps alive. `rsm` and `splatting` share it.
pub(super) fn reflective_map(
    setup: &Setup,
    name: &str,
    light: &LightView,
    map_size: u32,
    read_as: Access,
) -> Result<(ShadowMap, [Buffer; 2])> {
    let ctx = setup.ctx;
    let map = ShadowMap::new(
        setup,
        &ShadowDesc {
            name: &format!("{name}.map"),
            size: map_size,
            vert: "common/rsm.vert",
            frag: "common/rsm.frag",
            color_formats: &RSM_FORMATS,
            read_as,
            depth_read_as: Access::FragmentShaderRead,
        },
    )?;
    let materials = uniform_buffer(
        ctx,
        &material_block(&CORNER_MATERIALS),
        &format!("{name}.map.materials"),
    )?;
    map.bind_buffer(0, &materials)?;
    let t = light.to_light;
    let map_light = uniform_buffer(
        ctx,
        &[t.x, t.y, t.z, LIGHT_E * light.texel_area(map_size)],
        &format!("{name}.map.light"),
    )?;
    map.bind_buffer(1, &map_light)?;
    Ok((map, [materials, map_light]))
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "rsm";
    let ctx = setup.ctx;
    let p = setup.params;
    let int = |k: &str, lo: i64, hi: i64| {
        let v = p.int(k);
        if (lo..=hi).contains(&v) {
            Ok(v as u32)
        } else {
            Err(Error::Parameter(format!("{name}: {k} must be {lo}..={hi}")))
        }
    };
    let map_size = int("map", 16, 4096)?;
    let count = int("samples", 1, 1024)?;
    let low_size = int("low", 4, 256)?;
    let pcf = int("pcf", 0, 4)?;
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let camera = corner_camera();
    let aspect = setup.aspect();
    let light = rsm_light()?;
    let gather = Gather::new(&light, map_size, p.f32("radius"));

    // --- The reflective shadow map: normal and flux beside the depth, all sampled later.
    let (map, [materials, map_light]) =
        reflective_map(setup, name, &light, map_size, Access::FragmentShaderRead)?;

    // --- The G-buffer: colour read by both later passes; its depth by nothing.
    let gbuffer = GBuffer::new(
        setup,
        name,
        &CORNER_MATERIALS,
        GReads {
            color: Access::FragmentShaderRead,
            depth: Access::DepthAttachmentWrite,
        },
    )?;

    // --- The shared block and the sample pattern.
    let lvp = light.view_proj();
    let th = tan_half(&camera, aspect);
    let block = RsmBlock {
        light_view_proj: lvp.to_cols_array(),
        inv_light_view_proj: lvp.inverse().to_cols_array(),
        inv_view: camera.view().inverse().to_cols_array(),
        frustum: [
            th[0],
            th[1],
            setup.extent.width as f32,
            setup.extent.height as f32,
        ],
        light: [
            light.to_light.x,
            light.to_light.y,
            light.to_light.z,
            LIGHT_E,
        ],
        gather: [
            gather.radius,
            count as f32,
            gather.disc_texels(),
            p.f32("indirect"),
        ],
        check: [p.f32("distance"), p.f32("normal"), 0.0, gather.min_d2],
        shading: [
            p.f32("bias"),
            pcf as f32,
            AMBIENT,
            1.5 * light.texel_area(map_size).sqrt(),
        ],
        low: [low_size as f32, low_size as f32, 0.0, 0.0],
    };
    let block = Buffer::with_data(
        ctx,
        bytemuck::bytes_of(&block),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.block"),
    )?;
    let pattern: Vec<[f32; 4]> = sample_pattern(count as usize, PATTERN_SEED)
        .into_iter()
        .map(|(o, w)| [o.x as f32, o.y as f32, w as f32, 0.0])
        .collect();
    let samples = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&pattern),
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &format!("{name}.samples"),
    )?;

    // --- The low-resolution gather.
    let sampler = nearest_sampler(ctx, name)?;
    let low = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.low"),
            frag: "ch16/rsm-low.frag",
            format: INDIRECT_FORMAT,
            extent: vk::Extent2D {
                width: low_size,
                height: low_size,
            },
            inputs: &[&gbuffer.normal_depth],
            specialization: &[],
            read_as: Access::FragmentShaderRead,
        },
    )?;
    for (binding, image) in [(2, &map.depth), (3, &map.targets[0]), (4, &map.targets[1])] {
        low.bind_sampled(binding, image, &sampler)?;
    }
    low.bind_buffer(6, &block)?;
    low.bind_buffer(7, &samples)?;

    // --- The composite.
    let composite = OutputPass::new_specialized(
        setup,
        &format!("{name}.composite"),
        "ch16/rsm.frag",
        &[
            &gbuffer.normal_depth,
            &gbuffer.albedo,
            &map.depth,
            &map.targets[0],
            &map.targets[1],
            &low.target,
        ],
        &[(0, show)],
    )?;
    composite.bind_buffer(6, &block)?;
    composite.bind_buffer(7, &samples)?;
    Ok(Box::new(Rsm {
        objects: corner_scene(ctx, name)?,
        map,
        gbuffer,
        low,
        composite,
        light,
        camera,
        aspect,
        _buffers: [materials, map_light, block, samples],
        _sampler: sampler,
    }))
}

impl Technique for Rsm {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.map.record(frame, "rsm", &self.objects, &self.light)?;
        let g = &self.gbuffer;
        g.record(
            frame,
            &self.objects,
            self.camera.view(),
            self.camera.projection_vulkan(self.aspect),
        )?;
        let m = &self.map;
        let map_reads = [&m.depth, &m.targets[0], &m.targets[1]];
        let mut reads = vec![&g.normal_depth];
        reads.extend(map_reads);
        self.low
            .record::<u32>(frame, "gather-low", &reads, &[], None)?;
        let mut reads = vec![&g.normal_depth, &g.albedo];
        reads.extend(map_reads);
        reads.push(&self.low.target);
        self.composite
            .record::<u32>(frame, "composite", &reads, None)?;
        g.finish(frame)
    }

    fn depth(&self) -> Option<&Image> {
        self.gbuffer.readback_depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "rsm",
    section: "16.16",
    description: "reflective shadow maps: a directional light's map of depth, world normal and reflected flux; (16.35) gathered from hundreds of map texels on a low-resolution image, interpolated where the 4 nearest pass the distance and normal checks and gathered in full elsewhere; direct light with the kit's PCF shadow",
    params: &[
        ParamSpec {
            name: "map",
            kind: ParamKind::Int { min: 16, max: 4096 },
            default: "256",
            help: "the reflective shadow map's size (texels a side)",
        },
        ParamSpec {
            name: "samples",
            kind: ParamKind::Int { min: 1, max: 1024 },
            default: "400",
            help: "map texels gathered per point (the book's 300-400)",
        },
        ParamSpec {
            name: "low",
            kind: ParamKind::Int { min: 4, max: 256 },
            default: "32",
            help: "the low-resolution gather's size (the book's 32 or 64)",
        },
        super::float(
            "radius",
            0.005,
            1.0,
            "0.12",
            "the gather disc's radius in map texture coordinates",
        ),
        super::float(
            "distance",
            0.0,
            100.0,
            "0.6",
            "interpolation check: a low texel's point within this (world units)",
        ),
        super::float(
            "normal",
            -1.0,
            1.0,
            "0.9",
            "interpolation check: the cosine between its normal and the pixel's above this",
        ),
        super::float(
            "indirect",
            0.0,
            100.0,
            "1",
            "scale of the indirect light",
        ),
        ParamSpec {
            name: "pcf",
            kind: ParamKind::Int { min: 0, max: 4 },
            default: "1",
            help: "PCF radius r: (2r+1)^2 shadow-map texels",
        },
        super::float(
            "bias",
            0.0,
            0.1,
            "0.002",
            "shadow depth bias (map depth units)",
        ),
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "image",
            help: "the image, the indirect light, the full gather's irradiance, the marked pixels, or the direct light",
        },
    ],
    msaa: Msaa::No("the G-buffer is single-sampled"),
    features: &[],
    create,
};
