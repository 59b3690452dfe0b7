//! Axis-aligned bounding boxes (10.1.1) and rays, the currency of every spatial index.
use glam::Vec3;

/// An axis-aligned box `min ≤ p ≤ max` (closed on every side). A box with `min > max` on some
/// axis is empty; [`Aabb::EMPTY`] is the identity of [`Aabb::merge`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// The box spanned by two corners, in any order.
    pub fn new(a: Vec3, b: Vec3) -> Aabb {
        Aabb {
            min: a.min(b),
            max: a.max(b),
        }
    }

    pub fn from_point(p: Vec3) -> Aabb {
        Aabb { min: p, max: p }
    }

    /// The smallest box containing every point; `None` for no points or a non-finite one.
    // ERRATUM (10.1.1): the book starts max at p[1] and loops from 1, so p[0] never counts
    // towards the maximum; both bounds start from p[0] here.
    pub fn from_points(points: &[Vec3]) -> Option<Aabb> {
        let first = *points.first()?;
        let b = points
            .iter()
            .fold(Aabb::from_point(first), |b, &p| b.grow(p));
        (b.min.is_finite() && b.max.is_finite()).then_some(b)
    }

    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// Finite and not inverted: what every index accepts.
    pub fn is_valid(&self) -> bool {
        self.min.is_finite() && self.max.is_finite() && !self.is_empty()
    }

    /// The union of the items' boxes; a point at the origin for no items.
    pub fn of_items(items: &[(u32, Aabb)]) -> Aabb {
        if items.is_empty() {
            Aabb::from_point(Vec3::ZERO)
        } else {
            items.iter().fold(Aabb::EMPTY, |acc, (_, b)| acc.merge(*b))
        }
    }

    pub fn grow(self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    pub fn merge(self, o: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The overlap of two boxes (empty when they are disjoint).
    pub fn intersection(self, o: Aabb) -> Aabb {
        Aabb {
            min: self.min.max(o.min),
            max: self.max.min(o.max),
        }
    }

    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// `max − min` (zero for an empty box).
    pub fn extent(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            self.max - self.min
        }
    }

    /// 0, 1 or 2: the axis of the largest extent (the lowest index on ties).
    pub fn longest_axis(&self) -> usize {
        let e = self.extent();
        if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        }
    }

    pub fn volume(&self) -> f32 {
        let e = self.extent();
        e.x * e.y * e.z
    }

    pub fn surface_area(&self) -> f32 {
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    pub fn contains_point(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    pub fn contains(&self, o: &Aabb) -> bool {
        o.min.cmpge(self.min).all() && o.max.cmple(self.max).all()
    }

    /// Closed-interval overlap: boxes that touch overlap.
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.cmple(o.max).all() && o.min.cmple(self.max).all()
    }

    /// Squared distance from `p` to the nearest point of the box (0 inside).
    pub fn distance_sq(&self, p: Vec3) -> f32 {
        let d = (self.min - p).max(Vec3::ZERO).max(p - self.max);
        d.length_squared()
    }

    /// The eight corners; corner `i` takes `max` on x iff `i & 1`, y iff `i & 2`, z iff `i & 4`.
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 != 0 { self.max.x } else { self.min.x },
                if i & 2 != 0 { self.max.y } else { self.min.y },
                if i & 4 != 0 { self.max.z } else { self.min.z },
            )
        })
    }

    /// The parameter interval `[t0, t1]` (clipped to `[0, t_max]`) in which the ray is inside
    /// the box, or `None`. Slab method; rays parallel to a slab are inside it iff their origin
    /// is (no 0·∞ NaN).
    pub fn ray_interval(&self, ray: &Ray, t_max: f32) -> Option<(f32, f32)> {
        let (mut t0, mut t1) = (0.0f32, t_max);
        for a in 0..3 {
            let (o, d) = (ray.origin[a], ray.dir[a]);
            let (lo, hi) = (self.min[a], self.max[a]);
            if d == 0.0 {
                if o < lo || o > hi {
                    return None;
                }
                continue;
            }
            let inv = ray.inv_dir[a];
            let (mut near, mut far) = ((lo - o) * inv, (hi - o) * inv);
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
}

/// A ray `origin + t·dir`, `t ≥ 0`; `dir` need not be unit length (then t is not a distance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
    /// `1/dir` per component (∞ for a zero component; not used there).
    pub inv_dir: Vec3,
}

impl Ray {
    /// `None` for a zero or non-finite direction or a non-finite origin.
    pub fn new(origin: Vec3, dir: Vec3) -> Option<Ray> {
        (origin.is_finite() && dir.is_finite() && dir != Vec3::ZERO).then(|| Ray {
            origin,
            dir,
            inv_dir: Vec3::ONE / dir,
        })
    }

    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aabb_of_points_starts_from_the_first_point() {
        // The erratum's case: the first point holds the maximum.
        let pts = [
            Vec3::new(5.0, 5.0, 5.0),
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 3.0),
        ];
        let b = Aabb::from_points(&pts).unwrap();
        assert_eq!(b.min, Vec3::ZERO);
        assert_eq!(b.max, Vec3::splat(5.0));
        assert!(pts.iter().all(|&p| b.contains_point(p)));
        // Each face touches a point.
        for a in 0..3 {
            assert!(pts.iter().any(|p| p[a] == b.min[a]));
            assert!(pts.iter().any(|p| p[a] == b.max[a]));
        }
        assert_eq!(Aabb::from_points(&[]), None);
        assert_eq!(Aabb::from_points(&[Vec3::new(f32::NAN, 0.0, 0.0)]), None);
        let one = Aabb::from_points(&[Vec3::ONE]).unwrap();
        assert_eq!(one.volume(), 0.0);
    }

    #[test]
    fn overlap_distance_and_rays() {
        let a = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let touching = Aabb::new(Vec3::new(1.0, 0.0, 0.0), Vec3::new(2.0, 1.0, 1.0));
        assert!(a.overlaps(&touching));
        assert!(!a.overlaps(&Aabb::new(Vec3::splat(1.01), Vec3::splat(2.0))));
        assert!(Aabb::EMPTY.is_empty() && !Aabb::EMPTY.overlaps(&a));
        assert_eq!(Aabb::EMPTY.merge(a), a);
        assert_eq!(a.distance_sq(Vec3::new(0.5, 0.5, 0.5)), 0.0);
        assert_eq!(a.distance_sq(Vec3::new(3.0, 0.5, -1.0)), 4.0 + 1.0);
        let r = Ray::new(Vec3::new(-1.0, 0.5, 0.5), Vec3::X).unwrap();
        assert_eq!(a.ray_interval(&r, f32::INFINITY), Some((1.0, 2.0)));
        assert_eq!(a.ray_interval(&r, 0.5), None);
        // Parallel to the x slabs and the y = 1 face: on the face counts as inside.
        let r = Ray::new(Vec3::new(0.5, 1.0, -3.0), Vec3::Z).unwrap();
        assert_eq!(a.ray_interval(&r, 10.0), Some((3.0, 4.0)));
        let r = Ray::new(Vec3::new(0.5, 1.5, -3.0), Vec3::Z).unwrap();
        assert_eq!(a.ray_interval(&r, 10.0), None);
        // Origin inside.
        let r = Ray::new(Vec3::splat(0.5), Vec3::new(1.0, 1.0, 0.0)).unwrap();
        assert_eq!(a.ray_interval(&r, 10.0), Some((0.0, 0.5)));
        assert!(Ray::new(Vec3::ZERO, Vec3::ZERO).is_none());
    }
}
