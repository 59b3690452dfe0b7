//! `watercolor` (19.4, Fig. 19.2): the watercolour layers — diffuse thickness
//! (1 − max(n·h, 0)^50)·(1 − diffuse) (19.3) and unlit thickness (1 − max(n·l, 0))·(1 − ambient)
//! (19.4) with the book's ambient 0.4, diffuse (0, 0, 1) — mixed by (19.5) as
//! 1 − diffuse·unlit·noise, the noise a brush-stroke layer: a tileable noise map
//! ([`noise_map`], Perlin fBm of 18.4, stretched to [0, 1]) stretched by tex·(6.3, 2.0). `variant=soft` is the
//! book's softer-contour variant (diffuse thickness × max(n·v, 0)). The thicknesses are
//! evaluated per fragment (the book's vertex shader interpolates them, which gives the
//! highlight a Gouraud shape on a coarse mesh). Lit regions go white and the blue channel is
//! always 1, as the book's constants imply.
//!
//! The Vulkan code: the kit's mesh pass, a 256² RGBA8 noise texture (mip-mapped on the GPU
//! by a blit chain, sampled with REPEAT) and the variant as a specialization constant.
use super::{npr_scene, PAPER};
use crate::error::Result;
use crate::procedural::noise::Perlin;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{MeshScene, SceneOptions, MESH_PARAMS};
use crate::texture::Texture;
use glam::Vec2;

/// The brush-stroke map: size² texels of 4-octave fBm of the tileable 2D noise (base period 8
/// cells), stretched to fill [0, 1] (its minimum 0, its maximum 1) so the strokes have the
/// full range; it tiles, so the stretched lookup has no seams.
pub fn noise_map(size: u32, seed: i64) -> image::RgbaImage {
    let n = Perlin::new(seed);
    let size = size.clamp(1, 4096);
    let values: Vec<f32> = (0..size * size)
        .map(|i| {
            let p = Vec2::new((i % size) as f32 + 0.5, (i / size) as f32 + 0.5) / size as f32;
            (0..4)
                .map(|o| {
                    let period = 8 << o;
                    n.noise2_tiled(p * period as f32, period) / (1 << o) as f32
                })
                .sum()
        })
        .collect();
    let lo = values.iter().copied().fold(f32::INFINITY, f32::min);
    let hi = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let scale = if hi > lo { 1.0 / (hi - lo) } else { 0.0 };
    image::RgbaImage::from_fn(size, size, |x, y| {
        let v = (values[(y * size + x) as usize] - lo) * scale;
        let g = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        image::Rgba([g, g, g, 255])
    })
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let (mesh, camera, light) = npr_scene(setup)?;
    let p = setup.params;
    let material: [f32; 8] = [
        light.x,
        light.y,
        light.z,
        1.0,
        p.f32("stretch-u"),
        p.f32("stretch-v"),
        0.0,
        0.0,
    ];
    let noise = Texture::from_rgba8(
        setup.ctx,
        &noise_map(256, Perlin::BOOK_SEED),
        false,
        "watercolor.noise",
    )?;
    let opts = SceneOptions {
        specialization: vec![(0, u32::from(p.text("variant") == "soft"))],
        clear: PAPER,
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "watercolor",
        setup,
        (&mesh).into(),
        camera,
        "ch19/watercolor.frag",
        bytemuck::cast_slice(&material),
        Some(noise),
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "watercolor",
    section: "19.4 (Fig. 19.2)",
    description: "watercolour: diffuse and unlit layer thicknesses (19.3)-(19.4) mixed by (19.5) with a stretched brush-stroke noise layer; the book's variant with softer contours",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            name: "variant",
            kind: ParamKind::Choice(&["book", "soft"]),
            default: "book",
            help: "book, or soft: the diffuse layer scaled by max(n.v, 0)",
        },
        super::float("stretch-u", 0.1, 64.0, "6.3", "the noise map's repeat along u (the book's 6.3)"),
        super::float("stretch-v", 0.1, 64.0, "2.0", "the noise map's repeat along v (the book's 2.0)"),
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
