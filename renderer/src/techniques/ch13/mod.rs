//! Chapter 13 and 14.1, lighting models, on the GPU: one file per technique. This module holds
//! what they share: the model parameters from `--set`, the y-up teapot and camera of the
//! environment-lit techniques, and their common parameters.
mod ambient_cube;
mod brdf_grid;
mod environment;
mod ibl;
mod lighting;
mod sh_lighting;

pub use ambient_cube::{ambient_cube, STUDY_FACES};
pub use brdf_grid::{brdf_grid_cell, brdf_grid_light, brdf_grid_pixel, sweep};

use crate::error::{Error, Result};
use crate::lighting::models::{Model, ModelParams};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{ParamKind, ParamSpec, Params, Setup, TechniqueInfo};
use glam::{Mat4, Vec3};

pub(super) fn lighting_err(e: impl std::fmt::Display) -> Error {
    Error::Parameter(format!("lighting: {e}"))
}

/// The model's defaults overridden by every model parameter given with `--set`.
pub fn model_params(model: Model, params: &Params) -> Result<ModelParams> {
    let mut p = ModelParams::defaults(model);
    for &(name, _, _, _) in crate::lighting::models::PARAMS {
        if let Some(v) = params.get(name) {
            p.set(name, v).map_err(lighting_err)?;
        }
    }
    Ok(p)
}

/// The teapot standing on y = 0 with y up (the sky of `renderer::lighting::env` is y-up).
pub(super) fn teapot_y_up(time: f32) -> Mat4 {
    Mat4::from_rotation_y(0.5 * time)
        * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2)
        * Mat4::from_translation(Vec3::new(-0.2, 0.0, -1.4))
}

/// The mesh `ibl` and `sh-lighting` light: the teapot (y up) or a sphere.
pub(super) fn lit_mesh(setup: &Setup, name: &str) -> Result<Mesh> {
    match setup.params.text("mesh") {
        "sphere" => Ok(Mesh::sphere(1.6, 96, 48)),
        _ => {
            crate::curves::teapot::teapot_mesh(12).map_err(|e| Error::Model(format!("{name}: {e}")))
        }
    }
}

pub(super) fn model_for(setup: &Setup) -> fn(f32) -> Mat4 {
    match setup.params.text("mesh") {
        "sphere" => |t| Mat4::from_rotation_y(0.5 * t),
        _ => teapot_y_up,
    }
}

/// The camera of `ibl` and `sh-lighting`: y up, slightly above the object.
pub(super) fn env_camera() -> Camera {
    Camera {
        eye: Vec3::new(4.5, 2.0, 5.5),
        center: Vec3::new(0.0, 0.3, 0.0),
        up: Vec3::Y,
        fovy_degrees: 50.0,
        near: 0.5,
        far: 50.0,
    }
}

pub(super) fn env_size(setup: &Setup, name: &str) -> Result<u32> {
    u32::try_from(setup.params.int("env-size"))
        .ok()
        .filter(|s| s.is_power_of_two() && (32..=1024).contains(s))
        .ok_or_else(|| {
            Error::Parameter(format!(
                "{name}: env-size must be a power of two in 32..=1024"
            ))
        })
}

pub(super) const MESH_CHOICE: ParamSpec = ParamSpec {
    name: "mesh",
    kind: ParamKind::Choice(&["teapot", "sphere"]),
    default: "teapot",
    help: "the lit object",
};
pub(super) const ENV_SIZE: ParamSpec = ParamSpec {
    name: "env-size",
    kind: ParamKind::Int { min: 32, max: 1024 },
    default: "128",
    help: "environment cube face size (a power of two; the pre-filtered chain at half of it needs 5 mips)",
};
pub(super) const EXPOSURE: ParamSpec = ParamSpec {
    name: "exposure",
    kind: ParamKind::Float {
        min: 0.0,
        max: 100.0,
    },
    default: "1",
    help: "radiance scale before tone mapping",
};

/// The kernels of chapter 13 (`ashlar compute`).
pub(crate) const KERNELS: &[crate::kernel::KernelInfo] = &[environment::KERNEL];

/// The techniques of chapter 13, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    lighting::INFO,
    brdf_grid::INFO,
    ambient_cube::INFO,
    ibl::INFO,
    sh_lighting::INFO,
];
