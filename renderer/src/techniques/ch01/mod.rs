//! Chapter 1, the book's running example: a torus first drawn in one color (Fig. 1.1), then
//! textured and lit (Fig. 1.2). Both share the mesh pipeline of 9.9: vertex and index buffers
//! with the book's vertex layout, a depth attachment with the LESS test, back-face culling,
//! push-constant transforms and a uniform material block (plus a mip-mapped texture for 1.2).
mod torus;
mod torus_lit;

use crate::technique::{ParamKind, ParamSpec, TechniqueInfo};

pub(super) const fn unit(
    name: &'static str,
    default: &'static str,
    help: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float { min: 0.0, max: 1.0 },
        default,
        help,
    }
}

/// The techniques of chapter 1.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[torus::INFO, torus_lit::INFO];
