//! `fur` (16.6, figs. 16.11–16.13): the fur torus by shells. The torus is drawn `shells` + 1
//! times in one instanced draw, instance k pushed out along the normal by `length`·k/N with its
//! texture coordinates shifted by `comb`·(k/N)², so the hairs of the shell
//! map (a density texture: each texel a hair with probability `density`, its length in alpha)
//! lean and bend. Each shell keeps the hairs longer than its height (the book's discard below
//! alpha 0.01) and lights them with the book's hair model: the tangent bent by the offset,
//! c·√(1 − (t·l)²)·k_d + (1 − (t·h)²)^35·k_s. The book gives no shell count; 24 by default.
//!
//! The Vulkan code: one pipeline, one `vkCmdDrawIndexed` with N + 1 instances
//! (`gl_InstanceIndex` = the shell), alpha blending with depth writes on, so inner shells
//! drawn first are hidden only where an outer hair covers them; the hair map is an RGBA8 UNORM
//! texture with mipmaps.
use super::float;
use crate::error::Result;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_torus, uniform_buffer, DepthPass, MeshBuffers, Transform};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Blend, Buffer, GraphicsPipelineDesc, Image, Pipeline, Sampler, SamplerDesc,
    VertexLayout,
};
use ash::vk;
use glam::Mat4;

/// Texels of the shell map's side.
pub const SHELL_MAP: u32 = 256;

/// The shell map: a hair in a texel with probability `density`, brown with some variation,
/// its length in alpha (0.4..1); no hair: alpha 0.
pub fn shell_map(size: u32, density: f64, seed: u64) -> image::RgbaImage {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / (1u64 << 53) as f64
    };
    image::RgbaImage::from_fn(size, size, |_, _| {
        let (hair, len, tone) = (next(), next(), next());
        if hair >= density {
            return image::Rgba([0, 0, 0, 0]);
        }
        let k = 0.7 + 0.3 * tone;
        image::Rgba([
            (200.0 * k) as u8,
            (130.0 * k) as u8,
            (70.0 * k) as u8,
            ((0.4 + 0.6 * len) * 255.0) as u8,
        ])
    })
}

struct Fur {
    pass: DepthPass,
    pipeline: Pipeline,
    sets: DescriptorSets,
    mesh: MeshBuffers,
    camera: crate::scene::Camera,
    aspect: f32,
    shells: u32,
    _uniform: Buffer,
    texture: Texture,
    _sampler: Sampler,
    uploaded: bool,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "fur";
    let ctx = setup.ctx;
    let p = setup.params;
    let pass = DepthPass::new(setup, name, [0.08, 0.09, 0.12, 1.0])?;
    let texture = Texture::from_rgba8(
        ctx,
        &shell_map(SHELL_MAP, f64::from(p.f32("density")), 0xF0F),
        false,
        &format!("{name}.shell-map"),
    )?;
    let sampler = Sampler::new(ctx, SamplerDesc::default(), &format!("{name}.sampler"))?;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch16/fur.vert", "ch16/fur.frag"])
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth()
            .blend(vec![Blend::Alpha]),
        pass.render_pass.raw,
        0,
    )?;
    let camera = crate::techniques::kit::torus_camera();
    let light = camera.view() * glam::Vec4::new(4.0, 1.0, 6.0, 1.0);
    let shells = p.int("shells") as u32;
    let comb = [p.f32("comb-u"), p.f32("comb-v")];
    let block = [
        light.x,
        light.y,
        light.z,
        1.0,
        shells as f32,
        p.f32("length"),
        p.f32("kd"),
        p.f32("ks"),
        comb[0],
        comb[1],
        6.0,
        2.0,
    ];
    let uniform = uniform_buffer(ctx, &block, &format!("{name}.uniform"))?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    pipeline
        .layout
        .write_buffer(sets.first()?, 0, 0, &uniform)?;
    pipeline.layout.write_image(
        sets.first()?,
        0,
        1,
        texture.image.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    Ok(Box::new(Fur {
        pass,
        pipeline,
        sets,
        mesh: MeshBuffers::new(ctx, &book_torus(), &format!("{name}.torus"))?,
        camera,
        aspect: setup.aspect(),
        shells,
        _uniform: uniform,
        texture,
        _sampler: sampler,
        uploaded: false,
    }))
}

impl Technique for Fur {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        if !self.uploaded {
            frame
                .tracker()
                .assume_image(&self.texture.image, Access::FragmentShaderRead);
            self.uploaded = true;
        }
        self.pass.begin(frame, "shells")?;
        let d = frame.ctx.device();
        let mv = frame.view(&self.camera) * Mat4::from_rotation_z(0.3 * frame.time);
        let mvp = self.camera.projection_vulkan(self.aspect) * mv;
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        self.pipeline.push(frame.cmd, &Transform { mvp, mv })?;
        self.mesh.bind(d, frame.cmd);
        // SAFETY: inside the render pass; N + 1 instances, the shells from the skin outwards.
        unsafe { d.cmd_draw_indexed(frame.cmd, self.mesh.count, self.shells + 1, 0, 0, 0) };
        self.pass.end(frame);
        Ok(())
    }
    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "fur",
    section: "16.6",
    description: "the fur torus (fig. 16.13): shells in one instanced draw, a hair density map, combing offsets, the book's hair lighting",
    params: &[
        ParamSpec {
            name: "shells",
            kind: ParamKind::Int { min: 1, max: 128 },
            default: "24",
            help: "shells above the skin",
        },
        float("length", 0.0, 0.5, "0.12", "hair length (the outermost shell's offset)"),
        float("density", 0.0, 1.0, "0.45", "probability of a hair in a texel of the shell map"),
        float("comb-u", -0.2, 0.2, "0.03", "texture offset of the tips along u (combing)"),
        float("comb-v", -0.2, 0.2, "0.0", "texture offset of the tips along v"),
        float("kd", 0.0, 4.0, "1.0", "diffuse weight k_d"),
        float("ks", 0.0, 4.0, "0.3", "specular weight k_s"),
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
