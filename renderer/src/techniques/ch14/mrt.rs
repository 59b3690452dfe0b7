//! `mrt` (14.4): multiple render targets. One render pass whose single subpass has two colour
//! attachments and a depth attachment; the fragment shader writes location 0 (the lit colour,
//! RGBA8) and location 1 (the eye-space normal, RGBA16F) in one draw, Vulkan's counterpart of
//! an FBO with two colour textures and `glDrawBuffers(2, …)`. A second render pass shows both
//! targets side by side (left: colour, right: normals), sampling them with `texelFetch`; the
//! seam between the passes (colour-attachment write → fragment-shader read, and the way back
//! next frame) is a barrier the tracker derives from what each pass declares.
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    book_torus, knot_camera, model_at, OutputPass, Transform, DEPTH_FORMAT,
};
use crate::vk::sync::Access;
use crate::vk::{
    Attachment, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass, Pipeline,
    RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::Vec3;

/// The eye-space direction towards the light of ch14/mrt.frag (normalized).
pub fn mrt_light() -> Vec3 {
    Vec3::new(0.3, 0.5, 1.0).normalize()
}
/// Base colour and (ka, kd) of ch14/mrt.frag.
pub const MRT_BASE: [f32; 3] = [0.9, 0.55, 0.1];
pub const MRT_KA_KD: [f32; 2] = [0.15, 0.85];

const SHADED_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
const NORMAL_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

struct Mrt {
    targets: [Image; 2],
    depth: Image,
    scene_pass: RenderPass,
    scene_fb: Framebuffer,
    pipeline: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    show: OutputPass,
    aspect: f32,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "mrt";
    let ctx = setup.ctx;
    let (w, h) = (setup.extent.width / 2, setup.extent.height);
    if w == 0 {
        return Err(Error::Parameter(
            "mrt: the output must be at least 2 pixels wide (two targets side by side)".into(),
        ));
    }
    let target = |format, label: &str| {
        Image::new(
            ctx,
            ImageDesc::new_2d(
                w,
                h,
                format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
            ),
            &format!("{name}.{label}"),
        )
    };
    let targets = [
        target(SHADED_FORMAT, "shaded")?,
        target(NORMAL_FORMAT, "normal")?,
    ];
    let depth = Image::new(
        ctx,
        ImageDesc::new_2d(
            w,
            h,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
        ),
        &format!("{name}.depth"),
    )?;
    // Between frames both targets are in the state the show pass left them: sampled.
    let scene_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.scene"),
            vec![
                Attachment::color("shaded", SHADED_FORMAT, [0.05, 0.05, 0.07, 1.0])
                    .before(Access::FragmentShaderRead),
                Attachment::color("normal", NORMAL_FORMAT, [0.0; 4])
                    .before(Access::FragmentShaderRead),
                Attachment::depth("depth", DEPTH_FORMAT).before(Access::DepthAttachmentWrite),
            ],
        ),
    )?;
    let scene_fb = scene_pass.framebuffer(
        &[targets[0].view(), targets[1].view(), depth.view()],
        vk::Extent2D {
            width: w,
            height: h,
        },
        &format!("{name}.scene.fb"),
    )?;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["common/mesh.vert", "ch14/mrt.frag"])
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .blend(vec![crate::vk::Blend::Opaque, crate::vk::Blend::Opaque])
            .depth(),
        scene_pass.raw,
        0,
    )?;
    let mesh = book_torus();
    let (vertices, indices, index_count) = super::mesh_buffers(ctx, &mesh, name)?;
    let show = OutputPass::new(
        setup,
        &format!("{name}.show"),
        "ch14/mrt-show.frag",
        &[&targets[0], &targets[1]],
    )?;
    Ok(Box::new(Mrt {
        targets,
        depth,
        scene_pass,
        scene_fb,
        pipeline,
        vertices,
        indices,
        index_count,
        show,
        aspect: w as f32 / h as f32,
    }))
}

impl Technique for Mrt {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let [shaded, normal] = &self.targets;
        frame.begin(
            Pass::new("targets").render_pass(&self.scene_pass, &[shaded, normal, &self.depth]),
        )?;
        self.scene_pass.begin(frame.cmd, &self.scene_fb);
        // Farther than the torus's own camera (9.8): each target is half the output wide.
        let camera = knot_camera();
        let mv = frame.view(&camera) * model_at(frame.time);
        let transform = Transform {
            mvp: camera.projection_vulkan(self.aspect) * mv,
            mv,
        };
        self.pipeline.bind(frame.cmd, &[]);
        self.pipeline.push(frame.cmd, &transform)?;
        // SAFETY: inside the render pass; the buffers live as long as self.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, 0);
        }
        self.scene_pass.end(frame.cmd);
        frame.end_pass();

        self.show
            .record(frame, "show", &[shaded, normal], None::<&u32>)?;
        Ok(())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "mrt",
    section: "14.4",
    description: "two colour targets and depth written by one draw (lit colour, eye-space normals), shown side by side",
    params: &[],
    msaa: Msaa::No("its two render targets are single-sampled and shown texel for texel"),
    features: &[],
    create,
};
