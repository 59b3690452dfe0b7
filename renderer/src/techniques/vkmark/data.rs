//! The vkmark scenes' geometry, camera and images: built-in stand-ins with the triangle counts,
//! bounds and sizes of vkmark's files (read with assimp 5.2.5 and the flags vkmark uses), and
//! the loaders for the real ones (`mesh=` OBJ, `texture=` image).
use crate::error::Result;
use crate::technique::Setup;
use crate::texture::Texture;
use glam::{Mat4, Vec3, Vec4};
use image::{Rgba, RgbaImage};

/// vkmark's models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandIn {
    /// horse.3ds: 7172 triangles.
    Horse,
    /// cat.3ds: 14348 triangles.
    Cat,
    /// cube.3ds: 12 triangles, a texture over each face.
    Cube3ds,
}

/// (torus grid a x b, so 2ab triangles; bounds after vkmark's y negation).
fn shape(which: StandIn) -> (u32, u32, Vec3, Vec3) {
    match which {
        StandIn::Horse => (
            163,
            22,
            Vec3::new(-0.626680, -0.852198, -0.382131),
            Vec3::new(0.627071, 0.851605, 0.391028),
        ),
        StandIn::Cat => (
            211,
            34,
            Vec3::new(-2.233167, -1.341132, -1.283225),
            Vec3::new(2.252167, 1.35304, 1.244906),
        ),
        StandIn::Cube3ds => (0, 0, Vec3::splat(-1.0), Vec3::splat(1.0)),
    }
}

/// vkmark's loader: y of positions and normals negated, v of texture coordinates flipped.
fn push_vertex(out: &mut Vec<f32>, p: Vec3, n: Vec3, uv: Option<[f32; 2]>) {
    out.extend_from_slice(&[p.x, -p.y, p.z, n.x, -n.y, n.z]);
    if let Some([u, v]) = uv {
        out.extend_from_slice(&[u, 1.0 - v]);
    }
}

/// A stand-in model, as vkmark would upload the real one: 3 vertices a triangle, position and
/// normal (and with `with_uv` texture coordinates), in vkmark's coordinates.
///
/// Horse and cat: a torus grid of the model's triangle count, stretched to the model's bounding
/// box, so the camera vkmark derives from the bounds is the same. Cube: the ±1 box.
pub fn stand_in(which: StandIn, with_uv: bool) -> Vec<f32> {
    let (a, b, lo, hi) = shape(which);
    let mut out = Vec::new();
    if which == StandIn::Cube3ds {
        // Counter-clockwise seen from outside, in the file's coordinates (before the negation).
        for (n, t) in [
            (Vec3::X, Vec3::Y),
            (Vec3::NEG_X, Vec3::NEG_Y),
            (Vec3::Y, Vec3::NEG_X),
            (Vec3::NEG_Y, Vec3::X),
            (Vec3::Z, Vec3::X),
            (Vec3::NEG_Z, Vec3::NEG_X),
        ] {
            let bi = n.cross(t);
            let corner = |s: f32, r: f32| n + (2.0 * s - 1.0) * t + (2.0 * r - 1.0) * bi;
            for (s, r) in [
                (0.0, 0.0),
                (1.0, 0.0),
                (1.0, 1.0),
                (0.0, 0.0),
                (1.0, 1.0),
                (0.0, 1.0),
            ] {
                push_vertex(&mut out, corner(s, r), n, with_uv.then_some([s, r]));
            }
        }
        return out;
    }
    // The torus (R 1, r 0.5) in the file's coordinates; counter-clockwise seen from outside.
    let point = |i: u32, j: u32| {
        let (th, ph) = (
            i as f32 / a as f32 * std::f32::consts::TAU,
            j as f32 / b as f32 * std::f32::consts::TAU,
        );
        let p = Vec3::new(
            (1.0 + 0.5 * ph.cos()) * th.cos(),
            (1.0 + 0.5 * ph.cos()) * th.sin(),
            0.5 * ph.sin(),
        );
        let n = Vec3::new(ph.cos() * th.cos(), ph.cos() * th.sin(), ph.sin());
        (p, n, [i as f32 / a as f32, j as f32 / b as f32])
    };
    // Stretch the sampled torus onto the model's box (given after the y negation).
    let (file_lo, file_hi) = (Vec3::new(lo.x, -hi.y, lo.z), Vec3::new(hi.x, -lo.y, hi.z));
    let (mut pmin, mut pmax) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for i in 0..a {
        for j in 0..b {
            let p = point(i, j).0;
            pmin = pmin.min(p);
            pmax = pmax.max(p);
        }
    }
    let scale = (file_hi - file_lo) / (pmax - pmin);
    let place = |(p, n, uv): (Vec3, Vec3, [f32; 2])| {
        (file_lo + (p - pmin) * scale, (n / scale).normalize(), uv)
    };
    for i in 0..a {
        for j in 0..b {
            let q = [
                place(point(i, j)),
                place(point(i + 1, j)),
                place(point(i + 1, j + 1)),
                place(point(i, j + 1)),
            ];
            for k in [0, 1, 2, 0, 2, 3] {
                let (p, n, uv) = q[k];
                push_vertex(&mut out, p, n, with_uv.then_some(uv));
            }
        }
    }
    out
}

/// An OBJ file as vkmark loads a model: every triangle's 3 vertices, y negated.
pub fn obj_floats(path: &std::path::Path, with_uv: bool) -> Result<Vec<f32>> {
    let mesh = crate::mesh::Mesh::from_obj(path)?;
    mesh.validate()?;
    let mut out = Vec::with_capacity(mesh.indices.len() * if with_uv { 8 } else { 6 });
    for &i in &mesh.indices {
        let v = &mesh.vertices[i as usize];
        push_vertex(
            &mut out,
            Vec3::from(v.pos),
            Vec3::from(v.normal),
            with_uv.then_some(v.tex),
        );
    }
    Ok(out)
}

/// vkmark's model-viewer camera, from the model's bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelCamera {
    pub center: Vec3,
    pub diameter: f32,
    /// 2 atan(r / (2 + r)), radians.
    pub fovy: f32,
    pub near: f32,
    pub far: f32,
    /// The modelview's translation, (-cx, -cy, -(cz + offset + r)).
    pub translate: Vec3,
}

impl ModelCamera {
    /// glm::perspective with GLM_FORCE_DEPTH_ZERO_TO_ONE: right-handed, depth 0..1, no y flip.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let f = 1.0 / (self.fovy / 2.0).tan();
        let (n, far) = (self.near, self.far);
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, far / (n - far), -1.0),
            Vec4::new(0.0, 0.0, -(far * n) / (far - n), 0.0),
        )
    }
}

/// The camera vkmark frames a model with: its bounding box over the vertices (`stride` floats
/// each, position first), the eye `offset` (2.0; 2.5 in the texture scene) plus the radius in
/// front of the box centre.
pub fn model_camera(floats: &[f32], stride: usize, offset: f32) -> ModelCamera {
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for v in floats.chunks_exact(stride.max(3)) {
        let p = Vec3::new(v[0], v[1], v[2]);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if floats.len() < 3 {
        (lo, hi) = (Vec3::ZERO, Vec3::ONE);
    }
    let center = (lo + hi) / 2.0;
    let diameter = (hi - lo).length();
    let r = diameter / 2.0;
    ModelCamera {
        center,
        diameter,
        fovy: 2.0 * (r / (2.0 + r)).atan(),
        near: 2.0,
        far: 2.0 + diameter,
        translate: Vec3::new(-center.x, -center.y, -(center.z + offset + r)),
    }
}

/// glm::frustum with depth 0..1 (right-handed, no y flip).
pub fn frustum_zo(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(2.0 * n / (r - l), 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 * n / (t - b), 0.0, 0.0),
        Vec4::new((r + l) / (r - l), (t + b) / (t - b), f / (n - f), -1.0),
        Vec4::new(0.0, 0.0, -f * n / (f - n), 0.0),
    )
}

/// kmscube's cube as vkmark draws it: 36 vertices of position, colour and normal. The colour is
/// (x > 0, y > 0, z > 0) and, as assimp 5.2.5 computes it for the shared vertices of the PLY
/// file, the normal is (0, y, 0), in vkmark's coordinates.
pub fn kmscube() -> Vec<f32> {
    let mut out = Vec::with_capacity(36 * 9);
    // Faces counter-clockwise from outside in the file's coordinates, then vkmark's negation.
    for (n, t) in [
        (Vec3::Z, Vec3::X),
        (Vec3::NEG_Z, Vec3::NEG_X),
        (Vec3::X, Vec3::Y),
        (Vec3::NEG_X, Vec3::NEG_Y),
        (Vec3::Y, Vec3::NEG_X),
        (Vec3::NEG_Y, Vec3::X),
    ] {
        let bi = n.cross(t);
        for (s, r) in [
            (-1.0, -1.0),
            (1.0, -1.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1.0, 1.0),
            (-1.0, 1.0),
        ] {
            let file = n + s * t + r * bi;
            let p = Vec3::new(file.x, -file.y, file.z);
            let c = |x: f32| if x > 0.0 { 1.0 } else { 0.0 };
            out.extend_from_slice(&[p.x, p.y, p.z, c(p.x), c(p.y), c(p.z), 0.0, p.y, 0.0]);
        }
    }
    out
}

/// The image `param` names, or the built-in stand-in; one mip level, as vkmark's textures.
pub fn texture_or(
    setup: &Setup,
    param: &str,
    builtin: fn() -> RgbaImage,
    name: &str,
) -> Result<Texture> {
    match setup.params.text(param) {
        "" => Texture::from_rgba8_levels(setup.ctx, &builtin(), true, false, name),
        path => Texture::load_levels(setup.ctx, std::path::Path::new(path), true, false),
    }
}

/// Stand-in for crate-base.jpg (512x512): planks in a darker frame with a diagonal brace.
pub fn crate_texture() -> RgbaImage {
    RgbaImage::from_fn(512, 512, |x, y| {
        let (fx, fy) = (x as f32 / 511.0, y as f32 / 511.0);
        let frame = !(0.1..=0.9).contains(&fx) || !(0.1..=0.9).contains(&fy);
        let brace = (fx - fy).abs() < 0.07;
        let grain = 0.85 + 0.15 * ((fy * 90.0 + (fx * 7.0).sin() * 2.0).sin());
        let plank = if (fy * 5.0).fract() < 0.03 { 0.55 } else { 1.0 };
        let (r, g, b) = if frame || brace {
            (120.0, 78.0, 40.0)
        } else {
            (185.0 * plank, 135.0 * plank, 75.0 * plank)
        };
        Rgba([(r * grain) as u8, (g * grain) as u8, (b * grain) as u8, 255])
    })
}

/// Stand-in for desktop-background-800x600.png: a diagonal gradient with soft discs.
pub fn desktop_background() -> RgbaImage {
    RgbaImage::from_fn(800, 600, |x, y| {
        let (fx, fy) = (x as f32 / 799.0, y as f32 / 599.0);
        let mut c = Vec3::new(0.10 + 0.3 * fx, 0.25 + 0.2 * fy, 0.55 - 0.25 * fx);
        for (cx, cy, rad) in [(0.3, 0.4, 0.18), (0.7, 0.65, 0.25), (0.55, 0.2, 0.1)] {
            let d = ((fx - cx) * 800.0 / 600.0).hypot(fy - cy);
            c += Vec3::splat(0.25 * (1.0 - (d / rad).min(1.0)));
        }
        let c = (c.clamp(Vec3::ZERO, Vec3::ONE) * 255.0).round();
        Rgba([c.x as u8, c.y as u8, c.z as u8, 255])
    })
}

/// Stand-in for desktop-window.png (512x512 with alpha): a window with a title bar, a
/// translucent body and a transparent margin.
pub fn desktop_window() -> RgbaImage {
    RgbaImage::from_fn(512, 512, |x, y| {
        let (fx, fy) = (x as f32 / 511.0, y as f32 / 511.0);
        let inside = (0.04..=0.96).contains(&fx) && (0.04..=0.96).contains(&fy);
        if !inside {
            return Rgba([0, 0, 0, 0]);
        }
        if fy < 0.12 {
            Rgba([60, 90, 150, 245])
        } else {
            let shade = 215 + ((fx * 40.0) as u8 % 2) * 10;
            Rgba([shade, shade, shade, 200])
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stand_ins_have_vkmarks_triangle_counts_and_bounds() {
        for (which, triangles) in [
            (StandIn::Horse, 7172),
            (StandIn::Cat, 14348),
            (StandIn::Cube3ds, 12),
        ] {
            let f = stand_in(which, false);
            assert_eq!(f.len(), triangles * 3 * 6, "{which:?}");
            let (_, _, lo, hi) = shape(which);
            let cam = model_camera(&f, 6, 2.0);
            assert!(
                (cam.center - (lo + hi) / 2.0).length() < 1e-4,
                "{which:?} {cam:?}"
            );
            assert!(
                (cam.diameter - (hi - lo).length()).abs() < 1e-4,
                "{which:?}"
            );
            // Unit normals.
            for v in f.chunks_exact(6) {
                assert!((Vec3::new(v[3], v[4], v[5]).length() - 1.0).abs() < 1e-4);
            }
        }
        assert_eq!(stand_in(StandIn::Cube3ds, true).len(), 36 * 8);
    }

    #[test]
    fn the_horse_camera_is_vkmarks() {
        // vkmark's numbers for horse.3ds: fovy 39.6211 degrees, near 2, far 4.252245.
        let cam = model_camera(&stand_in(StandIn::Horse, false), 6, 2.0);
        assert!((cam.fovy.to_degrees() - 39.6211).abs() < 1e-3, "{cam:?}");
        assert!((cam.far - 4.252245).abs() < 1e-4, "{cam:?}");
        // And the cat's: 61.2762 degrees.
        let cat = model_camera(&stand_in(StandIn::Cat, false), 6, 2.0);
        assert!((cat.fovy.to_degrees() - 61.2762).abs() < 1e-3, "{cat:?}");
    }

    #[test]
    fn frustum_matches_glm() {
        // vkmark's cube projection at 800x600: P[0][0] 2.142857, P[1][1] 2.857143, P[2][2] -2.5,
        // P[3][2] -15.
        let a = 600.0 / 800.0;
        let p = frustum_zo(-2.8, 2.8, -2.8 * a, 2.8 * a, 6.0, 10.0);
        assert!((p.x_axis.x - 2.142857).abs() < 1e-5);
        assert!((p.y_axis.y - 2.857143).abs() < 1e-5);
        assert!((p.z_axis.z + 2.5).abs() < 1e-6 && p.z_axis.w == -1.0);
        assert!((p.w_axis.z + 15.0).abs() < 1e-5);
    }

    #[test]
    fn kmscube_has_36_vertices_coloured_by_octant() {
        let c = kmscube();
        assert_eq!(c.len(), 36 * 9);
        for v in c.chunks_exact(9) {
            for k in 0..3 {
                assert_eq!(v[3 + k], if v[k] > 0.0 { 1.0 } else { 0.0 });
            }
            assert_eq!([v[6], v[7], v[8]], [0.0, v[1], 0.0]);
        }
    }
}
