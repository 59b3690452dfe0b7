//! Bounding volumes beyond the AABB (10.1.2 sphere, 10.1.3 k-DOP, 10.1.4 OBB), and the
//! symmetric 3×3 Jacobi eigen-solver that orients an OBB along its points' principal axes.
//!
//! Every volume is a closed set: points on the boundary are inside, and volumes that merely
//! touch overlap (as for [`Aabb::overlaps`]). Ray queries return ray parameters `t` clipped to
//! `[0, t_max]`, like [`Aabb::ray_interval`]; they are distances only for a unit `ray.dir`.
//! Builders return `None` for no points or a non-finite point; zero-size volumes are valid.
//!
//! [`Aabb::overlaps`]: super::aabb::Aabb::overlaps
//! [`Aabb::ray_interval`]: super::aabb::Aabb::ray_interval
use glam::{DVec3, Vec3};

mod eigen;
mod kdop;
mod obb;
mod sphere;
#[cfg(test)]
mod testing;

pub use eigen::{sym_eigen, sym_eigen_with, SymEigen, JACOBI_MAX_SWEEPS, JACOBI_TOL};
pub use kdop::{Kdop, Kdop14, Kdop18, Kdop26, Kdop6, KdopDirections, KDOP_DIRECTIONS};
pub use obb::{Obb, PlaneSide, OBB_PARALLEL_EPS};
pub use sphere::Sphere;

/// The vertex average in f64; `None` for no points or a non-finite one.
fn mean(points: &[Vec3]) -> Option<DVec3> {
    if points.is_empty() || !points.iter().all(|p| p.is_finite()) {
        return None;
    }
    let sum = points.iter().fold(DVec3::ZERO, |s, p| s + p.as_dvec3());
    let c = sum / points.len() as f64;
    c.as_vec3().is_finite().then_some(c)
}
