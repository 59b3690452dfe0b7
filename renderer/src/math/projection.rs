//! Projections in the two conventions ashlar deals with, named so they cannot be confused.
//! [`gl`]: the book's OpenGL forms (9.7–9.8): clip z in −1..1, NDC y up. [`vulkan`]: what
//! ashlar renders with: clip z in 0..1, NDC y down (so the picture stays upright and
//! counter-clockwise triangles stay front-facing). Both share the book's `look_at`.
use glam::{Mat4, Vec3, Vec4};

/// The book's lookAt in its code form (9.7): f = normalize(eye − center), s = normalize(up × f),
/// u = f × s; rows (s, −(s,eye)), (u, −(u,eye)), (f, −(f,eye)). `None` when eye = center or up
/// is parallel to the view direction.
pub fn look_at(eye: Vec3, center: Vec3, up: Vec3) -> Option<Mat4> {
    let f = (eye - center).try_normalize()?;
    let s = up.cross(f).try_normalize()?;
    let u = f.cross(s);
    Some(Mat4::from_cols(
        Vec4::new(s.x, u.x, f.x, 0.0),
        Vec4::new(s.y, u.y, f.y, 0.0),
        Vec4::new(s.z, u.z, f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), -f.dot(eye), 1.0),
    ))
}

fn valid_frustum(fovy: f32, aspect: f32, near: f32, far: f32) -> bool {
    fovy > 0.0
        && fovy < std::f32::consts::PI
        && aspect > 0.0
        && near > 0.0
        && far > near
        && [fovy, aspect, near, far].iter().all(|v| v.is_finite())
}

/// OpenGL conventions (the book's).
pub mod gl {
    use super::*;

    /// gluPerspective: `fovy` in radians. Rows (c/a,0,0,0), (0,c,0,0),
    /// (0,0,(f+n)/(n−f),2fn/(n−f)), (0,0,−1,0) with c = cot(fovy/2). `None` for a bad frustum.
    pub fn perspective(fovy: f32, aspect: f32, near: f32, far: f32) -> Option<Mat4> {
        if !valid_frustum(fovy, aspect, near, far) {
            return None;
        }
        let c = 1.0 / (0.5 * fovy).tan();
        let (n, f) = (near, far);
        Some(Mat4::from_cols(
            Vec4::new(c / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, c, 0.0, 0.0),
            Vec4::new(0.0, 0.0, (f + n) / (n - f), -1.0),
            Vec4::new(0.0, 0.0, 2.0 * f * n / (n - f), 0.0),
        ))
    }

    /// glOrtho: maps the box [l,r]×[b,t]×[−n,−f] (eye space) to [−1,1]³. `None` for an empty box.
    #[allow(clippy::too_many_arguments)]
    pub fn ortho(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Option<Mat4> {
        if r == l || t == b || f == n || ![l, r, b, t, n, f].iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(Mat4::from_cols(
            Vec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
            Vec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
            Vec4::new(0.0, 0.0, -2.0 / (f - n), 0.0),
            Vec4::new(
                -(r + l) / (r - l),
                -(t + b) / (t - b),
                -(f + n) / (f - n),
                1.0,
            ),
        ))
    }
}

/// Vulkan conventions (what ashlar renders with).
pub mod vulkan {
    use super::*;

    /// The clip-space change from OpenGL to Vulkan: y negated, z ↦ (z + w)/2.
    pub fn from_gl() -> Mat4 {
        Mat4::from_cols(
            Vec4::new(1.0, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -1.0, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.5, 0.0),
            Vec4::new(0.0, 0.0, 0.5, 1.0),
        )
    }

    /// Perspective with depth 0 at the near plane and 1 at the far plane, y down: rows
    /// (c/a,0,0,0), (0,−c,0,0), (0,0,f/(n−f),nf/(n−f)), (0,0,−1,0). Equals `from_gl()·gl::perspective`.
    pub fn perspective(fovy: f32, aspect: f32, near: f32, far: f32) -> Option<Mat4> {
        if !valid_frustum(fovy, aspect, near, far) {
            return None;
        }
        let c = 1.0 / (0.5 * fovy).tan();
        let (n, f) = (near, far);
        Some(Mat4::from_cols(
            Vec4::new(c / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -c, 0.0, 0.0),
            Vec4::new(0.0, 0.0, f / (n - f), -1.0),
            Vec4::new(0.0, 0.0, n * f / (n - f), 0.0),
        ))
    }

    /// Orthographic projection of the eye-space box [l,r]×[b,t]×[−n,−f] to Vulkan clip space.
    pub fn ortho(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Option<Mat4> {
        Some(from_gl() * super::gl::ortho(l, r, b, t, n, f)?)
    }
}

/// Where a clip-space point lands: pixel coordinates with the origin at the top-left corner of a
/// `w × h` image (rows down) and window depth 0..1, for each convention's rules.
pub fn gl_window(clip: Vec4, w: f32, h: f32) -> Vec3 {
    let ndc = clip.truncate() / clip.w;
    // GL's window origin is bottom-left; rows of the read-back image count from the top.
    Vec3::new(
        (ndc.x + 1.0) * 0.5 * w,
        (1.0 - ndc.y) * 0.5 * h,
        (ndc.z + 1.0) * 0.5,
    )
}

/// See [`gl_window`]; Vulkan's framebuffer origin is top-left and its depth is NDC z.
pub fn vulkan_window(clip: Vec4, w: f32, h: f32) -> Vec3 {
    let ndc = clip.truncate() / clip.w;
    Vec3::new((ndc.x + 1.0) * 0.5 * w, (ndc.y + 1.0) * 0.5 * h, ndc.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_maps_eye_to_origin_and_center_down_minus_z() {
        let (eye, center) = (Vec3::new(5.0, 5.0, 5.0), Vec3::new(0.0, 1.0, 0.0));
        let v = look_at(eye, center, Vec3::Z).unwrap();
        assert!(v.transform_point3(eye).length() < 1e-5);
        let d = (eye - center).length();
        assert!((v.transform_point3(center) - Vec3::new(0.0, 0.0, -d)).length() < 1e-5);
        let r = glam::Mat3::from_mat4(v);
        assert!((r * r.transpose()).abs_diff_eq(glam::Mat3::IDENTITY, 1e-6));
        assert!(look_at(eye, eye, Vec3::Z).is_none());
        assert!(look_at(Vec3::Z, Vec3::ZERO, Vec3::Z).is_none());
    }

    #[test]
    fn the_same_point_lands_on_the_same_pixel_through_both_pipelines() {
        let (w, h) = (320.0, 200.0);
        let view = look_at(Vec3::splat(5.0), Vec3::ZERO, Vec3::Z).unwrap();
        let fovy = 60f32.to_radians();
        let pg = gl::perspective(fovy, w / h, 0.5, 20.0).unwrap();
        let pv = vulkan::perspective(fovy, w / h, 0.5, 20.0).unwrap();
        assert!((vulkan::from_gl() * pg).abs_diff_eq(pv, 1e-6));
        let og = gl::ortho(-3.0, 4.0, -2.0, 2.5, 0.5, 20.0).unwrap();
        let ov = vulkan::ortho(-3.0, 4.0, -2.0, 2.5, 0.5, 20.0).unwrap();
        for p in [
            Vec3::new(0.3, -0.7, 0.2),
            Vec3::new(1.0, 1.0, -1.0),
            Vec3::ZERO,
            Vec3::new(-2.0, 0.5, 1.5),
        ] {
            let e = (view * p.extend(1.0)).truncate().extend(1.0);
            for (g, v) in [(pg, pv), (og, ov)] {
                let a = gl_window(g * e, w, h);
                let b = vulkan_window(v * e, w, h);
                assert!((a - b).abs().max_element() < 1e-3, "{p}: {a} vs {b}");
            }
        }
        // Depth ends: near → 0 (Vulkan) / −1 (GL NDC), far → 1.
        let near = pv * Vec4::new(0.0, 0.0, -0.5, 1.0);
        let far = pv * Vec4::new(0.0, 0.0, -20.0, 1.0);
        assert!((near.z / near.w).abs() < 1e-6 && (far.z / far.w - 1.0).abs() < 1e-6);
        let near = pg * Vec4::new(0.0, 0.0, -0.5, 1.0);
        assert!((near.z / near.w + 1.0).abs() < 1e-5);
        // Up in the world is up in the image (rows decrease) through both.
        let top = view * Vec4::new(0.0, 0.0, 1.0, 1.0);
        let bottom = view * Vec4::new(0.0, 0.0, -1.0, 1.0);
        assert!(vulkan_window(pv * top, w, h).y < vulkan_window(pv * bottom, w, h).y);
    }

    #[test]
    fn bad_frusta_are_refused() {
        assert!(gl::perspective(0.0, 1.0, 0.1, 10.0).is_none());
        assert!(vulkan::perspective(1.0, 1.0, 1.0, 1.0).is_none());
        assert!(vulkan::perspective(1.0, f32::NAN, 0.1, 10.0).is_none());
        assert!(gl::ortho(0.0, 0.0, 0.0, 1.0, 0.0, 1.0).is_none());
    }
}
