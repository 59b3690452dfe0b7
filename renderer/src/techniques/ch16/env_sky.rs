//! The environment behind `env-refraction` and `water`: 9.10's cube map (sky, sun, a checkered
//! ground) uploaded once, and a full-screen pipeline in the technique's render pass that looks
//! it up along each pixel's world direction (ch16/env-sky.frag: the inverse of the projection
//! times the view's rotation), drawn first with no depth test.
use crate::error::Result;
use crate::scene::Camera;
use crate::technique::{Frame, Setup};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, GraphicsPipelineDesc, ImageDesc, Pipeline, RenderPass, Sampler};
use ash::vk;
use glam::{Mat3, Mat4, Vec4};

/// Texels along each face of the environment.
pub const FACE: u32 = 256;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SkyPush {
    clip_to_world_dir: [f32; 16],
    extent: [f32; 4],
}

pub struct EnvSky {
    pub cube: Texture,
    pipeline: Pipeline,
    sets: DescriptorSets,
    assumed: bool,
}

impl EnvSky {
    /// The cube and the pipeline for subpass 0 of `render_pass`, sampled by `sampler`.
    pub fn new(
        setup: &Setup,
        name: &str,
        render_pass: &RenderPass,
        sampler: &Sampler,
    ) -> Result<EnvSky> {
        let ctx = setup.ctx;
        let cube = Texture::from_texels(
            ctx,
            ImageDesc::new_cube(
                FACE,
                vk::Format::R8G8B8A8_SRGB,
                vk::ImageUsageFlags::SAMPLED,
            ),
            &crate::texture::procedural::environment_cube(FACE),
            &format!("{name}.environment"),
        )?;
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.environment"),
                &["common/fullscreen.vert", "ch16/env-sky.frag"],
            )
            .samples(setup.samples),
            render_pass.raw,
            0,
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.environment.set0"))?;
        pipeline.layout.write_image(
            sets.first()?,
            0,
            0,
            cube.image.view(),
            Some(sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
        Ok(EnvSky {
            cube,
            pipeline,
            sets,
            assumed: false,
        })
    }

    /// Declares the upload the first time (before the frame's first pass begins).
    pub fn assume_uploaded(&mut self, frame: &mut Frame) {
        if !self.assumed {
            frame
                .tracker()
                .assume_image(&self.cube.image, Access::FragmentShaderRead);
            self.assumed = true;
        }
    }

    /// Draws the environment (inside the render pass) as `camera` sees it.
    pub fn draw(&self, frame: &Frame, camera: &Camera, aspect: f32) -> Result<()> {
        let rotation = Mat4::from_mat3(Mat3::from_mat4(camera.view()));
        let push = SkyPush {
            clip_to_world_dir: (camera.projection_vulkan(aspect) * rotation)
                .inverse()
                .to_cols_array(),
            extent: Vec4::new(
                frame.extent.width as f32,
                frame.extent.height as f32,
                0.0,
                0.0,
            )
            .to_array(),
        };
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        self.pipeline.push(frame.cmd, &push)?;
        // SAFETY: inside the render pass; one full-screen triangle, no vertex buffer.
        unsafe { frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0) };
        Ok(())
    }
}
