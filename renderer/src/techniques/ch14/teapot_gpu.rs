//! `teapot-gpu` (14.6): the Utah teapot's 32 bicubic patches, and the 4 that weld its lid gap
//! (`curves::teapot::lid_seam_patches`), tessellated by the GPU. The vertex buffer holds only
//! the 576 control points (16 a patch, `PATCH_LIST` with 16 control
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

/// The 36 welded patches' control points, P_ij of patch k at 16k + i + 4j (the TES's order).
pub fn teapot_control_points() -> Result<Vec<[f32; 3]>> {
    let patches = crate::curves::teapot::teapot_patches_welded()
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

/// `teapot`'s camera.
fn camera() -> Camera {
    Camera {
        eye: Vec3::new(6.0, -5.0, 4.0),
        center: Vec3::ZERO,
        up: Vec3::Z,
        fovy_degrees: 45.0,
        near: 1.0,
        far: 30.0,
    }
}

/// The clip-space transform `teapot-gpu` draws with at `time` (what its control shader
/// projects the patch corners by in adaptive mode).
pub fn teapot_gpu_mvp(aspect: f32, time: f32) -> Mat4 {
    let c = camera();
    c.projection_vulkan(aspect) * c.view() * spin(time)
}

/// The outer levels (edges u = 0, v = 0, u = 1, v = 1) teapot.tesc's adaptive mode gives
/// the patch with control points `p` (16, P_ij at i + 4j): each edge's projected length in
/// pixels over `target_px`, clamped to [1, 64]. Inner levels are the larger across each way.
pub fn adaptive_levels(p: &[[f32; 3]], mvp: Mat4, viewport: [f32; 2], target_px: f32) -> [f32; 4] {
    let screen = |i: usize| {
        let c = mvp * Vec3::from(p[i]).extend(1.0);
        let n = c.truncate().truncate() / c.w;
        (n * 0.5 + glam::Vec2::splat(0.5)) * glam::Vec2::from(viewport)
    };
    let level = |a: usize, b: usize| (screen(a).distance(screen(b)) / target_px).clamp(1.0, 64.0);
    [level(0, 12), level(0, 3), level(3, 15), level(12, 15)]
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let points = teapot_control_points()?;
    let indices: Vec<u32> = (0..points.len() as u32).collect();
    let camera = camera();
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
    description: "the Utah teapot's 32 Bezier patches (and 4 welding its lid gap) tessellated by TCS/TES (uniform level, or per edge by screen size), lit as `teapot`",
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

/// One point `teapot-gpu`'s evaluation shader generated: its patch, (u, v), object-space
/// position and unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TeapotPoint {
    pub patch: u32,
    pub uv: [f32; 2],
    pub position: Vec3,
    pub normal: Vec3,
}

/// Every point the teapot's tessellation stages generate at uniform `level`, as its
/// evaluation shader places them (the capturing twin of `teapot.tese`, the same include),
/// with the count of evaluation invocations.
pub fn capture_teapot(ctx: &crate::vk::Context, level: u32) -> Result<(u32, Vec<TeapotPoint>)> {
    use crate::vk::{Buffer, GraphicsPipelineDesc};
    let name = "teapot-gpu.capture";
    if !(1..=64).contains(&level) {
        return Err(Error::Parameter(format!("{name}: level must be 1..=64")));
    }
    let points = teapot_control_points()?;
    let patches = (points.len() / 16) as u32;
    let capacity = 2 * patches * (level + 1) * (level + 1);
    let control = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&points),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.control-points"),
    )?;
    let transform = crate::techniques::kit::Transform {
        mvp: Mat4::IDENTITY,
        mv: Mat4::IDENTITY,
    };
    let desc = GraphicsPipelineDesc::new(
        name,
        &[
            "ch14/patch.vert",
            "ch14/teapot.tesc",
            "ch14/teapot-capture.tese",
        ],
    )
    .vertex(VertexLayout {
        stride: 12,
        attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
    })
    .patches(16)
    .specialize(1, (level as f32).to_bits());
    let bytes = super::capture(
        ctx,
        name,
        desc,
        super::CAPTURE_HEADER + u64::from(capacity) * 48,
        Some(capacity),
        |cmd, pipeline| {
            pipeline.push(cmd, &transform)?;
            // SAFETY: inside the capture's render pass; the buffer outlives its submission.
            unsafe {
                ctx.device()
                    .cmd_bind_vertex_buffers(cmd, 0, &[control.raw()], &[0]);
                ctx.device().cmd_draw(cmd, points.len() as u32, 1, 0, 0);
            }
            Ok(())
        },
    )?;
    let (count, records) = super::appended(&bytes, 48);
    let captured = records
        .iter()
        .map(|c| {
            let v: [f32; 12] = bytemuck::pod_read_unaligned(c);
            TeapotPoint {
                patch: v[3] as u32,
                uv: [v[0], v[1]],
                position: Vec3::new(v[4], v[5], v[6]),
                normal: Vec3::new(v[8], v[9], v[10]),
            }
        })
        .collect();
    Ok((count, captured))
}
