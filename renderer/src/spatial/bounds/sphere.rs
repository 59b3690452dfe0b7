//! The bounding sphere (10.1.2): the closed ball about the vertex average that contains every
//! point, with its overlap, ray and merge tests.
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};
use super::mean;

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

#[cfg(test)]
mod tests {
    use super::super::testing::{check_ray, close, cloud, config, ray, vec3};
    use super::*;
    use glam::DVec3;
    use proptest::prelude::*;

    fn sphere() -> impl Strategy<Value = Sphere> {
        (vec3(5.0), 0.0f32..3.0).prop_map(|(c, r)| Sphere::new(c, r).unwrap())
    }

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
}
