//! Clipping of triangles in homogeneous clip space, before the perspective divide
//! (Sutherland–Hodgman, §3.13, applied to the 4D half-spaces of Vulkan's view volume).
//!
//! Planes, each kept where `(plane, pos) ≥ 0`:
//! - near `z ≥ 0` and far `z ≤ w` (Vulkan's depth range 0..1); together they force `w ≥ 0`, so
//!   geometry behind the eye is removed before any division by `w`;
//! - a guard band `|x|, |y| ≤ GUARD_BAND·w`, 64 viewports wide: triangles reaching beyond it are
//!   cut so that screen coordinates stay within the fixed-point rasterizer's range. Inside the
//!   band nothing is cut (the rasterizer scissors to the viewport), like on GPUs.
//!
//! Attributes are interpolated linearly in clip space, which is exact: clip space is a linear
//! image of the triangle's plane. Each intersection is computed from the inside vertex toward
//! the outside one, so two triangles sharing an edge get bit-identical new vertices.
use glam::Vec4;

/// Half-width of the guard band in NDC units (the viewport is `[−1, 1]`).
pub const GUARD_BAND: f32 = 64.0;

/// A vertex after the vertex shader: clip-space position and `N` attributes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex<const N: usize> {
    pub pos: Vec4,
    pub attr: [f32; N],
}

impl<const N: usize> Vertex<N> {
    pub fn new(pos: Vec4, attr: [f32; N]) -> Self {
        Self { pos, attr }
    }

    fn lerp(&self, other: &Self, t: f32) -> Self {
        let mut attr = self.attr;
        for (a, b) in attr.iter_mut().zip(other.attr) {
            *a += (b - *a) * t;
        }
        Self {
            pos: self.pos + (other.pos - self.pos) * t,
            attr,
        }
    }
}

/// The clip planes as `(a, b, c, d)`: inside iff `a·x + b·y + c·z + d·w ≥ 0`.
pub const PLANES: [Vec4; 6] = [
    Vec4::new(0.0, 0.0, 1.0, 0.0),         // near: z ≥ 0
    Vec4::new(0.0, 0.0, -1.0, 1.0),        // far: z ≤ w
    Vec4::new(1.0, 0.0, 0.0, GUARD_BAND),  // x ≥ −G·w
    Vec4::new(-1.0, 0.0, 0.0, GUARD_BAND), // x ≤ G·w
    Vec4::new(0.0, 1.0, 0.0, GUARD_BAND),  // y ≥ −G·w
    Vec4::new(0.0, -1.0, 0.0, GUARD_BAND), // y ≤ G·w
];

/// What clipping did to a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clipped {
    /// Entirely inside: draw it as is.
    Inside,
    /// Cut: the polygon left in the output buffer (≥ 3 vertices, convex, same winding).
    Polygon,
    /// Nothing left (or a non-finite position).
    Outside,
}

/// Clips `tri` against [`PLANES`]. On [`Clipped::Polygon`] the polygon is left in `out`
/// (`scratch` is working space); both are cleared first. Allocation-free once the buffers have
/// grown (at most 9 vertices).
pub fn clip_triangle<const N: usize>(
    tri: &[Vertex<N>; 3],
    out: &mut Vec<Vertex<N>>,
    scratch: &mut Vec<Vertex<N>>,
) -> Clipped {
    out.clear();
    scratch.clear();
    if !tri.iter().all(|v| v.pos.is_finite()) {
        return Clipped::Outside;
    }
    let mut all_inside = true;
    for plane in PLANES {
        let d = tri.map(|v| plane.dot(v.pos));
        if d.iter().all(|&d| d < 0.0) {
            return Clipped::Outside;
        }
        all_inside &= d.iter().all(|&d| d >= 0.0);
    }
    if all_inside {
        return Clipped::Inside;
    }
    out.extend_from_slice(tri);
    for plane in PLANES {
        clip_polygon(out, scratch, plane);
        std::mem::swap(out, scratch);
        if out.len() < 3 {
            out.clear();
            return Clipped::Outside;
        }
    }
    Clipped::Polygon
}

/// One Sutherland–Hodgman step: `input` clipped to `plane` into `output`.
fn clip_polygon<const N: usize>(input: &[Vertex<N>], output: &mut Vec<Vertex<N>>, plane: Vec4) {
    output.clear();
    let n = input.len();
    for i in 0..n {
        let (p, q) = (&input[i], &input[(i + 1) % n]);
        let (dp, dq) = (plane.dot(p.pos), plane.dot(q.pos));
        if dp >= 0.0 {
            output.push(*p);
            if dq < 0.0 {
                output.push(p.lerp(q, dp / (dp - dq)));
            }
        } else if dq >= 0.0 {
            output.push(q.lerp(p, dq / (dq - dp)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32, w: f32, a: f32) -> Vertex<1> {
        Vertex::new(Vec4::new(x, y, z, w), [a])
    }

    #[test]
    fn inside_outside_and_cut() {
        let (mut out, mut s) = (Vec::new(), Vec::new());
        let inside = [
            v(0., 0., 0.5, 1., 0.),
            v(1., 0., 0.5, 1., 0.),
            v(0., 1., 0.5, 1., 0.),
        ];
        assert_eq!(clip_triangle(&inside, &mut out, &mut s), Clipped::Inside);
        let behind = [
            v(0., 0., -0.5, -1., 0.),
            v(1., 0., -0.5, -1., 0.),
            v(0., 1., -0.5, -1., 0.),
        ];
        assert_eq!(clip_triangle(&behind, &mut out, &mut s), Clipped::Outside);
        let nan = [
            v(f32::NAN, 0., 0.5, 1., 0.),
            v(1., 0., 0.5, 1., 0.),
            v(0., 1., 0.5, 1., 0.),
        ];
        assert_eq!(clip_triangle(&nan, &mut out, &mut s), Clipped::Outside);
        // One vertex behind the near plane: a quad, with the attribute interpolated at z = 0.
        let cut = [
            v(0., 0., -1., 1., 0.),
            v(1., 0., 1., 2., 2.),
            v(0., 1., 1., 2., 2.),
        ];
        assert_eq!(clip_triangle(&cut, &mut out, &mut s), Clipped::Polygon);
        assert_eq!(out.len(), 4);
        for p in &out {
            assert!(p.pos.z >= -1e-6 && p.pos.z <= p.pos.w + 1e-6);
        }
        assert!(out
            .iter()
            .any(|p| p.pos.z.abs() < 1e-6 && (p.attr[0] - 1.0).abs() < 1e-6));
    }

    #[test]
    fn shared_edge_gets_identical_vertices() {
        let (a, b) = (v(-0.5, 0., -1., 1., 0.), v(0.5, 0.3, 1., 1., 1.));
        let (c, d) = (v(0., 1., 0.5, 1., 0.), v(0., -1., 0.5, 1., 0.));
        let (mut o1, mut o2, mut s) = (Vec::new(), Vec::new(), Vec::new());
        clip_triangle(&[a, b, c], &mut o1, &mut s);
        clip_triangle(&[b, a, d], &mut o2, &mut s);
        // The point where edge ab crosses z = 0 is in both outputs, bit for bit.
        let common: Vec<_> = o1
            .iter()
            .filter(|p| ![a, b, c].contains(p) && o2.contains(p))
            .collect();
        assert_eq!(common.len(), 1);
        assert!(common[0].pos.z.abs() < 1e-6);
    }
}
