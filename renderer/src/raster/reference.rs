//! CPU reference rasterizer with Vulkan's conventions: the oracle for GPU tests (§5.4, §8.3).
//!
//! Pipeline per triangle:
//! 1. clip in homogeneous space ([`super::clip`]: near `z ≥ 0`, far `z ≤ w`, a guard band);
//!    triangles behind the eye are removed there, before any division by `w`;
//! 2. perspective divide and viewport transform to a `W × H` target:
//!    `x_f = (x/w + 1)/2·W`, `y_f = (y/w + 1)/2·H` (NDC y = −1 is row 0, rows go down),
//!    depth `z/w` in `[0, 1]`;
//! 3. culling by the framebuffer-space winding (Vulkan's sign: a triangle that looks
//!    counter-clockwise on screen is front-facing under [`FrontFace::CounterClockwise`]);
//! 4. coverage at pixel centres with the top-left rule on 1/256-pixel fixed-point vertices
//!    ([`super::triangle::TriangleSetup`]); a clipped polygon is drawn as a fan;
//! 5. depth `z/w` interpolated linearly in screen space, attributes perspective-correctly
//!    (interpolate `a/w` and `1/w`, divide), in `f64`;
//! 6. the book's z-test: a fragment passes iff its depth is strictly less than the stored one
//!    (ties keep the first drawn); a passing fragment is shaded and written.
use glam::Vec4;

use super::clip::{clip_triangle, Clipped, Vertex};
use super::depth::{DepthBuffer, DepthFormat};
use super::triangle::{snap_f64, SamplePoint, TriangleSetup};
use super::PixelRect;

/// Largest target width or height (keeps guard-band coordinates inside the fixed-point range).
pub const MAX_TARGET_SIZE: u32 = 1 << 14;

/// Which faces are discarded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum CullMode {
    #[default]
    None,
    Front,
    Back,
}

/// Which on-screen winding is front-facing (rows going down, as seen on screen).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FrontFace {
    #[default]
    CounterClockwise,
    Clockwise,
}

/// A fragment handed to the shading function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment<const N: usize> {
    pub x: u32,
    pub y: u32,
    /// `z/w` at the pixel centre, in `[0, 1]`.
    pub depth: f32,
    /// Perspective-correct attributes at the pixel centre.
    pub attr: [f32; N],
    pub front_facing: bool,
}

/// Counts from one draw call.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Triangles submitted.
    pub triangles: u64,
    /// Non-finite positions, or indices out of range.
    pub invalid: u64,
    /// Nothing left after clipping.
    pub clipped_away: u64,
    /// Zero area after snapping.
    pub degenerate: u64,
    /// Discarded by the cull mode.
    pub culled: u64,
    /// Fragments produced by coverage (before the depth test).
    pub fragments: u64,
    /// Fragments that passed the depth test and were written.
    pub depth_passed: u64,
}

/// A colour + depth target and the fixed-function state that draws into it.
#[derive(Clone, Debug)]
pub struct Rasterizer {
    width: u32,
    height: u32,
    pub cull: CullMode,
    pub front_face: FrontFace,
    color: Vec<Vec4>,
    depth: DepthBuffer,
    coverage: Vec<u32>,
}

/// Per-draw working buffers, reused across triangles.
struct Scratch<const N: usize> {
    poly: Vec<Vertex<N>>,
    tmp: Vec<Vertex<N>>,
    proj: Vec<Projected<N>>,
    fan: Vec<(TriangleSetup, [Projected<N>; 3])>,
}

impl<const N: usize> Default for Scratch<N> {
    fn default() -> Self {
        Self {
            poly: Vec::new(),
            tmp: Vec::new(),
            proj: Vec::new(),
            fan: Vec::new(),
        }
    }
}

/// A projected vertex: fixed-point screen position plus what interpolation needs.
#[derive(Clone, Copy)]
struct Projected<const N: usize> {
    fixed: [i64; 2],
    z: f64,
    inv_w: f64,
    attr: [f32; N],
}

impl Rasterizer {
    /// A target cleared to transparent black, the far depth and zero coverage. `None` if a
    /// dimension is 0 or exceeds [`MAX_TARGET_SIZE`].
    pub fn new(width: u32, height: u32, format: DepthFormat) -> Option<Self> {
        if width == 0 || height == 0 || width > MAX_TARGET_SIZE || height > MAX_TARGET_SIZE {
            return None;
        }
        let n = width as usize * height as usize;
        Some(Self {
            width,
            height,
            cull: CullMode::None,
            front_face: FrontFace::CounterClockwise,
            color: vec![Vec4::ZERO; n],
            depth: DepthBuffer::new(width, height, format),
            coverage: vec![0; n],
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// Clears colour to `color`, depth to the far value and coverage to 0.
    pub fn clear(&mut self, color: Vec4) {
        self.color.fill(color);
        self.depth.clear();
        self.coverage.fill(0);
    }

    /// Colour buffer, row-major.
    pub fn color(&self) -> &[Vec4] {
        &self.color
    }

    /// Colour converted to RGBA8 UNORM (`round(clamp(c, 0, 1)·255)`).
    pub fn color_rgba8(&self) -> Vec<[u8; 4]> {
        let q = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
        self.color
            .iter()
            .map(|c| [q(c.x), q(c.y), q(c.z), q(c.w)])
            .collect()
    }

    pub fn depth(&self) -> &DepthBuffer {
        &self.depth
    }

    /// Fragments rasterized per pixel since the last clear, whether or not they passed the
    /// depth test (2 or more on a pixel of a closed mesh means overlapping geometry).
    pub fn coverage(&self) -> &[u32] {
        &self.coverage
    }

    /// Colour at `(x, y)`, `None` outside.
    pub fn pixel(&self, x: u32, y: u32) -> Option<Vec4> {
        if x < self.width && y < self.height {
            self.color
                .get(y as usize * self.width as usize + x as usize)
                .copied()
        } else {
            None
        }
    }

    /// Draws a triangle list; `shade` colours each fragment that passes the depth test.
    pub fn draw<const N: usize>(
        &mut self,
        triangles: &[[Vertex<N>; 3]],
        mut shade: impl FnMut(&Fragment<N>) -> Vec4,
    ) -> DrawStats {
        let mut stats = DrawStats::default();
        let mut scratch = Scratch::default();
        for tri in triangles {
            self.draw_one(tri, &mut shade, &mut stats, &mut scratch);
        }
        stats
    }

    /// Draws an indexed triangle list (`indices.len() / 3` triangles, a partial last triangle
    /// ignored); a triangle with an index out of range counts as invalid and is skipped.
    pub fn draw_indexed<const N: usize>(
        &mut self,
        vertices: &[Vertex<N>],
        indices: &[u32],
        mut shade: impl FnMut(&Fragment<N>) -> Vec4,
    ) -> DrawStats {
        let mut stats = DrawStats::default();
        let mut scratch = Scratch::default();
        for t in indices.chunks_exact(3) {
            let get = |i: u32| vertices.get(i as usize).copied();
            match (get(t[0]), get(t[1]), get(t[2])) {
                (Some(a), Some(b), Some(c)) => {
                    self.draw_one(&[a, b, c], &mut shade, &mut stats, &mut scratch)
                }
                _ => {
                    stats.triangles += 1;
                    stats.invalid += 1;
                }
            }
        }
        stats
    }

    fn draw_one<const N: usize>(
        &mut self,
        tri: &[Vertex<N>; 3],
        shade: &mut impl FnMut(&Fragment<N>) -> Vec4,
        stats: &mut DrawStats,
        scratch: &mut Scratch<N>,
    ) {
        stats.triangles += 1;
        if !tri.iter().all(|v| v.pos.is_finite()) {
            stats.invalid += 1;
            return;
        }
        let Scratch {
            poly,
            tmp,
            proj,
            fan,
        } = scratch;
        let verts: &[Vertex<N>] = match clip_triangle(tri, poly, tmp) {
            Clipped::Inside => tri,
            Clipped::Polygon => poly,
            Clipped::Outside => {
                stats.clipped_away += 1;
                return;
            }
        };
        proj.clear();
        for v in verts {
            match self.project(v) {
                Some(p) => proj.push(p),
                None => {
                    // Only a vertex at w = 0 (the eye point) gets here: nothing to draw.
                    stats.clipped_away += 1;
                    return;
                }
            }
        }
        let Some(&p0) = proj.first() else { return };
        // Fan triangles; the polygon's winding is the sign of their total snapped area, and a
        // sliver whose snapping flipped it is skipped (it would overlap its neighbours).
        fan.clear();
        let mut total: i128 = 0;
        for w in proj.get(1..).unwrap_or(&[]).windows(2) {
            let (p1, p2) = (w[0], w[1]);
            if let Some(s) =
                TriangleSetup::from_fixed([p0.fixed, p1.fixed, p2.fixed], SamplePoint::PixelCenter)
            {
                total += s.signed_area2() as i128;
                fan.push((s, [p0, p1, p2]));
            }
        }
        if total == 0 {
            stats.degenerate += 1;
            return;
        }
        // Rows go down, so a negative standard signed area looks counter-clockwise on screen.
        let ccw = total < 0;
        let front_facing = ccw == (self.front_face == FrontFace::CounterClockwise);
        let culled = match self.cull {
            CullMode::None => false,
            CullMode::Front => front_facing,
            CullMode::Back => !front_facing,
        };
        if culled {
            stats.culled += 1;
            return;
        }
        let viewport = PixelRect::of_size(self.width, self.height);
        let width = self.width as usize;
        for (setup, p) in fan.iter() {
            if (setup.signed_area2() < 0) != ccw {
                continue;
            }
            let area2 = setup.area2() as f64;
            let Self {
                color,
                depth,
                coverage,
                ..
            } = self;
            setup.rasterize(Some(viewport), |x, y, e| {
                let (x, y) = (x as u32, y as u32);
                let l = e.map(|e| e as f64 / area2);
                let z = l[0] * p[0].z + l[1] * p[1].z + l[2] * p[2].z;
                let idx = y as usize * width + x as usize;
                if let Some(c) = coverage.get_mut(idx) {
                    *c += 1;
                }
                stats.fragments += 1;
                if !depth.test_and_set(x, y, z as f32) {
                    return;
                }
                stats.depth_passed += 1;
                let q = [l[0] * p[0].inv_w, l[1] * p[1].inv_w, l[2] * p[2].inv_w];
                let s = q[0] + q[1] + q[2];
                let b = q.map(|q| q / s);
                let attr = std::array::from_fn(|k| {
                    (b[0] * p[0].attr[k] as f64
                        + b[1] * p[1].attr[k] as f64
                        + b[2] * p[2].attr[k] as f64) as f32
                });
                let frag = Fragment {
                    x,
                    y,
                    depth: z as f32,
                    attr,
                    front_facing,
                };
                if let Some(c) = color.get_mut(idx) {
                    *c = shade(&frag);
                }
            });
        }
    }

    /// Perspective divide and viewport transform; `None` for `w ≤ 0` or out-of-range results.
    fn project<const N: usize>(&self, v: &Vertex<N>) -> Option<Projected<N>> {
        let p = v.pos.as_dvec4();
        if p.w.is_nan() || p.w <= 0.0 {
            return None;
        }
        let inv_w = 1.0 / p.w;
        let sx = (p.x * inv_w + 1.0) * 0.5 * self.width as f64;
        let sy = (p.y * inv_w + 1.0) * 0.5 * self.height as f64;
        Some(Projected {
            fixed: [snap_f64(sx)?, snap_f64(sy)?],
            z: p.z * inv_w,
            inv_w,
            attr: v.attr,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec3};
    use proptest::prelude::*;

    const W: u32 = 48;
    const H: u32 = 40;

    fn target() -> Rasterizer {
        Rasterizer::new(W, H, DepthFormat::Float32).expect("target")
    }

    fn ndc_of_pixel(x: f64, y: f64) -> (f64, f64) {
        (2.0 * x / W as f64 - 1.0, 2.0 * y / H as f64 - 1.0)
    }

    /// Independent coverage of a pixel centre by a screen-space triangle (f64, exact for
    /// 1/256-pixel coordinates), the top-left rule in the book's words: a centre on an edge
    /// counts iff the edge is a top edge (horizontal, triangle below) or a left edge
    /// (triangle to its right).
    fn oracle_screen(s: [[f64; 2]; 3], c: [f64; 2]) -> bool {
        (0..3).all(|i| {
            let (p, q, r) = (s[i], s[(i + 1) % 3], s[(i + 2) % 3]);
            let f = |t: [f64; 2]| (q[0] - p[0]) * (t[1] - p[1]) - (q[1] - p[1]) * (t[0] - p[0]);
            let (fc, fr) = (f(c), f(r));
            if fc * fr > 0.0 {
                return true;
            }
            if fc != 0.0 {
                return false;
            }
            if p[1] == q[1] {
                r[1] > p[1]
            } else {
                let x_line = p[0] + (r[1] - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
                r[0] > x_line
            }
        })
    }

    /// Clip-space barycentrics of the triangle point that projects to NDC `(nx, ny)`: solves
    /// `Σ b_i (x_i − nx·w_i) = 0`, `Σ b_i (y_i − ny·w_i) = 0`, `Σ b_i = 1` (Cramer's rule).
    fn clip_bary(t: &[Vertex<3>; 3], nx: f64, ny: f64) -> Option<[f64; 3]> {
        let p = t.map(|v| v.pos.as_dvec4());
        let r0 = p.map(|p| p.x - nx * p.w);
        let r1 = p.map(|p| p.y - ny * p.w);
        let m = glam::DMat3::from_cols(
            glam::DVec3::new(r0[0], r1[0], 1.0),
            glam::DVec3::new(r0[1], r1[1], 1.0),
            glam::DVec3::new(r0[2], r1[2], 1.0),
        );
        let det = m.determinant();
        if det.abs() < 1e-12 {
            return None;
        }
        let b = m.inverse() * glam::DVec3::new(0.0, 0.0, 1.0);
        Some([b.x, b.y, b.z])
    }

    /// Depth `z/w` and attributes of the triangle point that projects to pixel position
    /// `(px, py)`: the independent perspective-correct interpolation.
    fn oracle_interp(t: &[Vertex<3>; 3], px: f64, py: f64) -> Option<(f64, [f64; 3])> {
        let (nx, ny) = ndc_of_pixel(px, py);
        let b = clip_bary(t, nx, ny)?;
        let p = t.map(|v| v.pos.as_dvec4());
        let q = p[0] * b[0] + p[1] * b[1] + p[2] * b[2];
        let attr = std::array::from_fn(|k| (0..3).map(|i| b[i] * t[i].attr[k] as f64).sum());
        Some((q.z / q.w, attr))
    }

    /// Whether the pixel-centre ray hits the triangle inside Vulkan's depth range in front of
    /// the eye (the clipped triangle's coverage, computed without clipping).
    fn oracle_clip(t: &[Vertex<3>; 3], px: f64, py: f64) -> bool {
        let (nx, ny) = ndc_of_pixel(px, py);
        let Some(b) = clip_bary(t, nx, ny) else {
            return false;
        };
        let p = t.map(|v| v.pos.as_dvec4());
        let q = p[0] * b[0] + p[1] * b[1] + p[2] * b[2];
        b.iter().all(|&b| b >= 0.0) && q.w > 0.0 && q.z >= 0.0 && q.z <= q.w
    }

    fn covered(r: &Rasterizer) -> Vec<bool> {
        r.coverage().iter().map(|&c| c > 0).collect()
    }

    fn attrs(f: &Fragment<3>) -> Vec4 {
        Vec4::new(f.attr[0], f.attr[1], f.attr[2], 1.0)
    }

    /// Screen-space vertex (1/256-pixel grid) → clip space with a power-of-two w (exact).
    fn clip_from_screen(sx: i32, sy: i32, z: f32, w: f32) -> Vec4 {
        let (nx, ny) = ndc_of_pixel(sx as f64 / 256.0, sy as f64 / 256.0);
        Vec4::new(nx as f32 * w, ny as f32 * w, z * w, w)
    }

    #[test]
    fn target_size_limits() {
        assert!(Rasterizer::new(0, 4, DepthFormat::Float32).is_none());
        assert!(Rasterizer::new(4, MAX_TARGET_SIZE + 1, DepthFormat::Float32).is_none());
        assert!(Rasterizer::new(MAX_TARGET_SIZE, 1, DepthFormat::Unorm16).is_some());
    }

    #[test]
    fn viewport_follows_vulkan_y_down() {
        // A small triangle near NDC (−1, −1) lands in the top-left corner (row 0).
        let mut r = target();
        let v = |x: f32, y: f32| Vertex::new(Vec4::new(x, y, 0.5, 1.0), [0.0; 0]);
        r.draw(&[[v(-1.0, -1.0), v(-0.5, -1.0), v(-1.0, -0.5)]], |_| {
            Vec4::ONE
        });
        assert_eq!(r.pixel(0, 0), Some(Vec4::ONE));
        assert_eq!(r.pixel(W - 1, H - 1), Some(Vec4::ZERO));
        assert_eq!(r.depth().depth(0, 0), Some(0.5));
    }

    #[test]
    fn full_screen_quad_and_huge_clipped_triangle_cover_each_pixel_once() {
        let v = |x: f32, y: f32| Vertex::new(Vec4::new(x, y, 0.5, 1.0), [0.0; 0]);
        let mut r = target();
        let quad = [
            [v(-1., -1.), v(1., -1.), v(1., 1.)],
            [v(-1., -1.), v(1., 1.), v(-1., 1.)],
        ];
        let s = r.draw(&quad, |_| Vec4::ONE);
        assert!(r.coverage().iter().all(|&c| c == 1));
        assert_eq!(s.fragments, (W * H) as u64);
        // Beyond the 64× guard band: cut into a polygon, drawn as a fan without seams.
        let mut r = target();
        let s = r.draw(
            &[[v(-1000., -1000.), v(3000., -1000.), v(-1000., 3000.)]],
            |_| Vec4::ONE,
        );
        assert!(r.coverage().iter().all(|&c| c == 1));
        assert_eq!((s.clipped_away, s.degenerate, s.culled), (0, 0, 0));
    }

    #[test]
    fn triangle_behind_the_eye_or_invalid_draws_nothing() {
        let mut r = target();
        let v = |x: f32, y: f32, z: f32, w: f32| Vertex::new(Vec4::new(x, y, z, w), [0.0; 0]);
        let behind = [
            v(0., 0., -2., -1.),
            v(1., 0., -2., -1.),
            v(0., 1., -2., -1.),
        ];
        let eye = [v(0., 0., 0., 0.), v(0., 0., 0., 0.), v(0., 0., 0., 0.)];
        let nan = [
            v(f32::NAN, 0., 0.5, 1.),
            v(1., 0., 0.5, 1.),
            v(0., 1., 0.5, 1.),
        ];
        let flat = [v(0., 0., 0.5, 1.), v(0.5, 0.5, 0.5, 1.), v(1., 1., 0.5, 1.)];
        let s = r.draw(&[behind, eye, nan, flat], |_| Vec4::ONE);
        assert_eq!(s.triangles, 4);
        assert_eq!(s.invalid, 1);
        assert_eq!(s.clipped_away + s.degenerate, 3);
        assert_eq!(s.fragments, 0);
        let s = r.draw_indexed(&behind, &[0, 1, 7, 0, 1], |_| Vec4::ONE);
        assert_eq!((s.triangles, s.invalid), (1, 1));
        assert!(r.coverage().iter().all(|&c| c == 0));
    }

    #[test]
    fn cull_modes_and_front_facing() {
        // (0,0) → (0,1) → (1,0) in NDC looks counter-clockwise on a y-down screen.
        let v = |x: f32, y: f32| Vertex::new(Vec4::new(x, y, 0.5, 1.0), [0.0; 0]);
        let ccw = [v(0., 0.), v(0., 1.), v(1., 0.)];
        let cw = [v(0., 0.), v(1., 0.), v(0., 1.)];
        for (front_face, cull, tri, drawn, front) in [
            (FrontFace::CounterClockwise, CullMode::None, ccw, true, true),
            (FrontFace::CounterClockwise, CullMode::Back, ccw, true, true),
            (
                FrontFace::CounterClockwise,
                CullMode::Front,
                ccw,
                false,
                true,
            ),
            (
                FrontFace::CounterClockwise,
                CullMode::Back,
                cw,
                false,
                false,
            ),
            (FrontFace::Clockwise, CullMode::Back, cw, true, true),
            (FrontFace::Clockwise, CullMode::None, ccw, true, false),
        ] {
            let mut r = target();
            r.front_face = front_face;
            r.cull = cull;
            let mut facing = None;
            let s = r.draw(&[tri], |f| {
                facing = Some(f.front_facing);
                Vec4::ONE
            });
            assert_eq!(s.culled == 0, drawn);
            if drawn {
                assert_eq!(facing, Some(front));
            }
        }
    }

    #[test]
    fn fact35_equal_depth_first_drawn_wins() {
        for format in [
            DepthFormat::Float32,
            DepthFormat::Unorm16,
            DepthFormat::Unorm24,
            DepthFormat::Unorm32,
        ] {
            let mut r = Rasterizer::new(W, H, format).expect("target");
            let v = |x: f32, y: f32, c: f32| Vertex::new(Vec4::new(x, y, 0.25, 1.0), [c]);
            let red = [v(-1., -1., 1.), v(1., -1., 1.), v(-1., 1., 1.)];
            let blue = [v(-1., -1., 2.), v(1., -1., 2.), v(-1., 1., 2.)];
            r.draw(&[red, blue], |f| Vec4::splat(f.attr[0]));
            let n = r.coverage().iter().filter(|&&c| c == 2).count();
            assert!(n > 0);
            for (c, &k) in r.color().iter().zip(r.coverage()) {
                if k > 0 {
                    assert_eq!(*c, Vec4::splat(1.0));
                }
            }
            assert_eq!(r.depth().key(0, 0), Some(format.encode(0.25)));
            assert_eq!(r.depth().key(W - 1, H - 1), Some(format.far()));
        }
    }

    #[test]
    fn perspective_mesh_crossing_near_plane_has_no_duplicates_or_holes() {
        // A 8×8 grid on the plane y = −1 from z = +3 (behind the eye) to z = −20, seen by a
        // right-handed perspective camera with depth 0..1.
        let proj = perspective(1.2, W as f32 / H as f32, 0.5, 30.0);
        let n = 8;
        let mut verts = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let p = Vec3::new(
                    -6.0 + 12.0 * i as f32 / n as f32,
                    -1.0,
                    3.0 - 23.0 * j as f32 / n as f32,
                );
                verts.push(Vertex::new(proj * p.extend(1.0), [i as f32, j as f32, 0.0]));
            }
        }
        let mut idx = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (a, b) = (j * (n + 1) + i, j * (n + 1) + i + 1);
                let (c, d) = (a + n + 1, b + n + 1);
                idx.extend([a, b, d, a, d, c].map(|k| k as u32));
            }
        }
        let mut r = target();
        r.draw_indexed(&verts, &idx, attrs);
        assert!(r.coverage().iter().all(|&c| c <= 1), "duplicate fragments");
        let tris: Vec<[Vertex<3>; 3]> = idx
            .chunks_exact(3)
            .map(|t| {
                [
                    verts[t[0] as usize],
                    verts[t[1] as usize],
                    verts[t[2] as usize],
                ]
            })
            .collect();
        let cov = covered(&r);
        let mut checked = 0;
        for y in 0..H {
            for x in 0..W {
                let o = |dx: f64, dy: f64| {
                    tris.iter()
                        .any(|t| oracle_clip(t, x as f64 + 0.5 + dx, y as f64 + 0.5 + dy))
                };
                let d = 1.0 / 64.0;
                let c = o(0.0, 0.0);
                if [o(d, 0.0), o(-d, 0.0), o(0.0, d), o(0.0, -d)]
                    .iter()
                    .all(|&v| v == c)
                {
                    assert_eq!(cov[(y * W + x) as usize], c, "pixel ({x}, {y})");
                    checked += c as usize;
                }
            }
        }
        assert!(checked > 100);
    }

    /// Right-handed perspective looking down −z with Vulkan's depth range: z_ndc = 0 at the
    /// near plane, 1 at the far plane; w = −z_eye.
    fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
        let f = 1.0 / (fov_y / 2.0).tan();
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, far / (near - far), -1.0),
            Vec4::new(0.0, 0.0, near * far / (near - far), 0.0),
        )
    }

    fn screen_tri() -> impl Strategy<Value = ([[i32; 2]; 3], [f32; 3], [u8; 3])> {
        (
            proptest::array::uniform3(proptest::array::uniform2(-2560i32..15000)),
            proptest::array::uniform3(0.05f32..0.95),
            proptest::array::uniform3(0u8..4),
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn coverage_matches_independent_edge_test(
            (s, z, wexp) in screen_tri(),
            half in proptest::array::uniform3(proptest::array::uniform2(any::<bool>())),
        ) {
            // Vertices on the 1/256 grid (some on pixel-centre lines), w ∈ {0.5, 1, 2, 4}.
            let mut s = s;
            for (p, h) in s.iter_mut().zip(half) {
                for (c, h) in p.iter_mut().zip(h) {
                    if h { *c = c.div_euclid(256) * 256 + 128; }
                }
            }
            let tri: [Vertex<3>; 3] = std::array::from_fn(|i| {
                let w = 2f32.powi(wexp[i] as i32 - 1);
                Vertex::new(clip_from_screen(s[i][0], s[i][1], z[i], w), [0.0; 3])
            });
            let mut r = target();
            r.draw(&[tri], attrs);
            let sf = s.map(|p| [p[0] as f64 / 256.0, p[1] as f64 / 256.0]);
            let area = (sf[1][0] - sf[0][0]) * (sf[2][1] - sf[0][1]) - (sf[1][1] - sf[0][1]) * (sf[2][0] - sf[0][0]);
            let cov = covered(&r);
            for y in 0..H {
                for x in 0..W {
                    let expect = area != 0.0 && oracle_screen(sf, [x as f64 + 0.5, y as f64 + 0.5]);
                    prop_assert_eq!(cov[(y * W + x) as usize], expect, "pixel ({}, {})", x, y);
                }
            }
        }

        #[test]
        fn attributes_are_perspective_correct(
            (s, z, wexp) in screen_tri(),
            a in proptest::array::uniform3(proptest::array::uniform3(0.0f32..1.0)),
        ) {
            // Vertices on the 1/256 grid with w ∈ {1/2, 1, 2, 4} (so snapping is exact and the
            // perspective is strong), checked against clip-space barycentrics.
            let tri: [Vertex<3>; 3] = std::array::from_fn(|i| {
                let w = 2f32.powi(wexp[i] as i32 - 1);
                Vertex::new(clip_from_screen(s[i][0], s[i][1], z[i], w), a[i])
            });
            let mut frags = Vec::new();
            let mut r = target();
            r.draw(&[tri], |f| { frags.push(*f); Vec4::ONE });
            for f in &frags {
                let (cx, cy) = (f.x as f64 + 0.5, f.y as f64 + 0.5);
                let e = oracle_interp(&tri, cx, cy);
                prop_assert!(e.is_some());
                let (depth, attr) = e.unwrap_or_default();
                prop_assert!((f.depth as f64 - depth).abs() <= 1e-5, "depth {} vs {}", f.depth, depth);
                for (k, (&got, want)) in f.attr.iter().zip(attr).enumerate() {
                    prop_assert!((got as f64 - want).abs() <= 1e-4, "attr {}: {} vs {}", k, got, want);
                }
            }
        }

        #[test]
        fn clipped_attributes_are_perspective_correct(
            xy in proptest::array::uniform3(proptest::array::uniform2(-1.5f32..1.5)),
            z in proptest::array::uniform3(-0.5f32..1.0),
            w in proptest::array::uniform3(0.2f32..5.0),
            a in proptest::array::uniform3(proptest::array::uniform3(0.0f32..1.0)),
        ) {
            // Arbitrary vertices, some beyond the near plane (z < 0): snapping (here also of the
            // clipped vertices) moves every point of the triangle by at most √2/512 pixel, so the
            // tolerance adds the oracle's own variation over 1/256 pixel.
            let tri: [Vertex<3>; 3] = std::array::from_fn(|i| {
                Vertex::new(Vec4::new(xy[i][0] * w[i], xy[i][1] * w[i], z[i] * w[i], w[i]), a[i])
            });
            let mut frags = Vec::new();
            let mut r = target();
            r.draw(&[tri], |f| { frags.push(*f); Vec4::ONE });
            let d = 1.0 / 256.0;
            for f in &frags {
                let (cx, cy) = (f.x as f64 + 0.5, f.y as f64 + 0.5);
                let at = |dx: f64, dy: f64| oracle_interp(&tri, cx + dx, cy + dy);
                let (Some(c), Some(ex), Some(ey)) = (at(0.0, 0.0), at(d, 0.0), at(0.0, d)) else {
                    prop_assert!(false, "fragment where the oracle has no triangle point");
                    continue;
                };
                let tol = |v: f64, vx: f64, vy: f64, base: f64| base + 2.0 * ((vx - v).abs() + (vy - v).abs());
                prop_assert!((f.depth as f64 - c.0).abs() <= tol(c.0, ex.0, ey.0, 1e-5));
                for k in 0..3 {
                    prop_assert!((f.attr[k] as f64 - c.1[k]).abs() <= tol(c.1[k], ex.1[k], ey.1[k], 1e-4),
                        "attr {}: {} vs {}", k, f.attr[k], c.1[k]);
                }
            }
        }

        #[test]
        fn near_plane_clipping_matches_ray_oracle(
            xy in proptest::array::uniform3(proptest::array::uniform2(-2.0f32..2.0)),
            z in proptest::array::uniform3(-2.0f32..1.5),
            w in proptest::array::uniform3(-1.0f32..4.0),
        ) {
            // Random clip-space positions: some vertices behind the eye (w < 0), some beyond
            // the near (z < 0) or far (z > w) plane.
            let tri: [Vertex<3>; 3] =
                std::array::from_fn(|i| Vertex::new(Vec4::new(xy[i][0], xy[i][1], z[i], w[i]), [0.0; 3]));
            let mut r = target();
            r.draw(&[tri], attrs);
            prop_assert!(r.coverage().iter().all(|&c| c <= 1));
            let cov = covered(&r);
            let d = 1.0 / 64.0;
            for y in 0..H {
                for x in 0..W {
                    let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
                    let c = oracle_clip(&tri, cx, cy);
                    let stable = [(d, 0.0), (-d, 0.0), (0.0, d), (0.0, -d)]
                        .iter()
                        .all(|&(dx, dy)| oracle_clip(&tri, cx + dx, cy + dy) == c);
                    if stable {
                        prop_assert_eq!(cov[(y * W + x) as usize], c, "pixel ({}, {})", x, y);
                    }
                }
            }
        }

        #[test]
        fn fact35_any_draw_order_gives_same_image(
            tris in proptest::collection::vec(
                (proptest::array::uniform3(proptest::array::uniform2(-1.2f32..1.2)), 0.0f32..1.0),
                2..10,
            ),
            keys in proptest::collection::vec(any::<u32>(), 10),
            format_i in 0usize..4,
        ) {
            let format = [DepthFormat::Float32, DepthFormat::Unorm16, DepthFormat::Unorm24, DepthFormat::Unorm32][format_i];
            // Triangle k at constant NDC depth (k + 1)/(n + 1): all depths distinct.
            let n = tris.len();
            let list: Vec<[Vertex<3>; 3]> = tris
                .iter()
                .enumerate()
                .map(|(k, (p, c))| {
                    let d = (k + 1) as f32 / (n + 1) as f32;
                    p.map(|q| Vertex::new(Vec4::new(q[0], q[1], d, 1.0), [*c, k as f32, d]))
                })
                .collect();
            let mut a = Rasterizer::new(W, H, format).expect("target");
            a.draw(&list, attrs);
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by_key(|&i| keys[i]);
            let shuffled: Vec<_> = order.iter().map(|&i| list[i]).collect();
            let mut b = Rasterizer::new(W, H, format).expect("target");
            b.draw(&shuffled, attrs);
            prop_assert_eq!(a.color(), b.color());
            prop_assert_eq!(a.depth(), b.depth());
        }
    }
}
