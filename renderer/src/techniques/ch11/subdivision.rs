//! - `subdivision` (11.7.2): a cube refined by Catmull–Clark `level` times, shaded, with the
//!   refined mesh's edges and the original cage drawn over it as a `LINE_LIST` overlay in the
//!   same render pass (depth test `LESS_OR_EQUAL`, no depth writes; the surface carries a
//!   depth bias so its own edges pass).
use super::SHINY;
use crate::curves::subdivision::{self, PolyMesh};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{lit_material, LineVertex, MeshScene, SceneOptions};
use glam::{Mat4, Vec3};

/// The cube refined `level` times by Catmull–Clark, as drawn by `subdivision`.
pub fn subdivided_cube(level: u32) -> Result<(PolyMesh, Mesh)> {
    let refined = subdivision::subdivide(&PolyMesh::cube(), level)
        .map_err(|e| Error::Model(format!("subdivision: {e}")))?;
    let mesh = subdivision::to_mesh(&refined, "catmull-clark cube", true)
        .map_err(|e| Error::Model(format!("subdivision: {e}")))?;
    Ok((refined, mesh))
}

fn edge_lines(mesh: &PolyMesh, color: [f32; 3], out: &mut Vec<LineVertex>) {
    let p = mesh.positions();
    for [a, b] in subdivision::wireframe_edges(mesh) {
        for i in [a, b] {
            out.push(LineVertex {
                pos: p[i as usize].as_vec3().to_array(),
                color,
            });
        }
    }
}

/// The cube turns slowly about z and x so its corners come into view.
fn turn(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.4 * time + 0.5) * Mat4::from_rotation_x(0.25 * time + 0.3)
}

fn create_subdivision(setup: &Setup) -> Result<Box<dyn Technique>> {
    let level = u32::try_from(setup.params.int("level"))
        .ok()
        .filter(|l| *l <= 4)
        .ok_or_else(|| Error::Parameter("subdivision: level must be 0..=4".into()))?;
    let (refined, mesh) = subdivided_cube(level)?;
    let mut overlay = Vec::new();
    if setup.params.bool("wireframe") {
        edge_lines(&refined, [0.05, 0.05, 0.08], &mut overlay);
    }
    if setup.params.bool("cage") {
        edge_lines(&PolyMesh::cube(), [1.0, 0.6, 0.1], &mut overlay);
    }
    let camera = Camera::book(1.35, 0.2, 10.0);
    let material = lit_material(
        &camera,
        Vec3::new(2.0, 1.0, 3.0),
        SHINY,
        [0.45, 0.6, 0.85],
        [0.3; 3],
    );
    Ok(Box::new(MeshScene::with_options(
        "subdivision",
        setup,
        (&mesh).into(),
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        SceneOptions {
            model: turn,
            overlay,
            depth_bias: Some((1.0, 1.0)),
            ..SceneOptions::default()
        },
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "subdivision",
    section: "11.7.2",
    description: "a cube refined by Catmull-Clark subdivision, shaded, with its edges and the original cage overlaid; time turns it",
    params: &[
        ParamSpec {
            name: "level",
            kind: ParamKind::Int { min: 0, max: 4 },
            default: "2",
            help: "subdivision steps",
        },
        ParamSpec {
            name: "wireframe",
            kind: ParamKind::Bool,
            default: "true",
            help: "draw the refined mesh's edges",
        },
        ParamSpec {
            name: "cage",
            kind: ParamKind::Bool,
            default: "true",
            help: "draw the original cube's edges",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_subdivision,
};
