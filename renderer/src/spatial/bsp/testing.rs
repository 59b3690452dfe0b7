//! Polygons, scenes and strategies shared by the BSP tests.
use glam::Vec3;
use proptest::prelude::*;

use super::polygon::Polygon;
use super::tree::{splitmix64, BspTree, BuildOptions, Splitter, DEFAULT_EPS};

pub(super) fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// An axis-aligned square of half-size `h` centred at `c`, normal ±`axis` by `flip`.
pub(super) fn square(c: Vec3, axis: usize, h: f32, flip: bool, id: u32) -> Polygon {
    let (u, w) = match axis {
        0 => (Vec3::Y, Vec3::Z),
        1 => (Vec3::Z, Vec3::X),
        _ => (Vec3::X, Vec3::Y),
    };
    let mut vs = vec![
        c + (-u - w) * h,
        c + (u - w) * h,
        c + (u + w) * h,
        c + (-u + w) * h,
    ];
    if flip {
        vs.reverse();
    }
    Polygon::new(vs, id)
}

/// Independent area: fan of triangles.
pub(super) fn fan_area(p: &Polygon) -> f32 {
    let Some(&a) = p.vertices.first() else {
        return 0.0;
    };
    p.vertices
        .windows(2)
        .skip(1)
        .map(|w| 0.5 * (w[0] - a).cross(w[1] - a).length())
        .sum()
}

pub(super) fn ids(order: &[&Polygon]) -> Vec<u32> {
    order.iter().map(|p| p.id).collect()
}

pub(super) fn vec3(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// 5–40 random triangles in [−15, 15]³; about one in ten is flattened onto z = 0 (so
/// coplanar sets occur) and one in ten duplicates its predecessor.
pub(super) fn scene() -> impl Strategy<Value = Vec<Polygon>> {
    prop::collection::vec(
        (vec3(10.0), vec3(5.0), vec3(5.0), vec3(5.0), 0u8..10),
        5..=40,
    )
    .prop_map(|tris| {
        let mut out: Vec<Polygon> = Vec::new();
        for (i, (c, a, b, d, kind)) in tris.into_iter().enumerate() {
            let mut vs = vec![c + a, c + b, c + d];
            if kind == 0 {
                vs.iter_mut().for_each(|p| p.z = 0.0);
            }
            if let (1, Some(prev)) = (kind, out.last()) {
                vs = prev.vertices.clone();
            }
            out.push(Polygon::new(vs, i as u32));
        }
        out
    })
}

pub(super) fn splitter() -> impl Strategy<Value = Splitter> {
    prop_oneof![
        Just(Splitter::First),
        (1usize..12, 0.0f32..=1.0, any::<u64>()).prop_map(|(c, w, s)| Splitter::Scored {
            candidates: c,
            split_weight: w,
            seed: s,
        }),
    ]
}

pub(super) fn eye() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        4 => vec3(18.0),
        1 => (-18.0f32..18.0, -18.0f32..18.0).prop_map(|(x, y)| Vec3::new(x, y, 0.0)),
    ]
}

/// Pseudo-random unit directions.
pub(super) fn directions(seed: u64, n: usize) -> Vec<Vec3> {
    let mut s = seed;
    let mut unit = || (splitmix64(&mut s) >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0;
    let mut out = vec![];
    while out.len() < n {
        let d = Vec3::new(unit(), unit(), unit());
        if d.length() > 0.1 && d.length() <= 1.0 {
            out.push(d.normalize());
        }
    }
    out
}

pub(super) fn build(polys: &[Polygon], splitter: Splitter) -> BspTree {
    BspTree::build(
        polys.iter().cloned(),
        &BuildOptions {
            splitter,
            eps: DEFAULT_EPS,
        },
    )
}
