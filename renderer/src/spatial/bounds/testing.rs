//! Strategies and checks shared by the tests of the bounding volumes.
use glam::{Quat, Vec3};
use proptest::prelude::*;

use super::super::aabb::Ray;

/// Modest case counts; no regression files written into the source tree.
pub(super) fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::with_cases(64)
    }
}

pub(super) fn vec3(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

pub(super) fn rotation() -> impl Strategy<Value = Quat> {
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

pub(super) fn half_sizes() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        1 => Just(Vec3::ZERO),
        1 => (0.0f32..3.0).prop_map(|x| Vec3::new(x, 0.0, x * 0.5)),
        6 => (0.0f32..3.0, 0.0f32..3.0, 0.0f32..3.0).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
    ]
}

/// Points scattered in a random rotated, translated, anisotropic box (flat and collinear
/// clouds included).
pub(super) fn cloud() -> impl Strategy<Value = Vec<Vec3>> {
    (
        vec3(20.0),
        rotation(),
        half_sizes(),
        prop::collection::vec(vec3(1.0), 1..40),
    )
        .prop_map(|(c, q, h, u)| u.into_iter().map(|u| c + q * (u * h)).collect())
}

pub(super) fn ray() -> impl Strategy<Value = Ray> {
    let dir = prop_oneof![
        Just(Vec3::X),
        Just(-Vec3::Y),
        Just(Vec3::new(1.0, 1.0, 0.0)),
        Just(Vec3::new(-1.0, 1.0, 1.0)),
        vec3(1.0).prop_filter("non-zero", |d| d.length() > 0.05),
    ];
    (vec3(10.0), dir).prop_map(|(o, d)| Ray::new(o, d).unwrap())
}

pub(super) fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

pub(super) fn assert_orthonormal_right_handed(e: &[Vec3; 3]) {
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((e[i].dot(e[j]) - want).abs() < 1e-5, "{e:?}");
        }
    }
    assert!((e[0].cross(e[1]) - e[2]).length() < 1e-5, "{e:?}");
}

/// Ray-interval check against sampling: every sample inside a slightly shrunk volume lies
/// in the reported interval; the interval's ends and midpoint lie in a slightly grown one.
pub(super) fn check_ray(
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
