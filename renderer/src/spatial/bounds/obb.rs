//! Oriented bounding boxes (10.1.4): the covariance (principal-axes) OBB, its plane and ray
//! tests, and the separating-axis overlap test over 15 axes.
use glam::{Mat3, Quat, Vec3};

use super::super::aabb::{Aabb, Ray};
use super::eigen::{jacobi, JACOBI_MAX_SWEEPS, JACOBI_TOL};
use super::mean;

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
    use super::super::testing::{
        assert_orthonormal_right_handed, check_ray, close, cloud, config, half_sizes, ray,
        rotation, vec3,
    };
    use super::*;
    use glam::DVec3;
    use proptest::prelude::*;

    fn obb() -> impl Strategy<Value = Obb> {
        (vec3(5.0), rotation(), half_sizes())
            .prop_map(|(c, q, h)| Obb::from_rotation(c, q, h).unwrap())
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
