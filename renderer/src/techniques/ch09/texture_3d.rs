//! `texture-3d` (9.10): the knot textured by a 3D texture indexed with the untransformed
//! object-space position, as in the book's `sampler3D` example. The volume is a 64³ RGBA8
//! image (`VK_IMAGE_TYPE_3D`, its default view `VK_IMAGE_VIEW_TYPE_3D`) of periodic value-noise
//! fBm built on the CPU ([`noise_volume`]) and uploaded with one buffer-to-image copy of all
//! 64 slices; sampled trilinearly with `REPEAT`, so `--set scale=` (texture coordinates per
//! object unit) tiles it through the solid without seams. `--set lit=false` shows the texture's
//! colour alone (what the test compares, texel for texel, against the CPU).
//!
//! [`noise_volume`]: crate::texture::procedural::noise_volume
use crate::error::Result;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_knot, knot_camera, mesh_or_obj, Geometry, MeshScene};
use crate::techniques::kit::{SceneOptions, MESH_PARAMS};
use crate::texture::Texture;
use crate::vk::{ImageDesc, SamplerDesc};
use ash::vk;

/// Texels along each edge of the volume.
pub const VOLUME_SIZE: u32 = 64;
/// The volume's seed.
pub const VOLUME_SEED: u32 = 910;
pub const VOLUME_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = mesh_or_obj(setup, book_knot)?;
    let texels = crate::texture::procedural::noise_volume(VOLUME_SIZE, VOLUME_SEED);
    let volume = Texture::from_texels(
        setup.ctx,
        ImageDesc::new_3d(
            VOLUME_SIZE,
            VOLUME_SIZE,
            VOLUME_SIZE,
            VOLUME_FORMAT,
            vk::ImageUsageFlags::SAMPLED,
        ),
        &texels,
        "texture-3d.volume",
    )?;
    let material: [f32; 4] = [
        setup.params.f32("scale"),
        if setup.params.bool("lit") { 1.0 } else { 0.0 },
        0.0,
        0.0,
    ];
    let opts = SceneOptions {
        sampler: SamplerDesc::default()
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .address(vk::SamplerAddressMode::REPEAT),
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "texture-3d",
        setup,
        Geometry {
            vert: "ch09/object-space.vert",
            ..Geometry::from(&mesh)
        },
        knot_camera(),
        "ch09/texture-3d.frag",
        bytemuck::cast_slice(&material),
        Some(volume),
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "texture-3d",
    section: "9.10",
    description:
        "the knot carved from a 64^3 noise volume: a sampler3D indexed by object-space position",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            name: "scale",
            kind: ParamKind::Float {
                min: 0.001,
                max: 100.0,
            },
            default: "0.2",
            help: "3D texture coordinates per object-space unit (the volume repeats)",
        },
        ParamSpec {
            name: "lit",
            kind: ParamKind::Bool,
            default: "true",
            help: "a head-light diffuse term over the texture colour",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
