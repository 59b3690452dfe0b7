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

/// 9.8's rotation by mouse drag (later the book's `GlutRotateWindow::getRotation`): angles in
/// degrees per axis; a drag of (dx, dy) pixels since the last event turns x by −dy·180/200 and
/// z by −dx·180/200, y stays 0; z and y are wrapped into (−360, 360) (x is not, as printed).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MouseRotation {
    /// rot.x, rot.y, rot.z in degrees.
    pub rot: Vec3,
    old: (f32, f32),
}

impl MouseRotation {
    /// A button went down at (x, y) (window pixels): the drag starts there.
    pub fn press(&mut self, x: f32, y: f32) {
        self.old = (x, y);
    }

    /// The pointer moved to (x, y) with the button held.
    pub fn drag(&mut self, x: f32, y: f32) {
        let (ox, oy) = self.old;
        self.rot.x -= (oy - y) * 180.0 / 200.0;
        self.rot.z -= (ox - x) * 180.0 / 200.0;
        self.rot.y = 0.0;
        let wrap = |a: f32| {
            if a > 360.0 {
                a - 360.0
            } else if a < -360.0 {
                a + 360.0
            } else {
                a
            }
        };
        self.rot.z = wrap(self.rot.z);
        self.rot.y = wrap(self.rot.y);
        self.old = (x, y);
    }

    /// mv = rotateZ(−rot.z) · rotateY(rot.y) · rotateX(rot.x).
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_rotation_z(-self.rot.z.to_radians())
            * Mat4::from_rotation_y(self.rot.y.to_radians())
            * Mat4::from_rotation_x(self.rot.x.to_radians())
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

    #[test]
    fn mouse_drag_turns_as_the_book_says() {
        let mut m = MouseRotation::default();
        m.press(100.0, 100.0);
        m.drag(120.0, 90.0);
        // rot.x −= (100 − 90)·0.9, rot.z −= (100 − 120)·0.9.
        assert_eq!(m.rot, Vec3::new(-9.0, 0.0, 18.0));
        // mv = Rz(−18°) Rx(−9°), by hand: x' = Rx then Rz on (0, 1, 0).
        let (a, b) = ((-9f32).to_radians(), (-18f32).to_radians());
        let after_x = Vec3::new(0.0, a.cos(), a.sin());
        let want = Vec3::new(
            b.cos() * after_x.x - b.sin() * after_x.y,
            b.sin() * after_x.x + b.cos() * after_x.y,
            after_x.z,
        );
        let got = m.matrix().transform_vector3(Vec3::Y);
        assert!((got - want).length() < 1e-6, "{got} vs {want}");
        // z wraps into (−360, 360); x does not.
        // A drag of 500 px left: rot.z −= (120 − (−380))·0.9 = 450 → −432, wrapped to −72.
        m.drag(-380.0, 590.0);
        assert!((m.rot.z - -72.0).abs() < 1e-4, "{}", m.rot.z);
        assert_eq!(m.rot.x, -9.0 + 450.0);
        m.drag(120.0 - 800.0, 590.0);
        assert!(m.rot.z > -360.0 && m.rot.z < 360.0, "{}", m.rot.z);
    }
}
