//! `pn-triangles` (14.6, Fig. 14.23): curved PN triangles. The control shader computes the ten
//! position and six normal coefficients once per patch (`patch out`), the evaluation shader
//! the cubic position and quadratic normal at each generated point; the pass is
//! [`super::curved_triangles`]'s.
use super::curved_triangles::{create, Curved, LEVEL, SHAPE};
use crate::error::Result;
use crate::technique::{Msaa, Setup, Technique, TechniqueInfo};
use crate::vk::Feature;

fn create_pn(setup: &Setup) -> Result<Box<dyn Technique>> {
    create(setup, "pn-triangles", Curved::Pn)
}

pub(crate) const PN_INFO: TechniqueInfo = TechniqueInfo {
    name: "pn-triangles",
    section: "14.6 (Fig. 14.23)",
    description: "curved PN triangles by TCS/TES: cubic position and quadratic normal patches from corners and normals (patch outputs)",
    params: &[LEVEL, SHAPE],
    msaa: Msaa::Yes,
    features: &[Feature::TessellationShader],
    create: create_pn,
};
