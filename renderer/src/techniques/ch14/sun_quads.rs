//! `sun-quads` (14.2): the billboards' points grown into quads bisecting the directions to
//! the camera and to the sun (the sprite pass of [`super::billboards`] with the sun-quad
//! geometry shader). [`sun_quads`] is the geometry shader's construction on the CPU.
use super::billboards::{create, quad, BILLBOARDS};
use crate::error::Result;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::vk::Feature;
use glam::{Mat4, Vec3, Vec4};

/// The clip-space corners of each sun-bisector quad (f along the first axis, g the second).
pub fn sun_quads(mvp: Mat4, sun: Vec3) -> Vec<[Vec4; 6]> {
    BILLBOARDS
        .iter()
        .map(|b| {
            let c = mvp * Vec4::new(b[0], b[1], b[2], 1.0);
            let size = 0.5 * b[3];
            let v = -c.truncate().normalize();
            let f = (v + sun).normalize() * size;
            let g = f.cross(sun).normalize() * size;
            quad(c, g, f)
        })
        .collect()
}

/// The `sun` parameters as a unit vector (clip space, as the book's shader takes it).
pub fn sun_direction(x: f32, y: f32, z: f32) -> Result<Vec3> {
    let v = Vec3::new(x, y, z);
    if v.length() < 1e-6 {
        return Err(crate::error::Error::Parameter(
            "sun-quads: the sun direction (sun-x, sun-y, sun-z) must not be zero".into(),
        ));
    }
    Ok(v.normalize())
}

fn create_sun_quads(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let sun = sun_direction(p.f32("sun-x"), p.f32("sun-y"), p.f32("sun-z"))?;
    Ok(Box::new(create(
        setup,
        "sun-quads",
        "ch14/sun-quads.geom",
        (sun.extend(0.0), Vec4::ZERO),
    )?))
}

const fn sun_param(name: &'static str, default: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float {
            min: -1.0,
            max: 1.0,
        },
        default,
        help: "component of the sun direction (clip space; normalized)",
    }
}

pub(crate) const SUN_QUADS_INFO: TechniqueInfo = TechniqueInfo {
    name: "sun-quads",
    section: "14.2",
    description: "the billboards' points grown into quads bisecting the view and sun directions by a geometry shader",
    params: &[
        sun_param("sun-x", "0.3"),
        sun_param("sun-y", "0.8"),
        sun_param("sun-z", "0.5"),
    ],
    msaa: Msaa::Yes,
    features: &[Feature::GeometryShader],
    create: create_sun_quads,
};
