//! Bounding volumes beyond the AABB (10.1.2 sphere, 10.1.3 k-DOP, 10.1.4 OBB), and the
//! symmetric 3×3 Jacobi eigen-solver that orients an OBB along its points' principal axes.
//!
//! Every volume is a closed set: points on the boundary are inside, and volumes that merely
//! touch overlap (as for [`Aabb::overlaps`]). Ray queries return ray parameters `t` clipped to
//! `[0, t_max]`, like [`Aabb::ray_interval`]; they are distances only for a unit `ray.dir`.
//! Builders return `None` for no points or a non-finite point; zero-size volumes are valid.
use glam::{DVec3, Mat3, Quat, Vec3};

use super::aabb::{Aabb, Ray};

// ---------------------------------------------------------------------------------------------
// Sphere (10.1.2)
// ---------------------------------------------------------------------------------------------

/// The closed ball `|p − center| ≤ radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
}

impl Sphere {
    /// `None` for a non-finite centre or a negative or non-finite radius.
    pub fn new(center: Vec3, radius: f32) -> Option<Sphere> {
        (center.is_finite() && radius.is_finite() && radius >= 0.0)
            .then_some(Sphere { center, radius })
    }

    /// The book's sphere: centre = vertex average, radius = largest distance to it. Not the
    /// minimal sphere, but it contains every point (exactly, as tested by
    /// [`Sphere::contains_point`]).
    // ERRATUM (10.1.2): eq. 10.2 prints r = sqrt(max |c − v_i|); r = max |c − v_i| = sqrt(max |c − v_i|²).
    pub fn from_points(points: &[Vec3]) -> Option<Sphere> {
        let center = mean(points)?.as_vec3();
        let d2 = points
            .iter()
            .fold(0.0f32, |m, &p| m.max((p - center).length_squared()));
        let radius = sqrt_covering(d2);
        Sphere::new(center, radius)
    }

    pub fn contains_point(&self, p: Vec3) -> bool {
        (p - self.center).length_squared() <= self.radius * self.radius
    }

    /// `|c1 − c2| ≤ r1 + r2`. The book's test is strict (`<`); as all volumes here are closed,
    /// touching spheres (which share a point) overlap.
    pub fn overlaps(&self, o: &Sphere) -> bool {
        let r = self.radius + o.radius;
        (self.center - o.center).length_squared() <= r * r
    }

    /// Whether the ball and the (closed) box share a point; an empty box overlaps nothing.
    pub fn overlaps_aabb(&self, b: &Aabb) -> bool {
        !b.is_empty() && b.distance_sq(self.center) <= self.radius * self.radius
    }

    /// The parameter interval `[t0, t1] ⊆ [0, t_max]` inside the ball, or `None`. A ray that
    /// starts inside gets `t0 = 0`. Solved about the point of closest approach, which keeps
    /// the discriminant accurate for far-away origins.
    pub fn ray_interval(&self, ray: &Ray, t_max: f32) -> Option<(f32, f32)> {
        let a = ray.dir.length_squared();
        let f = ray.origin - self.center;
        let tc = -f.dot(ray.dir) / a;
        let closest = f + ray.dir * tc;
        let h2 = self.radius * self.radius - closest.length_squared();
        // Also rejects NaN (e.g. a direction whose square underflows).
        if h2.is_nan() || h2 < 0.0 {
            return None;
        }
        let half = (h2 / a).sqrt();
        let (t0, t1) = ((tc - half).max(0.0), (tc + half).min(t_max));
        (t0 <= t1).then_some((t0, t1))
    }

    /// The entry parameter of [`Sphere::ray_interval`].
    pub fn ray_hit(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        self.ray_interval(ray, t_max).map(|(t0, _)| t0)
    }

    /// The smallest sphere containing both (one of them if it contains the other).
    pub fn merge(self, o: Sphere) -> Sphere {
        let delta = o.center - self.center;
        let d = delta.length();
        if d + o.radius <= self.radius {
            return self;
        }
        if d + self.radius <= o.radius {
            return o;
        }
        // Here d > 0: with d = 0 one of the tests above holds.
        let r = (d + self.radius + o.radius) * 0.5;
        let center = self.center + delta * ((r - self.radius) / d);
        // Absorb rounding of the new centre so that both spheres stay inside.
        let radius = r
            .max((center - self.center).length() + self.radius)
            .max((center - o.center).length() + o.radius);
        Sphere { center, radius }
    }

    /// The box `center ± radius`.
    pub fn aabb(&self) -> Aabb {
        Aabb::new(self.center - self.radius, self.center + self.radius)
    }
}

/// `sqrt(x)` rounded up so that `r * r ≥ x` in f32 arithmetic (a few ulps at most).
fn sqrt_covering(x: f32) -> f32 {
    let mut r = x.sqrt();
    for _ in 0..4 {
        if !r.is_finite() || r * r >= x {
            break;
        }
        // The next float above a positive finite `r` (`f32::next_up` is newer than the MSRV).
        r = f32::from_bits(r.to_bits() + 1);
    }
    r
}

/// The vertex average in f64; `None` for no points or a non-finite one.
fn mean(points: &[Vec3]) -> Option<DVec3> {
    if points.is_empty() || !points.iter().all(|p| p.is_finite()) {
        return None;
    }
    let sum = points.iter().fold(DVec3::ZERO, |s, p| s + p.as_dvec3());
    let c = sum / points.len() as f64;
    c.as_vec3().is_finite().then_some(c)
}

// ---------------------------------------------------------------------------------------------
// k-DOP (10.1.3)
// ---------------------------------------------------------------------------------------------

/// The 13 standard k-DOP directions: the 3 axes, the 4 cube diagonals `(1, ±1, ±1)` and the 6
/// edge diagonals `(1, ±1, 0)`, `(1, 0, ±1)`, `(0, 1, ±1)`. They are deliberately not normalised:
/// projections onto them are exact sums of coordinates, and every k-DOP that uses a direction
/// uses the same vector, so slabs of different k compare directly.
pub const KDOP_DIRECTIONS: [Vec3; 13] = [
    Vec3::X,
    Vec3::Y,
    Vec3::Z,
    Vec3::new(1.0, 1.0, 1.0),
    Vec3::new(1.0, 1.0, -1.0),
    Vec3::new(1.0, -1.0, 1.0),
    Vec3::new(1.0, -1.0, -1.0),
    Vec3::new(1.0, 1.0, 0.0),
    Vec3::new(1.0, -1.0, 0.0),
    Vec3::new(1.0, 0.0, 1.0),
    Vec3::new(1.0, 0.0, -1.0),
    Vec3::new(0.0, 1.0, 1.0),
    Vec3::new(0.0, 1.0, -1.0),
];

const fn pick<const N: usize>(idx: [usize; N]) -> [Vec3; N] {
    let mut out = [Vec3::ZERO; N];
    let mut i = 0;
    while i < N {
        out[i] = KDOP_DIRECTIONS[idx[i]];
        i += 1;
    }
    out
}

/// A discrete oriented polytope: the intersection of `N` slabs `min[i] ≤ (p, n_i) ≤ max[i]`
/// over fixed directions `n_i` (k = 2N planes). The book's planes `(p, n_i) + d = 0` have
/// `d0 = −min[i]`, `d1 = −max[i]`. Slab values are in units of `|n_i|` (not normalised, see
/// [`KDOP_DIRECTIONS`]). Only `N` = 3, 7, 9, 13 (k = 6, 14, 18, 26) have directions; use the
/// aliases. A k-DOP with `min[i] > max[i]` on some slab is empty; [`Kdop::EMPTY`] is the
/// identity of [`Kdop::merge`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kdop<const N: usize> {
    pub min: [f32; N],
    pub max: [f32; N],
}

/// 6-DOP: the three axes, i.e. exactly an AABB.
pub type Kdop6 = Kdop<3>;
/// 14-DOP: axes + 4 cube diagonals.
pub type Kdop14 = Kdop<7>;
/// 18-DOP: axes + 6 edge diagonals.
pub type Kdop18 = Kdop<9>;
/// 26-DOP: axes + cube diagonals + edge diagonals.
pub type Kdop26 = Kdop<13>;

/// The direction set of a k-DOP size. Implemented only for the four standard sizes, so an
/// unsupported `N` is a compile error rather than a run-time failure. Every set starts with the
/// three axes.
pub trait KdopDirections<const N: usize> {
    const DIRS: [Vec3; N];
}

impl KdopDirections<3> for Kdop<3> {
    const DIRS: [Vec3; 3] = pick([0, 1, 2]);
}
impl KdopDirections<7> for Kdop<7> {
    const DIRS: [Vec3; 7] = pick([0, 1, 2, 3, 4, 5, 6]);
}
impl KdopDirections<9> for Kdop<9> {
    const DIRS: [Vec3; 9] = pick([0, 1, 2, 7, 8, 9, 10, 11, 12]);
}
impl KdopDirections<13> for Kdop<13> {
    const DIRS: [Vec3; 13] = KDOP_DIRECTIONS;
}

impl<const N: usize> Kdop<N> {
    pub const EMPTY: Kdop<N> = Kdop {
        min: [f32::INFINITY; N],
        max: [f32::NEG_INFINITY; N],
    };

    pub fn is_empty(&self) -> bool {
        self.min.iter().zip(&self.max).any(|(lo, hi)| lo > hi)
    }

    /// The union's k-DOP: the slabs' hulls (exact, like [`Aabb::merge`]).
    pub fn merge(self, o: Self) -> Self {
        let mut k = self;
        for (lo, &b) in k.min.iter_mut().zip(&o.min) {
            *lo = lo.min(b);
        }
        for (hi, &b) in k.max.iter_mut().zip(&o.max) {
            *hi = hi.max(b);
        }
        k
    }

    /// True iff every pair of slabs overlaps (closed intervals). Conservative: two disjoint
    /// polytopes whose separating plane is not among the `N` directions (e.g. an edge–edge
    /// cross product) are reported as overlapping; "no overlap" is always right.
    pub fn overlaps(&self, o: &Self) -> bool {
        self.min
            .iter()
            .zip(&self.max)
            .zip(o.min.iter().zip(&o.max))
            .all(|((a0, a1), (b0, b1))| a0 <= b1 && b0 <= a1)
    }
}

impl<const N: usize> Kdop<N>
where
    Kdop<N>: KdopDirections<N>,
{
    /// The `N` slab directions.
    pub fn directions() -> [Vec3; N] {
        Self::DIRS
    }

    /// `(p, n_i)` for every direction.
    pub fn project(p: Vec3) -> [f32; N] {
        Self::DIRS.map(|n| n.dot(p))
    }

    pub fn from_point(p: Vec3) -> Self {
        let v = Self::project(p);
        Kdop { min: v, max: v }
    }

    pub fn grow(self, p: Vec3) -> Self {
        self.merge(Self::from_point(p))
    }

    /// The tightest k-DOP of the points: each slab is the min/max of `(p, n_i)`, so every
    /// slab plane touches a point. `None` for no points, a non-finite point, or a projection
    /// that overflows.
    pub fn from_points(points: &[Vec3]) -> Option<Self> {
        if points.is_empty() || !points.iter().all(|p| p.is_finite()) {
            return None;
        }
        let k = points.iter().fold(Self::EMPTY, |k, &p| k.grow(p));
        k.is_finite().then_some(k)
    }

    fn is_finite(&self) -> bool {
        self.min.iter().chain(&self.max).all(|v| v.is_finite())
    }

    /// Exactly the points [`Kdop::from_points`] was built from (same arithmetic) are inside.
    pub fn contains_point(&self, p: Vec3) -> bool {
        Self::project(p)
            .iter()
            .zip(self.min.iter().zip(&self.max))
            .all(|(v, (lo, hi))| lo <= v && v <= hi)
    }

    /// The tightest k-DOP of a box (its support in every direction); [`Kdop::EMPTY`] for an
    /// empty box. An infinite box gives infinite slabs, never NaN.
    pub fn from_aabb(b: &Aabb) -> Self {
        if b.is_empty() {
            return Self::EMPTY;
        }
        let mut k = Self::EMPTY;
        for ((n, lo), hi) in Self::DIRS.iter().zip(&mut k.min).zip(&mut k.max) {
            let (mut l, mut h) = (0.0f32, 0.0f32);
            for a in 0..3 {
                // Zero components are skipped so that 0·∞ never enters.
                let (na, mn, mx) = (n[a], b.min[a], b.max[a]);
                if na > 0.0 {
                    l += na * mn;
                    h += na * mx;
                } else if na < 0.0 {
                    l += na * mx;
                    h += na * mn;
                }
            }
            *lo = if l.is_nan() { f32::NEG_INFINITY } else { l };
            *hi = if h.is_nan() { f32::INFINITY } else { h };
        }
        k
    }

    /// The box of the three axis slabs (every direction set starts with the axes). Exact for
    /// k-DOPs built by this module, whose slabs are all tight; merely enclosing for hand-made
    /// ones whose diagonal slabs cut deeper. For [`Kdop6`] the conversion is lossless.
    pub fn aabb(&self) -> Aabb {
        match (self.min.get(0..3), self.max.get(0..3)) {
            (Some(&[a, b, c]), Some(&[d, e, f])) => Aabb {
                min: Vec3::new(a, b, c),
                max: Vec3::new(d, e, f),
            },
            _ => Aabb::EMPTY,
        }
    }

    /// The parameter interval `[t0, t1] ⊆ [0, t_max]` inside the polytope, or `None`: the slab
    /// method over the `N` directions. `t` is the ray's own parameter; the length of `n_i`
    /// cancels out of `t = (d − (o, n_i)) / (dir, n_i)`. A ray parallel to a slab is inside it
    /// iff its origin is. Matches [`Aabb::ray_interval`] bit for bit on a [`Kdop6`].
    pub fn ray_interval(&self, ray: &Ray, t_max: f32) -> Option<(f32, f32)> {
        if self.is_empty() {
            return None;
        }
        let (mut t0, mut t1) = (0.0f32, t_max);
        for ((n, &lo), &hi) in Self::DIRS.iter().zip(&self.min).zip(&self.max) {
            let (on, dn) = (n.dot(ray.origin), n.dot(ray.dir));
            if dn == 0.0 {
                if on < lo || on > hi {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / dn;
            let (mut near, mut far) = ((lo - on) * inv, (hi - on) * inv);
            if near > far {
                std::mem::swap(&mut near, &mut far);
            }
            t0 = t0.max(near);
            t1 = t1.min(far);
            if t0 > t1 {
                return None;
            }
        }
        Some((t0, t1))
    }

    /// The entry parameter of [`Kdop::ray_interval`].
    pub fn ray_hit(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        self.ray_interval(ray, t_max).map(|(t0, _)| t0)
    }
}

impl From<Kdop6> for Aabb {
    fn from(k: Kdop6) -> Aabb {
        k.aabb()
    }
}

impl From<Aabb> for Kdop6 {
    fn from(b: Aabb) -> Kdop6 {
        Kdop6::from_aabb(&b)
    }
}

// ---------------------------------------------------------------------------------------------
// Symmetric 3×3 eigen-solver (for the OBB's principal axes)
// ---------------------------------------------------------------------------------------------

/// Default relative tolerance of [`sym_eigen`]: iterate until the off-diagonal Frobenius norm is
/// at most `JACOBI_TOL` times the matrix's Frobenius norm (computed in f64).
pub const JACOBI_TOL: f64 = 1e-12;
/// Default sweep limit of [`sym_eigen`]; cyclic Jacobi on 3×3 converges quadratically, in a
/// handful of sweeps.
pub const JACOBI_MAX_SWEEPS: u32 = 32;

/// Eigen-decomposition of a symmetric 3×3 matrix: `M·vectors[i] = values[i]·vectors[i]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymEigen {
    /// Eigenvalues, largest first.
    pub values: Vec3,
    /// Unit eigenvectors, orthonormal and right-handed (`v0 × v1 = v2`). Within a repeated
    /// eigenvalue's eigenspace the basis is arbitrary but still orthonormal.
    pub vectors: [Vec3; 3],
    /// False if the sweep limit was reached first (the result is then less accurate, but
    /// `vectors` is still orthonormal).
    pub converged: bool,
}

/// [`sym_eigen_with`] with [`JACOBI_TOL`] and [`JACOBI_MAX_SWEEPS`].
pub fn sym_eigen(m: Mat3) -> Option<SymEigen> {
    sym_eigen_with(m, JACOBI_TOL, JACOBI_MAX_SWEEPS)
}

/// Cyclic Jacobi eigen-decomposition of the symmetric part `(M + Mᵀ)/2`, in f64. `None` for a
/// non-finite matrix or a result that does not fit f32.
pub fn sym_eigen_with(m: Mat3, tol: f64, max_sweeps: u32) -> Option<SymEigen> {
    if !m.is_finite() {
        return None;
    }
    let c = m.to_cols_array_2d();
    let a: [[f64; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (f64::from(c[j][i]) + f64::from(c[i][j])) * 0.5)
    });
    let e = jacobi(a, tol, max_sweeps)?;
    let out = SymEigen {
        values: e.values.as_vec3(),
        vectors: e.vectors.map(|v| v.as_vec3()),
        converged: e.converged,
    };
    out.values.is_finite().then_some(out)
}

struct Eigen64 {
    values: DVec3,
    vectors: [DVec3; 3],
    converged: bool,
}

/// Cyclic Jacobi rotations (Numerical Recipes' formulation) on a symmetric matrix; the
/// accumulated rotation is orthogonal whatever the input, so degenerate (rank-deficient,
/// repeated-eigenvalue) matrices still yield an orthonormal basis.
fn jacobi(mut a: [[f64; 3]; 3], tol: f64, max_sweeps: u32) -> Option<Eigen64> {
    if !a.iter().flatten().all(|x| x.is_finite()) {
        return None;
    }
    let norm2: f64 = a.iter().flatten().map(|x| x * x).sum();
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut converged = false;
    let mut sweeps = 0;
    loop {
        let off2 = 2.0 * (a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2]);
        if off2 <= tol * tol * norm2 {
            converged = true;
            break;
        }
        if sweeps >= max_sweeps {
            break;
        }
        sweeps += 1;
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a[p][q];
            if apq == 0.0 {
                continue;
            }
            let r = 3 - p - q;
            let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
            // t = tan of the rotation angle, the smaller root of t² + 2θt − 1 = 0; for huge θ
            // (θ² would overflow) t ≈ 1/(2θ).
            let t = if theta.abs() > 1e150 {
                0.5 / theta
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            a[p][p] -= t * apq;
            a[q][q] += t * apq;
            a[p][q] = 0.0;
            a[q][p] = 0.0;
            let (arp, arq) = (a[r][p], a[r][q]);
            a[r][p] = c * arp - s * arq;
            a[p][r] = a[r][p];
            a[r][q] = s * arp + c * arq;
            a[q][r] = a[r][q];
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // Column k of v is the eigenvector of a[k][k]; sort by eigenvalue, largest first.
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let col = |k: usize| DVec3::new(v[0][k], v[1][k], v[2][k]);
    let [i0, i1, i2] = order;
    // Re-orthonormalise (rounding only) and make the basis right-handed.
    let e0 = col(i0).try_normalize()?;
    let e1 = (col(i1) - e0 * e0.dot(col(i1))).try_normalize()?;
    let e2 = e0.cross(e1);
    Some(Eigen64 {
        values: DVec3::new(a[i0][i0], a[i1][i1], a[i2][i2]),
        vectors: [e0, e1, e2],
        converged,
    })
}

// ---------------------------------------------------------------------------------------------
// OBB (10.1.4)
// ---------------------------------------------------------------------------------------------

/// Default for the `eps` of [`Obb::separating_axis`]: added to every `|(e_i¹, e_j²)|` so that
/// the cross-product axes of (nearly) parallel edges, which degenerate to ~0, cannot report a
/// spurious separation, and scales a slack against rounding in the centre offset. It makes the
/// test conservative by about `eps` times the boxes' size and distance.
pub const OBB_PARALLEL_EPS: f32 = 1e-6;

/// Where a volume lies relative to the plane `(p, n) + d = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneSide {
    /// `(p, n) + d > 0` for every point of the volume.
    Front,
    /// `(p, n) + d < 0` for every point of the volume.
    Back,
    /// The plane cuts or touches the volume (also the answer for a non-finite plane).
    Straddles,
}

/// An oriented box `p = center + Σ y_i·axes[i]`, `|y_i| ≤ half[i]`. `axes` are orthonormal and
/// right-handed, `half ≥ 0`; constructors here guarantee both.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obb {
    pub center: Vec3,
    pub axes: [Vec3; 3],
    pub half: Vec3,
}

impl Obb {
    /// A box rotated by `rotation` (normalised here); `None` for a zero or non-finite
    /// quaternion or non-finite centre/half-sizes. Negative half-sizes are taken as their
    /// absolute value.
    pub fn from_rotation(center: Vec3, rotation: Quat, half: Vec3) -> Option<Obb> {
        let len = rotation.length();
        if len.is_nan() || len.is_infinite() || len <= 1e-6 {
            return None;
        }
        let m = Mat3::from_quat(rotation * (1.0 / len));
        Obb {
            center,
            axes: [m.x_axis, m.y_axis, m.z_axis],
            half: half.abs(),
        }
        .checked()
    }

    /// The same box as an OBB with the world axes; `None` for an empty or non-finite box.
    pub fn from_aabb(b: &Aabb) -> Option<Obb> {
        if !b.is_valid() {
            return None;
        }
        let center = b.min * 0.5 + b.max * 0.5;
        Obb {
            center,
            axes: [Vec3::X, Vec3::Y, Vec3::Z],
            // Both corners measured as `contains_point` measures them, so they are inside.
            half: (b.max - center).max(center - b.min),
        }
        .checked()
    }

    /// The book's OBB: centre = vertex average, axes = eigenvectors of the covariance
    /// `M = (1/n)·Σ (v − c)(v − c)ᵀ` (largest variance first), half-sizes
    /// `s_i = max |(e_i, v − c)|`. Contains every point exactly; `None` for no points or a
    /// non-finite one. Degenerate sets (one point, collinear, coplanar, isotropic) still get an
    /// orthonormal basis.
    // ERRATUM (10.1.4): book code keeps the largest positive projection (no abs) and writes c = ave(v,n)/n; c = Σv/n, s_i = max |·|.
    pub fn from_points_book(points: &[Vec3]) -> Option<Obb> {
        let (c, axes) = principal_frame(points)?;
        Obb {
            center: c,
            axes,
            half: Vec3::ZERO,
        }
        .covering(points)
    }

    /// Tighter than [`Obb::from_points_book`]: same axes, but the centre is moved to the
    /// midpoint of each axis's min/max projection, so `s_i = (max − min)/2` (never larger).
    pub fn from_points(points: &[Vec3]) -> Option<Obb> {
        let (c, axes) = principal_frame(points)?;
        let book = Obb {
            center: c,
            axes,
            half: Vec3::ZERO,
        };
        let (lo, hi) = points.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| {
                let l = book.local(p);
                (lo.min(l), hi.max(l))
            },
        );
        let mid = lo * 0.5 + hi * 0.5;
        Obb {
            center: c + axes[0] * mid.x + axes[1] * mid.y + axes[2] * mid.z,
            axes,
            half: Vec3::ZERO,
        }
        .covering(points)
    }

    /// Sets `half` to the largest |local coordinate| of the points (the arithmetic of
    /// `contains_point`, so containment is exact).
    fn covering(mut self, points: &[Vec3]) -> Option<Obb> {
        self.half = points
            .iter()
            .fold(Vec3::ZERO, |h, &p| h.max(self.local(p).abs()));
        self.checked()
    }

    fn checked(self) -> Option<Obb> {
        let finite = self.center.is_finite()
            && self.half.is_finite()
            && self.axes.iter().all(|a| a.is_finite());
        finite.then_some(self)
    }

    /// The box coordinates `(e_i, p − center)` of a point.
    pub fn local(&self, p: Vec3) -> Vec3 {
        let d = p - self.center;
        Vec3::new(
            self.axes[0].dot(d),
            self.axes[1].dot(d),
            self.axes[2].dot(d),
        )
    }

    /// A direction in box coordinates `(e_i, v)`.
    fn local_dir(&self, v: Vec3) -> Vec3 {
        Vec3::new(
            self.axes[0].dot(v),
            self.axes[1].dot(v),
            self.axes[2].dot(v),
        )
    }

    pub fn contains_point(&self, p: Vec3) -> bool {
        self.local(p).abs().cmple(self.half).all()
    }

    /// Corner `i` takes `+half` along `axes[0]` iff `i & 1`, `axes[1]` iff `i & 2`,
    /// `axes[2]` iff `i & 4` (as [`Aabb::corners`]).
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            let s = |bit: usize, h: f32| if i & bit != 0 { h } else { -h };
            self.center
                + self.axes[0] * s(1, self.half.x)
                + self.axes[1] * s(2, self.half.y)
                + self.axes[2] * s(4, self.half.z)
        })
    }

    pub fn volume(&self) -> f32 {
        8.0 * self.half.x * self.half.y * self.half.z
    }

    /// The enclosing axis-aligned box: `center ± Σ |e_i|·s_i` (exact up to rounding).
    pub fn aabb(&self) -> Aabb {
        let ext = self.axes[0].abs() * self.half.x
            + self.axes[1].abs() * self.half.y
            + self.axes[2].abs() * self.half.z;
        Aabb {
            min: self.center - ext,
            max: self.center + ext,
        }
    }

    /// Half the box's extent along `n`, in units of `|n|`: `r = Σ s_i·|(e_i, n)|`.
    pub fn projected_radius(&self, n: Vec3) -> f32 {
        self.half.x * self.axes[0].dot(n).abs()
            + self.half.y * self.axes[1].dot(n).abs()
            + self.half.z * self.axes[2].dot(n).abs()
    }

    /// The box against the plane `(p, n) + d = 0` (`n` need not be unit): disjoint iff
    /// `r < |(c, n) + d|`, and then on the side of its centre. Touching counts as
    /// [`PlaneSide::Straddles`].
    pub fn classify_plane(&self, n: Vec3, d: f32) -> PlaneSide {
        let r = self.projected_radius(n);
        let s = self.center.dot(n) + d;
        if r < s.abs() {
            if s > 0.0 {
                PlaneSide::Front
            } else {
                PlaneSide::Back
            }
        } else {
            PlaneSide::Straddles
        }
    }

    /// Separating-axis test with [`OBB_PARALLEL_EPS`]: true unless one of the 15 axes
    /// separates the boxes. Touching boxes overlap.
    pub fn overlaps(&self, o: &Obb) -> bool {
        self.separating_axis(o, OBB_PARALLEL_EPS).is_none()
    }

    /// The first of the 15 candidate axes that separates the boxes, or `None` if they overlap:
    /// `0..3` are `self.axes[i]`, `3..6` are `o.axes[j]`, `6 + 3i + j` is
    /// `self.axes[i] × o.axes[j]`. `eps` is added to every `r_ij = |(e_i¹, e_j²)|` and, times
    /// the sum of `|c2 − c1|₁` and all half-sizes, to every `r1 + r2`; it can only turn
    /// "separated" into "overlapping", so a separating axis returned is always genuine (beyond
    /// rounding); `eps = 0` is the exact textbook test. Non-finite boxes are never separated.
    // ERRATUM (10.1.4): the book says projections overlap iff |(c1 − c2, l)| > r1 + r2; that is when l separates them.
    pub fn separating_axis(&self, o: &Obb, eps: f32) -> Option<usize> {
        let a = self.half.to_array();
        let b = o.half.to_array();
        // r[i][j] = (e_i¹, e_j²): box 2's axes in box 1's frame; ar = |r| + eps.
        let r: [[f32; 3]; 3] = std::array::from_fn(|i| self.local_dir(o.axes[i]).to_array());
        // (r above is indexed [j][i]; transpose into [i][j].)
        let r: [[f32; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| r[j][i]));
        let ar: [[f32; 3]; 3] = r.map(|row| row.map(|x| x.abs() + eps));
        // The centre offset c2 − c1 in box 1's frame.
        let t = self.local(o.center).to_array();
        // Rounding in `t` must not separate boxes that touch (flat ones included), so every
        // comparison also gets a slack of `eps` times the configuration's size.
        let size =
            t.iter().map(|x| x.abs()).sum::<f32>() + a.iter().sum::<f32>() + b.iter().sum::<f32>();
        let slack = eps * size;
        let sep = |dist: f32, ra: f32, rb: f32| dist.abs() > ra + rb + slack;

        for i in 0..3 {
            let rb = b[0] * ar[i][0] + b[1] * ar[i][1] + b[2] * ar[i][2];
            if sep(t[i], a[i], rb) {
                return Some(i);
            }
        }
        for j in 0..3 {
            let ra = a[0] * ar[0][j] + a[1] * ar[1][j] + a[2] * ar[2][j];
            let dist = t[0] * r[0][j] + t[1] * r[1][j] + t[2] * r[2][j];
            if sep(dist, ra, b[j]) {
                return Some(3 + j);
            }
        }
        // l = e_i¹ × e_j²: |(l, e_k¹)| = r_{m,j} with m the third index, and likewise for box 2.
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            for j in 0..3 {
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                let ra = a[i1] * ar[i2][j] + a[i2] * ar[i1][j];
                let rb = b[j1] * ar[i][j2] + b[j2] * ar[i][j1];
                let dist = t[i2] * r[i1][j] - t[i1] * r[i2][j];
                if sep(dist, ra, rb) {
                    return Some(6 + 3 * i + j);
                }
            }
        }
        None
    }

    /// The parameter interval `[t0, t1] ⊆ [0, t_max]` inside the box, or `None`: the ray is
    /// moved into box coordinates (a rotation, so `t` is unchanged) and clipped by the slabs
    /// `|y_i| ≤ s_i`.
    pub fn ray_interval(&self, ray: &Ray, t_max: f32) -> Option<(f32, f32)> {
        let local = Ray::new(self.local(ray.origin), self.local_dir(ray.dir))?;
        Aabb {
            min: -self.half,
            max: self.half,
        }
        .ray_interval(&local, t_max)
    }

    /// The entry parameter of [`Obb::ray_interval`].
    pub fn ray_hit(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        self.ray_interval(ray, t_max).map(|(t0, _)| t0)
    }

    /// An OBB containing both: [`Obb::from_points`] of the 16 corners (contains both boxes up
    /// to the rounding of the corners). `None` only on overflow or non-finite input.
    pub fn merge(&self, o: &Obb) -> Option<Obb> {
        let mut pts = [Vec3::ZERO; 16];
        pts[..8].copy_from_slice(&self.corners());
        pts[8..].copy_from_slice(&o.corners());
        Obb::from_points(&pts)
    }
}

/// The vertex average and the covariance eigenvectors (f64 throughout, then rounded).
fn principal_frame(points: &[Vec3]) -> Option<(Vec3, [Vec3; 3])> {
    let c = mean(points)?;
    let mut m = [[0.0f64; 3]; 3];
    for p in points {
        let d = (p.as_dvec3() - c).to_array();
        for (row, di) in m.iter_mut().zip(d) {
            for (x, dj) in row.iter_mut().zip(d) {
                *x += di * dj;
            }
        }
    }
    let inv_n = 1.0 / points.len() as f64;
    let m = m.map(|row| row.map(|x| x * inv_n));
    let e = jacobi(m, JACOBI_TOL, JACOBI_MAX_SWEEPS)?;
    let axes = e.vectors.map(|v| v.as_vec3());
    let center = c.as_vec3();
    (center.is_finite() && axes.iter().all(|a| a.is_finite())).then_some((center, axes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Modest case counts; no regression files written into the source tree.
    fn config() -> ProptestConfig {
        ProptestConfig {
            failure_persistence: None,
            ..ProptestConfig::with_cases(64)
        }
    }

    // ---- strategies ----------------------------------------------------------------------

    fn vec3(r: f32) -> impl Strategy<Value = Vec3> {
        (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn rotation() -> impl Strategy<Value = Quat> {
        prop_oneof![
            1 => Just(Quat::IDENTITY),
            1 => Just(Quat::from_rotation_z(std::f32::consts::FRAC_PI_4)),
            6 => (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
                .prop_filter("non-zero quaternion", |(x, y, z, w)| {
                    x * x + y * y + z * z + w * w > 0.01
                })
                .prop_map(|(x, y, z, w)| Quat::from_xyzw(x, y, z, w).normalize()),
        ]
    }

    fn half_sizes() -> impl Strategy<Value = Vec3> {
        prop_oneof![
            1 => Just(Vec3::ZERO),
            1 => (0.0f32..3.0).prop_map(|x| Vec3::new(x, 0.0, x * 0.5)),
            6 => (0.0f32..3.0, 0.0f32..3.0, 0.0f32..3.0).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
        ]
    }

    fn obb() -> impl Strategy<Value = Obb> {
        (vec3(5.0), rotation(), half_sizes())
            .prop_map(|(c, q, h)| Obb::from_rotation(c, q, h).unwrap())
    }

    /// Points scattered in a random rotated, translated, anisotropic box (flat and collinear
    /// clouds included).
    fn cloud() -> impl Strategy<Value = Vec<Vec3>> {
        (
            vec3(20.0),
            rotation(),
            half_sizes(),
            prop::collection::vec(vec3(1.0), 1..40),
        )
            .prop_map(|(c, q, h, u)| u.into_iter().map(|u| c + q * (u * h)).collect())
    }

    fn sphere() -> impl Strategy<Value = Sphere> {
        (vec3(5.0), 0.0f32..3.0).prop_map(|(c, r)| Sphere::new(c, r).unwrap())
    }

    fn ray() -> impl Strategy<Value = Ray> {
        let dir = prop_oneof![
            Just(Vec3::X),
            Just(-Vec3::Y),
            Just(Vec3::new(1.0, 1.0, 0.0)),
            Just(Vec3::new(-1.0, 1.0, 1.0)),
            vec3(1.0).prop_filter("non-zero", |d| d.length() > 0.05),
        ];
        (vec3(10.0), dir).prop_map(|(o, d)| Ray::new(o, d).unwrap())
    }

    // ---- helpers -------------------------------------------------------------------------

    fn close(a: f32, b: f32, tol: f32) -> bool {
        (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
    }

    fn assert_orthonormal_right_handed(e: &[Vec3; 3]) {
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((e[i].dot(e[j]) - want).abs() < 1e-5, "{e:?}");
            }
        }
        assert!((e[0].cross(e[1]) - e[2]).length() < 1e-5, "{e:?}");
    }

    /// Projection interval of a corner set on `l` (brute force).
    fn interval(pts: &[Vec3], l: Vec3) -> (f32, f32) {
        pts.iter()
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.dot(l)), hi.max(p.dot(l)))
            })
    }

    /// The 15 SAT axes in world space, in `separating_axis`'s numbering.
    fn sat_axes(a: &Obb, b: &Obb) -> Vec<Vec3> {
        let mut v: Vec<Vec3> = a.axes.iter().chain(&b.axes).copied().collect();
        for ea in &a.axes {
            for eb in &b.axes {
                v.push(ea.cross(*eb));
            }
        }
        v
    }

    /// Points on the box: corners, edge midpoints, face centres, centre.
    fn samples(o: &Obb) -> Vec<Vec3> {
        let mut v = Vec::new();
        for x in [-1.0f32, 0.0, 1.0] {
            for y in [-1.0f32, 0.0, 1.0] {
                for z in [-1.0f32, 0.0, 1.0] {
                    let y_ = Vec3::new(x, y, z) * o.half;
                    v.push(o.center + o.axes[0] * y_.x + o.axes[1] * y_.y + o.axes[2] * y_.z);
                }
            }
        }
        v
    }

    fn grown(o: &Obb, by: f32) -> Obb {
        Obb {
            half: o.half + by,
            ..*o
        }
    }

    /// Ray-interval check against sampling: every sample inside a slightly shrunk volume lies
    /// in the reported interval; the interval's ends and midpoint lie in a slightly grown one.
    fn check_ray(
        ray: &Ray,
        t_max: f32,
        got: Option<(f32, f32)>,
        inside_shrunk: impl Fn(Vec3) -> bool,
        inside_grown: impl Fn(Vec3) -> bool,
    ) {
        let steps = 400;
        for k in 0..=steps {
            let t = t_max * k as f32 / steps as f32;
            if inside_shrunk(ray.at(t)) {
                let (t0, t1) = got.unwrap_or_else(|| panic!("missed sample t = {t}"));
                assert!(t0 - 1e-3 <= t && t <= t1 + 1e-3, "t = {t} outside {got:?}");
            }
        }
        if let Some((t0, t1)) = got {
            assert!(0.0 <= t0 && t0 <= t1 && t1 <= t_max, "{got:?}");
            for t in [t0, t1, 0.5 * (t0 + t1)] {
                assert!(inside_grown(ray.at(t)), "t = {t} of {got:?} not inside");
            }
        }
    }

    // ---- sphere --------------------------------------------------------------------------

    #[test]
    fn bounding_sphere_from_centroid_contains_every_point() {
        // Fact 33; the radius is the largest distance, not its square root (erratum).
        let pts = [
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(2.0, 3.0, 0.0),
        ];
        let s = Sphere::from_points(&pts).unwrap();
        assert_eq!(s.center, Vec3::new(2.0, 1.0, 0.0));
        assert!(close(s.radius, 5.0f32.sqrt(), 1e-6));
        assert!(pts.iter().all(|&p| s.contains_point(p)));
        assert_eq!(Sphere::from_points(&[]), None);
        assert_eq!(
            Sphere::from_points(&[Vec3::ONE, Vec3::new(0.0, f32::NAN, 0.0)]),
            None
        );
        let one = Sphere::from_points(&[Vec3::ONE]).unwrap();
        assert_eq!((one.center, one.radius), (Vec3::ONE, 0.0));
        assert!(one.contains_point(Vec3::ONE));
    }

    #[test]
    fn spheres_intersect_iff_centre_distance_below_radius_sum() {
        // Fact 33: |c1 − c2| < r1 + r2 overlaps, > does not; touching (=) overlaps here.
        let a = Sphere::new(Vec3::ZERO, 1.0).unwrap();
        let at = |x: f32, r: f32| Sphere::new(Vec3::new(x, 0.0, 0.0), r).unwrap();
        assert!(a.overlaps(&at(2.9, 2.0)));
        assert!(!a.overlaps(&at(3.1, 2.0)));
        assert!(a.overlaps(&at(3.0, 2.0)) && at(3.0, 2.0).overlaps(&a));
        assert!(a.overlaps(&a));
        assert!(a.overlaps(&at(0.1, 0.0)), "a point inside");
        assert_eq!(Sphere::new(Vec3::ZERO, -1.0), None);
        assert_eq!(Sphere::new(Vec3::ZERO, f32::NAN), None);
    }

    #[test]
    fn sphere_aabb_overlap_cases() {
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let s = |c: Vec3, r: f32| Sphere::new(c, r).unwrap();
        // Face, edge and corner regions, touching and just missing.
        assert!(s(Vec3::new(2.0, 0.5, 0.5), 1.0).overlaps_aabb(&b));
        assert!(!s(Vec3::new(2.0, 0.5, 0.5), 0.99).overlaps_aabb(&b));
        let e = Vec3::new(2.0, 2.0, 0.5); // distance √2 from the edge x = y = 1
        assert!(s(e, 1.4143).overlaps_aabb(&b) && !s(e, 1.4141).overlaps_aabb(&b));
        let c = Vec3::splat(2.0); // distance √3 from the corner (1, 1, 1)
        assert!(s(c, 1.7321).overlaps_aabb(&b) && !s(c, 1.732).overlaps_aabb(&b));
        assert!(s(Vec3::splat(0.5), 0.0).overlaps_aabb(&b), "inside");
        assert!(!s(Vec3::splat(0.5), 10.0).overlaps_aabb(&Aabb::EMPTY));
    }

    #[test]
    fn sphere_ray_analytic_cases() {
        let s = Sphere::new(Vec3::ZERO, 1.0).unwrap();
        let r = |o: Vec3, d: Vec3| Ray::new(o, d).unwrap();
        let inf = f32::INFINITY;
        assert_eq!(
            s.ray_interval(&r(Vec3::new(-5.0, 0.0, 0.0), Vec3::X), inf),
            Some((4.0, 6.0))
        );
        // Non-unit direction: t is the ray parameter.
        assert_eq!(
            s.ray_interval(&r(Vec3::new(-5.0, 0.0, 0.0), 2.0 * Vec3::X), inf),
            Some((2.0, 3.0))
        );
        assert_eq!(s.ray_hit(&r(Vec3::ZERO, Vec3::Y), inf), Some(0.0), "inside");
        assert_eq!(
            s.ray_interval(&r(Vec3::new(-5.0, 1.0, 0.0), Vec3::X), inf),
            Some((5.0, 5.0)),
            "tangent"
        );
        assert_eq!(
            s.ray_hit(&r(Vec3::new(-5.0, 1.01, 0.0), Vec3::X), inf),
            None
        );
        assert_eq!(
            s.ray_hit(&r(Vec3::new(-5.0, 0.0, 0.0), -Vec3::X), inf),
            None
        );
        assert_eq!(s.ray_hit(&r(Vec3::new(-5.0, 0.0, 0.0), Vec3::X), 3.9), None);
        assert_eq!(
            s.ray_interval(&r(Vec3::new(-5.0, 0.0, 0.0), Vec3::X), 5.0),
            Some((4.0, 5.0))
        );
        let point = Sphere::new(Vec3::ONE, 0.0).unwrap();
        assert_eq!(point.ray_hit(&r(Vec3::ZERO, Vec3::ONE), inf), Some(1.0));
    }

    #[test]
    fn sphere_merge_cases() {
        let s = |x: f32, r: f32| Sphere::new(Vec3::new(x, 0.0, 0.0), r).unwrap();
        let m = s(0.0, 1.0).merge(s(4.0, 1.0));
        assert!(
            close(m.radius, 3.0, 1e-6) && (m.center - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6
        );
        assert_eq!(s(0.0, 5.0).merge(s(1.0, 1.0)), s(0.0, 5.0), "nested");
        assert_eq!(s(1.0, 1.0).merge(s(0.0, 5.0)), s(0.0, 5.0), "nested");
        assert_eq!(s(1.0, 2.0).merge(s(1.0, 2.0)), s(1.0, 2.0), "equal");
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn sphere_from_points_is_centroid_and_max_distance(pts in cloud()) {
            let s = Sphere::from_points(&pts).unwrap();
            prop_assert!(pts.iter().all(|&p| s.contains_point(p)));
            let n = pts.len() as f64;
            let c = pts.iter().fold(DVec3::ZERO, |a, p| a + p.as_dvec3()) / n;
            let r = pts.iter().map(|p| (p.as_dvec3() - c).length()).fold(0.0, f64::max);
            prop_assert!((s.center.as_dvec3() - c).length() < 1e-4);
            prop_assert!((f64::from(s.radius) - r).abs() < 1e-4);
        }

        #[test]
        fn sphere_overlap_matches_centre_distance(a in sphere(), b in sphere()) {
            let d = (a.center.as_dvec3() - b.center.as_dvec3()).length();
            let sum = f64::from(a.radius) + f64::from(b.radius);
            prop_assume!((d - sum).abs() > 1e-4);
            prop_assert_eq!(a.overlaps(&b), d < sum);
            prop_assert_eq!(a.overlaps(&b), b.overlaps(&a));
        }

        #[test]
        fn sphere_aabb_overlap_matches_sampling(s in sphere(), c in vec3(5.0), e in vec3(3.0)) {
            let b = Aabb::new(c, c + e.abs());
            // Any sample of the ball inside the box proves overlap.
            let mut hit = false;
            for x in -4..=4 {
                for y in -4..=4 {
                    for z in -4..=4 {
                        let u = Vec3::new(x as f32, y as f32, z as f32) / 4.0;
                        if u.length() <= 1.0 && b.contains_point(s.center + u * s.radius) {
                            hit = true;
                        }
                    }
                }
            }
            if hit {
                prop_assert!(s.overlaps_aabb(&b));
            }
            // An overlap has a witness: the box point nearest the centre.
            if s.overlaps_aabb(&b) {
                let q = s.center.clamp(b.min, b.max);
                prop_assert!(b.contains_point(q));
                prop_assert!((q - s.center).length() <= s.radius * (1.0 + 1e-5) + 1e-6);
            }
        }

        #[test]
        fn sphere_merge_is_smallest_enclosing(a in sphere(), b in sphere(), dirs in prop::collection::vec(vec3(1.0), 8)) {
            let m = a.merge(b);
            let d = (a.center - b.center).length();
            let want = a.radius.max(b.radius).max((d + a.radius + b.radius) * 0.5);
            prop_assert!(close(m.radius, want, 1e-5));
            let grown = Sphere { radius: m.radius * (1.0 + 1e-5) + 1e-5, ..m };
            for u in dirs.iter().filter_map(|u| u.try_normalize()) {
                for s in [a, b] {
                    prop_assert!(grown.contains_point(s.center + u * s.radius));
                }
            }
            prop_assert!(m.aabb().contains_point(m.center + Vec3::X * m.radius));
        }

        #[test]
        fn sphere_ray_matches_sampling(s in sphere(), r in ray()) {
            let t_max = 30.0;
            let got = s.ray_interval(&r, t_max);
            let shrunk = Sphere { radius: (s.radius - 1e-3).max(0.0), ..s };
            let grown = Sphere { radius: s.radius + 1e-3, ..s };
            check_ray(&r, t_max, got, |p| shrunk.radius > 0.0 && shrunk.contains_point(p), |p| grown.contains_point(p));
        }
    }

    // ---- k-DOP ---------------------------------------------------------------------------

    fn check_kdop_of_points<const N: usize>(pts: &[Vec3])
    where
        Kdop<N>: KdopDirections<N>,
    {
        let k = Kdop::<N>::from_points(pts).unwrap();
        assert!(pts.iter().all(|&p| k.contains_point(p)));
        // Support tightness: each slab's min and max are attained by some point.
        for (i, n) in Kdop::<N>::directions().iter().enumerate() {
            assert!(pts.iter().any(|p| p.dot(*n) == k.min[i]));
            assert!(pts.iter().any(|p| p.dot(*n) == k.max[i]));
        }
        // The axis slabs are the AABB.
        assert_eq!(k.aabb(), Aabb::from_points(pts).unwrap());
    }

    #[test]
    fn kdop_direction_sets() {
        assert_eq!(Kdop6::directions(), [Vec3::X, Vec3::Y, Vec3::Z]);
        let d14 = Kdop14::directions();
        let d18 = Kdop18::directions();
        let d26 = Kdop26::directions();
        assert_eq!(&d14[..3], &Kdop6::directions()[..]);
        assert_eq!(&d18[..3], &Kdop6::directions()[..]);
        // 14: the 4 cube diagonals; 18: the 6 edge diagonals; 26 = both, all distinct.
        assert!(d14[3..].iter().all(|n| n.abs() == Vec3::ONE));
        assert!(d18[3..]
            .iter()
            .all(|n| n.abs().element_sum() == 2.0 && n.abs().max_element() == 1.0));
        assert!(d14.iter().chain(&d18[3..]).all(|n| d26.contains(n)));
        for (i, a) in d26.iter().enumerate() {
            for b in &d26[i + 1..] {
                assert!(a.cross(*b) != Vec3::ZERO, "parallel directions {a} {b}");
            }
        }
    }

    #[test]
    fn kdop6_is_exactly_the_aabb() {
        let pts = [
            Vec3::new(5.0, -1.0, 2.0),
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 3.0),
        ];
        let k = Kdop6::from_points(&pts).unwrap();
        let b = Aabb::from_points(&pts).unwrap();
        assert_eq!(Aabb::from(k), b);
        assert_eq!(Kdop6::from(b), k);
        assert_eq!(Kdop6::from_aabb(&Aabb::EMPTY), Kdop6::EMPTY);
        assert!(Kdop26::from_aabb(&Aabb::EMPTY).is_empty());
        assert!(Kdop26::EMPTY.aabb().is_empty());
        assert_eq!(Kdop14::from_points(&[]), None);
        assert_eq!(Kdop14::from_points(&[Vec3::new(0.0, 0.0, f32::NAN)]), None);
        let one = Kdop26::from_points(&[Vec3::ONE]).unwrap();
        assert!(one.contains_point(Vec3::ONE) && !one.contains_point(Vec3::new(1.0, 1.0, 1.001)));
        // An infinite box gives infinite slabs, not NaN.
        let inf = Aabb::new(
            Vec3::new(f32::NEG_INFINITY, 0.0, 0.0),
            Vec3::new(0.0, f32::INFINITY, 1.0),
        );
        let k = Kdop26::from_aabb(&inf);
        assert!(k.min.iter().chain(&k.max).all(|v| !v.is_nan()));
        assert!(k.contains_point(Vec3::new(-1e30, 1e30, 0.5)));
    }

    #[test]
    fn kdop_diagonal_slabs_cut_corners() {
        // The tetrahedron-ish set: a 14-DOP cuts off the AABB corner (1, 1, 1).
        let pts = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let k6 = Kdop6::from_points(&pts).unwrap();
        let k14 = Kdop14::from_points(&pts).unwrap();
        let k18 = Kdop18::from_points(&pts).unwrap();
        assert!(k6.contains_point(Vec3::ONE));
        assert!(!k14.contains_point(Vec3::ONE));
        assert!(!k18.contains_point(Vec3::new(1.0, 1.0, 0.0)));
        assert!(k14.contains_point(Vec3::splat(1.0 / 3.0)));
        // Point sets whose AABBs overlap but whose 14-DOPs do not.
        let far = pts.map(|p| Vec3::ONE * 1.9 - p);
        let a6 = Kdop6::from_points(&far).unwrap();
        assert!(k6.overlaps(&a6));
        assert!(!k14.overlaps(&Kdop14::from_points(&far).unwrap()));
        // Touching k-DOPs overlap.
        let shifted = pts.map(|p| p + Vec3::X);
        assert!(k26(&pts).overlaps(&k26(&shifted)));
    }

    fn k26(p: &[Vec3]) -> Kdop26 {
        Kdop26::from_points(p).unwrap()
    }

    #[test]
    fn kdop_ray_analytic_cases() {
        let unit = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let k = Kdop26::from_aabb(&unit);
        let r = |o: Vec3, d: Vec3| Ray::new(o, d).unwrap();
        // Along the diagonal through two corners; the diagonal slabs do not shorten it.
        assert_eq!(
            k.ray_interval(&r(Vec3::splat(-1.0), Vec3::ONE), 10.0),
            Some((1.0, 2.0))
        );
        // Touching a corner only.
        assert_eq!(
            Kdop14::from_aabb(&unit).ray_interval(
                &r(Vec3::new(0.0, 2.0, 1.0), Vec3::new(1.0, -1.0, 0.0)),
                10.0
            ),
            Some((1.0, 1.0))
        );
        // A 26-DOP of a point cloud is cut by diagonal slabs: the ray x = y = 0.9 along z
        // crosses the AABB of the tetrahedron corners but not its 26-DOP.
        let tet = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let ray = r(Vec3::new(0.9, 0.9, -1.0), Vec3::Z);
        assert!(Kdop6::from_points(&tet)
            .unwrap()
            .ray_hit(&ray, 10.0)
            .is_some());
        assert_eq!(k26(&tet).ray_hit(&ray, 10.0), None);
        assert_eq!(Kdop26::EMPTY.ray_hit(&ray, 10.0), None);
        // Origin inside.
        assert_eq!(
            k.ray_interval(&r(Vec3::splat(0.5), Vec3::X), 10.0),
            Some((0.0, 0.5))
        );
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn kdops_contain_their_points_and_touch_them(pts in cloud()) {
            check_kdop_of_points::<3>(&pts);
            check_kdop_of_points::<7>(&pts);
            check_kdop_of_points::<9>(&pts);
            check_kdop_of_points::<13>(&pts);
            prop_assert_eq!(Kdop6::from_points(&pts).unwrap().aabb(), Aabb::from_points(&pts).unwrap());
        }

        #[test]
        fn more_directions_are_no_larger(pts in cloud(), probes in prop::collection::vec(vec3(1.0), 64)) {
            let (k6, k14, k18, k26) = (
                Kdop6::from_points(&pts).unwrap(),
                Kdop14::from_points(&pts).unwrap(),
                Kdop18::from_points(&pts).unwrap(),
                Kdop26::from_points(&pts).unwrap(),
            );
            // Probe points spread over (a bit more than) the AABB.
            let b = k6.aabb();
            for u in probes {
                let p = b.center() + u * (b.extent() * 0.6 + 0.1);
                if k26.contains_point(p) {
                    prop_assert!(k14.contains_point(p) && k18.contains_point(p));
                }
                if k14.contains_point(p) || k18.contains_point(p) {
                    prop_assert!(k6.contains_point(p));
                }
            }
        }

        #[test]
        fn kdop_merge_is_the_union_kdop(a in cloud(), b in cloud()) {
            let all: Vec<Vec3> = a.iter().chain(&b).copied().collect();
            prop_assert_eq!(k26(&a).merge(k26(&b)), k26(&all));
            prop_assert_eq!(Kdop26::EMPTY.merge(k26(&a)), k26(&a));
        }

        #[test]
        fn kdop_overlap_is_implied_by_a_shared_point(a in cloud(), b in cloud(), shared in any::<bool>()) {
            let mut b = b;
            if shared {
                b.push(a[0]);
            }
            let (ka, kb) = (Kdop18::from_points(&a).unwrap(), Kdop18::from_points(&b).unwrap());
            let common = a.iter().any(|&p| kb.contains_point(p)) || b.iter().any(|&p| ka.contains_point(p));
            if common {
                prop_assert!(ka.overlaps(&kb) && kb.overlaps(&ka));
            }
            if !ka.overlaps(&kb) {
                prop_assert!(!common);
            }
            // Conservative against the AABB: a 6-DOP miss implies an 18-DOP miss.
            if !Kdop6::from_points(&a).unwrap().overlaps(&Kdop6::from_points(&b).unwrap()) {
                prop_assert!(!ka.overlaps(&kb));
            }
        }

        #[test]
        fn kdop_from_aabb_is_the_kdop_of_its_corners(c in vec3(10.0), e in vec3(5.0)) {
            let b = Aabb::new(c, c + e.abs());
            prop_assert_eq!(Kdop26::from_aabb(&b), k26(&b.corners()));
            prop_assert_eq!(Kdop14::from_aabb(&b).aabb(), b);
        }

        #[test]
        fn kdop_ray_matches_sampling(pts in cloud(), r in ray()) {
            let t_max = 60.0;
            let k = k26(&pts);
            let got = k.ray_interval(&r, t_max);
            let widen = |d: f32| {
                let mut w = k;
                w.min.iter_mut().for_each(|v| *v -= d);
                w.max.iter_mut().for_each(|v| *v += d);
                w
            };
            let (shrunk, grown) = (widen(-1e-3), widen(1e-3));
            check_ray(&r, t_max, got, |p| !shrunk.is_empty() && shrunk.contains_point(p), |p| grown.contains_point(p));
            // A 6-DOP ray test is the AABB's, bit for bit.
            let k6 = Kdop6::from_points(&pts).unwrap();
            prop_assert_eq!(k6.ray_interval(&r, t_max), k6.aabb().ray_interval(&r, t_max));
        }
    }

    // ---- Jacobi --------------------------------------------------------------------------

    fn check_eigen(m: Mat3, e: &SymEigen) {
        assert!(e.converged);
        assert_orthonormal_right_handed(&e.vectors);
        let scale = 1.0 + m.to_cols_array().iter().fold(0.0f32, |a, x| a.max(x.abs()));
        for (v, l) in e.vectors.iter().zip(e.values.to_array()) {
            assert!((m * *v - *v * l).length() < 1e-5 * scale, "{m:?} {e:?}");
        }
        assert!(e.values.x >= e.values.y && e.values.y >= e.values.z);
        // Invariants: trace, sum of principal 2×2 minors, determinant.
        let [l0, l1, l2] = e.values.to_array().map(f64::from);
        let a: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| f64::from(m.col(j)[i])));
        let trace = a[0][0] + a[1][1] + a[2][2];
        let minors = a[0][0] * a[1][1] - a[0][1] * a[1][0] + a[0][0] * a[2][2] - a[0][2] * a[2][0]
            + a[1][1] * a[2][2]
            - a[1][2] * a[2][1];
        let det = f64::from(m.determinant());
        let s = f64::from(scale);
        assert!((l0 + l1 + l2 - trace).abs() < 1e-5 * s);
        assert!((l0 * l1 + l0 * l2 + l1 * l2 - minors).abs() < 1e-5 * s * s);
        assert!((l0 * l1 * l2 - det).abs() < 1e-5 * s * s * s);
    }

    fn sym(q: Quat, d: Vec3) -> Mat3 {
        let r = Mat3::from_quat(q);
        r * Mat3::from_diagonal(d) * r.transpose()
    }

    #[test]
    fn jacobi_diagonal_and_degenerate_matrices() {
        let e = sym_eigen(Mat3::from_diagonal(Vec3::new(1.0, 3.0, 2.0))).unwrap();
        assert_eq!(e.values, Vec3::new(3.0, 2.0, 1.0));
        assert_eq!(e.vectors.map(Vec3::abs), [Vec3::Y, Vec3::Z, Vec3::X]);
        check_eigen(Mat3::from_diagonal(Vec3::new(1.0, 3.0, 2.0)), &e);
        for m in [
            Mat3::ZERO,
            Mat3::IDENTITY * 7.0,
            Mat3::from_diagonal(Vec3::new(0.0, 0.0, -2.0)),
        ] {
            check_eigen(m, &sym_eigen(m).unwrap());
        }
        // Rank one (collinear points' covariance): u uᵀ.
        let u = Vec3::new(1.0, 2.0, -2.0) / 3.0;
        let m = Mat3::from_cols(u * u.x, u * u.y, u * u.z);
        let e = sym_eigen(m).unwrap();
        check_eigen(m, &e);
        assert!((e.values - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-6);
        assert!(e.vectors[0].dot(u).abs() > 1.0 - 1e-6);
        // Only the symmetric part counts; non-finite input is refused.
        let skew = Mat3::from_cols(
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::ZERO,
        );
        assert_eq!(sym_eigen(skew).unwrap().values, Vec3::ZERO);
        assert_eq!(
            sym_eigen(Mat3::from_diagonal(Vec3::new(1.0, f32::NAN, 0.0))),
            None
        );
        assert_eq!(sym_eigen(Mat3::IDENTITY * f32::INFINITY), None);
        // A sweep limit of zero reports non-convergence but still an orthonormal basis.
        let m = sym(Quat::from_rotation_x(0.3), Vec3::new(1.0, 2.0, 3.0));
        let e = sym_eigen_with(m, JACOBI_TOL, 0).unwrap();
        assert!(!e.converged);
        assert_orthonormal_right_handed(&e.vectors);
    }

    #[test]
    fn jacobi_repeated_eigenvalues() {
        let q = Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7);
        let m = sym(q, Vec3::new(2.0, 2.0, 5.0));
        let e = sym_eigen(m).unwrap();
        check_eigen(m, &e);
        assert!((e.values - Vec3::new(5.0, 2.0, 2.0)).length() < 1e-5);
        let axis = Mat3::from_quat(q).z_axis;
        assert!(e.vectors[0].dot(axis).abs() > 1.0 - 1e-5);
        assert!(e.vectors[1].dot(axis).abs() < 1e-4 && e.vectors[2].dot(axis).abs() < 1e-4);
        let m = sym(q, Vec3::splat(-3.0));
        check_eigen(m, &sym_eigen(m).unwrap());
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn jacobi_solves_random_symmetric_matrices(v in prop::collection::vec(-10.0f32..10.0, 6)) {
            let m = Mat3::from_cols(
                Vec3::new(v[0], v[1], v[2]),
                Vec3::new(v[1], v[3], v[4]),
                Vec3::new(v[2], v[4], v[5]),
            );
            check_eigen(m, &sym_eigen(m).unwrap());
        }

        #[test]
        fn jacobi_recovers_constructed_spectra(q in rotation(), d in vec3(10.0)) {
            let m = sym(q, d);
            let e = sym_eigen(m).unwrap();
            check_eigen(m, &e);
            let mut want = d.to_array();
            want.sort_by(|a, b| b.total_cmp(a));
            prop_assert!((e.values - Vec3::from(want)).length() < 1e-4);
        }
    }

    // ---- OBB -----------------------------------------------------------------------------

    #[test]
    fn obb_from_points_degenerate_sets() {
        assert_eq!(Obb::from_points(&[]), None);
        assert_eq!(
            Obb::from_points_book(&[Vec3::new(f32::INFINITY, 0.0, 0.0)]),
            None
        );
        let one = Obb::from_points(&[Vec3::ONE]).unwrap();
        assert_eq!((one.center, one.half), (Vec3::ONE, Vec3::ZERO));
        assert_orthonormal_right_handed(&one.axes);
        assert!(one.contains_point(Vec3::ONE));
        let line: Vec<Vec3> = (0..5)
            .map(|i| Vec3::new(1.0, 2.0, 2.0) * i as f32)
            .collect();
        let cube = Aabb::new(Vec3::ZERO, Vec3::ONE).corners();
        let plane: Vec<Vec3> = (0..9)
            .map(|i| Vec3::new((i % 3) as f32, (i / 3) as f32, 0.0))
            .collect();
        for pts in [&line[..], &cube[..], &plane[..]] {
            for o in [
                Obb::from_points(pts).unwrap(),
                Obb::from_points_book(pts).unwrap(),
            ] {
                assert_orthonormal_right_handed(&o.axes);
                assert!(pts.iter().all(|&p| o.contains_point(p)));
            }
        }
        let o = Obb::from_points(&line).unwrap();
        assert!(o.axes[0].dot(Vec3::new(1.0, 2.0, 2.0) / 3.0).abs() > 1.0 - 1e-6);
        assert!(close(o.half.x, 6.0, 1e-5) && o.half.y < 1e-5 && o.half.z < 1e-5);
        let o = Obb::from_points(&plane).unwrap();
        assert!(
            o.axes[2].z.abs() > 1.0 - 1e-6 && o.half.z < 1e-6,
            "normal of the plane"
        );
    }

    #[test]
    fn book_obb_needs_the_absolute_projection() {
        // Skewed set: mean at 0 but the extreme points are on the negative side. The largest
        // positive projection (book code) would cut off (−3, 0, 0).
        let pts = [
            Vec3::new(-3.0, 0.0, 0.0),
            Vec3::new(1.0, 0.1, 0.0),
            Vec3::new(1.0, -0.1, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
        ];
        let o = Obb::from_points_book(&pts).unwrap();
        assert_eq!(o.center, Vec3::ZERO);
        assert!(close(o.half.x, 3.0, 1e-6));
        assert!(pts.iter().all(|&p| o.contains_point(p)));
        let tight = Obb::from_points(&pts).unwrap();
        assert!(
            close(tight.half.x, 2.0, 1e-6)
                && (tight.center - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-6
        );
    }

    #[test]
    fn obb_aabb_conversions() {
        let b = Aabb::new(Vec3::new(-1.0, 2.0, 0.5), Vec3::new(3.0, 2.5, 0.5));
        let o = Obb::from_aabb(&b).unwrap();
        assert_eq!(o.aabb(), b);
        assert!(b.corners().iter().all(|&p| o.contains_point(p)));
        assert_eq!(Obb::from_aabb(&Aabb::EMPTY), None);
        // A cube turned 45° about z: its AABB is √2 wider in x and y.
        let o = Obb::from_rotation(
            Vec3::ZERO,
            Quat::from_rotation_z(std::f32::consts::FRAC_PI_4),
            Vec3::ONE,
        )
        .unwrap();
        let a = o.aabb();
        assert!((a.max - Vec3::new(2f32.sqrt(), 2f32.sqrt(), 1.0)).length() < 1e-6);
        assert!((a.min + a.max).length() < 1e-6);
        assert!(close(o.volume(), 8.0, 1e-6));
        assert_eq!(
            Obb::from_rotation(Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0), Vec3::ONE),
            None
        );
    }

    #[test]
    fn obb_ray_analytic_cases() {
        let r = |o: Vec3, d: Vec3| Ray::new(o, d).unwrap();
        let diamond = Obb::from_rotation(
            Vec3::ZERO,
            Quat::from_rotation_z(std::f32::consts::FRAC_PI_4),
            Vec3::ONE,
        )
        .unwrap();
        let (t0, t1) = diamond
            .ray_interval(&r(Vec3::new(-5.0, 0.0, 0.0), Vec3::X), 100.0)
            .unwrap();
        assert!(close(t0, 5.0 - 2f32.sqrt(), 1e-6) && close(t1, 5.0 + 2f32.sqrt(), 1e-6));
        // Misses through the cut-off AABB corner; starts inside; parallel outside.
        let through_aabb_corner = r(Vec3::new(-1.0, 3.5, 0.0), Vec3::new(1.0, -1.0, 0.0));
        assert!(diamond
            .aabb()
            .ray_interval(&through_aabb_corner, 100.0)
            .is_some());
        assert_eq!(diamond.ray_hit(&through_aabb_corner, 100.0), None);
        assert_eq!(
            diamond.ray_hit(&r(Vec3::ZERO, Vec3::new(0.3, 1.0, 0.2)), 100.0),
            Some(0.0)
        );
        let b = Obb::from_aabb(&Aabb::new(Vec3::ZERO, Vec3::ONE)).unwrap();
        assert_eq!(
            b.ray_interval(&r(Vec3::new(-1.0, 0.5, 0.5), Vec3::X), 10.0),
            Some((1.0, 2.0))
        );
        assert_eq!(
            b.ray_interval(&r(Vec3::new(0.5, 1.5, -3.0), Vec3::Z), 10.0),
            None
        );
        assert_eq!(
            b.ray_interval(&r(Vec3::splat(-1.0), Vec3::ONE), 10.0),
            Some((1.0, 2.0)),
            "corner to corner"
        );
        assert_eq!(
            b.ray_interval(
                &r(Vec3::new(0.0, 2.0, 1.0), Vec3::new(1.0, -1.0, 0.0)),
                10.0
            ),
            Some((1.0, 1.0)),
            "grazes a corner"
        );
    }

    #[test]
    fn obb_plane_cases() {
        let o = Obb::from_rotation(
            Vec3::ZERO,
            Quat::from_rotation_z(std::f32::consts::FRAC_PI_4),
            Vec3::ONE,
        )
        .unwrap();
        let s2 = 2f32.sqrt();
        assert_eq!(o.classify_plane(Vec3::X, -1.5), PlaneSide::Back);
        assert_eq!(o.classify_plane(Vec3::X, 1.5), PlaneSide::Front);
        assert_eq!(o.classify_plane(Vec3::X, -1.3), PlaneSide::Straddles);
        assert_eq!(
            o.classify_plane(Vec3::new(1.0, 1.0, 0.0), -1.01 * s2),
            PlaneSide::Back,
            "non-unit normal"
        );
        assert_eq!(
            o.classify_plane(Vec3::ZERO, 1.0),
            PlaneSide::Front,
            "constant plane function"
        );
        assert_eq!(
            o.classify_plane(Vec3::new(f32::NAN, 0.0, 0.0), 1.0),
            PlaneSide::Straddles
        );
    }

    #[test]
    fn identical_obbs_are_never_separated_examples() {
        // Fact 34, thin and degenerate boxes included.
        for h in [
            Vec3::ONE,
            Vec3::ZERO,
            Vec3::new(5.0, 0.0, 0.0),
            Vec3::new(1e-3, 2.0, 0.0),
        ] {
            let o = Obb::from_rotation(Vec3::splat(3.0), Quat::from_rotation_y(0.7), h).unwrap();
            assert!(o.overlaps(&o));
        }
        // Parallel edges: boxes side by side with aligned axes, touching, and 0.01 apart.
        let a = Obb::from_aabb(&Aabb::new(Vec3::ZERO, Vec3::ONE)).unwrap();
        let b = Obb::from_aabb(&Aabb::new(
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 1.0),
        ))
        .unwrap();
        let c = Obb::from_aabb(&Aabb::new(
            Vec3::new(1.01, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 1.0),
        ))
        .unwrap();
        assert!(a.overlaps(&b));
        assert_eq!(a.separating_axis(&c, OBB_PARALLEL_EPS), Some(0));
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn obb_from_covariance_has_orthonormal_axes_and_contains_points(pts in cloud()) {
            // Fact 34 (with |projection| half-sizes).
            let book = Obb::from_points_book(&pts).unwrap();
            let tight = Obb::from_points(&pts).unwrap();
            for o in [book, tight] {
                assert_orthonormal_right_handed(&o.axes);
                prop_assert!(pts.iter().all(|&p| o.contains_point(p)));
            }
            let n = pts.len() as f64;
            let c = pts.iter().fold(DVec3::ZERO, |a, p| a + p.as_dvec3()) / n;
            prop_assert!((book.center.as_dvec3() - c).length() < 1e-4);
            prop_assert_eq!(book.axes, tight.axes);
            prop_assert!(tight.half.cmple(book.half + 1e-4).all());
            // Both faces of every tight slab touch a point.
            for i in 0..3 {
                let h = tight.half[i];
                let proj: Vec<f32> = pts.iter().map(|&p| tight.local(p)[i]).collect();
                prop_assert!(proj.iter().any(|&v| close(v, h, 1e-4)));
                prop_assert!(proj.iter().any(|&v| close(v, -h, 1e-4)));
            }
        }

        #[test]
        fn obb_of_rotated_box_corners_recovers_the_box(c in vec3(10.0), q in rotation(), s in 0.5f32..3.0) {
            // Distinct half-sizes, so the covariance diag(s_i²) has a unique eigenbasis.
            let want = Obb::from_rotation(c, q, Vec3::new(s, s * 0.7, s * 0.4)).unwrap();
            for o in [Obb::from_points(&want.corners()).unwrap(), Obb::from_points_book(&want.corners()).unwrap()] {
                prop_assert!((o.center - want.center).length() < 1e-4);
                prop_assert!((o.half - want.half).length() < 1e-4 * (1.0 + s));
                for i in 0..3 {
                    prop_assert!(o.axes[i].dot(want.axes[i]).abs() > 1.0 - 1e-5);
                }
            }
        }

        #[test]
        fn identical_obbs_are_never_separated(o in obb()) {
            prop_assert!(o.overlaps(&o));
        }

        #[test]
        fn obbs_beyond_projected_radii_are_disjoint(a in obb(), q in rotation(), h in half_sizes(), axis in 0usize..15, gap in 0.01f32..2.0) {
            // Fact 34: place b so that its projection on one of the 15 axes is `gap` beyond a's.
            let b0 = Obb::from_rotation(Vec3::ZERO, q, h).unwrap();
            let l = sat_axes(&a, &b0)[axis];
            prop_assume!(l.length() > 0.1);
            let l = l.normalize();
            let center = a.center + l * (a.projected_radius(l) + b0.projected_radius(l) + gap);
            let b = Obb { center, ..b0 };
            let found = a.separating_axis(&b, OBB_PARALLEL_EPS);
            prop_assert!(found.is_some());
            prop_assert!(!a.overlaps(&b) && !b.overlaps(&a));
        }

        #[test]
        fn obbs_sharing_a_point_overlap(a in obb(), q in rotation(), h in half_sizes(), u in vec3(0.9), w in vec3(0.9)) {
            let p = a.center + a.axes[0] * (u.x * a.half.x) + a.axes[1] * (u.y * a.half.y) + a.axes[2] * (u.z * a.half.z);
            let b0 = Obb::from_rotation(Vec3::ZERO, q, h).unwrap();
            let y = w * h;
            let b = Obb { center: p - b0.axes[0] * y.x - b0.axes[1] * y.y - b0.axes[2] * y.z, ..b0 };
            // p is shared up to the rounding of its construction: exactly when both boxes
            // report it inside, and always once one box is grown by a hair.
            if a.contains_point(p) && b.contains_point(p) {
                prop_assert!(a.overlaps(&b) && b.overlaps(&a));
            }
            let ga = grown(&a, 1e-4);
            prop_assert!(ga.overlaps(&b) && b.overlaps(&ga));
        }

        #[test]
        fn obb_sat_agrees_with_brute_force(a in obb(), b in obb()) {
            let (ca, cb) = (a.corners(), b.corners());
            let axes = sat_axes(&a, &b);
            match a.separating_axis(&b, OBB_PARALLEL_EPS) {
                Some(k) => {
                    // The reported axis really separates the corner sets...
                    let (lo_a, hi_a) = interval(&ca, axes[k]);
                    let (lo_b, hi_b) = interval(&cb, axes[k]);
                    prop_assert!(hi_a < lo_b + 1e-4 || hi_b < lo_a + 1e-4);
                    // ...and no sample point of one lies in the other.
                    prop_assert!(samples(&a).iter().all(|&p| !grown(&b, -1e-3).contains_point(p)));
                    prop_assert!(samples(&b).iter().all(|&p| !grown(&a, -1e-3).contains_point(p)));
                }
                None => {
                    // Every well-conditioned axis's corner projections overlap, and by the
                    // SAT the boxes intersect.
                    for l in axes.iter().filter(|l| l.length() > 0.05).map(|l| l.normalize()) {
                        let (lo_a, hi_a) = interval(&ca, l);
                        let (lo_b, hi_b) = interval(&cb, l);
                        prop_assert!(lo_b <= hi_a + 1e-3 && lo_a <= hi_b + 1e-3, "axis {l}");
                    }
                }
            }
            prop_assert_eq!(a.overlaps(&b), b.overlaps(&a));
        }

        #[test]
        fn obb_plane_matches_corner_signed_distances(o in obb(), n in vec3(1.0), d in -8.0f32..8.0) {
            let vals: Vec<f32> = o.corners().iter().map(|p| p.dot(n) + d).collect();
            let lo = vals.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = vals.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let tol = 1e-4 * (1.0 + d.abs() + n.length() * (o.center.length() + o.half.length()));
            let side = o.classify_plane(n, d);
            if lo > tol {
                prop_assert_eq!(side, PlaneSide::Front);
            } else if hi < -tol {
                prop_assert_eq!(side, PlaneSide::Back);
            } else if lo < -tol && hi > tol {
                prop_assert_eq!(side, PlaneSide::Straddles);
            }
        }

        #[test]
        fn obb_ray_matches_sampling(o in obb(), r in ray()) {
            let t_max = 40.0;
            let got = o.ray_interval(&r, t_max);
            let shrunk = grown(&o, -1e-3);
            check_ray(&r, t_max, got, |p| shrunk.half.min_element() >= 0.0 && shrunk.contains_point(p), |p| grown(&o, 1e-3).contains_point(p));
        }

        #[test]
        fn obb_aabb_and_merge_enclose(a in obb(), b in obb()) {
            let bx = a.aabb();
            let loose = Aabb::new(bx.min - 1e-4, bx.max + 1e-4);
            for p in a.corners() {
                prop_assert!(loose.contains_point(p));
            }
            // Each face of the AABB touches a corner.
            for k in 0..3 {
                prop_assert!(a.corners().iter().any(|p| (p[k] - bx.min[k]).abs() < 1e-4));
                prop_assert!(a.corners().iter().any(|p| (p[k] - bx.max[k]).abs() < 1e-4));
            }
            let m = a.merge(&b).unwrap();
            assert_orthonormal_right_handed(&m.axes);
            for p in a.corners().iter().chain(&b.corners()).chain(&samples(&a)).chain(&samples(&b)) {
                prop_assert!(grown(&m, 1e-4).contains_point(*p));
            }
        }
    }
}
