//! `splatting` (16.17): splatting indirect illumination — the scatter counterpart of `rsm`'s
//! gather, on top of the kit's G-buffer. The corner scene's directional light renders the
//! kit's reflective shadow map; a compute pass picks `lights` secondary lights from it (one per
//! stratum of a √lights × √lights grid over the map, the book's "64 or less, carefully
//! distributed", each standing for its stratum's flux); each is drawn as a screen quad (the
//! splat) covering the sphere within which its (16.35) contribution exceeds `epsilon`, so
//! brighter lights get bigger splats; the fragment shader adds that light's irradiance at the
//! G-buffer point into an indirect buffer by additive blending; the composite lights the
//! G-buffer directly (PCF-shadowed) and adds albedo·E/π. `show=splats` counts the splats over
//! each pixel. The selected lights are read back (`results`), which the check sums on the CPU.
//!
//! The Vulkan code: the map and G-buffer passes, a compute dispatch writing the lights into a
//! storage buffer (declared a compute-shader write: the tracker derives compute write →
//! vertex/fragment read for the splat pass, which reads it as instance data with no vertex
//! buffer), the splat pass (one instanced draw of 4-vertex triangle strips, blend ONE + ONE
//! into RGBA16F, no depth), and the composite. The buffer is host-visible; its host read after
//! the frame is declared too.
use super::rsm::rsm_light;
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::gbuffer::{
    corner_camera, corner_scene, tan_half, GBuffer, GReads, SceneObject, CORNER_MATERIALS,
};
use crate::techniques::kit::shadow::{LightView, ShadowMap};
use crate::techniques::kit::{nearest_sampler, OutputPass};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Blend, Buffer, BufferDesc, Framebuffer, GraphicsPipelineDesc, Image,
    ImageDesc, MemoryLocation, Pass, Pipeline, RenderPass, RenderPassDesc, Sampler,
};
use ash::vk;

/// The indirect buffer: irradiance rgb and the splat count.
pub const SPLAT_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// The light's irradiance and the ambient, as `rsm`'s.
const LIGHT_E: f32 = super::rsm::LIGHT_E;
const AMBIENT: f32 = 0.06;
/// Bytes of one secondary light (ch16/splat-common.glsl's Vpl).
const VPL_BYTES: u64 = 48;

const SHOWS: [&str; 4] = ["image", "indirect", "irradiance", "splats"];

/// The Splat block of ch16/splat-common.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SplatBlock {
    view_proj: [f32; 16],
    inv_view: [f32; 16],
    light_view_proj: [f32; 16],
    inv_light_view_proj: [f32; 16],
    frustum: [f32; 4],
    light: [f32; 4],
    params: [f32; 4],
    shading: [f32; 4],
}

/// One selected light as the check reads it: world position, splat radius, normal, flux.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vpl {
    position: [f32; 4],
    normal: [f32; 4],
    flux: [f32; 4],
}

struct Splatting {
    map: ShadowMap,
    gbuffer: GBuffer,
    objects: Vec<SceneObject>,
    select: (Pipeline, DescriptorSets),
    strata: u32,
    vpls: Buffer,
    indirect: Image,
    splat_pass: RenderPass,
    splat_fb: Framebuffer,
    splat: (Pipeline, DescriptorSets),
    composite: OutputPass,
    light: LightView,
    camera: Camera,
    aspect: f32,
    min_d2: f32,
    _buffers: [Buffer; 3],
    _sampler: Sampler,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "splatting";
    let ctx = setup.ctx;
    let p = setup.params;
    let strata = match p.int("lights") {
        16 => 4,
        36 => 6,
        64 => 8,
        n => {
            return Err(Error::Parameter(format!(
                "{name}: lights must be 16, 36 or 64, not {n}"
            )))
        }
    };
    let map_size = u32::try_from(p.int("map"))
        .ok()
        .filter(|m| (16..=4096).contains(m))
        .ok_or_else(|| Error::Parameter(format!("{name}: map must be 16..=4096")))?;
    let epsilon = p.f32("epsilon");
    if epsilon <= 0.0 {
        return Err(Error::Parameter(format!("{name}: epsilon must be > 0")));
    }
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let camera = corner_camera();
    let aspect = setup.aspect();
    let light = rsm_light()?;

    // --- The reflective shadow map and the G-buffer, as `rsm` renders them.
    let (map, [materials, map_light]) =
        super::rsm::reflective_map(setup, name, &light, map_size, Access::ComputeShaderRead)?;
    let gbuffer = GBuffer::new(
        setup,
        name,
        &CORNER_MATERIALS,
        GReads {
            color: Access::FragmentShaderRead,
            depth: Access::DepthAttachmentWrite,
        },
    )?;

    // --- The shared block: a light stands for a stratum, whose area clamps d^2.
    let stratum_texels = (map_size / strata) * (map_size / strata);
    let min_d2 = light.texel_area(map_size) * stratum_texels as f32;
    let lvp = light.view_proj();
    let th = tan_half(&camera, aspect);
    let block = SplatBlock {
        view_proj: (camera.projection_vulkan(aspect) * camera.view()).to_cols_array(),
        inv_view: camera.view().inverse().to_cols_array(),
        light_view_proj: lvp.to_cols_array(),
        inv_light_view_proj: lvp.inverse().to_cols_array(),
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
        params: [p.f32("indirect"), min_d2, epsilon, strata as f32],
        shading: [0.002, 1.0, AMBIENT, 1.5 * light.texel_area(map_size).sqrt()],
    };
    let block = Buffer::with_data(
        ctx,
        bytemuck::bytes_of(&block),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.block"),
    )?;
    // Host-visible: the check reads the selected lights back.
    let vpls = Buffer::new(
        ctx,
        BufferDesc::new(
            VPL_BYTES * u64::from(strata * strata),
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )
        .location(MemoryLocation::GpuToCpu),
        &format!("{name}.lights"),
    )?;

    // --- The selection: one invocation per stratum.
    let sampler = nearest_sampler(ctx, name)?;
    let select = Pipeline::compute(ctx, &format!("{name}.select"), "ch16/splat-select.comp")?;
    let select_sets = select
        .layout
        .allocate_sets(0, 1, &format!("{name}.select.set0"))?;
    for (binding, image) in [(2, &map.depth), (3, &map.targets[0]), (4, &map.targets[1])] {
        select.layout.write_image(
            select_sets.first()?,
            0,
            binding,
            image.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
    }
    select
        .layout
        .write_buffer(select_sets.first()?, 0, 6, &block)?;
    select
        .layout
        .write_buffer(select_sets.first()?, 0, 7, &vpls)?;

    // --- The splat pass: additive into the indirect buffer, cleared each frame.
    let indirect = Image::new(
        ctx,
        ImageDesc::new_2d(
            setup.extent.width,
            setup.extent.height,
            SPLAT_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        ),
        &format!("{name}.indirect"),
    )?;
    let splat_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.splats"),
            vec![Attachment::color("indirect", SPLAT_FORMAT, [0.0; 4])
                .before(Access::FragmentShaderRead)],
        ),
    )?;
    let splat_fb = splat_pass.framebuffer(
        &[indirect.view()],
        setup.extent,
        &format!("{name}.splats.fb"),
    )?;
    let splat = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.splat"),
            &["ch16/splat.vert", "ch16/splat.frag"],
        )
        .topology(vk::PrimitiveTopology::TRIANGLE_STRIP)
        .cull(vk::CullModeFlags::NONE)
        .blend(vec![Blend::Additive]),
        splat_pass.raw,
        0,
    )?;
    let splat_sets = splat
        .layout
        .allocate_sets(0, 1, &format!("{name}.splat.set0"))?;
    splat.layout.write_image(
        splat_sets.first()?,
        0,
        0,
        gbuffer.normal_depth.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    splat
        .layout
        .write_buffer(splat_sets.first()?, 0, 6, &block)?;
    splat
        .layout
        .write_buffer(splat_sets.first()?, 0, 7, &vpls)?;

    // --- The composite.
    let composite = OutputPass::new_specialized(
        setup,
        &format!("{name}.composite"),
        "ch16/splat-composite.frag",
        &[&gbuffer.normal_depth, &gbuffer.albedo, &map.depth],
        &[(0, show)],
    )?;
    composite.bind_sampled(5, &indirect, &sampler)?;
    composite.bind_buffer(6, &block)?;
    Ok(Box::new(Splatting {
        objects: corner_scene(ctx, name)?,
        map,
        gbuffer,
        select: (select, select_sets),
        strata,
        vpls,
        indirect,
        splat_pass,
        splat_fb,
        splat: (splat, splat_sets),
        composite,
        light,
        camera,
        aspect,
        min_d2,
        _buffers: [materials, map_light, block],
        _sampler: sampler,
    }))
}

impl Technique for Splatting {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let m = &self.map;
        m.record(frame, "rsm", &self.objects, &self.light)?;
        let g = &self.gbuffer;
        g.record(
            frame,
            &self.objects,
            self.camera.view(),
            self.camera.projection_vulkan(self.aspect),
        )?;

        // The lights, from the map.
        frame.begin(
            Pass::new("select")
                .image(&m.depth, Access::ComputeShaderRead)
                .image(&m.targets[0], Access::ComputeShaderRead)
                .image(&m.targets[1], Access::ComputeShaderRead)
                .buffer(&self.vpls, Access::ComputeShaderWrite),
        )?;
        self.select.0.bind(frame.cmd, &self.select.1.sets);
        // SAFETY: outside a render pass with the compute pipeline bound; one 8x8 group
        // covers the at most 8x8 strata.
        unsafe { d.cmd_dispatch(frame.cmd, 1, 1, 1) };
        frame.end_pass();

        // One splat per light.
        frame.begin(
            Pass::new("splats")
                .image(&g.normal_depth, Access::FragmentShaderRead)
                .buffer(&self.vpls, Access::AnyRead)
                .render_pass(&self.splat_pass, &[&self.indirect]),
        )?;
        self.splat_pass.begin(frame.cmd, &self.splat_fb);
        self.splat.0.bind(frame.cmd, &self.splat.1.sets);
        // SAFETY: inside the splat pass; 4 strip vertices per light, no vertex buffer.
        unsafe { d.cmd_draw(frame.cmd, 4, self.strata * self.strata, 0, 0) };
        self.splat_pass.end(frame.cmd);
        frame.end_pass();

        self.composite.record::<u32>(
            frame,
            "composite",
            &[&g.normal_depth, &g.albedo, &m.depth, &self.indirect],
            None,
        )?;
        g.finish(frame)?;
        // The lights are read by the host after the frame (`results`).
        frame.sync(Pass::new("lights.host").buffer(&self.vpls, Access::HostRead))
    }

    fn depth(&self) -> Option<&Image> {
        self.gbuffer.readback_depth()
    }

    fn results(&self) -> Option<serde_json::Value> {
        let bytes = self.vpls.mapped()?;
        let n = (self.strata * self.strata) as usize;
        let lights: Vec<Vpl> = bytemuck::pod_collect_to_vec(bytes.get(..n * VPL_BYTES as usize)?);
        Some(serde_json::json!({
            "min_d2": self.min_d2,
            "lights": lights
                .iter()
                .map(|v| serde_json::json!({
                    "position": &v.position[..3],
                    "radius": v.position[3],
                    "normal": &v.normal[..3],
                    "flux": &v.flux[..3],
                }))
                .collect::<Vec<_>>(),
        }))
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "splatting",
    section: "16.17",
    description: "splatting indirect illumination: secondary lights picked by a compute pass from a reflective shadow map (one per stratum), each drawn as a screen quad sized by its brightness that adds its (16.35) light to the G-buffer by additive blending",
    params: &[
        ParamSpec {
            name: "lights",
            kind: ParamKind::Int { min: 16, max: 64 },
            default: "64",
            help: "secondary lights: 16, 36 or 64 (strata of the map)",
        },
        ParamSpec {
            name: "map",
            kind: ParamKind::Int { min: 16, max: 4096 },
            default: "256",
            help: "the reflective shadow map's size (texels a side)",
        },
        super::float(
            "epsilon",
            1e-5,
            1.0,
            "0.01",
            "a splat covers where its light's contribution albedo*E/pi can exceed this (per unit albedo)",
        ),
        super::float("indirect", 0.0, 100.0, "1", "scale of the indirect light"),
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "image",
            help: "the image, the indirect light, the irradiance, or the splats over each pixel",
        },
    ],
    msaa: Msaa::No("the G-buffer is single-sampled"),
    features: &[],
    create,
};
