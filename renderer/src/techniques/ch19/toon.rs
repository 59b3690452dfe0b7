//! `toon` (19.1, Fig. 19.1): cartoon shading — max(n·l, 0) quantised to the book's 0.2, 0.5,
//! 0.8, 1 and the highlight max(n·h, 0)^50 to 0 or 1, times the book's yellow and white.
//! `quantise=branches` is the book's if-chain; `quantise=ramp` the book's alternative, a 1D
//! lookup texture (256 texels from [`crate::lighting::npr::toon_diffuse`], nearest
//! filtering, clamped), which agrees but for the pixels whose n·l falls in the texel that
//! holds a step.
//!
//! The Vulkan code: the kit's mesh pass with a specialization constant choosing the
//! quantisation (one pipeline per choice, no branch on a uniform), and a 256×1 RGBA8 texture
//! uploaded through a staging buffer and sampled with a NEAREST/CLAMP sampler.
use super::{float, npr_scene, PAPER};
use crate::error::Result;
use crate::lighting::npr::{toon_diffuse, TOON_DIFFUSE, TOON_SPECULAR};
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{MeshScene, SceneOptions, MESH_PARAMS};
use crate::texture::Texture;
use crate::vk::SamplerDesc;
use ash::vk;

/// The 1D ramp: texel i holds toon_diffuse((i + 0.5)/256).
pub fn toon_ramp_1d() -> image::RgbaImage {
    image::RgbaImage::from_fn(256, 1, |x, _| {
        let q = (toon_diffuse((x as f32 + 0.5) / 256.0) * 255.0).round() as u8;
        image::Rgba([q, q, q, 255])
    })
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let (mesh, camera, light) = npr_scene(setup)?;
    let p = setup.params;
    let quantise = u32::from(p.text("quantise") == "ramp");
    let material: [f32; 12] = [
        light.x,
        light.y,
        light.z,
        1.0,
        TOON_DIFFUSE.x,
        TOON_DIFFUSE.y,
        TOON_DIFFUSE.z,
        1.0,
        TOON_SPECULAR.x,
        TOON_SPECULAR.y,
        TOON_SPECULAR.z,
        p.f32("spec-power"),
    ];
    let ramp = Texture::from_rgba8_levels(setup.ctx, &toon_ramp_1d(), false, false, "toon.ramp")?;
    let opts = SceneOptions {
        specialization: vec![(0, quantise)],
        clear: PAPER,
        sampler: SamplerDesc {
            filter: vk::Filter::NEAREST,
            mipmap: vk::SamplerMipmapMode::NEAREST,
            address: vk::SamplerAddressMode::CLAMP_TO_EDGE,
            max_anisotropy: 1,
            max_lod_hundredths: None,
        },
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "toon",
        setup,
        (&mesh).into(),
        camera,
        "ch19/toon.frag",
        bytemuck::cast_slice(&material),
        Some(ramp),
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "toon",
    section: "19.1 (Fig. 19.1)",
    description: "cartoon shading: diffuse quantised to 0.2/0.5/0.8/1 and the highlight to 0/1 (the book's yellow and white), by branches or a 1D ramp texture",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            name: "quantise",
            kind: ParamKind::Choice(&["branches", "ramp"]),
            default: "branches",
            help: "the book's if-chain or its 1D lookup texture",
        },
        float("spec-power", 1.0, 512.0, "50", "the highlight's exponent (the book's 50)"),
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
