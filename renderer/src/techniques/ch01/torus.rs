//! `torus` (Fig. 1.1): the running example's torus in one flat color, drawn by the kit's mesh
//! pass: vertex and index buffers, a depth attachment, back-face culling, push constants and one
//! uniform block.
use super::unit;
use crate::error::Result;
use crate::technique::{Msaa, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::MESH_PARAMS;
use crate::techniques::kit::{book_torus, torus_camera};
use crate::techniques::kit::{mesh_or_obj, MeshScene};

fn create_torus(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = mesh_or_obj(setup, book_torus)?;
    let g = |n: &str| setup.params.f32(n);
    let color = [g("r"), g("g"), g("b"), 1.0f32];
    Ok(Box::new(MeshScene::new(
        "torus",
        setup,
        &mesh,
        torus_camera(),
        "ch01/flat.frag",
        bytemuck::cast_slice(&color),
        None,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "torus",
    section: "1 (Fig. 1.1)",
    description: "the running example's torus in one flat color; time rotates it",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        unit("r", "0.9", "red of the color"),
        unit("g", "0.55", "green of the color"),
        unit("b", "0.1", "blue of the color"),
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_torus,
};
