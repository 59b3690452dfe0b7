//! Parametric surfaces (book 11.2 surfaces, 11.3.3, 11.3.4, 11.5.2, 11.6): the [`Surface`]
//! trait with exact first and second partial derivatives, Bezier patches of any degree (and the
//! bicubic matrix form), bicubic Hermite patches, NURBS surfaces, surfaces of revolution; the
//! first and second fundamental forms with Gaussian and mean curvature, surface area by
//! Gauss–Legendre quadrature, and tessellation into [`Mesh`] triangle lists.
//!
//! [`Mesh`]: crate::mesh::Mesh
use glam::DVec3;

use crate::curves::basis::KnotError;

mod bezier_patch;
mod differential;
mod hermite_patch;
mod nurbs_surface;
mod revolution;
mod tessellation;
#[cfg(test)]
mod testing;

pub use bezier_patch::{bicubic_bezier_matrix_form, BezierPatch, PatchEdge, BEZIER_M};
pub use differential::{
    fundamental_forms, gaussian_curvature, mean_curvature, mean_curvature_sum, surface_area,
    FundamentalForms, Surface, SurfaceJet,
};
pub use hermite_patch::{HermitePatch, HERMITE_M};
pub use nurbs_surface::NurbsSurface;
pub use revolution::{CurveProfile, FnProfile, Profile, ProfileJet, Revolution};
pub use tessellation::{tessellate, tessellate_patches, tessellate_with};

pub use crate::math::quadrature::gauss_legendre;

/// Why a surface cannot be built or tessellated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SurfaceError {
    #[error("control grid is empty")]
    EmptyGrid,
    #[error("control grid row {row} has {len} points, expected {expected}")]
    RaggedGrid {
        row: usize,
        len: usize,
        expected: usize,
    },
    #[error("control point ({i}, {j}) is not finite")]
    NotFinite { i: usize, j: usize },
    #[error("weight grid is {rows}×{cols}, control grid is {expected_rows}×{expected_cols}")]
    WeightShape {
        rows: usize,
        cols: usize,
        expected_rows: usize,
        expected_cols: usize,
    },
    #[error("weight ({i}, {j}) = {w} must be finite and > 0")]
    BadWeight { i: usize, j: usize, w: f64 },
    #[error("{dir} knots serve {knots} control points, the grid has {points}")]
    KnotPoints {
        dir: char,
        knots: usize,
        points: usize,
    },
    #[error(transparent)]
    Knots(#[from] KnotError),
    #[error("parameter range [{0}, {1}] must be finite and non-empty")]
    BadRange(f64, f64),
    #[error("tessellation needs at least one segment in u and in v")]
    ZeroSegments,
    #[error("tessellation {nu}×{nv} has too many vertices for u32 indices")]
    TooManyVertices { nu: usize, nv: usize },
    #[error("surface is not finite at (u, v) = ({u}, {v})")]
    NonFiniteSample { u: f64, v: f64 },
    #[error("every triangle of the tessellation is degenerate")]
    NoTriangles,
}

/// Checks a control grid is non-empty, rectangular and finite; returns (rows, cols).
fn check_grid(grid: &[Vec<DVec3>]) -> Result<(usize, usize), SurfaceError> {
    let rows = grid.len();
    let cols = grid.first().map_or(0, Vec::len);
    if rows == 0 || cols == 0 {
        return Err(SurfaceError::EmptyGrid);
    }
    for (i, row) in grid.iter().enumerate() {
        if row.len() != cols {
            return Err(SurfaceError::RaggedGrid {
                row: i,
                len: row.len(),
                expected: cols,
            });
        }
        if let Some(j) = row.iter().position(|p| !p.is_finite()) {
            return Err(SurfaceError::NotFinite { i, j });
        }
    }
    Ok((rows, cols))
}
