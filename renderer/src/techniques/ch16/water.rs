//! `water` (16.12, fig. 16.30): noise-based water, no FFT, as the book's section describes it.
//! A grid of `grid`² cells is moved up and down in the vertex shader by three octaves of a
//! periodic 3D noise volume drifting with time (`waves` their height); the fragment shader takes
//! the normal from the same noise (plus a finer octave of ripples) and shades by (16.26):
//! C = c_w(θ)(1 − F) + F·c_sky + max(r·l, 0)^k, with the water's colour
//! c_w = c1·cos θ + c2·(1 − cos θ) (the refracted light of the water body: deep blue looking
//! down, green-blue at grazing angles), Schlick's Fresnel term for water, the sky cube along the
//! reflected ray and the sun's glint (`glint` = k). The book gives no constants; these are
//! ashlar's.
//!
//! The Vulkan code: the environment by a full-screen pipeline, then the water mesh; the noise
//! volume (RGBA8, `REPEAT`) is sampled by both the vertex and the fragment stage, so its upload
//! is declared readable by any stage; push constants shared by the two stages (view-projection,
//! time, wave height).
use super::env_sky::EnvSky;
use crate::error::Result;
use crate::mesh::{Mesh, Vertex};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, DepthPass, MeshBuffers};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Buffer, GraphicsPipelineDesc, Image, ImageDesc, Pipeline, Sampler, SamplerDesc,
    VertexLayout,
};
use ash::vk;
use glam::Vec3;

/// The noise volume's side.
const NOISE: u32 = 64;
/// Half the side of the water grid, in world units.
const HALF: f32 = 40.0;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct WaterPush {
    vp: [f32; 16],
    params: [f32; 4],
}

/// The water grid: (n + 1)² vertices over [−HALF, HALF]² at z = 0, two triangles a cell.
pub fn water_grid(n: u32) -> Mesh {
    let mut vertices = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            vertices.push(Vertex {
                pos: [(2.0 * u - 1.0) * HALF, (2.0 * v - 1.0) * HALF, 0.0],
                tex: [u, v],
                normal: [0.0, 0.0, 1.0],
                tangent: [1.0, 0.0, 0.0],
                binormal: [0.0, 1.0, 0.0],
            });
        }
    }
    let mut indices = Vec::with_capacity((6 * n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
            indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
    }
    Mesh {
        name: "water".into(),
        vertices,
        indices,
    }
}

/// The camera over the water, looking towards the sun of 9.10's environment.
pub fn water_camera() -> Camera {
    Camera {
        eye: Vec3::new(-6.0, -3.0, 2.2),
        center: Vec3::new(4.0, 2.0, 0.0),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 200.0,
    }
}

struct Water {
    pass: DepthPass,
    sky: EnvSky,
    water: (Pipeline, DescriptorSets),
    mesh: MeshBuffers,
    camera: Camera,
    aspect: f32,
    waves: f32,
    noise: Texture,
    _sampler: Sampler,
    _uniform: Buffer,
    uploaded: bool,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "water";
    let ctx = setup.ctx;
    let p = setup.params;
    let pass = DepthPass::new(setup, name, [0.0, 0.0, 0.0, 1.0])?;
    let noise = Texture::from_texels(
        ctx,
        ImageDesc::new_3d(
            NOISE,
            NOISE,
            NOISE,
            vk::Format::R8G8B8A8_UNORM,
            vk::ImageUsageFlags::SAMPLED,
        ),
        &crate::texture::procedural::noise_volume(NOISE, 12),
        &format!("{name}.noise"),
    )?;
    let sampler = Sampler::new(ctx, SamplerDesc::default(), &format!("{name}.sampler"))?;
    let sky = EnvSky::new(setup, name, &pass.render_pass, &sampler)?;
    let water = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.surface"),
            &["ch16/water.vert", "ch16/water.frag"],
        )
        .samples(setup.samples)
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE)
        .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let camera = water_camera();
    let sun = Vec3::new(1.0, 0.5, 0.6).normalize();
    let uniform = uniform_buffer(
        ctx,
        &[
            camera.eye.x,
            camera.eye.y,
            camera.eye.z,
            1.0,
            sun.x,
            sun.y,
            sun.z,
            p.f32("glint"),
            0.0,
            0.07,
            0.14,
            1.0,
            0.08,
            0.33,
            0.36,
            1.0,
        ],
        &format!("{name}.uniform"),
    )?;
    let sets = water
        .layout
        .allocate_sets(0, 1, &format!("{name}.surface.set0"))?;
    let ds = sets.first()?;
    water.layout.write_buffer(ds, 0, 0, &uniform)?;
    water.layout.write_image(
        ds,
        0,
        1,
        noise.image.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    water.layout.write_image(
        ds,
        0,
        2,
        sky.cube.image.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    Ok(Box::new(Water {
        pass,
        sky,
        water: (water, sets),
        mesh: MeshBuffers::new(
            ctx,
            &water_grid(p.int("grid") as u32),
            &format!("{name}.grid"),
        )?,
        camera,
        aspect: setup.aspect(),
        waves: p.f32("waves"),
        noise,
        _sampler: sampler,
        _uniform: uniform,
        uploaded: false,
    }))
}

impl Technique for Water {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.sky.assume_uploaded(frame);
        if !self.uploaded {
            // The noise is read by the vertex and the fragment stage.
            frame
                .tracker()
                .assume_image(&self.noise.image, Access::AnyRead);
            self.uploaded = true;
        }
        self.pass.begin(frame, "shade")?;
        let d = frame.ctx.device();
        let view = frame.view(&self.camera);
        let proj = self.camera.projection_vulkan(self.aspect);
        self.sky.draw(frame, &self.camera, self.aspect)?;
        self.water.0.bind(frame.cmd, &self.water.1.sets);
        self.water.0.push(
            frame.cmd,
            &WaterPush {
                vp: (proj * view).to_cols_array(),
                params: [frame.time, self.waves, 0.0, 0.0],
            },
        )?;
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
    name: "water",
    section: "16.12",
    description: "noise-based water (no FFT): vertices and normals from noise octaves, (16.26) water colour, Fresnel, sky reflection and sun glint",
    params: &[
        ParamSpec {
            name: "grid",
            kind: ParamKind::Int { min: 8, max: 1024 },
            default: "192",
            help: "cells along each side of the water grid",
        },
        ParamSpec {
            name: "waves",
            kind: ParamKind::Float { min: 0.0, max: 2.0 },
            default: "0.35",
            help: "height of the noise waves",
        },
        ParamSpec {
            name: "glint",
            kind: ParamKind::Float { min: 1.0, max: 4096.0 },
            default: "400",
            help: "exponent k of the sun's glint",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
