//! `sh-lighting` (13.17): the sky projected onto SH bands by a compute shader (workgroup
//! reduction), irradiance evaluated per vertex or per pixel in the kit's mesh pass.
use super::{env_camera, env_size, lit_mesh, model_for, ENV_SIZE, EXPOSURE, MESH_CHOICE};
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::environment::Environment;
use crate::techniques::kit::{MeshScene, SceneOptions};
use crate::vk::Image;
use crate::vk::PassTiming;
use ash::vk;
use glam::{Mat4, Vec4};

/// The uniform block of common/sh-lighting.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ShBlock {
    coeff: [Vec4; 25],
    eye_to_world: Mat4,
    albedo: Vec4,
    config: [u32; 4],
    exposure: Vec4,
}

struct ShLighting {
    scene: MeshScene,
    env: Environment,
    block: ShBlock,
}

impl Technique for ShLighting {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.scene.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        self.scene.depth()
    }
    fn report(&self) -> Option<String> {
        Some(format!(
            "{}{}",
            self.env.sh_report(),
            self.env.timing_report()
        ))
    }
    /// The environment is computed in the frame loop's set-up submission.
    fn prepare(&mut self, frame: &mut Frame) -> Result<bool> {
        self.env.record(frame)?;
        Ok(true)
    }
    /// Its SH coefficients go into the material block before the first frame.
    fn prepared(&mut self, passes: &[PassTiming]) -> Result<()> {
        self.env.finish(passes)?;
        for (i, c) in self.env.sh.iter().enumerate().take(25) {
            self.block.coeff[i] = c.extend(0.0);
        }
        self.scene.write_material(bytemuck::bytes_of(&self.block))
    }
    fn results(&self) -> Option<serde_json::Value> {
        Some(self.env.results())
    }
}

fn create_sh_lighting(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "sh-lighting";
    let bands = u32::try_from(setup.params.int("bands"))
        .ok()
        .filter(|b| (1..=5).contains(b))
        .ok_or_else(|| Error::Parameter(format!("{name}: bands must be 1..=5")))?;
    let env = Environment::new(setup.ctx, env_size(setup, name)?, bands)?;
    let mesh = lit_mesh(setup, name)?;
    let camera = env_camera();
    // The coefficients are written once the environment has been computed (`prepared`).
    let coeff = [Vec4::ZERO; 25];
    let per_vertex = u32::from(setup.params.text("per") == "vertex");
    let block = ShBlock {
        coeff,
        eye_to_world: camera.view().inverse(),
        albedo: Vec4::new(0.8, 0.8, 0.8, 1.0),
        config: [bands, per_vertex, 0, 0],
        exposure: Vec4::new(setup.params.f32("exposure"), 0.0, 0.0, 0.0),
    };
    let scene = MeshScene::with_options(
        name,
        setup,
        crate::techniques::kit::Geometry {
            vert: "ch13/sh-lighting.vert",
            ..(&mesh).into()
        },
        camera,
        "ch13/sh-lighting.frag",
        bytemuck::bytes_of(&block),
        None,
        SceneOptions {
            cull: vk::CullModeFlags::NONE,
            model: model_for(setup),
            ..SceneOptions::default()
        },
    )?;
    Ok(Box::new(ShLighting { scene, env, block }))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "sh-lighting",
    section: "13.17",
    description: "spherical-harmonic lighting: the sky projected onto SH bands by a compute shader, irradiance evaluated per vertex or per pixel (coefficients in NAME.txt)",
    params: &[
        ParamSpec {
            name: "bands",
            kind: ParamKind::Int { min: 1, max: 5 },
            default: "3",
            help: "SH bands (l = 0..bands-1; 3 bands = 9 coefficients)",
        },
        ParamSpec {
            name: "per",
            kind: ParamKind::Choice(&["pixel", "vertex"]),
            default: "pixel",
            help: "where the irradiance is evaluated",
        },
        MESH_CHOICE,
        ENV_SIZE,
        EXPOSURE,
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_sh_lighting,
};
