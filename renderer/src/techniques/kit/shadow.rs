//! Shadow maps: a pass from a light into a sampled depth image — and, for a reflective shadow
//! map (16.16), colour targets beside it (world normal, flux) — over the kit's scene objects,
//! with an orthographic directional light. common/shadow.glsl holds the lookup: percentage-
//! closer filtering of (2r+1)² texels compared by hand (texelFetch), so any depth format that
//! can be sampled works and the compare is visible in the shader.
use super::gbuffer::SceneObject;
use super::mesh_pass::Transform;
use crate::error::Result;
use crate::math::projection;
use crate::technique::{Frame, Setup};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Blend, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass, Pipeline,
    RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

pub const SHADOW_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// An orthographic light: world → light view (the book's lookAt) → Vulkan clip (depth 0..1,
/// y down), so texture coordinate (ndc.xy + 1)/2 is the texel the pass rendered.
#[derive(Clone, Copy, Debug)]
pub struct LightView {
    pub view: Mat4,
    pub proj: Mat4,
    /// Unit vector from the scene towards the light.
    pub to_light: Vec3,
    /// Half the side of the square the map covers, across the beam.
    pub half_extent: f32,
}

impl LightView {
    /// A directional light shining along −`to_light` over the square of half side
    /// `half_extent` centred on `center`, its near plane `distance` before the centre and its
    /// far plane as far behind.
    pub fn directional(
        to_light: Vec3,
        center: Vec3,
        half_extent: f32,
        distance: f32,
    ) -> Result<Self> {
        let to_light = to_light.normalize();
        let up = if to_light.y.abs() > 0.99 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let bad = || crate::error::Error::Parameter("shadow map: a degenerate light".into());
        let view = projection::look_at(center + to_light * distance, center, up).ok_or_else(bad)?;
        let proj = projection::vulkan::ortho(
            -half_extent,
            half_extent,
            -half_extent,
            half_extent,
            0.0,
            2.0 * distance,
        )
        .ok_or_else(bad)?;
        Ok(LightView {
            view,
            proj,
            to_light,
            half_extent,
        })
    }

    pub fn view_proj(&self) -> Mat4 {
        self.proj * self.view
    }

    /// The area across the beam one texel of a `size`² map covers.
    pub fn texel_area(&self, size: u32) -> f32 {
        let t = 2.0 * self.half_extent / size as f32;
        t * t
    }
}

/// A shadow map's pass: its square size, its shaders (the vertex stage gets
/// mvp = light view-projection · model and mv = model, i.e. world space), the formats of the
/// colour targets the fragment stage writes (none for plain depth), and how its images are
/// last read in a frame (the state the next frame's pass finds them in).
pub struct ShadowDesc<'a> {
    pub name: &'a str,
    pub size: u32,
    pub vert: &'a str,
    pub frag: &'a str,
    pub color_formats: &'a [vk::Format],
    /// How the colour targets are last read in a frame.
    pub read_as: Access,
    /// How the depth is last read in a frame.
    pub depth_read_as: Access,
}

pub struct ShadowMap {
    pub depth: Image,
    pub targets: Vec<Image>,
    pub size: u32,
    render_pass: RenderPass,
    framebuffer: Framebuffer,
    pipeline: Pipeline,
    sets: Option<DescriptorSets>,
}

impl ShadowMap {
    pub fn new(setup: &Setup, desc: &ShadowDesc) -> Result<ShadowMap> {
        let ctx = setup.ctx;
        let name = desc.name;
        let n = desc.size;
        let sampled = vk::ImageUsageFlags::SAMPLED;
        let depth = Image::new(
            ctx,
            ImageDesc::new_2d(
                n,
                n,
                SHADOW_FORMAT,
                vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | sampled,
            ),
            &format!("{name}.depth"),
        )?;
        let targets = desc
            .color_formats
            .iter()
            .enumerate()
            .map(|(i, &f)| {
                Image::new(
                    ctx,
                    ImageDesc::new_2d(n, n, f, vk::ImageUsageFlags::COLOR_ATTACHMENT | sampled),
                    &format!("{name}.target{i}"),
                )
            })
            .collect::<Result<Vec<_>>>()?;
        const NAMES: [&str; 4] = ["target0", "target1", "target2", "target3"];
        let mut attachments: Vec<Attachment> = desc
            .color_formats
            .iter()
            .zip(NAMES)
            .map(|(&f, an)| Attachment::color(an, f, [0.0; 4]).before(desc.read_as))
            .collect();
        attachments.push(
            Attachment::depth("depth", SHADOW_FORMAT)
                .store(vk::AttachmentStoreOp::STORE)
                .before(desc.depth_read_as),
        );
        let render_pass = RenderPass::new(ctx, RenderPassDesc::single(name, attachments))?;
        let mut views: Vec<vk::ImageView> = targets.iter().map(|t| t.view()).collect();
        views.push(depth.view());
        let framebuffer = render_pass.framebuffer(
            &views,
            vk::Extent2D {
                width: n,
                height: n,
            },
            &format!("{name}.fb"),
        )?;
        // No culling: the map sees the scene's back faces where the camera sees front ones.
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(name, &[desc.vert, desc.frag])
                .vertex(VertexLayout::mesh())
                .cull(vk::CullModeFlags::NONE)
                .depth()
                .blend(vec![Blend::Opaque; desc.color_formats.len()]),
            render_pass.raw,
            0,
        )?;
        let sets = if !pipeline.layout.set_layouts.is_empty() {
            Some(
                pipeline
                    .layout
                    .allocate_sets(0, 1, &format!("{name}.set0"))?,
            )
        } else {
            None
        };
        Ok(ShadowMap {
            depth,
            targets,
            size: n,
            render_pass,
            framebuffer,
            pipeline,
            sets,
        })
    }

    /// Binds `buffer` at set 0 `binding` of the map's shaders (a material block).
    pub fn bind_buffer(&self, binding: u32, buffer: &crate::vk::Buffer) -> Result<()> {
        match &self.sets {
            Some(s) => self
                .pipeline
                .layout
                .write_buffer(s.first()?, 0, binding, buffer),
            None => Err(crate::error::Error::Pipeline(
                "shadow map: its shaders declare no descriptor set".into(),
            )),
        }
    }

    /// The pass `pass`: every object seen from `light`, firstInstance = its material.
    pub fn record(
        &self,
        frame: &mut Frame,
        pass: &str,
        objects: &[SceneObject],
        light: &LightView,
    ) -> Result<()> {
        let d = frame.ctx.device();
        let mut images: Vec<&Image> = self.targets.iter().collect();
        images.push(&self.depth);
        frame.begin(Pass::new(pass).render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, &self.framebuffer);
        let sets = self.sets.as_ref().map_or(&[][..], |s| &s.sets[..]);
        self.pipeline.bind(frame.cmd, sets);
        let vp = light.view_proj();
        for o in objects {
            let model = (o.model)(frame.time);
            self.pipeline.push(
                frame.cmd,
                &Transform {
                    mvp: vp * model,
                    mv: model,
                },
            )?;
            o.mesh.bind(d, frame.cmd);
            // SAFETY: inside the render pass with the pipeline and this mesh bound.
            unsafe { d.cmd_draw_indexed(frame.cmd, o.mesh.count, 1, 0, 0, o.material) };
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}
