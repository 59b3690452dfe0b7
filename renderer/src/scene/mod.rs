//! Cameras and transforms that feed the GPU.
use crate::math::projection;
use glam::{Mat4, Vec3};

/// A perspective camera as the book sets it up (9.7–9.8): lookAt(eye, center, up) and
/// perspective(fovy, aspect, near, far).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub center: Vec3,
    pub up: Vec3,
    pub fovy_degrees: f32,
    pub near: f32,
    pub far: f32,
}

impl Camera {
    /// The book's usual camera: eye (e,e,e) looking at the origin, z up, 60°.
    pub fn book(e: f32, near: f32, far: f32) -> Self {
        Self {
            eye: Vec3::splat(e),
            center: Vec3::ZERO,
            up: Vec3::Z,
            fovy_degrees: 60.0,
            near,
            far,
        }
    }

    /// The book's lookAt (9.7), see [`projection::look_at`]; identity for a degenerate camera
    /// (eye = center, or up along the view direction).
    pub fn view(&self) -> Mat4 {
        projection::look_at(self.eye, self.center, self.up).unwrap_or(Mat4::IDENTITY)
    }

    /// The projection in Vulkan's clip conventions (z in 0..1, y down), see
    /// [`projection::vulkan::perspective`]; identity for an invalid frustum.
    pub fn projection_vulkan(&self, aspect: f32) -> Mat4 {
        projection::vulkan::perspective(self.fovy_degrees.to_radians(), aspect, self.near, self.far)
            .unwrap_or(Mat4::IDENTITY)
    }

    /// The book's OpenGL perspective (9.7, gluPerspective): clip z in −1..1, y up.
    pub fn projection_gl(&self, aspect: f32) -> Mat4 {
        projection::gl::perspective(self.fovy_degrees.to_radians(), aspect, self.near, self.far)
            .unwrap_or(Mat4::IDENTITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn look_at_maps_eye_to_origin_and_center_to_minus_z() {
        let c = Camera::book(3.0, 0.5, 15.0);
        let v = c.view();
        assert!(v.transform_point3(c.eye).length() < 1e-5);
        let p = v.transform_point3(c.center);
        let d = (c.eye - c.center).length();
        assert!((p - Vec3::new(0.0, 0.0, -d)).length() < 1e-5, "{p}");
        // Up projects to +y in eye space.
        assert!(v.transform_vector3(Vec3::Z).y > 0.0);
    }

    #[test]
    fn vulkan_and_gl_projections_land_on_the_same_pixel() {
        let c = Camera::book(5.0, 0.5, 20.0);
        let (w, h) = (320.0f32, 200.0f32);
        for p in [
            Vec3::new(0.3, -0.7, 0.2),
            Vec3::new(1.0, 1.0, -1.0),
            Vec3::ZERO,
        ] {
            let e = c.view().transform_point3(p);
            let vk = c.projection_vulkan(w / h) * e.extend(1.0);
            let gl = c.projection_gl(w / h) * e.extend(1.0);
            let (vx, vy) = ((vk.x / vk.w + 1.0) * 0.5 * w, (vk.y / vk.w + 1.0) * 0.5 * h); // y down
            let (gx, gy) = ((gl.x / gl.w + 1.0) * 0.5 * w, (1.0 - gl.y / gl.w) * 0.5 * h); // GL y up → rows down
            assert!((vx - gx).abs() < 1e-3 && (vy - gy).abs() < 1e-3);
            // Depth: Vulkan's 0..1 is GL's −1..1 remapped.
            assert!((vk.z / vk.w - (gl.z / gl.w * 0.5 + 0.5)).abs() < 1e-4);
        }
        let near = c.projection_vulkan(1.0) * Vec4::new(0.0, 0.0, -0.5, 1.0);
        let far = c.projection_vulkan(1.0) * Vec4::new(0.0, 0.0, -20.0, 1.0);
        assert!((near.z / near.w).abs() < 1e-6 && (far.z / far.w - 1.0).abs() < 1e-6);
    }
}
