//! Subdivision (book 11.7): curve schemes of 11.7.1 (corner cutting, which the book calls
//! "Doo–Sabin" and is Chaikin's scheme, and the cubic B-spline rule the book calls
//! "Catmull–Clark") for open and closed polylines, and Catmull–Clark surface subdivision of
//! 11.7.2 on polygon meshes of any face valence, with boundary rules, sharp and semi-sharp
//! creases, limit positions, conversion to a GPU [`Mesh`] and the control-cage wireframe.
//!
//! Meshes are f64 ([`DVec3`]); faces are counter-clockwise seen from outside.
//!
//! [`Mesh`]: crate::mesh::Mesh
//! [`DVec3`]: glam::DVec3

mod catmull_clark;
mod curve;
mod output;
mod poly_mesh;
#[cfg(test)]
mod testing;

pub use catmull_clark::{
    catmull_clark, catmull_clark_step, limit_position, subdivide, subdivide_creased, Creases,
};
pub use curve::{subdivide_curve, subdivide_curve_n, CurveScheme};
pub use output::{to_mesh, wireframe_edges};
pub use poly_mesh::{Adjacency, PolyMesh};

/// Errors from subdivision input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubdivisionError {
    #[error("polyline needs at least {needed} points, got {got}")]
    TooFewPoints { needed: usize, got: usize },
    #[error("result would be too large: {0}")]
    TooLarge(String),
    #[error("mesh has no faces")]
    NoFaces,
    #[error("vertex {vertex} has a non-finite position")]
    NonFinite { vertex: usize },
    #[error("face {face} has {count} vertices; at least 3 are needed")]
    FaceTooSmall { face: usize, count: usize },
    #[error("face {face} refers to vertex {index}, but the mesh has {count} vertices")]
    IndexOutOfRange {
        face: usize,
        index: u32,
        count: usize,
    },
    #[error("face {face} uses vertex {vertex} more than once")]
    RepeatedVertex { face: usize, vertex: u32 },
    #[error("edge ({a}, {b}) is used by more than two faces")]
    NonManifoldEdge { a: u32, b: u32 },
    #[error("edge ({a}, {b}) is traversed in the same direction by two faces")]
    InconsistentOrientation { a: u32, b: u32 },
    #[error("crease ({a}, {b}) is not an edge of the mesh")]
    UnknownCrease { a: u32, b: u32 },
    #[error("crease sharpness {0} is not a non-negative number")]
    BadSharpness(f64),
    #[error("vertex {vertex} has no limit stencil: {reason}")]
    NoLimitStencil { vertex: u32, reason: &'static str },
    #[error("mesh conversion failed: {0}")]
    Mesh(String),
}
