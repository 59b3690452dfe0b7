//! `env-refraction` (16.5): an object mirroring and refracting its environment. `mode=reflect`
//! looks the cube map up along reflect(−v, n); `refract` along refract(−v, n, η) with one index
//! (`eta`); `chromatic` refracts each channel by its own index, the book's (0.9, 0.92, 0.94), for
//! dispersion; both mixed with the reflection by the book's Fresnel term f = max(0, v·n)^5 or
//! Schlick's (`fresnel=book|schlick|none`); `embm` reflects the normal perturbed by a
//! tangent-space normal map (environment-mapped bump mapping). The environment is the cube map
//! of 9.10's examples (sky, sun, a checkered ground), seen behind the object.
//!
//! The Vulkan code: one render pass; the environment drawn first by a full-screen pipeline (no
//! depth test) sampling the CUBE view, then the object with depth; the mode and Fresnel term are
//! specialization constants of one fragment shader, the normal map a second sampled image. The
//! refraction directions are checked against Snell's law by the `effects-check` kernel
//! (`--set function=refraction`).
use super::env_sky::EnvSky;
use super::fieldstone_normal_map;
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    book_knot, knot_camera, model_at, uniform_buffer, DepthPass, MeshBuffers,
};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Buffer, GraphicsPipelineDesc, Image, Pipeline, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;

const MODES: [&str; 4] = ["reflect", "refract", "chromatic", "embm"];
const FRESNELS: [&str; 3] = ["book", "schlick", "none"];
const OBJECTS: [&str; 2] = ["sphere", "knot"];

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ObjectPush {
    mvp: [f32; 16],
    model: [f32; 16],
}

struct EnvRefraction {
    pass: DepthPass,
    sky: EnvSky,
    object: (Pipeline, DescriptorSets),
    mesh: MeshBuffers,
    camera: Camera,
    aspect: f32,
    normals: Texture,
    _sampler: Sampler,
    _uniform: Buffer,
    uploaded: bool,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "env-refraction";
    let ctx = setup.ctx;
    let p = setup.params;
    let pass = DepthPass::new(setup, name, [0.0, 0.0, 0.0, 1.0])?;
    let diffuse = crate::texture::procedural::fieldstone(256, 256, 7);
    let normals = Texture::from_rgba8(
        ctx,
        &fieldstone_normal_map(&diffuse, 0.02),
        false,
        &format!("{name}.normal-map"),
    )?;
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )?;
    let sky = EnvSky::new(setup, name, &pass.render_pass, &sampler)?;
    let mode = MODES.iter().position(|m| *m == p.text("mode")).unwrap_or(2) as u32;
    let fresnel = FRESNELS
        .iter()
        .position(|m| *m == p.text("fresnel"))
        .unwrap_or(0) as u32;
    let object = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.object"),
            &["ch16/env.vert", "ch16/env.frag"],
        )
        .samples(setup.samples)
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::BACK)
        .depth()
        .specialize(0, mode)
        .specialize(1, fresnel),
        pass.render_pass.raw,
        0,
    )?;
    let camera = knot_camera();
    let (mesh, repeats) = match p.text("object") {
        "knot" => (book_knot(), 8.0),
        _ => (Mesh::sphere(2.5, 96, 48), 4.0),
    };
    let uniform = uniform_buffer(
        ctx,
        &[
            camera.eye.x,
            camera.eye.y,
            camera.eye.z,
            1.0,
            p.f32("eta"),
            repeats,
            0.0,
            0.0,
        ],
        &format!("{name}.uniform"),
    )?;
    let sets = object
        .layout
        .allocate_sets(0, 1, &format!("{name}.object.set0"))?;
    let ds = sets.first()?;
    object.layout.write_buffer(ds, 0, 0, &uniform)?;
    for (k, img) in [&sky.cube.image, &normals.image].into_iter().enumerate() {
        object.layout.write_image(
            ds,
            0,
            1 + k as u32,
            img.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
    }
    Ok(Box::new(EnvRefraction {
        pass,
        sky,
        object: (object, sets),
        mesh: MeshBuffers::new(ctx, &mesh, &format!("{name}.mesh"))?,
        camera,
        aspect: setup.aspect(),
        normals,
        _sampler: sampler,
        _uniform: uniform,
        uploaded: false,
    }))
}

impl Technique for EnvRefraction {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.sky.assume_uploaded(frame);
        if !self.uploaded {
            frame
                .tracker()
                .assume_image(&self.normals.image, Access::FragmentShaderRead);
            self.uploaded = true;
        }
        self.pass.begin(frame, "shade")?;
        let d = frame.ctx.device();
        let view = frame.view(&self.camera);
        let proj = self.camera.projection_vulkan(self.aspect);
        self.sky.draw(frame, &self.camera, self.aspect)?;
        let model = model_at(frame.time);
        self.object.0.bind(frame.cmd, &self.object.1.sets);
        self.object.0.push(
            frame.cmd,
            &ObjectPush {
                mvp: (proj * view * model).to_cols_array(),
                model: model.to_cols_array(),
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
    name: "env-refraction",
    section: "16.5",
    description: "environment reflection, refraction with one or three indices (dispersion) mixed by a Fresnel term, and EMBM",
    params: &[
        ParamSpec {
            name: "mode",
            kind: ParamKind::Choice(&MODES),
            default: "chromatic",
            help: "reflection, refraction (eta), the book's chromatic refraction, or EMBM",
        },
        ParamSpec {
            name: "fresnel",
            kind: ParamKind::Choice(&FRESNELS),
            default: "book",
            help: "the mix of reflection and refraction: max(0, v.n)^5, Schlick's, or refraction alone",
        },
        ParamSpec {
            name: "eta",
            kind: ParamKind::Float { min: 0.2, max: 5.0 },
            default: "0.75",
            help: "n1/n2 of mode=refract (0.75: air into water)",
        },
        ParamSpec {
            name: "object",
            kind: ParamKind::Choice(&OBJECTS),
            default: "sphere",
            help: "what reflects and refracts",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
