//! Planes and convex polygons of the BSP tree (10.6): Newell planes, classification against a
//! plane within a tolerance, splitting, and the exact ray–polygon test.
use glam::Vec3;

use super::super::aabb::{Aabb, Ray};

/// A Newell normal shorter than this fraction of the squared box diagonal is rounding noise
/// (the vertices are collinear).
const COLLINEAR_REL: f32 = 1e-6;

/// The plane `(p, n) + d = 0` with unit `n`; [`Plane::signed_distance`] is positive on the
/// side `n` points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub n: Vec3,
    pub d: f32,
}

impl Plane {
    /// The plane through `p` with normal direction `n` (any length); `None` for a zero or
    /// non-finite normal or a non-finite point.
    pub fn from_point_normal(p: Vec3, n: Vec3) -> Option<Plane> {
        let n = n.try_normalize()?;
        let d = -n.dot(p);
        (p.is_finite() && d.is_finite()).then_some(Plane { n, d })
    }

    /// The best-fit plane of a polygon by Newell's method (robust for slightly non-planar
    /// input), through the vertex average. The normal follows the winding (counter-clockwise
    /// seen from the positive side). `None` for fewer than 3 vertices, a non-finite vertex, or
    /// collinear vertices.
    pub fn newell(vertices: &[Vec3]) -> Option<Plane> {
        let (n2, c) = newell_raw(vertices)?;
        Plane::from_point_normal(c, n2)
    }

    pub fn signed_distance(&self, p: Vec3) -> f32 {
        self.n.dot(p) + self.d
    }
}

/// Twice the area vector (Newell) of a polygon and its vertex average; `None` for fewer than
/// 3 or non-finite vertices, or a vector that is rounding noise. Computed about the average so
/// that polygons far from the origin keep their precision.
fn newell_raw(vertices: &[Vec3]) -> Option<(Vec3, Vec3)> {
    if vertices.len() < 3 || !vertices.iter().all(|v| v.is_finite()) {
        return None;
    }
    let c = vertices.iter().copied().sum::<Vec3>() / vertices.len() as f32;
    let mut n = Vec3::ZERO;
    for (a, b) in edges(vertices) {
        let (a, b) = (a - c, b - c);
        n += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    let diag2 = Aabb::from_points(vertices)?.extent().length_squared();
    (n.is_finite() && c.is_finite() && n.length() > COLLINEAR_REL * diag2).then_some((n, c))
}

/// The edges `(v[i], v[i+1])` of a closed polygon, the last one back to `v[0]`.
pub(super) fn edges(v: &[Vec3]) -> impl Iterator<Item = (Vec3, Vec3)> + '_ {
    v.iter().copied().zip(v.iter().copied().cycle().skip(1))
}

/// Where a polygon lies relative to a plane, within a tolerance `eps`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Some vertex farther than `eps` on the positive side, none on the negative side.
    Positive,
    Negative,
    /// Every vertex within `eps` of the plane.
    Coplanar,
    /// Vertices farther than `eps` on both sides: the polygon must be split.
    Straddling,
}

/// A convex polygon, planar within tolerance, with the id of the input polygon it is (or is a
/// piece of).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    pub vertices: Vec<Vec3>,
    pub id: u32,
}

impl Polygon {
    pub fn new(vertices: Vec<Vec3>, id: u32) -> Polygon {
        Polygon { vertices, id }
    }

    /// Newell's plane, see [`Plane::newell`].
    pub fn plane(&self) -> Option<Plane> {
        Plane::newell(&self.vertices)
    }

    /// The area (half the Newell vector's length); 0 for a polygon without a plane.
    pub fn area(&self) -> f32 {
        newell_raw(&self.vertices).map_or(0.0, |(n, _)| 0.5 * n.length())
    }

    /// `None` for no vertices or a non-finite one.
    pub fn bbox(&self) -> Option<Aabb> {
        Aabb::from_points(&self.vertices)
    }

    /// Classifies the vertices by signed distance; a vertex whose distance is NaN counts as
    /// on the plane.
    pub fn classify(&self, plane: &Plane, eps: f32) -> Side {
        let (mut pos, mut neg) = (false, false);
        for &v in &self.vertices {
            let s = plane.signed_distance(v);
            pos |= s > eps;
            neg |= s < -eps;
        }
        match (pos, neg) {
            (true, true) => Side::Straddling,
            (true, false) => Side::Positive,
            (false, true) => Side::Negative,
            (false, false) => Side::Coplanar,
        }
    }

    /// The pieces of the polygon on the positive and the negative side of `plane`.
    ///
    /// A straddling polygon is cut: vertices within `eps` of the plane go to both pieces, edges
    /// crossing from one side to the other are cut at the plane. A piece with fewer than 3
    /// vertices or thinner than `eps` is dropped (`None`). A polygon that does not straddle comes
    /// back whole on its side; a coplanar one on the positive side (as the book files it).
    pub fn split(&self, plane: &Plane, eps: f32) -> (Option<Polygon>, Option<Polygon>) {
        match self.classify(plane, eps) {
            Side::Positive | Side::Coplanar => return (Some(self.clone()), None),
            Side::Negative => return (None, Some(self.clone())),
            Side::Straddling => {}
        }
        let cap = self.vertices.len() + 2;
        let (mut pos, mut neg) = (Vec::with_capacity(cap), Vec::with_capacity(cap));
        for (a, b) in edges(&self.vertices) {
            let (sa, sb) = (plane.signed_distance(a), plane.signed_distance(b));
            if sa > eps {
                pos.push(a);
            } else if sa < -eps {
                neg.push(a);
            } else {
                pos.push(a);
                neg.push(a);
            }
            if (sa > eps && sb < -eps) || (sa < -eps && sb > eps) {
                let x = a + (b - a) * (sa / (sa - sb));
                pos.push(x);
                neg.push(x);
            }
        }
        let keep = |v: Vec<Vec3>| is_solid(&v, eps).then(|| Polygon::new(v, self.id));
        (keep(pos), keep(neg))
    }

    /// The exact ray–convex-polygon test: the `t ∈ [0, t_max]` where the ray meets the
    /// polygon's plane inside the polygon (edges included). `None` on a miss, for a ray
    /// parallel to the plane (edge-on polygons are not hit), or a polygon without a plane.
    pub fn intersect_ray(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        ray_hit(&self.vertices, &self.plane()?, ray, t_max)
    }
}

/// True for 3+ vertices spanning a polygon wider than `eps` (area > ½·eps·box diagonal).
pub(super) fn is_solid(v: &[Vec3], eps: f32) -> bool {
    let Some((n, _)) = newell_raw(v) else {
        return false;
    };
    let diag = Aabb::from_points(v).map_or(0.0, |b| b.extent().length());
    n.length() > eps * diag
}

pub(super) fn ray_hit(v: &[Vec3], plane: &Plane, ray: &Ray, t_max: f32) -> Option<f32> {
    let k = plane.n.dot(ray.dir);
    if k == 0.0 || !k.is_finite() {
        return None;
    }
    let t = -plane.signed_distance(ray.origin) / k;
    if !(0.0..=t_max).contains(&t) {
        return None;
    }
    let p = ray.at(t);
    edges(v)
        .all(|(a, b)| (b - a).cross(p - a).dot(plane.n) >= 0.0)
        .then_some(t)
}

#[cfg(test)]
mod tests {
    use super::super::testing::{fan_area, square, v};
    use super::super::{BspTree, BuildOptions, Splitter, DEFAULT_EPS};
    use super::*;

    #[test]
    fn newell_plane_follows_winding_and_rejects_degenerate_polygons() {
        let sq = square(v(0.0, 0.0, 2.0), 2, 1.0, false, 0);
        let p = sq.plane().unwrap();
        assert!((p.n - Vec3::Z).length() < 1e-6 && (p.d + 2.0).abs() < 1e-6);
        assert!((sq.area() - 4.0).abs() < 1e-5);
        let p = square(v(0.0, 0.0, 2.0), 2, 1.0, true, 0).plane().unwrap();
        assert!((p.n + Vec3::Z).length() < 1e-6 && (p.d - 2.0).abs() < 1e-6);
        // A slightly non-planar quad still gets a unit normal close to the mean one.
        let q = [
            v(0.0, 0.0, 0.0),
            v(1.0, 0.0, 0.01),
            v(1.0, 1.0, 0.0),
            v(0.0, 1.0, 0.01),
        ];
        let p = Plane::newell(&q).unwrap();
        assert!((p.n.length() - 1.0).abs() < 1e-6 && p.n.z > 0.999);
        // Far from the origin.
        let far: Vec<Vec3> = sq.vertices.iter().map(|&x| x + v(1e4, -1e4, 0.0)).collect();
        assert!(Plane::newell(&far).unwrap().n.z > 0.9999);
        assert_eq!(Plane::newell(&[Vec3::ZERO, Vec3::X]), None);
        assert_eq!(Plane::newell(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0]), None);
        let c = [v(0.1, 0.2, 0.3), v(0.2, 0.4, 0.6), v(0.7, 1.4, 2.1)];
        assert_eq!(Plane::newell(&c), None);
        assert_eq!(Plane::newell(&[Vec3::NAN, Vec3::X, Vec3::Y]), None);
        assert_eq!(Plane::from_point_normal(Vec3::ZERO, Vec3::ZERO), None);
        assert_eq!(Polygon::new(vec![Vec3::NAN; 3], 0).area(), 0.0);
    }

    #[test]
    fn straddling_square_splits_into_pieces_whose_areas_sum_to_the_square() {
        let sq = square(Vec3::ZERO, 2, 1.0, false, 7); // [−1, 1]² at z = 0
        let plane = Plane::from_point_normal(v(0.3, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(sq.classify(&plane, DEFAULT_EPS), Side::Straddling);
        let (p, n) = sq.split(&plane, DEFAULT_EPS);
        let (p, n) = (p.unwrap(), n.unwrap());
        assert_eq!((p.id, n.id), (7, 7));
        assert!((fan_area(&p) - 0.7 * 2.0).abs() < 1e-5);
        assert!((fan_area(&n) - 1.3 * 2.0).abs() < 1e-5);
        assert!((fan_area(&p) + fan_area(&n) - fan_area(&sq)).abs() < 1e-5);
        assert!(p.vertices.iter().all(|&x| x.x >= 0.3 - 1e-6));
        assert!(n.vertices.iter().all(|&x| x.x <= 0.3 + 1e-6));
        assert_eq!(p.classify(&plane, DEFAULT_EPS), Side::Positive);
        assert_eq!(n.classify(&plane, DEFAULT_EPS), Side::Negative);
        // Both pieces keep the square's winding.
        assert!(p.plane().unwrap().n.z > 0.99 && n.plane().unwrap().n.z > 0.99);
    }

    #[test]
    fn polygon_touching_the_plane_at_a_vertex_or_edge_is_not_split() {
        let plane = Plane::from_point_normal(Vec3::ZERO, Vec3::X).unwrap();
        let eps = DEFAULT_EPS;
        let vertex = Polygon::new(
            vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0)],
            0,
        );
        let edge = Polygon::new(
            vec![v(0.0, 0.0, 0.0), v(-1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)],
            1,
        );
        // A vertex just inside the tolerance on the other side still only touches.
        let near = Polygon::new(
            vec![v(-0.5 * eps, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0)],
            2,
        );
        assert_eq!(vertex.classify(&plane, eps), Side::Positive);
        assert_eq!(edge.classify(&plane, eps), Side::Negative);
        assert_eq!(near.classify(&plane, eps), Side::Positive);
        assert_eq!(vertex.split(&plane, eps), (Some(vertex.clone()), None));
        assert_eq!(edge.split(&plane, eps), (None, Some(edge.clone())));
        let on = square(Vec3::ZERO, 0, 1.0, false, 3);
        assert_eq!(on.classify(&plane, eps), Side::Coplanar);
        // In a tree, none of them is split.
        let splitter = square(Vec3::ZERO, 0, 5.0, false, 9);
        let tree = BspTree::new([splitter, vertex, edge, near]);
        assert_eq!(tree.stats().splits, 0);
        assert_eq!(tree.len(), 4);
    }

    #[test]
    fn sliver_pieces_are_dropped() {
        let tri = Polygon::new(
            vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)],
            0,
        );
        let eps = 1e-3;
        // The corner (1, 0) within eps of the plane: touching, not split.
        let plane = Plane::from_point_normal(v(0.9995, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(tri.classify(&plane, eps), Side::Negative);
        // The corner 1.2·eps beyond the plane: the corner piece (legs 1.2·eps, width
        // 1.2·eps/√2 < eps) is dropped, the rest kept.
        let plane = Plane::from_point_normal(v(0.9988, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(tri.classify(&plane, eps), Side::Straddling);
        let (p, n) = tri.split(&plane, eps);
        assert!(p.is_none(), "sliver dropped");
        assert!((fan_area(&n.unwrap()) - 0.5).abs() < 1e-5);
        // With a finer tolerance both pieces are kept.
        let (p, n) = tri.split(&plane, 1e-4);
        assert!(p.is_some() && n.is_some());
        let tree = BspTree::build(
            [
                Polygon::new(
                    vec![
                        v(0.9988, -1.0, -1.0),
                        v(0.9988, 1.0, -1.0),
                        v(0.9988, 0.0, 1.0),
                    ],
                    1,
                ),
                tri,
            ],
            &BuildOptions {
                splitter: Splitter::First,
                eps,
            },
        );
        let s = tree.stats();
        assert_eq!(
            (s.splits, s.dropped, s.pieces, s.split_pieces),
            (1, 1, 2, 1)
        );
    }

    #[test]
    fn exact_ray_polygon_test() {
        let sq = square(Vec3::ZERO, 2, 1.0, false, 0);
        let r = Ray::new(v(0.5, 0.5, 3.0), -Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), Some(3.0));
        assert_eq!(sq.intersect_ray(&r, 2.0), None);
        // From behind: both sides count.
        let r = Ray::new(v(0.5, 0.5, -3.0), Vec3::Z * 2.0).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), Some(1.5));
        let r = Ray::new(v(1.5, 0.5, 3.0), -Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), None);
        // On the edge: closed.
        let r = Ray::new(v(1.0, 0.0, 3.0), -Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), Some(3.0));
        // Parallel, in the plane: edge-on, no hit.
        let r = Ray::new(v(-3.0, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), None);
        // Pointing away.
        let r = Ray::new(v(0.0, 0.0, 3.0), Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), None);
    }
}
