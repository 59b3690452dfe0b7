//! `light-prepass` (16.14, fig. 16.36): light pre-pass rendering of `deferred`'s scene and
//! lights. Geometry pass 1 writes a G-buffer of one RGBA16F target (z_eye, the two-component
//! normal of Fig. 16.34, the specular power); the light pass accumulates (16.32) — L_rgb =
//! Σ I·att·max(n·l, 0) and L_a = Σ lum(I)·att·max(n·l, 0)·max(n·h, 0)^k — into an RGBA16F light
//! buffer; geometry pass 2 draws the scene again with its materials: albedo·(ambient + L_rgb)
//! plus k_s times the specular (16.33) S = chromaticity·L_a, (16.34) chromaticity =
//! L_rgb/lum(L_rgb). The G-buffer is 8 bytes a pixel against layout C's 20 (`ashlar explain`
//! prints both), for a second geometry pass. `specular=deferred` drops the n·l factor of L_a,
//! which is `deferred`'s Blinn–Phong (its shadeLight): with one light the two images are equal
//! (a test holds them to 4e-3), with many the chromaticity is an average and highlights differ.
//! The light falloff, the light set (`lights`, seed `LIGHT_SEED`), the camera and the materials
//! are `deferred`'s, so `ashlar bench deferred light-prepass` compares the two methods on the
//! same work.
//!
//! The Vulkan code: three render passes. Pass 1 stores the G-buffer target and the depth; the
//! light pass (a full-screen triangle into the light buffer, the lights a storage buffer) reads
//! the G-buffer through a derived barrier; pass 2 loads the same depth as a read-only
//! attachment (DEPTH_STENCIL_READ_ONLY_OPTIMAL, compare EQUAL, no writes: only the stored
//! surfaces are shaded, once each) and samples the light buffer through a second derived
//! barrier. Both geometry passes run one vertex shader module on the same vertices, which is what
//! makes the EQUAL test exact (ch16/lpp.vert says why it is not declared `invariant`).
use super::deferred::{deferred_camera, ground_mesh, knot_model};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{ImagePass, ImagePassDesc, MeshBuffers, Transform};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Blend, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::Mat4;

/// The G-buffer target's and the light buffer's format.
pub const LPP_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// `deferred`'s background.
const BACKGROUND: [f32; 4] = [0.02, 0.025, 0.04, 1.0];

const SPECULARS: [&str; 2] = ["book", "deferred"];
const SHOWS: [&str; 3] = ["image", "light", "specular"];

/// Uniform block `View` of ch16/lpp-light.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewBlock {
    inv_proj: [f32; 16],
    params: [f32; 4],
}

struct LightPrepass {
    gbuffer: Image,
    depth: Image,
    gbuffer_pass: RenderPass,
    gbuffer_fb: Framebuffer,
    geometry: Pipeline,
    light: ImagePass,
    material_pass: RenderPass,
    material_fbs: Vec<Framebuffer>,
    material: Pipeline,
    material_sets: DescriptorSets,
    /// The knot (material 0) and the ground (material 1).
    meshes: [MeshBuffers; 2],
    light_count: u32,
    camera: Camera,
    aspect: f32,
    depth_output: bool,
    _buffers: [Buffer; 2],
    _sampler: crate::vk::Sampler,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "light-prepass";
    let ctx = setup.ctx;
    let p = setup.params;
    let light_count = u32::try_from(p.int("lights"))
        .ok()
        .filter(|n| (1..=1024).contains(n))
        .ok_or_else(|| Error::Parameter(format!("{name}: lights must be 1..=1024")))?;
    let specular = SPECULARS
        .iter()
        .position(|s| *s == p.text("specular"))
        .unwrap_or(0) as u32;
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let (w, h) = (setup.extent.width, setup.extent.height);

    // --- Images: the one-target G-buffer and the depth both geometry passes use.
    let gbuffer = Image::new(
        ctx,
        ImageDesc::new_2d(
            w,
            h,
            LPP_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        ),
        &format!("{name}.gbuffer"),
    )?;
    let mut depth_usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT;
    if setup.depth_output {
        depth_usage |= vk::ImageUsageFlags::TRANSFER_SRC;
    }
    let depth = Image::new(
        ctx,
        ImageDesc::new_2d(w, h, DEPTH_FORMAT, depth_usage),
        &format!("{name}.depth"),
    )?;
    // The depth's state between frames: pass 2's read-only use, or the frame loop's copy.
    let depth_rest = if setup.depth_output {
        Access::TransferRead
    } else {
        Access::DepthStencilReadOnly
    };

    // --- Pass 1: the G-buffer (read by the light pass) and the depth (stored for pass 2).
    let gbuffer_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.gbuffer"),
            vec![
                Attachment::color("gbuffer", LPP_FORMAT, [0.0; 4])
                    .before(Access::FragmentShaderRead),
                Attachment::depth("depth", DEPTH_FORMAT)
                    .store(vk::AttachmentStoreOp::STORE)
                    .before(depth_rest),
            ],
        ),
    )?;
    let gbuffer_fb = gbuffer_pass.framebuffer(
        &[gbuffer.view(), depth.view()],
        setup.extent,
        &format!("{name}.gbuffer.fb"),
    )?;
    let geometry = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.geometry"),
            &["ch16/lpp.vert", "ch16/lpp-gbuffer.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::BACK)
        .depth()
        .blend(vec![Blend::Opaque]),
        gbuffer_pass.raw,
        0,
    )?;

    // --- The light pass: every light over every covered pixel, into the light buffer.
    let light = ImagePass::new(
        setup,
        &ImagePassDesc {
            name: &format!("{name}.light"),
            frag: "ch16/lpp-light.frag",
            format: LPP_FORMAT,
            extent: setup.extent,
            inputs: &[&gbuffer],
            specialization: &[(0, specular)],
            read_as: Access::FragmentShaderRead,
        },
    )?;
    let camera = deferred_camera();
    let aspect = setup.aspect();
    let lights = super::deferred::lights_buffer(ctx, name, light_count, &camera)?;
    light.bind_buffer(1, &lights)?;
    let view_block = ViewBlock {
        inv_proj: camera.projection_vulkan(aspect).inverse().to_cols_array(),
        params: [camera.near, camera.far, w as f32, h as f32],
    };
    let view = Buffer::with_data(
        ctx,
        bytemuck::bytes_of(&view_block),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.view"),
    )?;
    light.bind_buffer(2, &view)?;

    // --- Pass 2: the output and the depth, loaded read-only for the EQUAL test.
    let material_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.material"),
            vec![
                setup.output_attachment(BACKGROUND),
                Attachment::depth("depth", DEPTH_FORMAT)
                    .load(vk::AttachmentLoadOp::LOAD)
                    .store(if setup.depth_output {
                        vk::AttachmentStoreOp::STORE
                    } else {
                        vk::AttachmentStoreOp::DONT_CARE
                    })
                    .read_only_in(0)
                    .before(Access::DepthAttachmentWrite)
                    .after(depth_rest),
            ],
        ),
    )?;
    let material_fbs = setup
        .outputs
        .iter()
        .enumerate()
        .map(|(i, o)| {
            material_pass.framebuffer(
                &[o.view(), depth.view()],
                setup.extent,
                &format!("{name}.material.fb{i}"),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let material = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.material"),
            &["ch16/lpp.vert", "ch16/lpp-material.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::BACK)
        .depth_test_only(vk::CompareOp::EQUAL)
        .specialize(0, show),
        material_pass.raw,
        0,
    )?;
    let sampler = crate::techniques::kit::nearest_sampler(ctx, name)?;
    let material_sets = material
        .layout
        .allocate_sets(0, 1, &format!("{name}.material.set0"))?;
    material.layout.write_image(
        material_sets.first()?,
        0,
        0,
        light.target.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    let meshes = [
        MeshBuffers::new(ctx, &Mesh::knot(1.0, 4.0, 120, 30), &format!("{name}.knot"))?,
        MeshBuffers::new(ctx, &ground_mesh(), &format!("{name}.ground"))?,
    ];
    Ok(Box::new(LightPrepass {
        gbuffer,
        depth,
        gbuffer_pass,
        gbuffer_fb,
        geometry,
        light,
        material_pass,
        material_fbs,
        material,
        material_sets,
        meshes,
        light_count,
        camera,
        aspect,
        depth_output: setup.depth_output,
        _buffers: [lights, view],
        _sampler: sampler,
    }))
}

impl LightPrepass {
    /// The scene's two draws with `pipeline` (bound): firstInstance is the material index.
    fn draw_scene(&self, frame: &Frame, pipeline: &Pipeline) -> Result<()> {
        let d = frame.ctx.device();
        // The lights stay where set-up put them in eye space: the viewer's drag turns the
        // scene under them.
        let view = frame.view(&self.camera);
        let proj = self.camera.projection_vulkan(self.aspect);
        for (i, (mesh, model)) in self
            .meshes
            .iter()
            .zip([knot_model(frame.time), Mat4::IDENTITY])
            .enumerate()
        {
            let mv = view * model;
            pipeline.push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
            mesh.bind(d, frame.cmd);
            // SAFETY: inside a render pass with `pipeline` and this mesh bound.
            unsafe { d.cmd_draw_indexed(frame.cmd, mesh.count, 1, 0, 0, i as u32) };
        }
        Ok(())
    }
}

impl Technique for LightPrepass {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        frame.begin(
            Pass::new("gbuffer").render_pass(&self.gbuffer_pass, &[&self.gbuffer, &self.depth]),
        )?;
        self.gbuffer_pass.begin(frame.cmd, &self.gbuffer_fb);
        self.geometry.bind(frame.cmd, &[]);
        self.draw_scene(frame, &self.geometry)?;
        self.gbuffer_pass.end(frame.cmd);
        frame.end_pass();

        self.light.record(
            frame,
            "lights",
            &[&self.gbuffer],
            &[],
            Some(&self.light_count),
        )?;

        let fb = self.material_fbs.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "light-prepass: no framebuffer for slot {}",
                frame.slot
            ))
        })?;
        let output = frame.output;
        frame.begin(
            Pass::new("material")
                .image(&self.light.target, Access::FragmentShaderRead)
                .render_pass(&self.material_pass, &[output, &self.depth]),
        )?;
        self.material_pass.begin(frame.cmd, fb);
        self.material.bind(frame.cmd, &self.material_sets.sets);
        self.draw_scene(frame, &self.material)?;
        self.material_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "light-prepass",
    section: "16.14",
    description: "light pre-pass: z_eye + normal + power in one RGBA16F target, (16.32) diffuse and luminance-specular sums of deferred's lights into a light buffer, a second geometry pass (depth EQUAL, read-only) applying the materials with the (16.33)-(16.34) chromaticity; time turns the knot",
    params: &[
        ParamSpec {
            name: "lights",
            kind: ParamKind::Int { min: 1, max: 1024 },
            default: "64",
            help: "point lights (deferred's deterministic set)",
        },
        ParamSpec {
            name: "specular",
            kind: ParamKind::Choice(&SPECULARS),
            default: "book",
            help: "L_a weighted by n.l as (16.32), or deferred's Blinn-Phong (equal images for one light)",
        },
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "image",
            help: "the image, the light buffer's L_rgb, or the specular term",
        },
    ],
    msaa: Msaa::No("the G-buffer and the light buffer are single-sampled"),
    features: &[],
    create,
};
