//! `point-sprites` (9.13): 1000 points uniform in [−5, 5]³ (seeded), drawn as a `POINT_LIST`
//! whose vertex shader writes `gl_PointSize` 15; the fragment shader reads the sprite texture
//! at `gl_PointCoord` and uses its red channel for every channel, alpha included; blending
//! (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) with no depth test, as printed, eye (7, 7, 7).
//!
//! Unsorted (the book's code), the sprites composite in buffer order, which is wrong wherever
//! two overlap; `--set sort=true` follows the book's remark and draws them back to front: each
//! frame the CPU sorts the points by eye-space depth ([`sprite_order`]) and writes the order into
//! that frame slot's index buffer (host-visible; the frame loop has waited for the slot, so no
//! GPU read is in flight), and one indexed draw composites them correctly. Points larger than 1
//! need the device's `largePoints` feature; sizes are clamped to its `pointSizeRange`.
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{model_at, ColorTarget};
use crate::texture::Texture;
use crate::util::SplitMix64;
use crate::vk::{
    Blend, Buffer, BufferDesc, Feature, Framebuffer, GraphicsPipelineDesc, MemoryLocation, Pass,
    Pipeline, RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// The book's example.
pub const SPRITES: usize = 1000;
/// gl_PointSize, pixels.
pub const SPRITE_SIZE: f32 = 15.0;
/// Texels across the sprite texture (one level: sampled bilinearly at ~2:1).
pub const SPRITE_TEXTURE: u32 = 32;
const SEED: u64 = 0x0913_0913;

/// The points: each coordinate randUniform()·10 − 5, from a fixed seed.
pub fn sprite_points() -> Vec<Vec3> {
    let mut rng = SplitMix64::new(SEED);
    (0..SPRITES)
        .map(|_| {
            let (x, y, z) = (
                rng.range(-5.0, 5.0),
                rng.range(-5.0, 5.0),
                rng.range(-5.0, 5.0),
            );
            Vec3::new(x, y, z)
        })
        .collect()
}

/// Eye (7, 7, 7), looking at the centre of the cloud.
pub fn sprite_camera() -> Camera {
    Camera {
        eye: Vec3::splat(7.0),
        center: Vec3::ZERO,
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

/// The cloud turns like the other mesh examples.
pub fn sprite_model(time: f32) -> Mat4 {
    model_at(time)
}

/// Back-to-front order under model-view `mv`: farthest (most negative eye-space z) first;
/// equal depths keep buffer order.
pub fn sprite_order(points: &[Vec3], mv: Mat4) -> Vec<u32> {
    let z: Vec<f32> = points.iter().map(|&p| mv.transform_point3(p).z).collect();
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    order.sort_by(|&a, &b| z[a as usize].total_cmp(&z[b as usize]));
    order
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    // An array: glam's Mat4 is 16-byte aligned and would pad the block to 80 bytes.
    mvp: [f32; 16],
    size: f32,
}

struct PointSprites {
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    pipeline: Pipeline,
    sets: crate::vk::pipeline::DescriptorSets,
    points: Vec<Vec3>,
    vertices: Buffer,
    /// One index buffer per frame slot, rewritten with the frame's order when sorting.
    indices: Vec<Buffer>,
    sort: bool,
    size: f32,
    aspect: f32,
    _texture: (Texture, Sampler),
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "point-sprites";
    let ctx = setup.ctx;
    let color = ColorTarget::new(setup, name)?;
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(name, color.attachments(setup, [0.0, 0.0, 0.0, 1.0], None)),
    )?;
    let framebuffers = color.framebuffers(setup, &render_pass, None, name)?;
    let layout = VertexLayout {
        stride: 12,
        attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
    };
    // No depth test or write: the order of the draw alone decides what shows.
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch09/point-sprite.vert", "ch09/point-sprite.frag"])
            .samples(setup.samples)
            .vertex(layout)
            .topology(vk::PrimitiveTopology::POINT_LIST)
            .cull(vk::CullModeFlags::NONE)
            .blend(vec![Blend::Alpha]),
        render_pass.raw,
        0,
    )?;
    let points = sprite_points();
    let vertices = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&points),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.vertices"),
    )?;
    let identity: Vec<u32> = (0..points.len() as u32).collect();
    let indices = (0..setup.outputs.len().max(1))
        .map(|i| {
            let b = Buffer::new(
                ctx,
                BufferDesc::new(
                    (identity.len() * 4) as u64,
                    vk::BufferUsageFlags::INDEX_BUFFER,
                )
                .location(MemoryLocation::CpuToGpu),
                &format!("{name}.slot{i}.indices"),
            )?;
            b.write(0, bytemuck::cast_slice(&identity))?;
            Ok(b)
        })
        .collect::<Result<Vec<_>>>()?;
    let img = crate::texture::procedural::fire_sprite(SPRITE_TEXTURE);
    let texture = Texture::from_rgba8_levels(ctx, &img, false, false, &format!("{name}.fire"))?;
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default()
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    pipeline.layout.write_image(
        sets.first()?,
        0,
        0,
        texture.image.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    let range = ctx.limits().point_size_range;
    Ok(Box::new(PointSprites {
        render_pass,
        framebuffers,
        color,
        pipeline,
        sets,
        points,
        vertices,
        indices,
        sort: setup.params.bool("sort"),
        size: SPRITE_SIZE.clamp(range[0], range[1]),
        aspect: setup.aspect(),
        _texture: (texture, sampler),
    }))
}

impl Technique for PointSprites {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let camera = sprite_camera();
        let mv = frame.view(&camera) * sprite_model(frame.time);
        let indices = self.indices.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "point-sprites: no index buffer for slot {}",
                frame.slot
            ))
        })?;
        if self.sort {
            indices.write(0, bytemuck::cast_slice(&sprite_order(&self.points, mv)))?;
        }
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "point-sprites: no framebuffer for slot {}",
                frame.slot
            ))
        })?;
        let images = self.color.images(frame.output, None);
        frame.begin(Pass::new("sprites").render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        let push = Push {
            mvp: (camera.projection_vulkan(self.aspect) * mv).to_cols_array(),
            size: self.size,
        };
        self.pipeline.push(frame.cmd, &push)?;
        let d = frame.ctx.device();
        // SAFETY: inside the render pass; the buffers live as long as self.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, self.points.len() as u32, 1, 0, 0, 0);
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "point-sprites",
    section: "9.13",
    description: "1000 seeded points as 15-pixel sprites, texture red as alpha, alpha-blended without depth; sort=true draws back to front",
    params: &[ParamSpec {
        name: "sort",
        kind: ParamKind::Bool,
        default: "false",
        help: "sort the sprites back to front each frame (the book's remark)",
    }],
    msaa: Msaa::Yes,
    features: &[Feature::LargePoints],
    create,
};
