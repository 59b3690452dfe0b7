//! `depth-complexity` (8.1.2): how many front-facing polygons each pixel's projector crosses,
//! shown as a heat map. Pass 1 (`count`) draws a row of eight tori seen almost end-on into an
//! R16_SFLOAT image with blending (ONE, ONE), every fragment writing 1.0 and no depth buffer at
//! all, back faces culled (`--set cull=none` counts back faces too: then a closed mesh always
//! adds an even number); the sum per pixel is the depth complexity (exact to 2048: every
//! device must blend R16_SFLOAT). Pass 2 (`heat`) reads it with `texelFetch` and maps counts
//! to a ramp (0 black … 8+ white); `--set show=count` writes the count itself (capture to EXR
//! to read it). The seam between the passes is a derived colour-attachment → fragment-read
//! barrier. The pipeline statistics' fragment-shader invocations of pass 1 are the sum of the
//! counts over the image.
//!
//! The test draws the same tori with the same matrices through the CPU reference rasterizer
//! (`raster::reference`, Vulkan's coverage rules) and compares its per-pixel coverage.
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{index_buffers, OutputPass};
use crate::vk::sync::Access;
use crate::vk::{
    Attachment, Blend, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass, Pipeline,
    RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// Tori in the row.
pub const COMPLEXITY_OBJECTS: usize = 8;
const COUNT_FORMAT: vk::Format = vk::Format::R16_SFLOAT;

/// The torus of the row (tube 0.5, ring 1.5, a modest tessellation).
pub fn complexity_mesh() -> Mesh {
    Mesh::torus(0.5, 1.5, 32, 16)
}

/// Object `i`'s model matrix at `time`: centres 3 apart along x, each torus stood up and
/// turned by its own angle, the whole row turning slowly about its axis.
pub fn complexity_model(i: usize, time: f32) -> Mat4 {
    let x = 3.0 * i as f32 - 10.5;
    Mat4::from_rotation_x(0.2 * time)
        * Mat4::from_translation(Vec3::new(x, 0.0, 0.0))
        * Mat4::from_rotation_z(0.45 * i as f32 + 0.3)
        * Mat4::from_rotation_x(1.2)
}

/// Looking down the row from beyond its first torus.
pub fn complexity_camera() -> Camera {
    Camera {
        eye: Vec3::new(-26.0, 3.0, 2.0),
        center: Vec3::new(0.0, 0.0, 0.0),
        up: Vec3::Z,
        fovy_degrees: 24.0,
        near: 0.5,
        far: 60.0,
    }
}

struct DepthComplexity {
    counts: Image,
    count_pass: RenderPass,
    count_fb: Framebuffer,
    count: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    heat: OutputPass,
    raw: i32,
    aspect: f32,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "depth-complexity";
    let ctx = setup.ctx;
    let counts = Image::new(
        ctx,
        ImageDesc::new_2d(
            setup.extent.width,
            setup.extent.height,
            COUNT_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        ),
        &format!("{name}.counts"),
    )?;
    // No depth attachment: nothing is hidden, everything is counted.
    let count_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.count"),
            vec![Attachment::color("counts", COUNT_FORMAT, [0.0; 4])
                .before(Access::FragmentShaderRead)],
        ),
    )?;
    let count_fb =
        count_pass.framebuffer(&[counts.view()], setup.extent, &format!("{name}.count.fb"))?;
    let cull = if setup.params.text("cull") == "none" {
        vk::CullModeFlags::NONE
    } else {
        vk::CullModeFlags::BACK
    };
    let count = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.count"),
            &["ch08/count.vert", "ch08/count.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(cull)
        .blend(vec![Blend::Additive]),
        count_pass.raw,
        0,
    )?;
    let mesh = complexity_mesh();
    let (vertices, indices, index_count) =
        index_buffers(ctx, mesh.vertex_bytes(), &mesh.indices, name)?;
    let heat = OutputPass::new(setup, &format!("{name}.heat"), "ch08/heat.frag", &[&counts])?;
    Ok(Box::new(DepthComplexity {
        counts,
        count_pass,
        count_fb,
        count,
        vertices,
        indices,
        index_count,
        heat,
        raw: i32::from(setup.params.text("show") == "count"),
        aspect: setup.aspect(),
    }))
}

impl Technique for DepthComplexity {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        frame.begin(Pass::new("count").render_pass(&self.count_pass, &[&self.counts]))?;
        self.count_pass.begin(frame.cmd, &self.count_fb);
        self.count.bind(frame.cmd, &[]);
        let camera = complexity_camera();
        let vp = camera.projection_vulkan(self.aspect) * frame.view(&camera);
        // SAFETY: inside the render pass; the buffers live as long as self.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
        }
        for i in 0..COMPLEXITY_OBJECTS {
            self.count
                .push(frame.cmd, &(vp * complexity_model(i, frame.time)))?;
            // SAFETY: as above.
            unsafe { d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, 0) };
        }
        self.count_pass.end(frame.cmd);
        frame.end_pass();

        self.heat
            .record(frame, "heat", &[&self.counts], Some(&self.raw))?;
        Ok(())
    }
}

const CULLS: [&str; 2] = ["back", "none"];
const SHOWS: [&str; 2] = ["heat", "count"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "depth-complexity",
    section: "8.1.2",
    description: "per-pixel depth complexity of a row of tori, counted by additive blending without a depth buffer, as a heat map",
    params: &[
        ParamSpec {
            name: "cull",
            kind: ParamKind::Choice(&CULLS),
            default: "back",
            help: "count front faces only (the book's definition), or every face",
        },
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "heat",
            help: "the heat map, or the raw count in every channel (capture to EXR)",
        },
    ],
    msaa: Msaa::No("it counts fragments per pixel; samples would count each pixel several times"),
    features: &[],
    create,
};
