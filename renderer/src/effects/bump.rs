//! 16.4: bump mapping. Normal maps encoded as (16.2) c = (n + 1)/2 and decoded as (16.3)
//! n = normalize(2c − 1); the tangent space of a triangle (16.4)–(16.9); vectors into tangent
//! space; the book's tangent-space lighting.
use glam::{DVec2, DVec3};

/// (16.2): a unit normal into colour components in [0, 1].
pub fn encode_normal(n: DVec3) -> DVec3 {
    (n + DVec3::ONE) * 0.5
}

/// (16.3): a colour back into a unit normal (renormalised: filtering shortens it).
pub fn decode_normal(c: DVec3) -> DVec3 {
    super::unit(2.0 * c - DVec3::ONE)
}

/// An orthonormal tangent frame: tangent (along +p of the texture), binormal (along +q),
/// normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub t: DVec3,
    pub b: DVec3,
    pub n: DVec3,
}

/// (16.5)–(16.8): the unnormalised t′, b′ with v1 − v0 = Δp1·t′ + Δq1·b′ and v2 − v0 =
/// Δp2·t′ + Δq2·b′, or `None` when the texture coordinates are degenerate.
pub fn edge_solution(v: [DVec3; 3], uv: [DVec2; 3]) -> Option<(DVec3, DVec3)> {
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let det = d1.x * d2.y - d2.x * d1.y;
    if det.abs() < 1e-12 {
        return None;
    }
    // (16.6): [t′; b′] = A·B/det, A = [Δq2, −Δq1; −Δp2, Δp1], B = [v1 − v0; v2 − v0].
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    Some(((d2.y * e1 - d1.y * e2) / det, (d1.x * e2 - d2.x * e1) / det))
}

/// (16.9), the intended Gram–Schmidt: t = t′ − (n·t′)n, b = b′ − (n·b′)n − (t·b′)t/‖t‖², then
/// t and b normalised. Book erratum: the printed (16.9) subtracts (n, b)b and (t′, b)t′, which
/// is not an orthogonalisation; this is the standard one the text describes.
pub fn gram_schmidt(n: DVec3, t_prime: DVec3, b_prime: DVec3) -> Frame {
    let n = super::unit(n);
    let t = t_prime - n.dot(t_prime) * n;
    let tt = t.length_squared();
    let b = b_prime
        - n.dot(b_prime) * n
        - if tt > 0.0 {
            t.dot(b_prime) / tt * t
        } else {
            DVec3::ZERO
        };
    Frame {
        t: super::unit(t),
        b: super::unit(b),
        n,
    }
}

/// The tangent space of the triangle v0 v1 v2 (counter-clockwise front face) with texture
/// coordinates `uv`: (16.4) n, (16.6)–(16.8) t′ and b′, (16.9). The book writes (16.4) with the
/// edges the other way round, for its clockwise front faces: the same normal.
pub fn triangle_frame(v: [DVec3; 3], uv: [DVec2; 3]) -> Option<Frame> {
    let n = (v[1] - v[0]).cross(v[2] - v[0]).try_normalize()?;
    let (t, b) = edge_solution(v, uv)?;
    Some(gram_schmidt(n, t, b))
}

/// The book's `computeTangents`, an independent route to (16.6): per axis, the plane through
/// (Δpos_axis, Δp, Δq) of both edges gives ∂pos_axis/∂p = −cp.y/cp.x and ∂pos_axis/∂q =
/// −cp.z/cp.x (0 where |cp.x| ≤ ε); t flipped when (t × b)·n < 0. Returns (t, b) unnormalised.
pub fn compute_tangents_per_axis(v: [DVec3; 3], uv: [DVec2; 3], n: DVec3) -> (DVec3, DVec3) {
    const EPS: f64 = 1e-12;
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let mut t = DVec3::ZERO;
    let mut b = DVec3::ZERO;
    for axis in 0..3 {
        let cp = DVec3::new(e1[axis], d1.x, d1.y).cross(DVec3::new(e2[axis], d2.x, d2.y));
        if cp.x.abs() > EPS {
            t[axis] = -cp.y / cp.x;
            b[axis] = -cp.z / cp.x;
        }
    }
    if t.cross(b).dot(n) < 0.0 {
        t = -t;
    }
    (t, b)
}

/// A vector into tangent space: (a·t, a·b, a·n) (the book's vertex shader does it to l and v).
pub fn to_tangent_space(a: DVec3, f: &Frame) -> DVec3 {
    DVec3::new(a.dot(f.t), a.dot(f.b), a.dot(f.n))
}

/// The book's vertex shader: unit vectors to the light and to the eye from eye-space point `p`,
/// in the tangent space of `f` (eye space too).
pub fn tangent_light_view(p: DVec3, light: DVec3, eye: DVec3, f: &Frame) -> (DVec3, DVec3) {
    (
        to_tangent_space(super::unit(light - p), f),
        to_tangent_space(super::unit(eye - p), f),
    )
}

/// The book's fragment shader: diffuse·max(n·l, 0) + max(n·h, 0)^p (white), with n decoded from
/// the normal map (16.3) and l, v renormalised after interpolation.
pub fn shade(map: DVec3, diffuse: DVec3, l: DVec3, v: DVec3, power: f64) -> DVec3 {
    let n = decode_normal(map);
    let (l, v) = (super::unit(l), super::unit(v));
    let h = super::unit(l + v);
    diffuse * n.dot(l).max(0.0) + DVec3::splat(n.dot(h).max(0.0).powf(power))
}

/// The tangent-space normal of a height field h(p, q) (heights in texture units × `scale`) by
/// central differences over a `w`×`h` texel grid that wraps: n = normalize(−∂h/∂p, −∂h/∂q, 1).
pub fn height_normal(
    height: &dyn Fn(i64, i64) -> f64,
    x: i64,
    y: i64,
    size: (u32, u32),
    scale: f64,
) -> DVec3 {
    let (w, h) = (f64::from(size.0), f64::from(size.1));
    let dp = (height(x + 1, y) - height(x - 1, y)) * 0.5 * w * scale;
    let dq = (height(x, y + 1) - height(x, y - 1)) * 0.5 * h * scale;
    DVec3::new(-dp, -dq, 1.0).normalize()
}

/// Per-vertex frames of an indexed triangle mesh: each triangle's t′, b′ (16.6)–(16.8) summed
/// at its vertices, then (16.9) against the vertex normal. A vertex no triangle gives a frame
/// keeps any frame around its normal.
pub fn vertex_frames(pos: &[DVec3], uv: &[DVec2], normal: &[DVec3], indices: &[u32]) -> Vec<Frame> {
    let mut acc = vec![(DVec3::ZERO, DVec3::ZERO); pos.len()];
    for tri in indices.chunks_exact(3) {
        let k = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        if k.iter().any(|&i| i >= pos.len() || i >= uv.len()) {
            continue;
        }
        if let Some((t, b)) = edge_solution(k.map(|i| pos[i]), k.map(|i| uv[i])) {
            for i in k {
                acc[i].0 += t;
                acc[i].1 += b;
            }
        }
    }
    acc.iter()
        .enumerate()
        .map(|(i, &(t, b))| {
            let n = normal.get(i).copied().unwrap_or(DVec3::Z);
            let f = gram_schmidt(n, t, b);
            if f.t == DVec3::ZERO || f.b == DVec3::ZERO {
                let t = n.any_orthonormal_vector();
                Frame {
                    t,
                    b: n.cross(t),
                    n,
                }
            } else {
                f
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn encoding_round_trips_and_decoding_renormalises() {
        let n = DVec3::new(0.3, -0.5, 0.8).normalize();
        let c = encode_normal(n);
        assert!(c.min_element() >= 0.0 && c.max_element() <= 1.0);
        assert!((decode_normal(c) - n).length() < 1e-12);
        // Bilinear filtering of two normals shortens their average; (16.3) renormalises.
        let m = (encode_normal(DVec3::X) + encode_normal(DVec3::Z)) * 0.5;
        assert!(((2.0 * m - DVec3::ONE).length() - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((decode_normal(m).length() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn edge_solution_satisfies_16_5_and_matches_compute_tangents() {
        let mut s = 7;
        for _ in 0..200 {
            let v = [0; 3].map(|_| DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)));
            let uv = [0; 3].map(|_| DVec2::new(lcg(&mut s), lcg(&mut s)));
            let Some((t, b)) = edge_solution(v, uv) else {
                continue;
            };
            let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
            assert!((d1.x * t + d1.y * b - (v[1] - v[0])).length() < 1e-9);
            assert!((d2.x * t + d2.y * b - (v[2] - v[0])).length() < 1e-9);
            // The book's per-axis computeTangents is the same solution (up to its flip of t).
            let n = (v[1] - v[0]).cross(v[2] - v[0]);
            let (t2, b2) = compute_tangents_per_axis(v, uv, n);
            let sign = if t.cross(b).dot(n) < 0.0 { -1.0 } else { 1.0 };
            assert!(
                (t2 - sign * t).length() < 1e-6 * t.length().max(1.0),
                "{t} {t2}"
            );
            assert!((b2 - b).length() < 1e-6 * b.length().max(1.0));
        }
    }

    #[test]
    fn gram_schmidt_gives_an_orthonormal_frame_in_the_triangle_plane() {
        let mut s = 11;
        for _ in 0..200 {
            let v = [0; 3].map(|_| DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)));
            let uv = [0; 3].map(|_| DVec2::new(lcg(&mut s), lcg(&mut s)));
            let Some(f) = triangle_frame(v, uv) else {
                continue;
            };
            for a in [f.t, f.b, f.n] {
                assert!((a.length() - 1.0).abs() < 1e-9);
            }
            assert!(f.t.dot(f.n).abs() < 1e-9 && f.b.dot(f.n).abs() < 1e-9);
            assert!(f.t.dot(f.b).abs() < 1e-9);
            // t keeps the direction of ∂pos/∂p.
            let (t, _) = edge_solution(v, uv).unwrap();
            assert!(t.dot(f.t) > 0.0);
        }
    }

    #[test]
    fn axis_aligned_quad_has_the_obvious_frame() {
        // The quad z = 0 with p along x and q along y: t = x, b = y, n = z.
        let v = [
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 3.0, 0.0),
        ];
        let uv = [DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)];
        let f = triangle_frame(v, uv).unwrap();
        assert!((f.t - DVec3::X).length() < 1e-12);
        assert!((f.b - DVec3::Y).length() < 1e-12);
        assert!((f.n - DVec3::Z).length() < 1e-12);
        // A light straight above is (0, 0, 1) in tangent space.
        let (l, _) = tangent_light_view(DVec3::ZERO, DVec3::new(0.0, 0.0, 5.0), DVec3::Z, &f);
        assert!((l - DVec3::Z).length() < 1e-12);
    }

    #[test]
    fn vertex_frames_of_a_quad_strip_are_the_face_frames() {
        // Two faces of a box sharing no vertices: +z (p along x, q along y) and +x (p along y,
        // q along z).
        let pos = [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
        ];
        let uv = [
            DVec2::ZERO,
            DVec2::X,
            DVec2::ONE,
            DVec2::Y,
            DVec2::ZERO,
            DVec2::X,
            DVec2::ONE,
            DVec2::Y,
        ];
        let normal = [
            DVec3::Z,
            DVec3::Z,
            DVec3::Z,
            DVec3::Z,
            DVec3::X,
            DVec3::X,
            DVec3::X,
            DVec3::X,
        ];
        let f = vertex_frames(&pos, &uv, &normal, &[0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7]);
        for v in &f[..4] {
            assert!((v.t - DVec3::X).length() < 1e-12 && (v.b - DVec3::Y).length() < 1e-12);
        }
        for v in &f[4..] {
            assert!((v.t - DVec3::Y).length() < 1e-12 && (v.b - DVec3::Z).length() < 1e-12);
        }
    }

    #[test]
    fn flat_normal_map_shades_like_lambert_plus_blinn() {
        let l = DVec3::new(0.0, 0.6, 0.8);
        let v = DVec3::Z;
        let c = shade(
            encode_normal(DVec3::Z),
            DVec3::new(0.5, 0.4, 0.3),
            l,
            v,
            20.0,
        );
        let h = (l + v).normalize();
        let want = DVec3::new(0.5, 0.4, 0.3) * 0.8 + DVec3::splat(h.z.powf(20.0));
        assert!((c - want).length() < 1e-12);
    }

    #[test]
    fn height_normal_of_a_ramp_tilts_against_the_slope() {
        // h = x/w over a 16-texel grid: ∂h/∂p = 1 (× scale 0.5) -> n ∝ (−0.5, 0, 1).
        let f = |x: i64, _y: i64| x as f64 / 16.0;
        let n = height_normal(&f, 4, 4, (16, 16), 0.5);
        assert!((n - DVec3::new(-0.5, 0.0, 1.0).normalize()).length() < 1e-12);
    }
}
