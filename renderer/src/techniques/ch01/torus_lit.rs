//! `torus-lit` (Fig. 1.2): the torus textured (procedural fieldstone, uploaded and mip-mapped
//! on the GPU by a blit chain) and lit by Blinn-Phong: the kit's mesh pass plus a combined image
//! sampler.
use super::unit;
use crate::error::Result;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_torus, torus_camera};
use crate::techniques::kit::{mesh_or_obj, texture_or_file, MeshScene};
use crate::techniques::kit::{MESH_PARAMS, MESH_TEXTURE_PARAMS};
use glam::Vec4;

fn create_torus_lit(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = mesh_or_obj(setup, book_torus)?;
    let texture = texture_or_file(setup)?;
    let camera = torus_camera();
    // A light above and to the side of the eye, given in world space, fixed to the world.
    let light_eye = camera.view() * Vec4::new(2.0, 5.0, 6.0, 1.0);
    let p = setup.params;
    let material: [f32; 12] = [
        light_eye.x,
        light_eye.y,
        light_eye.z,
        1.0,
        p.f32("ka"),
        p.f32("kd"),
        p.f32("ks"),
        p.f32("shininess"),
        2.0,
        1.0,
        0.0,
        0.0,
    ];
    Ok(Box::new(MeshScene::new(
        "torus-lit",
        setup,
        &mesh,
        camera,
        "ch01/lit-textured.frag",
        bytemuck::cast_slice(&material),
        Some(texture),
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "torus-lit",
    section: "1 (Fig. 1.2)",
    description:
        "the torus textured (procedural fieldstone) and lit by Blinn-Phong; time rotates it",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        MESH_TEXTURE_PARAMS[1],
        unit("ka", "0.15", "ambient coefficient"),
        unit("kd", "0.85", "diffuse coefficient"),
        unit("ks", "0.35", "specular coefficient"),
        ParamSpec {
            name: "shininess",
            kind: ParamKind::Float {
                min: 1.0,
                max: 512.0,
            },
            default: "40",
            help: "Blinn-Phong exponent p",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_torus_lit,
};
