//! `instancing` (9.11): 100 tori from one mesh, placed by `gl_InstanceIndex` in the book's
//! 10×10 grid (offset (id mod 10 − 5, id div 10 − 5, 0) × 5, the torus scaled by 0.3), by one
//! `vkCmdDrawIndexed` of 100 instances or (`--set mode=per-draw`) 100 draws of one instance each
//! with `firstInstance` = id, the same shader and the same pixels; `ashlar bench instancing`
//! reports the CPU recording time per draw of each. [`instance_offset`] is the shader's
//! placement on the CPU.
use crate::error::Result;
use crate::scene::Camera;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_torus, lit_material, Geometry, MeshScene, SceneOptions};
use glam::{Mat4, Vec3};

/// Instances of the book's example.
pub const INSTANCES: u32 = 100;

/// Where instance `id` puts a point of the mesh: 0.3 p + 5 offs (the vertex shader's rule).
pub fn instance_offset(id: u32, p: Vec3) -> Vec3 {
    let offs = Vec3::new((id % 10) as f32 - 5.0, (id / 10) as f32 - 5.0, 0.0);
    0.3 * p + 5.0 * offs
}

/// The grid turns slowly about z, seen from above and to the side.
pub fn instancing_model(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.2 * time)
}

/// The camera: the whole 50 × 50 grid in view.
pub fn instancing_camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, -42.0, 48.0),
        center: Vec3::new(-2.5, -2.5, 0.0),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 1.0,
        far: 150.0,
    }
}

const MODES: [&str; 2] = ["instanced", "per-draw"];

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = book_torus();
    let camera = instancing_camera();
    let material = lit_material(
        &camera,
        Vec3::new(10.0, -30.0, 60.0),
        [0.15, 0.85, 0.35, 40.0],
        [0.85, 0.6, 0.25],
        [0.4, 0.3, 0.6],
    );
    let opts = SceneOptions {
        model: instancing_model,
        instances: INSTANCES,
        separate_draws: setup.params.text("mode") == "per-draw",
        ..SceneOptions::default()
    };
    Ok(Box::new(MeshScene::with_options(
        "instancing",
        setup,
        Geometry {
            vert: "ch09/instancing.vert",
            ..Geometry::from(&mesh)
        },
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "instancing",
    section: "9.11",
    description: "100 tori in the book's 10x10 grid from gl_InstanceIndex: one instanced draw, or 100 single-instance draws (mode=per-draw)",
    params: &[ParamSpec {
        name: "mode",
        kind: ParamKind::Choice(&MODES),
        default: "instanced",
        help: "one draw of 100 instances, or 100 draws of one (firstInstance = id)",
    }],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
