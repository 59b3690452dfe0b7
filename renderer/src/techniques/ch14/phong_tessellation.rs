//! `phong-tessellation` (14.6): each generated point of the flat triangle projected onto the
//! corners' tangent planes and blended by `alpha`; the pass is [`super::curved_triangles`]'s.
use super::curved_triangles::{create, Curved, LEVEL, SHAPE};
use crate::error::Result;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::vk::Feature;

fn create_phong(setup: &Setup) -> Result<Box<dyn Technique>> {
    create(setup, "phong-tessellation", Curved::Phong)
}

pub(crate) const PHONG_INFO: TechniqueInfo = TechniqueInfo {
    name: "phong-tessellation",
    section: "14.6",
    description: "Phong tessellation by TCS/TES: each point projected onto the corners' tangent planes and blended by alpha",
    params: &[
        LEVEL,
        SHAPE,
        ParamSpec {
            name: "alpha",
            kind: ParamKind::Float { min: 0.0, max: 1.0 },
            default: "1",
            help: "blend between the flat and the projected point (the book's listing: 1)",
        },
    ],
    msaa: Msaa::Yes,
    features: &[Feature::TessellationShader],
    create: create_phong,
};
