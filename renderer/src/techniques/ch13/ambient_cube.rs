//! `ambient-cube` (13.16): the Half-Life 2 ambient cube, six face colours blended by the squared
//! components of the world-space normal, on the teapot. The Vulkan code: the kit's mesh pass with
//! culling off; the six colours and the eye-to-world rotation in one uniform block.
use super::teapot_y_up;
use crate::error::{Error, Result};
use crate::lighting::env::AmbientCube;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{MeshScene, SceneOptions};
use ash::vk;
use glam::Vec3;

/// The six colours of `ambient-cube --set source=faces`: a distinct hue per axis so the
/// n_i² blending is visible.
pub const STUDY_FACES: [Vec3; 6] = [
    Vec3::new(0.9, 0.2, 0.15),
    Vec3::new(0.1, 0.7, 0.8),
    Vec3::new(0.95, 0.95, 0.9),
    Vec3::new(0.25, 0.15, 0.05),
    Vec3::new(0.2, 0.3, 0.95),
    Vec3::new(0.9, 0.8, 0.1),
];

/// The ambient cube `ambient-cube` uses for `source` ("faces" or "sky").
pub fn ambient_cube(source: &str) -> Result<AmbientCube> {
    match source {
        "sky" => AmbientCube::from_environment(crate::lighting::env::sky64, 48)
            .map_err(|e| Error::Model(format!("ambient-cube: {e}"))),
        _ => Ok(AmbientCube {
            colors: STUDY_FACES,
        }),
    }
}
fn create_ambient_cube(setup: &Setup) -> Result<Box<dyn Technique>> {
    let cube = ambient_cube(setup.params.text("source"))?;
    let mesh: Mesh = crate::curves::teapot::teapot_mesh(10)
        .map_err(|e| Error::Model(format!("ambient-cube: {e}")))?;
    let camera = Camera {
        eye: Vec3::new(5.0, 3.5, 6.0),
        center: Vec3::ZERO,
        up: Vec3::Y,
        fovy_degrees: 45.0,
        near: 1.0,
        far: 30.0,
    };
    let eye_to_world = camera.view().inverse();
    let mut block: Vec<f32> = Vec::with_capacity(6 * 4 + 16 + 4);
    for c in cube.colors {
        block.extend_from_slice(&c.extend(0.0).to_array());
    }
    block.extend_from_slice(&eye_to_world.to_cols_array());
    block.extend_from_slice(&[0.8, 0.8, 0.8, 1.0]);
    Ok(Box::new(MeshScene::with_options(
        "ambient-cube",
        setup,
        (&mesh).into(),
        camera,
        "ch13/ambient-cube.frag",
        bytemuck::cast_slice(&block),
        None,
        SceneOptions {
            cull: vk::CullModeFlags::NONE,
            model: teapot_y_up,
            ..SceneOptions::default()
        },
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "ambient-cube",
    section: "13.16",
    description: "the Half-Life 2 ambient cube: six face colours weighted by the squared normal components, on the teapot; time turns it",
    params: &[ParamSpec {
        name: "source",
        kind: ParamKind::Choice(&["faces", "sky"]),
        default: "faces",
        help: "six study colours, or the procedural sky projected onto the cube",
    }],
    msaa: Msaa::Yes,
    features: &[],
    create: create_ambient_cube,
};
