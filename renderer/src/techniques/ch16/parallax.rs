//! `parallax` (16.7, figs. 16.16–16.22): a relief quad by parallax mapping (16.10), offset
//! limiting (16.11), steep parallax, parallax occlusion mapping or cone step mapping, chosen by
//! `--set method=`. All five work in tangent space on one height field (domes and grooves,
//! [`crate::effects::parallax::HeightField::bumps`]), sampled bilinearly with texelFetch so the
//! CPU twins in [`crate::effects::parallax`] compute the same texture coordinates (the
//! `effects-check` kernel, `--set function=parallax`, checks all five, and the CPU tests check
//! POM and cone stepping against a fine ray march).
//!
//! The Vulkan code: the cone map is precomputed on the GPU in `prepare` by a compute shader
//! (ch16/cone-map.comp, the `cone-map` kernel) into a storage buffer, copied into an
//! R32_SFLOAT image by `vkCmdCopyBufferToImage`, and sampled by the fragment shader; the seams
//! compute write → transfer read → transfer write → fragment read are derived by the tracker.
//! The method is a specialization constant: each is its own pipeline, its own loop.
use crate::effects::parallax::HeightField;
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::compute::{dispatch, storage};
use crate::techniques::kit::{nearest_sampler, uniform_buffer, DepthPass, MeshBuffers, Transform};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Buffer, Context, GraphicsPipelineDesc, Image, ImageDesc, Pass, Pipeline, Sampler,
    VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

pub const METHODS: [&str; 5] = ["parallax", "offset-limited", "steep", "pom", "cone-step"];
const SHOWS: [&str; 2] = ["shaded", "height"];

/// The cone map's compute pass: the height field as a texture, the cones into a buffer.
pub struct ConeMapper {
    pub field: HeightField,
    pub heights: Texture,
    pub cones: Buffer,
    pipeline: Pipeline,
    sets: DescriptorSets,
    _sampler: Sampler,
    assumed: bool,
}

impl ConeMapper {
    pub fn new(ctx: &Context, field: HeightField, name: &str) -> Result<ConeMapper> {
        let heights = super::field_texture(ctx, &field, &format!("{name}.heights"))?;
        let cones = storage(
            ctx,
            &format!("{name}.cones"),
            u64::from(field.w * field.h) * 4,
        )?;
        let pipeline = Pipeline::compute(ctx, &format!("{name}.cone-map"), "ch16/cone-map.comp")?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.cone-map.set0"))?;
        let sampler = nearest_sampler(ctx, name)?;
        pipeline.layout.write_image(
            sets.first()?,
            0,
            0,
            heights.image.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
        pipeline.layout.write_buffer(sets.first()?, 0, 1, &cones)?;
        Ok(ConeMapper {
            field,
            heights,
            cones,
            pipeline,
            sets,
            _sampler: sampler,
            assumed: false,
        })
    }

    /// The pass `cone-map`: one invocation per texel.
    pub fn record(&mut self, frame: &mut Frame) -> Result<()> {
        if !self.assumed {
            frame
                .tracker()
                .assume_image(&self.heights.image, Access::FragmentShaderRead);
            self.assumed = true;
        }
        frame.begin(
            Pass::new("cone-map")
                .image(&self.heights.image, Access::ComputeShaderRead)
                .buffer(&self.cones, Access::ComputeShaderWrite),
        )?;
        let (w, h) = (self.field.w, self.field.h);
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &[w, h],
            [w.div_ceil(8), h.div_ceil(8), 1],
        )?;
        frame.end_pass();
        Ok(())
    }
}

struct Parallax {
    pass: DepthPass,
    pipeline: Pipeline,
    sets: DescriptorSets,
    mesh: MeshBuffers,
    mapper: ConeMapper,
    cone_image: Image,
    camera: Camera,
    aspect: f32,
    _sampler: Sampler,
    _uniform: Buffer,
}

/// The camera over the relief quad.
pub fn parallax_camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, -2.4, 1.5),
        center: Vec3::new(0.0, 0.15, 0.0),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 20.0,
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "parallax";
    let ctx = setup.ctx;
    let p = setup.params;
    let pass = DepthPass::new(setup, name, [0.05, 0.05, 0.08, 1.0])?;
    let (size, cells) = super::RELIEF;
    let mapper = ConeMapper::new(ctx, HeightField::bumps(size, cells), name)?;
    let cone_image = Image::new(
        ctx,
        ImageDesc::new_2d(
            size,
            size,
            vk::Format::R32_SFLOAT,
            vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
        ),
        &format!("{name}.cone-image"),
    )?;
    let method = METHODS
        .iter()
        .position(|m| *m == p.text("method"))
        .unwrap_or(3) as u32;
    let show = SHOWS.iter().position(|m| *m == p.text("show")).unwrap_or(0) as u32;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch16/parallax.vert", "ch16/parallax.frag"])
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth()
            .specialize(0, method)
            .specialize(1, show),
        pass.render_pass.raw,
        0,
    )?;
    let camera = parallax_camera();
    let light = camera.view() * glam::Vec4::new(-3.0, -1.0, 4.0, 1.0);
    let uniform = uniform_buffer(
        ctx,
        &[
            light.x,
            light.y,
            light.z,
            1.0,
            p.f32("scale"),
            p.f32("bias"),
            p.int("steps") as f32,
            2.0,
        ],
        &format!("{name}.uniform"),
    )?;
    let sampler = nearest_sampler(ctx, name)?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let ds = sets.first()?;
    pipeline.layout.write_buffer(ds, 0, 0, &uniform)?;
    for (k, img) in [&mapper.heights.image, &cone_image].into_iter().enumerate() {
        pipeline.layout.write_image(
            ds,
            0,
            1 + k as u32,
            img.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
    }
    let mut quad = Mesh::quad();
    quad.fit_to_sphere(Vec3::ZERO, 2.0f32.sqrt() * 1.6);
    Ok(Box::new(Parallax {
        pass,
        pipeline,
        sets,
        mesh: MeshBuffers::new(ctx, &quad, &format!("{name}.quad"))?,
        mapper,
        cone_image,
        camera,
        aspect: setup.aspect(),
        _sampler: sampler,
        _uniform: uniform,
    }))
}

impl Technique for Parallax {
    fn prepare(&mut self, frame: &mut Frame) -> Result<bool> {
        self.mapper.record(frame)?;
        frame.begin(
            Pass::new("cone-upload")
                .buffer(&self.mapper.cones, Access::TransferRead)
                .image(&self.cone_image, Access::TransferWrite),
        )?;
        let (w, h) = (self.mapper.field.w, self.mapper.field.h);
        let region = vk::BufferImageCopy::default()
            .image_subresource(
                vk::ImageSubresourceLayers::default()
                    .aspect_mask(vk::ImageAspectFlags::COLOR)
                    .layer_count(1),
            )
            .image_extent(vk::Extent3D {
                width: w,
                height: h,
                depth: 1,
            });
        // SAFETY: outside a render pass; the buffer holds w·h floats, the image is w×h R32F in
        // TRANSFER_DST_OPTIMAL after the seam above.
        unsafe {
            frame.ctx.device().cmd_copy_buffer_to_image(
                frame.cmd,
                self.mapper.cones.raw(),
                self.cone_image.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[region],
            )
        };
        frame.end_pass();
        Ok(true)
    }

    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.pass.begin_declared(
            frame,
            Pass::new("shade")
                .image(&self.mapper.heights.image, Access::FragmentShaderRead)
                .image(&self.cone_image, Access::FragmentShaderRead),
        )?;
        let d = frame.ctx.device();
        let mv = frame.view(&self.camera) * Mat4::from_rotation_z(0.3 * frame.time);
        let mvp = self.camera.projection_vulkan(self.aspect) * mv;
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        self.pipeline.push(frame.cmd, &Transform { mvp, mv })?;
        self.mesh.bind(d, frame.cmd);
        self.mesh.draw(d, frame.cmd);
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "parallax",
    section: "16.7",
    description: "a relief quad by parallax, offset-limited, steep, occlusion (POM) or cone step mapping; the cone map by a compute shader",
    params: &[
        ParamSpec {
            name: "method",
            kind: ParamKind::Choice(&METHODS),
            default: "pom",
            help: "(16.10), (16.11), steep parallax, POM or cone step mapping",
        },
        ParamSpec {
            name: "scale",
            kind: ParamKind::Float { min: 0.0, max: 0.3 },
            default: "0.08",
            help: "depth of the relief in texture units",
        },
        ParamSpec {
            name: "bias",
            kind: ParamKind::Float { min: -0.3, max: 0.3 },
            default: "0",
            help: "bias of (16.10)/(16.11)",
        },
        ParamSpec {
            name: "steps",
            kind: ParamKind::Int { min: 1, max: 256 },
            default: "16",
            help: "layers of steep parallax and POM, steps of cone stepping (the book's 10)",
        },
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "shaded",
            help: "the shaded relief, or the height each pixel's ray reached",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
