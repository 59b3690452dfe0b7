//! Test support: random scenes and queries (degenerate ones included), and the comparison of an
//! index with the brute-force oracle. Used by every index's property tests.
use glam::Vec3;
use proptest::prelude::*;

use super::aabb::{Aabb, Ray};
use super::query::{box_hit, BruteForce, SpatialIndex};

/// A coordinate on a coarse lattice in [−50, 50], so that duplicates, touching boxes and rays
/// through corners occur often.
fn coord() -> impl Strategy<Value = f32> {
    prop_oneof![(-20i32..=20).prop_map(|i| i as f32 * 2.5), -50.0f32..50.0,]
}

pub fn point() -> impl Strategy<Value = Vec3> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Boxes of all sizes, zero-size (points, flat boxes) included.
pub fn aabb() -> impl Strategy<Value = Aabb> {
    (
        point(),
        prop_oneof![
            Just(Vec3::ZERO),
            (0.0f32..3.0, 0.0f32..3.0, 0.0f32..3.0).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
            (0.0f32..30.0, 0.0f32..30.0, 0.0f32..0.001).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
        ],
    )
        .prop_map(|(p, e)| Aabb::new(p, p + e))
}

/// Objects with ids 0..n, a few exact duplicates among them.
pub fn items(max: usize) -> impl Strategy<Value = Vec<(u32, Aabb)>> {
    prop::collection::vec(aabb(), 0..max).prop_map(|boxes| {
        let mut v: Vec<(u32, Aabb)> = Vec::new();
        for (i, b) in boxes.into_iter().enumerate() {
            // Every fifth object duplicates the previous one's box.
            let b = if i % 5 == 4 { v[i - 1].1 } else { b };
            v.push((i as u32, b));
        }
        v
    })
}

/// Rays in random directions, along the axes, and with zero components.
pub fn ray() -> impl Strategy<Value = Ray> {
    let dir = prop_oneof![
        Just(Vec3::X),
        Just(-Vec3::Y),
        Just(Vec3::Z),
        (-1i32..=1, -1i32..=1, -1i32..=1)
            .prop_map(|(x, y, z)| Vec3::new(x as f32, y as f32, z as f32)),
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
    ];
    (point(), dir).prop_filter_map("zero direction", |(o, d)| Ray::new(o, d))
}

/// A query set for one scene.
#[derive(Clone, Debug)]
pub struct Queries {
    pub boxes: Vec<Aabb>,
    pub points: Vec<(Vec3, f32)>,
    pub rays: Vec<Ray>,
}

pub fn queries() -> impl Strategy<Value = Queries> {
    (
        prop::collection::vec(aabb(), 1..8),
        prop::collection::vec((point(), prop_oneof![Just(0.0f32), 0.0f32..20.0]), 1..8),
        prop::collection::vec(ray(), 1..8),
    )
        .prop_map(|(boxes, points, rays)| Queries {
            boxes,
            points,
            rays,
        })
}

fn sorted(mut v: Vec<u32>) -> Vec<u32> {
    v.sort_unstable();
    v
}

/// Fails unless `index` (built over `items`) answers every query exactly as brute force does:
/// the same id sets (no duplicates) and the same first hit, both with the boxes as objects and
/// with a stricter exact test (objects hit only at the far side of their box).
pub fn assert_matches_brute_force(index: &dyn SpatialIndex, items: &[(u32, Aabb)], q: &Queries) {
    let brute = BruteForce::new(items);
    assert_eq!(index.len(), items.len(), "{}: len", index.name());
    let boxes: std::collections::HashMap<u32, Aabb> = items.iter().copied().collect();
    for b in &q.boxes {
        let (mut got, mut want) = (Vec::new(), Vec::new());
        index.query_box(b, &mut got);
        brute.query_box(b, &mut want);
        assert_eq!(
            sorted(got),
            sorted(want),
            "{}: box query {b:?}",
            index.name()
        );
    }
    for &(p, r) in &q.points {
        let (mut got, mut want) = (Vec::new(), Vec::new());
        index.query_radius(p, r, &mut got);
        brute.query_radius(p, r, &mut want);
        assert_eq!(
            sorted(got),
            sorted(want),
            "{}: radius query {p} {r}",
            index.name()
        );
    }
    for ray in &q.rays {
        for t_max in [f32::INFINITY, 30.0] {
            let entry = |id: u32| box_hit(ray, &boxes[&id], t_max);
            let far = |id: u32| boxes[&id].ray_interval(ray, t_max).map(|(_, t1)| t1);
            let got = index.first_hit(ray, t_max, &mut { entry });
            let want = brute.first_hit(ray, t_max, &mut { entry });
            assert_eq!(got, want, "{}: first hit (box entry) {ray:?}", index.name());
            let got = index.first_hit(ray, t_max, &mut { far });
            let want = brute.first_hit(ray, t_max, &mut { far });
            assert_eq!(got, want, "{}: first hit (box exit) {ray:?}", index.name());
        }
    }
}

proptest! {
    #[test]
    fn brute_force_is_its_own_oracle(items in items(40), q in queries()) {
        assert_matches_brute_force(&BruteForce::new(&items), &items, &q);
    }
}
