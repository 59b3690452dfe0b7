//! `toon-ramp` (19.2): extended cartoon shading — a 2D toon map looked up at
//! (0.2 + max(n·l, 0), second axis). The book's second axis is the window depth
//! gl_FragCoord.z; `axis=depth` maps the knot's depth range onto it (so the bands fade into
//! the paper toward the back), `axis=highlight` uses the highlight max(n·h, 0)^p, another
//! axis the book suggests. The book gives no map; the built-in one ([`toon_map`]) holds the
//! toon bands of 19.1 at its top row and fades them toward [`FOG`] with the second axis;
//! `--set texture=FILE` loads your own (u across, the second axis down the image).
//!
//! The Vulkan code: the kit's mesh pass, a 256×64 RGBA8 texture sampled LINEAR/CLAMP, the
//! second axis chosen by a specialization constant; the depth range in a uniform block.
use super::{npr_scene, PAPER};
use crate::error::Result;
use crate::lighting::npr::{toon_diffuse, TOON_DIFFUSE};
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{MeshScene, SceneOptions, MESH_PARAMS, TEXTURE_PARAM};
use crate::texture::Texture;
use crate::vk::SamplerDesc;
use ash::vk;
use glam::Vec3;

/// The colour the map fades to at the far end of its second axis.
pub const FOG: Vec3 = Vec3::new(0.96, 0.95, 0.92);
const MAP_W: u32 = 256;
const MAP_H: u32 = 64;

/// The built-in map: at texture coordinates (u, v) ∈ [0, 1]² (v = 0 the top row), the 19.1 band of
/// u − 0.2 on [0, 1.2] stretched across the width, times the book's yellow, mixed toward
/// [`FOG`] by v^1.5.
pub fn toon_map() -> image::RgbaImage {
    image::RgbaImage::from_fn(MAP_W, MAP_H, |x, y| {
        let u = (x as f32 + 0.5) / MAP_W as f32;
        let v = (y as f32 + 0.5) / MAP_H as f32;
        let band = toon_diffuse(u - 0.2);
        let c = (band * TOON_DIFFUSE).lerp(FOG, v.powf(1.5));
        let b = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
        image::Rgba([b(c.x), b(c.y), b(c.z), 255])
    })
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let (mesh, camera, light) = npr_scene(setup)?;
    let p = setup.params;
    // The window depths of the nearest and farthest points of a sphere about the origin (the
    // model turns about it) holding the mesh's bounding sphere.
    let (centre, radius) = mesh.bounding_sphere();
    let radius = centre.length() + radius;
    let proj = camera.projection_vulkan(1.0);
    let eye_dist = (camera.view() * glam::Vec4::W).z;
    let depth = |z: f32| {
        let c = proj * glam::Vec4::new(0.0, 0.0, z, 1.0);
        c.z / c.w
    };
    let (near, far) = (depth(eye_dist + radius), depth(eye_dist - radius));
    let material: [f32; 8] = [
        light.x,
        light.y,
        light.z,
        1.0,
        near,
        far,
        p.f32("spec-power"),
        0.0,
    ];
    let texture = match p.text("texture") {
        "" => Texture::from_rgba8_levels(setup.ctx, &toon_map(), false, false, "toon-ramp.map")?,
        path => Texture::load(setup.ctx, std::path::Path::new(path), false)?,
    };
    let opts = SceneOptions {
        specialization: vec![(0, u32::from(p.text("axis") == "highlight"))],
        clear: PAPER,
        sampler: SamplerDesc {
            filter: vk::Filter::LINEAR,
            mipmap: vk::SamplerMipmapMode::NEAREST,
            address: vk::SamplerAddressMode::CLAMP_TO_EDGE,
            max_anisotropy: 1,
            max_lod_hundredths: Some(0),
        },
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "toon-ramp",
        setup,
        (&mesh).into(),
        camera,
        "ch19/toon-ramp.frag",
        bytemuck::cast_slice(&material),
        Some(texture),
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "toon-ramp",
    section: "19.2",
    description: "extended cartoon shading: a 2D toon map indexed by 0.2 + n.l and the window depth (or the highlight), the bands fading with distance",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            help: "image file used instead of the built-in toon map (u across, the second axis up)",
            ..TEXTURE_PARAM
        },
        ParamSpec {
            name: "axis",
            kind: ParamKind::Choice(&["depth", "highlight"]),
            default: "depth",
            help: "the map's second axis: the window depth (the book's) or the highlight (n.h)^p",
        },
        super::float("spec-power", 1.0, 512.0, "30", "the highlight's exponent for axis=highlight"),
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
