//! - `teapot` (11.3.3): the Utah teapot's 32 bicubic Bezier patches, and the 4 that weld the
//!   data's lid gap (`curves::teapot::lid_seam_patches`), tessellated on the CPU
//!   (`level` samples per patch side), lit on both sides (back faces flip the normal in the
//!   fragment shader, culling off: the patches are not a closed solid).
use super::SHINY;
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{lit_material, MeshScene, SceneOptions};
use ash::vk;
use glam::{Mat4, Vec3};

/// The teapot stands on the xy plane (the data is z-up, like the book's camera) and turns
/// about its axis.
fn spin(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.5 * time) * Mat4::from_translation(Vec3::new(-0.2, 0.0, -1.4))
}

fn create_teapot(setup: &Setup) -> Result<Box<dyn Technique>> {
    let level = usize::try_from(setup.params.int("level"))
        .ok()
        .filter(|l| (1..=64).contains(l))
        .ok_or_else(|| Error::Parameter("teapot: level must be 1..=64".into()))?;
    let mesh = crate::curves::teapot::teapot_mesh(level)
        .map_err(|e| Error::Model(format!("teapot: {e}")))?;
    mesh.validate()?;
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
    Ok(Box::new(MeshScene::with_options(
        "teapot",
        setup,
        (&mesh).into(),
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        SceneOptions {
            // Open patches (rim, spout tip): both sides are visible.
            cull: vk::CullModeFlags::NONE,
            model: spin,
            ..SceneOptions::default()
        },
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "teapot",
    section: "11.3.3",
    description: "the Utah teapot from its 32 bicubic Bezier patches (and 4 welding the lid gap), tessellated on the CPU and lit on both sides; time turns it",
    params: &[ParamSpec {
        name: "level",
        kind: ParamKind::Int { min: 1, max: 64 },
        default: "12",
        help: "samples per patch side (each patch becomes 2*level^2 triangles)",
    }],
    msaa: Msaa::Yes,
    features: &[],
    create: create_teapot,
};
