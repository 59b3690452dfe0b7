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

pub fn sorted(mut v: Vec<u32>) -> Vec<u32> {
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

/// The box from `min` to `max`.
pub fn b(min: [f32; 3], max: [f32; 3]) -> Aabb {
    Aabb::new(Vec3::from(min), Vec3::from(max))
}

/// An inverted box (min above max), which every builder must reject.
pub const INVERTED: Aabb = Aabb {
    min: Vec3::ONE,
    max: Vec3::ZERO,
};

/// A deterministic pseudo-random stream in [0, 1).
pub fn lcg(seed: &mut u64) -> f32 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 40) as f32 / (1u64 << 24) as f32
}

/// A deterministic pseudo-random scene of `n` boxes in a 1000³ cube (sizes up to 20).
pub fn random_scene(n: usize, seed: u64) -> Vec<(u32, Aabb)> {
    let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
    (0..n as u32)
        .map(|id| {
            let p = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 1000.0;
            let e = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 20.0;
            (id, Aabb::new(p, p + e))
        })
        .collect()
}

/// A huge sparse "stadium" (big walls and floor, sparse seats) around a dense, tiny
/// "teapot" cluster of 1500 boxes.
pub fn teapot_in_stadium() -> Vec<(u32, Aabb)> {
    let mut v = Vec::new();
    let big = 10_000.0;
    let mut push = |b: Aabb| v.push((v.len() as u32, b));
    push(Aabb::new(
        Vec3::new(-big, -big, -1.0),
        Vec3::new(big, big, 0.0),
    ));
    push(Aabb::new(
        Vec3::new(-big, -big, 0.0),
        Vec3::new(-big + 1.0, big, 500.0),
    ));
    push(Aabb::new(
        Vec3::new(big - 1.0, -big, 0.0),
        Vec3::new(big, big, 500.0),
    ));
    for k in random_scene(300, 7) {
        let p = k.1.min * Vec3::new(20.0, 20.0, 0.5) - Vec3::new(big, big, 0.0);
        push(Aabb::new(p, p + Vec3::ONE));
    }
    for (i, k) in random_scene(1500, 11).into_iter().enumerate() {
        let p = Vec3::new(3.0, 4.0, 1.0) + k.1.min * 0.001;
        let b = Aabb::new(p, p + k.1.extent() * 0.0001);
        push(if i % 10 == 0 { Aabb::from_point(p) } else { b });
    }
    v
}

/// Centres of about `n` of `items`, plus the origin, (500, 500, 500) and (3, 4, 1), as probe
/// points for [`sanity`].
pub fn probes(items: &[(u32, Aabb)], n: usize) -> Vec<Vec3> {
    let step = (items.len() / n).max(1);
    items
        .iter()
        .step_by(step)
        .map(|(_, b)| b.center())
        .chain([Vec3::ZERO, Vec3::splat(500.0), Vec3::new(3.0, 4.0, 1.0)])
        .collect()
}

/// Box, radius and ray queries against brute force on a fixed scene.
pub fn sanity(index: &dyn SpatialIndex, items: &[(u32, Aabb)], probes: &[Vec3]) {
    let brute = BruteForce::new(items);
    assert_eq!(index.len(), items.len());
    let boxes: std::collections::HashMap<u32, Aabb> = items.iter().copied().collect();
    for (k, &p) in probes.iter().enumerate() {
        let s = [0.0, 0.01, 1.0, 30.0, 300.0][k % 5];
        let q = Aabb::new(p - Vec3::splat(s), p + Vec3::splat(s));
        let (mut got, mut want) = (Vec::new(), Vec::new());
        index.query_box(&q, &mut got);
        brute.query_box(&q, &mut want);
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want, "{} box {q:?}", index.name());
        let (mut got, mut want) = (Vec::new(), Vec::new());
        index.query_radius(p, s, &mut got);
        brute.query_radius(p, s, &mut want);
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want, "{} radius {p} {s}", index.name());
        let dirs = [
            Vec3::new(1.0, 0.3, -0.2),
            -Vec3::X,
            Vec3::Y,
            Vec3::new(-0.5, -0.5, 0.7),
        ];
        let dir = dirs[k % dirs.len()];
        let ray = Ray::new(p - dir * 500.0, dir).unwrap();
        for t_max in [f32::INFINITY, 400.0] {
            let mut entry = |id: u32| box_hit(&ray, &boxes[&id], t_max);
            let got = index.first_hit(&ray, t_max, &mut entry);
            let want = brute.first_hit(&ray, t_max, &mut entry);
            assert_eq!(got, want, "{} ray {ray:?}", index.name());
        }
    }
}

/// 300 tiny boxes within 0.01 of (3, 3, 3) plus six huge boxes far away (a smaller, more
/// compact teapot-in-a-stadium than [`teapot_in_stadium`]); query it with [`teapot_queries`].
pub fn teapot_among_blocks() -> Vec<(u32, Aabb)> {
    let mut s = 7;
    let mut v: Vec<(u32, Aabb)> = (0..300)
        .map(|i| {
            let p = Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 0.01 + 3.0;
            (i, Aabb::new(p, p + Vec3::splat(lcg(&mut s) * 0.001)))
        })
        .collect();
    for (i, c) in [
        [1000.0, 0.0, 0.0],
        [-1000.0, 0.0, 0.0],
        [0.0, 1000.0, 0.0],
        [0.0, -1000.0, 0.0],
        [0.0, 0.0, 1000.0],
        [0.0, 0.0, -1000.0],
    ]
    .into_iter()
    .enumerate()
    {
        let c = Vec3::from(c);
        v.push((300 + i as u32, Aabb::new(c - 100.0, c + 100.0)));
    }
    v
}

/// Queries aimed at [`teapot_among_blocks`]: into and through the cluster, at the blocks, and
/// around everything.
pub fn teapot_queries() -> Queries {
    let t = Vec3::splat(3.005);
    let rays = [
        (Vec3::new(-2000.0, -1500.0, -1000.0), t),
        (
            Vec3::new(3.004, 3.006, -500.0),
            Vec3::new(3.004, 3.006, 0.0),
        ),
        (Vec3::new(2000.0, 3.005, 3.005), t),
        (t, Vec3::new(1000.0, 0.0, 0.0)),
        (Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)),
        (Vec3::new(-5.0, 3.002, 3.002), Vec3::new(1.0, 3.002, 3.002)),
    ]
    .iter()
    .filter_map(|&(o, target)| Ray::new(o, target - o))
    .collect();
    Queries {
        boxes: vec![
            Aabb::new(Vec3::splat(3.0), Vec3::splat(3.004)),
            Aabb::new(Vec3::splat(3.002), Vec3::splat(3.0021)),
            Aabb::new(Vec3::splat(-950.0), Vec3::splat(950.0)),
            Aabb::new(Vec3::new(900.0, -1.0, -1.0), Vec3::new(2000.0, 1.0, 1.0)),
        ],
        points: vec![(t, 0.003), (t, 0.0), (Vec3::ZERO, 905.0), (t, 2000.0)],
        rays,
    }
}

/// Fails unless the first box query and the first ray of `q` find something in `items` (by
/// brute force), so that a scene test does not pass vacuously.
pub fn assert_queries_find_something(items: &[(u32, Aabb)], q: &Queries) {
    let brute = BruteForce::new(items);
    let mut out = Vec::new();
    brute.query_box(&q.boxes[0], &mut out);
    assert!(!out.is_empty());
    assert!(brute
        .first_hit(&q.rays[0], f32::INFINITY, &mut |id| Some(id as f32))
        .is_some());
}

/// 4096 small boxes on a jittered 16³ lattice; query it with [`lattice_4096_queries`].
pub fn lattice_4096() -> Vec<(u32, Aabb)> {
    let mut s = 11;
    (0..4096u32)
        .map(|i| {
            let c = Vec3::new((i % 16) as f32, (i / 16 % 16) as f32, (i / 256) as f32);
            let p = c * 4.0 + Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s));
            (i, Aabb::new(p, p + Vec3::splat(0.5 + lcg(&mut s) * 3.0)))
        })
        .collect()
}

pub fn lattice_4096_queries() -> Queries {
    let mut s = 5;
    let mut pt =
        |k: f32| Vec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * k - Vec3::splat(k * 0.1);
    Queries {
        boxes: (0..6)
            .map(|_| {
                let p = pt(70.0);
                Aabb::new(p, p + pt(10.0).abs())
            })
            .collect(),
        points: (0..6).map(|i| (pt(70.0), i as f32 * 2.0)).collect(),
        rays: (0..8)
            .filter_map(|_| Ray::new(pt(200.0) - 50.0, pt(2.0)))
            .collect(),
    }
}

/// Eight boxes meeting at one point, and twenty slabs sharing one face.
pub fn meeting_boxes() -> [Vec<(u32, Aabb)>; 2] {
    let p = 0.3;
    let corner = (0..8u32)
        .map(|i| {
            let side = |bit: u32| if i & bit != 0 { (p, 1.0) } else { (-1.0, p) };
            let (x, y, z) = (side(1), side(2), side(4));
            (i, b([x.0, y.0, z.0], [x.1, y.1, z.1]))
        })
        .collect();
    let face = (0..20)
        .map(|i| {
            (
                i,
                b(
                    [0.3, 0.0, 0.0],
                    [0.3 + 0.01 * i as f32, 1.0, 1.0 - 0.01 * i as f32],
                ),
            )
        })
        .collect();
    [corner, face]
}

/// `n` objects with the same box, [1, 2]³.
pub fn identical_boxes(n: u32) -> Vec<(u32, Aabb)> {
    (0..n).map(|i| (i, b([1.0; 3], [2.0; 3]))).collect()
}

/// `n` objects that are all the point `p`.
pub fn coincident_points(n: u32, p: f32) -> Vec<(u32, Aabb)> {
    (0..n).map(|i| (i, b([p; 3], [p; 3]))).collect()
}

/// The empty scene, 50 identical boxes and 50 copies of the point (3.005, 3.005, 3.005) (the
/// centre of [`teapot_queries`]).
pub fn degenerate_scenes() -> [Vec<(u32, Aabb)>; 3] {
    [
        Vec::new(),
        identical_boxes(50),
        coincident_points(50, 3.005),
    ]
}

proptest! {
    #[test]
    fn brute_force_is_its_own_oracle(items in items(40), q in queries()) {
        assert_matches_brute_force(&BruteForce::new(&items), &items, &q);
    }
}
