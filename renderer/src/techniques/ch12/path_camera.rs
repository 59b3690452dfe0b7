//! - `path-camera` (12.5): a scene seen from a camera moving along a closed Catmull–Rom path
//!   over `time`, aimed at the scene's centre with the book's frame v, s = v × y, u = s × v,
//!   or along the path's tangent (book frame, or a rotation-minimizing frame). The camera is the only thing that changes per frame (a
//!   push constant); the path and a ground grid are drawn as a line overlay.
use super::model_err;
use crate::animation::{Aim, PathCamera};
use crate::curves::catmull_rom::CatmullRom;
use crate::curves::Curve;
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{texture_or_file, LineVertex, MeshScene, SceneOptions};
use crate::vk::Image;
use glam::{DVec3, Mat4, Vec3};

/// The closed path of `path-camera` (y up, as the book's frame assumes): eight points around
/// the scene at varying heights, joined by a Catmull–Rom spline (τ = 0.5).
pub fn camera_path() -> Result<CatmullRom<DVec3>> {
    let points: Vec<DVec3> = (0..8)
        .map(|i| {
            let a = i as f64 / 8.0 * std::f64::consts::TAU;
            let r = if i % 2 == 0 { 9.0 } else { 7.0 };
            DVec3::new(r * a.cos(), 2.5 + 1.5 * (2.0 * a).sin(), r * a.sin())
        })
        .collect();
    CatmullRom::closed(points, 0.5).map_err(|e| model_err("path-camera", e))
}

/// How the `path-camera` camera is oriented on its path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathAim {
    /// At the scene's centre with the book's frame (12.5): v, s = v × y, u = s × v.
    Center,
    /// Along the tangent, up from the book's frame (s = t × y, u = s × t).
    Tangent,
    /// Along the tangent, up from a rotation-minimizing (parallel-transport) frame: no roll
    /// from the world's y, only what the path's turning forces.
    Transport,
}

/// Frames of the rotation-minimizing sequence precomputed for [`PathAim::Transport`].
const TRANSPORT_SAMPLES: usize = 4096;

/// The camera of `path-camera`: a path, a lap time and an orientation rule.
pub struct CameraRig {
    pub path: CatmullRom<DVec3>,
    /// Seconds per lap.
    pub period: f32,
    pub aim: PathAim,
    frames: Vec<crate::animation::MovingFrame>,
}

impl CameraRig {
    pub fn new(period: f32, aim: PathAim) -> Result<CameraRig> {
        let path = camera_path()?;
        let frames = if aim == PathAim::Transport {
            crate::animation::parallel_transport_frames(&path, TRANSPORT_SAMPLES, Some(DVec3::Y))
                .map_err(|e| model_err("path-camera", e))?
        } else {
            Vec::new()
        };
        Ok(CameraRig {
            path,
            period,
            aim,
            frames,
        })
    }

    /// The camera at `time` seconds (one lap per period).
    pub fn camera_at(&self, time: f32) -> Result<Camera> {
        let (a, b) = self.path.domain();
        let lap = (time as f64 / self.period as f64).rem_euclid(1.0);
        let u = a + (b - a) * lap;
        let err = |e| model_err("path-camera", e);
        let f = match self.aim {
            PathAim::Center => PathCamera::new(&self.path, Aim::Point(DVec3::new(0.0, 1.0, 0.0)))
                .frame(u)
                .map_err(err)?,
            PathAim::Tangent => PathCamera::new(&self.path, Aim::Tangent)
                .frame(u)
                .map_err(err)?,
            PathAim::Transport => {
                let i = (lap * (self.frames.len() - 1) as f64).round() as usize;
                let m = self
                    .frames
                    .get(i)
                    .ok_or_else(|| Error::Model("path-camera: no transport frame".into()))?;
                m.camera()
            }
        };
        Ok(Camera {
            eye: f.position.as_vec3(),
            center: (f.position + f.view).as_vec3(),
            up: f.up.as_vec3(),
            fovy_degrees: 60.0,
            near: 0.1,
            far: 60.0,
        })
    }
}

/// Appends `mesh` transformed by `m` (normals and tangents by its rotation part).
fn append(out: &mut Mesh, mesh: &Mesh, m: Mat4) {
    let base = out.vertices.len() as u32;
    let n = glam::Mat3::from_mat4(m).inverse().transpose();
    let r = glam::Mat3::from_mat4(m);
    let t = |v: [f32; 3], mat: glam::Mat3| (mat * Vec3::from(v)).normalize_or_zero().to_array();
    out.vertices.extend(mesh.vertices.iter().map(|v| Vertex {
        pos: m.transform_point3(Vec3::from(v.pos)).to_array(),
        tex: v.tex,
        normal: t(v.normal, n),
        tangent: t(v.tangent, r),
        binormal: t(v.binormal, r),
    }));
    out.indices.extend(mesh.indices.iter().map(|i| i + base));
}

/// The scene `path-camera` looks at: a ring of tori and knots around a sphere on a ground
/// plane, all in one mesh (one draw).
pub fn path_scene() -> Mesh {
    let mut scene = Mesh {
        name: "path scene".into(),
        vertices: Vec::new(),
        indices: Vec::new(),
    };
    let mut ground = Mesh::quad();
    for v in &mut ground.vertices {
        v.tex = [v.tex[0] * 15.0, v.tex[1] * 15.0];
    }
    // The quad lies in z = 0 facing +z: turn it to face +y and scale it to 60 × 60.
    let ground_m =
        Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2) * Mat4::from_scale(Vec3::splat(30.0));
    append(&mut scene, &ground, ground_m);
    append(
        &mut scene,
        &Mesh::sphere(1.2, 48, 24),
        Mat4::from_translation(Vec3::new(0.0, 1.2, 0.0)),
    );
    let torus = Mesh::torus(0.25, 0.75, 48, 16);
    let knot = Mesh::knot(0.3, 4.0, 120, 12);
    for i in 0..6 {
        let a = i as f32 / 6.0 * std::f32::consts::TAU;
        let at = Mat4::from_translation(Vec3::new(4.0 * a.cos(), 1.1, 4.0 * a.sin()));
        if i % 2 == 0 {
            append(&mut scene, &torus, at * Mat4::from_rotation_y(-a));
        } else {
            append(&mut scene, &knot, at * Mat4::from_scale(Vec3::splat(0.8)));
        }
    }
    scene
}

struct PathCameraTechnique {
    scene: MeshScene,
    rig: CameraRig,
}

fn create_path_camera(setup: &Setup) -> Result<Box<dyn Technique>> {
    let aim = match setup.params.text("aim") {
        "tangent" => PathAim::Tangent,
        "transport" => PathAim::Transport,
        _ => PathAim::Center,
    };
    let rig = CameraRig::new(setup.params.f32("period"), aim)?;
    let camera = rig.camera_at(0.0)?;
    let mesh = path_scene();
    mesh.validate()?;
    let mut overlay = Vec::new();
    let samples = rig.path.polyline(400);
    for w in samples.windows(2) {
        for p in w {
            overlay.push(LineVertex {
                pos: p.as_vec3().to_array(),
                color: [1.0, 0.85, 0.2],
            });
        }
    }
    for i in -15..=15 {
        let c = i as f32 * 2.0;
        for (a, b) in [
            ([c, 0.01, -30.0], [c, 0.01, 30.0]),
            ([-30.0, 0.01, c], [30.0, 0.01, c]),
        ] {
            overlay.push(LineVertex {
                pos: a,
                color: [0.1, 0.1, 0.1],
            });
            overlay.push(LineVertex {
                pos: b,
                color: [0.1, 0.1, 0.1],
            });
        }
    }
    let texture = texture_or_file(setup)?;
    // ch01/lit-textured.frag takes its light in eye space: a light just above the moving
    // camera (a headlight) keeps the material constant; texture repeat 1×1.
    let material: [f32; 12] = [0.0, 3.0, 0.0, 1.0, 0.2, 0.8, 0.25, 24.0, 1.0, 1.0, 0.0, 0.0];
    let scene = MeshScene::with_options(
        "path-camera",
        setup,
        (&mesh).into(),
        camera,
        "ch01/lit-textured.frag",
        bytemuck::cast_slice(&material),
        Some(texture),
        SceneOptions {
            model: |_| Mat4::IDENTITY,
            overlay,
            ..SceneOptions::default()
        },
    )?;
    Ok(Box::new(PathCameraTechnique { scene, rig }))
}

impl Technique for PathCameraTechnique {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.scene.camera = self.rig.camera_at(frame.time)?;
        self.scene.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        self.scene.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "path-camera",
    section: "12.5",
    description: "a scene seen from a camera following a closed Catmull-Rom path over time, aimed at the centre (the book's frame) or along the path",
    params: &[
        ParamSpec {
            name: "period",
            kind: ParamKind::Float {
                min: 0.1,
                max: 3600.0,
            },
            default: "20",
            help: "seconds per lap",
        },
        ParamSpec {
            name: "aim",
            kind: ParamKind::Choice(&["center", "tangent", "transport"]),
            default: "center",
            help: "look at the scene's centre (book frame), along the path (book frame), or along the path with a parallel-transport frame",
        },
        crate::techniques::kit::MESH_TEXTURE_PARAMS[1],
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_path_camera,
};
