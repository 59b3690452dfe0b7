//! `gs-passthrough` (14.2): the smallest geometry shader, between the kit's mesh vertex shader
//! and its Blinn-Phong fragment shader: triangles in, a 3-vertex `triangle_strip` out, every
//! attribute re-emitted. It changes no pixel (`--set geometry=false` leaves the stage out, a
//! test compares the two), so the bench shows what the stage itself costs, and the pipeline
//! statistics count one invocation and one primitive out per triangle.
use crate::error::Result;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_torus, lit_material, torus_camera};
use crate::techniques::kit::{mesh_or_obj, Geometry, MeshScene, SceneOptions, MESH_PARAMS};
use crate::vk::Feature;
use glam::Vec3;

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = mesh_or_obj(setup, book_torus)?;
    let camera = torus_camera();
    let material = lit_material(
        &camera,
        Vec3::new(2.0, 5.0, 6.0),
        [0.15, 0.85, 0.35, 40.0],
        [0.3, 0.6, 0.9],
        [0.9, 0.5, 0.2],
    );
    let opts = SceneOptions {
        geometry: setup
            .params
            .bool("geometry")
            .then_some("ch14/passthrough.geom"),
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "gs-passthrough",
        setup,
        Geometry::from(&mesh),
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "gs-passthrough",
    section: "14.2",
    description: "the torus through a pass-through geometry shader (triangles in, 3-vertex strips out); geometry=false leaves the stage out",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            name: "geometry",
            kind: ParamKind::Bool,
            default: "true",
            help: "insert the pass-through geometry shader (false: vertex -> fragment directly)",
        },
    ],
    msaa: Msaa::Yes,
    features: &[Feature::GeometryShader],
    create,
};
