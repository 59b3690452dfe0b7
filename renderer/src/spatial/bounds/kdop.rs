//! k-DOPs (10.1.3): discrete oriented polytopes, the intersection of slabs over 3, 7, 9 or 13
//! fixed directions (k = 6, 14, 18, 26).
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};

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

#[cfg(test)]
mod tests {
    use super::super::testing::{check_ray, cloud, config, ray, vec3};
    use super::*;
    use proptest::prelude::*;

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
}
