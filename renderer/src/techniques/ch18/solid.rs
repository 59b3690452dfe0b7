//! `marble`, `wood`, `erosion` (18.5): the book's solid textures on the knot (or `mesh=`),
//! textured by object position pp = position·`frequency`, through the shaders' turbulence
//! 2|N(t) − 0.5| + |N(2t) − 0.5| + 0.5|N(4t) − 0.5| of a periodic noise volume N (values in
//! [0, 1] centred at 0.5, four decorrelated components). Marble (18.5) mixes grey and blue
//! by f³, wood (18.6) rings in the x–z plane at frequency 12 mixed by f², erosion discards
//! where the four turbulence components sum below `threshold` and fades the rust in over 0.3
//! (the book's undefined `offs` taken as the threshold; its diff = max(n·l, 0) + 0.3 written as
//! a vec4 constructor by mistake is taken as meant). The book's constants throughout.
//!
//! `source=texture` samples a `volume`³ RGBA16F 3D texture (trilinear, REPEAT) that a compute
//! pass fills at set-up from the tables (`ch18/noise-volume.comp`: imageStore into a 3D
//! storage image, then a GENERAL → SHADER_READ_ONLY barrier); `source=analytic` computes the
//! same N in the fragment shader from the tables (a storage buffer), exactly — the
//! difference between the two images is the texture's interpolation error.
//!
//! The Vulkan code: the kit's mesh pass with a vertex stage that forwards the object-space
//! position, the material and source as specialization constants, a sampled 3D image and a
//! storage buffer in one descriptor set.
use super::{procedural_buffers, ProceduralBuffers, PAPER_GREY};
use crate::error::{Error, Result};
use crate::procedural::noise::Perlin;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    book_knot, knot_camera, mesh_or_obj, Geometry, MeshScene, SceneOptions, MESH_PARAMS,
};
use crate::texture::Texture;
use crate::vk::sync::image_barrier;
use crate::vk::{Access, Image, ImageDesc, Pipeline, SamplerDesc};
use ash::vk;
use glam::Vec3;

/// Lattice cells across the noise volume (it tiles with this period).
pub const VOLUME_PERIOD: u32 = 8;

struct Solid {
    scene: MeshScene,
    _buffers: ProceduralBuffers,
}

impl Technique for Solid {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.scene.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        Technique::depth(&self.scene)
    }
}

/// Fills a size³ RGBA16F volume with N by a compute dispatch (one-shot at set-up) and leaves
/// it SHADER_READ_ONLY for sampling.
pub(super) fn noise_volume(
    setup: &Setup,
    name: &str,
    buffers: &ProceduralBuffers,
    size: u32,
) -> Result<Image> {
    let ctx = setup.ctx;
    let volume = Image::new(
        ctx,
        ImageDesc::new_3d(
            size,
            size,
            size,
            vk::Format::R16G16B16A16_SFLOAT,
            vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED,
        ),
        &format!("{name}.noise-volume"),
    )?;
    let pipeline = Pipeline::compute(
        ctx,
        &format!("{name}.noise-volume"),
        "ch18/noise-volume.comp",
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.noise-volume.set0"))?;
    let set = sets.first()?;
    pipeline.layout.write_buffer(set, 0, 0, &buffers.tables)?;
    pipeline
        .layout
        .write_image(set, 0, 2, volume.view(), None, vk::ImageLayout::GENERAL)?;
    let groups = size.div_ceil(4);
    let push = [size as i32, VOLUME_PERIOD as i32, 0, 0];
    ctx.one_shot(&format!("{name}.noise-volume"), |cmd| {
        let range = volume.desc().full_range();
        image_barrier(
            ctx,
            cmd,
            volume.raw(),
            range,
            Access::Nothing,
            Access::ComputeShaderWrite,
        );
        pipeline.bind(cmd, &[set]);
        pipeline.push(cmd, &push)?;
        // SAFETY: recording, the pipeline and its set bound, the volume in GENERAL.
        unsafe { ctx.device().cmd_dispatch(cmd, groups, groups, groups) };
        image_barrier(
            ctx,
            cmd,
            volume.raw(),
            range,
            Access::ComputeShaderWrite,
            Access::FragmentShaderRead,
        );
        Ok(())
    })?;
    Ok(volume)
}

fn create(setup: &Setup, material: u32, name: &'static str) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let mesh = mesh_or_obj(setup, book_knot)?;
    let camera = knot_camera();
    let light = camera.view() * Vec3::new(-2.0, 8.0, 5.0).extend(1.0);
    let size = u32::try_from(p.int("volume"))
        .ok()
        .filter(|s| (8..=256).contains(s))
        .ok_or_else(|| Error::Parameter(format!("{name}: volume must be 8..=256")))?;
    let buffers = procedural_buffers(setup, name, &Perlin::book(), 1)?;
    let volume = noise_volume(setup, name, &buffers, size)?;
    let analytic = p.text("source") == "analytic";
    let block: [f32; 8] = [
        light.x,
        light.y,
        light.z,
        1.0,
        p.f32("frequency"),
        p.f32("scale"),
        p.f32("threshold"),
        VOLUME_PERIOD as f32,
    ];
    let mut geometry: Geometry = (&mesh).into();
    geometry.vert = "ch18/solid.vert";
    let opts = SceneOptions {
        specialization: vec![(0, material), (1, u32::from(analytic))],
        clear: PAPER_GREY,
        // Erosion shows the inside through its holes.
        cull: vk::CullModeFlags::NONE,
        // Trilinear, repeating, no anisotropy (one level; a software rasterizer's anisotropic
        // path is slow and buys nothing on a volume this smooth).
        sampler: SamplerDesc::default(),
        ..SceneOptions::default()
    };
    let scene = MeshScene::with_options(
        name,
        setup,
        geometry,
        camera,
        "ch18/solid.frag",
        bytemuck::cast_slice(&block),
        Some(Texture { image: volume }),
        opts,
    )?;
    // Bound for both sources: SOURCE is a specialization constant, so the texture variant
    // still declares (and statically uses) the tables.
    scene.bind_buffer(3, &buffers.tables)?;
    Ok(Box::new(Solid {
        scene,
        _buffers: buffers,
    }))
}

pub(super) const SOURCE: ParamSpec = ParamSpec {
    name: "source",
    kind: ParamKind::Choice(&["texture", "analytic"]),
    default: "texture",
    help: "texture: the compute-generated noise volume, sampled trilinearly; analytic: the same noise computed in the shader",
};
pub(super) const VOLUME: ParamSpec = ParamSpec {
    name: "volume",
    kind: ParamKind::Int { min: 8, max: 256 },
    default: "64",
    help: "texels per side of the noise volume (8 lattice cells across it)",
};

/// The parameters the three solid textures share, with each one's defaults and the help
/// for the two it may not use.
const fn solid_params(
    frequency: &'static str,
    scale: &'static str,
    scale_help: &'static str,
    threshold: &'static str,
    threshold_help: &'static str,
) -> [ParamSpec; 8] {
    [
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        SOURCE,
        VOLUME,
        super::float(
            "frequency",
            0.01,
            100.0,
            frequency,
            "pp = object position * frequency",
        ),
        super::float("scale", 0.0, 100.0, scale, scale_help),
        super::float("threshold", 0.0, 8.0, threshold, threshold_help),
    ]
}

const TURBULENCE_WEIGHT: &str = "the turbulence's weight in the sine";
const UNUSED_THRESHOLD: &str = "unused (erosion's)";

pub(crate) const MARBLE: TechniqueInfo = TechniqueInfo {
    name: "marble",
    section: "18.5",
    description: "the book's marble (18.5): 0.5(1 + sin(pp.x + scale turbulence)), grey to blue by f^3, the highlight weighted by 1 - f; turbulence from a compute-generated noise volume or computed in the shader",
    params: &solid_params("2", "5", TURBULENCE_WEIGHT, "1.2", UNUSED_THRESHOLD),
    msaa: Msaa::Yes,
    features: &[],
    create: |s| create(s, 0, "marble"),
};

pub(crate) const WOOD: TechniqueInfo = TechniqueInfo {
    name: "wood",
    section: "18.5",
    description: "the book's wood (18.6): rings 0.5(1 + sin(12 sqrt(x^2 + z^2) + scale turbulence)) in the x-z plane, two browns by f^2; turbulence from a compute-generated noise volume or computed in the shader",
    params: &solid_params("0.5", "4", TURBULENCE_WEIGHT, "1.2", UNUSED_THRESHOLD),
    msaa: Msaa::Yes,
    features: &[],
    create: |s| create(s, 1, "wood"),
};

pub(crate) const EROSION: TechniqueInfo = TechniqueInfo {
    name: "erosion",
    section: "18.5",
    description: "the book's erosion (rust): the four turbulence components summed, discarded below threshold, the dark red rust faded in over 0.3 above it",
    params: &solid_params(
        "2",
        "0",
        "unused (marble's and wood's)",
        "1.0",
        "the sum of the four turbulence components below which the surface is eaten away",
    ),
    msaa: Msaa::Yes,
    features: &[],
    create: |s| create(s, 2, "erosion"),
};
