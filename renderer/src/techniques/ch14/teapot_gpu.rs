//! `teapot-gpu` (14.6): the Utah teapot's 32 bicubic patches tessellated by the GPU. The
//! vertex buffer holds only the 512 control points (16 a patch, `PATCH_LIST` with 16 control
//! points); the control shader sets the levels (one level everywhere, or per edge from its
//! projected length: `--set adaptive=true`, `target-px`), the evaluation shader evaluates
//! position and normal on the patch. Camera, light, material and motion are `teapot`'s (11.3.3,
//! the same patches tessellated on the CPU), so the two render the same image and
//! `ashlar bench teapot teapot-gpu` compares CPU-built meshes with GPU tessellation.
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{lit_material, Geometry, MeshScene, SceneOptions};
use crate::vk::{Feature, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec3};

/// `teapot`'s motion, camera and material (ch11/teapot.rs), repeated so the images agree.
fn spin(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.5 * time) * Mat4::from_translation(Vec3::new(-0.2, 0.0, -1.4))
}

/// `teapot`'s (k_a, k_d, k_s, p) (chapter 11's SHINY; chapters do not import each other).
const SHINY: [f32; 4] = [0.12, 0.8, 0.45, 48.0];

/// The 32 patches' control points, P_ij of patch k at 16k + i + 4j (the TES's order).
pub fn teapot_control_points() -> Result<Vec<[f32; 3]>> {
    let patches = crate::curves::teapot::teapot_patches()
        .map_err(|e| Error::Model(format!("teapot-gpu: {e}")))?;
    let mut out = Vec::with_capacity(patches.len() * 16);
    for p in &patches {
        let c = p.control_points();
        for j in 0..4 {
            for i in 0..4 {
                let q = c
                    .get(i)
                    .and_then(|r| r.get(j))
                    .ok_or_else(|| Error::Model("teapot-gpu: a patch is not bicubic".into()))?;
                out.push([q.x as f32, q.y as f32, q.z as f32]);
            }
        }
    }
    Ok(out)
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let points = teapot_control_points()?;
    let indices: Vec<u32> = (0..points.len() as u32).collect();
    let camera = Camera {
        eye: Vec3::new(6.0, -5.0, 4.0),
        center: Vec3::ZERO,
        up: Vec3::Z,
        fovy_degrees: 45.0,
        near: 1.0,
        far: 30.0,
    };
    let material = lit_material(
        &camera,
        Vec3::new(4.0, -8.0, 10.0),
        SHINY,
        [0.8, 0.75, 0.65],
        [0.35, 0.2, 0.15],
    );
    let geometry = Geometry {
        label: "teapot control points",
        vertices: bytemuck::cast_slice(&points),
        indices: &indices,
        layout: VertexLayout {
            stride: 12,
            attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
        },
        vert: "ch14/patch.vert",
    };
    let level = p.int("level") as f32;
    let opts = SceneOptions {
        cull: vk::CullModeFlags::NONE,
        model: spin,
        tessellation: Some(("ch14/teapot.tesc", "ch14/teapot.tese", 16)),
        specialization: vec![
            (1, level.to_bits()),
            (2, u32::from(p.bool("adaptive"))),
            (3, p.f32("target-px").to_bits()),
            (4, (setup.extent.width as f32).to_bits()),
            (5, (setup.extent.height as f32).to_bits()),
        ],
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "teapot-gpu",
        setup,
        geometry,
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "teapot-gpu",
    section: "14.6",
    description: "the Utah teapot's 32 Bezier patches tessellated by TCS/TES (uniform level, or per edge by screen size), lit as `teapot`",
    params: &[
        ParamSpec {
            name: "level",
            kind: ParamKind::Int { min: 1, max: 64 },
            default: "12",
            help: "tessellation level of every edge (teapot's level: segments per patch side)",
        },
        ParamSpec {
            name: "adaptive",
            kind: ParamKind::Bool,
            default: "false",
            help: "levels per edge from the edge's projected length (target-px pixels a segment)",
        },
        ParamSpec {
            name: "target-px",
            kind: ParamKind::Float {
                min: 1.0,
                max: 256.0,
            },
            default: "12",
            help: "with adaptive: on-screen pixels per segment",
        },
    ],
    msaa: Msaa::Yes,
    features: &[Feature::TessellationShader],
    create,
};
