//! The curved-triangle pass of `pn-triangles` and `phong-tessellation` (14.6, Fig. 14.23):
//! triangles curved by the
//! tessellation stages from their corners and normals alone. The draw is a `PATCH_LIST` of 3
//! control points (an indexed mesh drawn as patches); the control shader forwards corners and
//! normals (PN: invocation 0 also computes the ten position and six normal coefficients as
//! `patch out` variables, the per-patch outputs every evaluation invocation reads); the
//! evaluation shader places each point by the cubic (PN) or quadratic (Phong) patch and
//! outputs what common/mesh.vert does, so the kit's mesh pass lights it. The level and Phong's
//! α are specialization constants.
//!
//! Shapes: `triangle` (Fig. 14.23: one triangle whose normals lean outward) and `octahedron`
//! (8 flat faces whose vertex normals point away from the centre: curved into a near-sphere).
//! [`capture_curved`] runs the same evaluation with every point stored, for the check against
//! `curves::pn` (`PnTriangle`, `phong`).
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::technique::{ParamKind, ParamSpec, Setup, Technique};
use crate::techniques::kit::{lit_material, torus_camera, Geometry, MeshScene, SceneOptions};
use crate::vk::{Context, GraphicsPipelineDesc, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec3};

/// Which curved patch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Curved {
    Pn,
    Phong,
}

impl Curved {
    fn files(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Curved::Pn => ("ch14/pn.tesc", "ch14/pn.tese", "ch14/pn-capture.tese"),
            Curved::Phong => (
                "ch14/phong.tesc",
                "ch14/phong.tese",
                "ch14/phong-capture.tese",
            ),
        }
    }
}

pub const CURVED_SHAPES: [&str; 2] = ["triangle", "octahedron"];

fn vertex(p: Vec3, n: Vec3) -> Vertex {
    let t = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let tangent = (t - n * n.dot(t)).normalize();
    Vertex {
        pos: p.to_array(),
        tex: [0.0, 0.0],
        normal: n.to_array(),
        tangent: tangent.to_array(),
        binormal: n.cross(tangent).to_array(),
    }
}

/// The control mesh of a shape: corners and the normals the patches curve towards.
pub fn curved_mesh(shape: &str) -> Result<Mesh> {
    let (vertices, indices) = match shape {
        "triangle" => {
            // An equilateral triangle in z = 0 (counter-clockwise seen from +z), each normal
            // leaning 40° outward from +z.
            let corners: Vec<Vec3> = (0..3)
                .map(|k| {
                    let a = std::f32::consts::FRAC_PI_2 + k as f32 * std::f32::consts::TAU / 3.0;
                    Vec3::new(1.6 * a.cos(), 1.6 * a.sin(), 0.0)
                })
                .collect();
            let lean = 40f32.to_radians();
            let v = corners
                .iter()
                .map(|&c| {
                    let out = c.normalize();
                    vertex(c, (Vec3::Z * lean.cos() + out * lean.sin()).normalize())
                })
                .collect();
            (v, vec![0, 1, 2])
        }
        "octahedron" => {
            let p = [
                Vec3::X,
                Vec3::Y,
                Vec3::NEG_X,
                Vec3::NEG_Y,
                Vec3::Z,
                Vec3::NEG_Z,
            ];
            let v = p.iter().map(|&q| vertex(q * 1.2, q)).collect();
            // Upper faces (x, y, z) counter-clockwise from outside, then the lower ones.
            let mut i = Vec::new();
            for k in 0..4u32 {
                let (a, b) = (k, (k + 1) % 4);
                i.extend([a, b, 4]);
                i.extend([b, a, 5]);
            }
            (v, i)
        }
        other => {
            return Err(Error::Parameter(format!(
                "unknown shape '{other}' (expected {})",
                CURVED_SHAPES.join(", ")
            )))
        }
    };
    Ok(Mesh {
        name: shape.to_string(),
        vertices,
        indices,
    })
}

fn model(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.4 * time) * Mat4::from_rotation_x(-0.5)
}

pub(super) fn create(
    setup: &Setup,
    name: &'static str,
    kind: Curved,
) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let mesh = curved_mesh(p.text("shape"))?;
    let camera = torus_camera();
    let material = lit_material(
        &camera,
        Vec3::new(2.0, 5.0, 6.0),
        [0.12, 0.8, 0.45, 40.0],
        [0.35, 0.65, 0.9],
        [0.9, 0.45, 0.2],
    );
    let (tesc, tese, _) = kind.files();
    let alpha = if kind == Curved::Phong {
        p.f32("alpha")
    } else {
        1.0
    };
    let opts = SceneOptions {
        cull: vk::CullModeFlags::NONE,
        model,
        tessellation: Some((tesc, tese, 3)),
        specialization: vec![(1, (p.int("level") as f32).to_bits()), (2, alpha.to_bits())],
        ..SceneOptions::default()
    };
    let geometry = Geometry {
        vert: "ch14/tri-patch.vert",
        ..Geometry::from(&mesh)
    };
    Ok(Box::new(MeshScene::with_options(
        name,
        setup,
        geometry,
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        opts,
    )?))
}

/// One generated point: its patch (triangle index), (u, v, w), position and normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvedPoint {
    pub triangle: u32,
    pub uvw: [f32; 3],
    pub position: Vec3,
    pub normal: Vec3,
}

/// Every point the evaluation shader of `kind` generates on `mesh` at `level` (and Phong's
/// `alpha`), in object space, read back from the storage buffer it appends to, with the
/// count of evaluation invocations.
pub fn capture_curved(
    ctx: &Context,
    kind: Curved,
    mesh: &Mesh,
    level: u32,
    alpha: f32,
) -> Result<(u32, Vec<CurvedPoint>)> {
    let name = "curved-triangles.capture";
    let (tesc, _, capture) = kind.files();
    let triangles = (mesh.indices.len() / 3) as u64;
    let per = u64::from(level + 1) * u64::from(level + 2);
    let capacity = u32::try_from(2 * triangles * per)
        .map_err(|_| Error::Parameter(format!("{name}: too many points")))?;
    let (vertices, indices, index_count) = super::mesh_buffers(ctx, mesh, name)?;
    let desc = GraphicsPipelineDesc::new(name, &["ch14/tri-patch.vert", tesc, capture])
        .vertex(VertexLayout::mesh())
        .patches(3)
        .specialize(1, (level as f32).to_bits())
        .specialize(2, alpha.to_bits());
    let bytes = super::capture(
        ctx,
        name,
        desc,
        super::CAPTURE_HEADER + u64::from(capacity) * 48,
        Some(capacity),
        |cmd, _| {
            // SAFETY: inside the capture's render pass; the buffers outlive its submission.
            unsafe {
                let d = ctx.device();
                d.cmd_bind_vertex_buffers(cmd, 0, &[vertices.raw()], &[0]);
                d.cmd_bind_index_buffer(cmd, indices.raw(), 0, vk::IndexType::UINT32);
                d.cmd_draw_indexed(cmd, index_count, 1, 0, 0, 0);
            }
            Ok(())
        },
    )?;
    let (count, records) = super::appended(&bytes, 48);
    let points = records
        .iter()
        .map(|c| {
            let v: [f32; 12] = bytemuck::pod_read_unaligned(c);
            CurvedPoint {
                triangle: v[3] as u32,
                uvw: [v[0], v[1], v[2]],
                position: Vec3::new(v[4], v[5], v[6]),
                normal: Vec3::new(v[8], v[9], v[10]),
            }
        })
        .collect();
    Ok((count, points))
}

pub(super) const LEVEL: ParamSpec = ParamSpec {
    name: "level",
    kind: ParamKind::Int { min: 1, max: 64 },
    default: "5",
    help: "inner and outer tessellation levels (Fig. 14.23: 5)",
};

pub(super) const SHAPE: ParamSpec = ParamSpec {
    name: "shape",
    kind: ParamKind::Choice(&CURVED_SHAPES),
    default: "octahedron",
    help: "control mesh: one triangle with outward-leaning normals, or an octahedron with radial normals",
};
