//! `portals` (8.6, 8.7): a level of 4×4 rooms joined by doors, each room with a turning torus,
//! seen from a level camera that looks around. Before recording, the CPU finds the rooms to
//! draw (`visibility::portals`): by the book's `renderScene` — the view wedge narrowed through
//! each door it sees (`--set cull=portals`, the default), by the eye's room's precomputed
//! potentially-visible set (`cull=pvs`, 8.7, anti-penumbrae), or all of them (`cull=none`).
//! Only those rooms' floors, walls and tori are drawn; the z-buffer resolves the rest, so the
//! image is the same whichever set is used (the frustum's side planes are vertical: the plan's
//! wedge is exact). The rooms drawn per frame are in the results.
//!
//! The Vulkan side is plain: one render pass, one lit pipeline, one vertex buffer holding every
//! room's geometry with each room's index range, so culling a room is skipping its draws.
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{index_buffers, lit_material, uniform_buffer, DepthPass, Transform};
use crate::visibility::portals::{grid_level, Level, LevelError, Wedge};
use crate::visibility::pvs::pvs;
use crate::vk::{Buffer, GraphicsPipelineDesc, Image, Pipeline, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec2, Vec3};

/// Rooms along each side, their size and height, and the doors' width.
pub const ROOMS: usize = 4;
pub const ROOM_SIZE: f32 = 10.0;
pub const ROOM_HEIGHT: f32 = 3.0;
pub const DOOR: f32 = 2.5;
const FOVY: f32 = 60.0;
const FRAMES_LOGGED: usize = 4096;

/// The level: a door in every shared wall but those the rule closes (a fixed maze).
pub fn portal_level() -> std::result::Result<Level, LevelError> {
    grid_level(ROOMS, ROOMS, ROOM_SIZE, DOOR, |a, b| {
        (a * 7 + b * 3) % 5 != 0
    })
}

/// The eye (in a corner of room (1, 1), at eye height) and its view direction at `time`: turning about z.
pub fn portal_view(time: f32) -> (Vec3, Vec2) {
    let a = 0.35 * time + 0.4;
    (Vec3::new(11.0, 11.3, 1.7), Vec2::new(a.cos(), a.sin()))
}

/// The level camera at `time` (no pitch, so the frustum's side planes are vertical).
pub fn portal_camera(time: f32) -> Camera {
    let (eye, d) = portal_view(time);
    Camera {
        eye,
        center: eye + Vec3::new(d.x, d.y, 0.0),
        up: Vec3::Z,
        fovy_degrees: FOVY,
        near: 0.1,
        far: 100.0,
    }
}

/// The plan's view wedge of the camera for an output of `aspect`.
pub fn portal_wedge(time: f32, aspect: f32) -> Wedge {
    let (eye, d) = portal_view(time);
    let half = ((FOVY.to_radians() * 0.5).tan() * aspect).atan();
    Wedge::new(Vec2::new(eye.x, eye.y), d, half)
}

fn vertex(p: Vec3, n: Vec3, t: Vec3, uv: [f32; 2]) -> Vertex {
    Vertex {
        pos: p.to_array(),
        tex: uv,
        normal: n.to_array(),
        tangent: t.to_array(),
        binormal: n.cross(t).to_array(),
    }
}

/// Room `c`'s floor, ceiling and the inner faces of its walls (doors left open), appended.
fn room_geometry(level: &Level, c: usize, vertices: &mut Vec<Vertex>, indices: &mut Vec<u32>) {
    let poly = &level.cells()[c];
    let mut quad = |q: [Vec3; 4], n: Vec3| {
        let base = vertices.len() as u32;
        let t = (q[1] - q[0]).normalize_or_zero();
        for (k, p) in q.iter().enumerate() {
            vertices.push(vertex(*p, n, t, [(k & 1) as f32, (k >> 1) as f32]));
        }
        indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    };
    let z = |p: Vec2, h: f32| Vec3::new(p.x, p.y, h);
    quad(
        [
            z(poly[0], 0.0),
            z(poly[1], 0.0),
            z(poly[2], 0.0),
            z(poly[3], 0.0),
        ],
        Vec3::Z,
    );
    // The ceiling closes the room (facing down), so nothing is seen over a wall: the plan's
    // visibility is the whole story.
    let h = ROOM_HEIGHT;
    quad(
        [z(poly[3], h), z(poly[2], h), z(poly[1], h), z(poly[0], h)],
        Vec3::NEG_Z,
    );
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        let e = b - a;
        // Inward normal of a counter-clockwise polygon's edge.
        let n = Vec3::new(-e.y, e.x, 0.0).normalize_or_zero();
        // The door pieces on this edge, as parameters along it.
        let mut gaps: Vec<(f32, f32)> = level
            .portals_of(c)
            .iter()
            .filter_map(|&p| {
                let q = level.portals()[p];
                let t = |x: Vec2| (x - a).dot(e) / e.length_squared();
                let on = crate::visibility::cross(e, q.a - a).abs() < 1e-3 * e.length()
                    && crate::visibility::cross(e, q.b - a).abs() < 1e-3 * e.length();
                on.then(|| {
                    let (s0, s1) = (t(q.a), t(q.b));
                    (s0.min(s1), s0.max(s1))
                })
            })
            .collect();
        gaps.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut s = 0.0;
        for (g0, g1) in gaps.into_iter().chain(std::iter::once((1.0, 1.0))) {
            if g0 > s + 1e-4 {
                let (p0, p1) = (a + e * s, a + e * g0);
                quad(
                    [
                        // Counter-clockwise seen from inside the room.
                        z(p1, 0.0),
                        z(p0, 0.0),
                        z(p0, ROOM_HEIGHT),
                        z(p1, ROOM_HEIGHT),
                    ],
                    n,
                );
            }
            s = s.max(g1);
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Cull {
    Portals,
    Pvs,
    None,
}

struct Portals {
    pass: DepthPass,
    pipeline: Pipeline,
    room_set: vk::DescriptorSet,
    object_set: vk::DescriptorSet,
    _sets: crate::vk::pipeline::DescriptorSets,
    rooms: (Buffer, Buffer),
    /// Each room's (first index, index count).
    ranges: Vec<(u32, u32)>,
    torus: (Buffer, Buffer, u32),
    level: Level,
    pvs: Vec<Vec<usize>>,
    cull: Cull,
    aspect: f32,
    log: Vec<Vec<usize>>,
    _materials: [Buffer; 2],
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "portals";
    let ctx = setup.ctx;
    let pass = DepthPass::new(setup, name, [0.02, 0.02, 0.03, 1.0])?;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["common/mesh.vert", "common/lit.frag"])
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let level = portal_level().map_err(|e| Error::Parameter(format!("{name}: {e}")))?;
    let (mut vertices, mut indices, mut ranges) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..level.cells().len() {
        let first = indices.len() as u32;
        room_geometry(&level, c, &mut vertices, &mut indices);
        ranges.push((first, indices.len() as u32 - first));
    }
    let room_mesh = Mesh {
        name: "rooms".into(),
        vertices,
        indices,
    };
    let (rv, ri, _) = index_buffers(
        ctx,
        room_mesh.vertex_bytes(),
        &room_mesh.indices,
        &format!("{name}.rooms"),
    )?;
    let torus = Mesh::torus(0.35, 1.2, 48, 24);
    let torus = index_buffers(
        ctx,
        torus.vertex_bytes(),
        &torus.indices,
        &format!("{name}.torus"),
    )?;
    // The light is carried in eye space by lit.frag: a head light just above the eye.
    let camera = portal_camera(0.0);
    let material = |front: [f32; 3], label: &str| {
        let mut m = lit_material(
            &camera,
            Vec3::ZERO,
            [0.25, 0.75, 0.2, 20.0],
            front,
            [0.2; 3],
        );
        m[..4].copy_from_slice(&[0.0, 0.5, 0.0, 1.0]);
        uniform_buffer(ctx, &m, &format!("{name}.{label}.material"))
    };
    let materials = [
        material([0.7, 0.68, 0.6], "rooms")?,
        material([0.2, 0.55, 0.9], "torus")?,
    ];
    let sets = pipeline
        .layout
        .allocate_sets(0, 2, &format!("{name}.set0"))?;
    let (room_set, object_set) = match sets.sets.as_slice() {
        [a, b] => (*a, *b),
        _ => {
            return Err(Error::Parameter(format!(
                "{name}: two descriptor sets expected"
            )))
        }
    };
    pipeline
        .layout
        .write_buffer(room_set, 0, 0, &materials[0])?;
    pipeline
        .layout
        .write_buffer(object_set, 0, 0, &materials[1])?;
    let cull = match setup.params.text("cull") {
        "pvs" => Cull::Pvs,
        "none" => Cull::None,
        _ => Cull::Portals,
    };
    let pvs = if cull == Cull::Pvs {
        pvs(&level)
    } else {
        Vec::new()
    };
    Ok(Box::new(Portals {
        pass,
        pipeline,
        room_set,
        object_set,
        _sets: sets,
        rooms: (rv, ri),
        ranges,
        torus,
        level,
        pvs,
        cull,
        aspect: setup.aspect(),
        log: Vec::new(),
        _materials: materials,
    }))
}

impl Portals {
    /// The rooms drawn at `time`.
    fn rooms_to_draw(&self, time: f32) -> Vec<usize> {
        let wedge = portal_wedge(time, self.aspect);
        match self.cull {
            Cull::None => (0..self.level.cells().len()).collect(),
            Cull::Portals => self.level.visible(wedge).cells,
            Cull::Pvs => self
                .level
                .locate(wedge.eye)
                .and_then(|c| self.pvs.get(c).cloned())
                .unwrap_or_default(),
        }
    }
}

/// Where room `c`'s torus stands and how it turns at `time`.
pub fn room_object_model(level: &Level, c: usize, time: f32) -> Mat4 {
    let poly = &level.cells()[c];
    let centre = poly.iter().copied().sum::<Vec2>() / poly.len().max(1) as f32;
    Mat4::from_translation(Vec3::new(centre.x, centre.y, 1.5))
        * Mat4::from_rotation_z(time + c as f32)
        * Mat4::from_rotation_x(1.2)
}

impl Technique for Portals {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let draw = self.rooms_to_draw(frame.time);
        self.pass.begin(frame, "shade")?;
        let camera = portal_camera(frame.time);
        let (view, proj) = (frame.view(&camera), camera.projection_vulkan(self.aspect));
        let d = frame.ctx.device();
        let cmd = frame.cmd;
        self.pipeline.bind(cmd, &[self.room_set]);
        self.pipeline.push(
            cmd,
            &Transform {
                mvp: proj * view,
                mv: view,
            },
        )?;
        // SAFETY: inside the render pass; the buffers live as long as self.
        unsafe {
            d.cmd_bind_vertex_buffers(cmd, 0, &[self.rooms.0.raw()], &[0]);
            d.cmd_bind_index_buffer(cmd, self.rooms.1.raw(), 0, vk::IndexType::UINT32);
            for &c in &draw {
                if let Some(&(first, count)) = self.ranges.get(c) {
                    d.cmd_draw_indexed(cmd, count, 1, first, 0, 0);
                }
            }
        }
        self.pipeline.bind(cmd, &[self.object_set]);
        // SAFETY: as above.
        unsafe {
            d.cmd_bind_vertex_buffers(cmd, 0, &[self.torus.0.raw()], &[0]);
            d.cmd_bind_index_buffer(cmd, self.torus.1.raw(), 0, vk::IndexType::UINT32);
        }
        for &c in &draw {
            let m = room_object_model(&self.level, c, frame.time);
            self.pipeline.push(
                cmd,
                &Transform {
                    mvp: proj * view * m,
                    mv: view * m,
                },
            )?;
            // SAFETY: as above.
            unsafe { d.cmd_draw_indexed(cmd, self.torus.2, 1, 0, 0, 0) };
        }
        self.pass.end(frame);
        if self.log.len() < FRAMES_LOGGED {
            self.log.push(draw);
        }
        Ok(())
    }
    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
    fn results(&self) -> Option<serde_json::Value> {
        Some(serde_json::json!({
            "rooms": self.level.cells().len(),
            "frames": self.log.iter().map(|d| serde_json::json!({"drawn": d.len(), "cells": d})).collect::<Vec<_>>(),
        }))
    }
}

const CULLS: [&str; 3] = ["portals", "pvs", "none"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "portals",
    section: "8.6-8.7",
    description: "4x4 rooms with doors: only the rooms seen through portals (or in the eye room's PVS) are drawn; rooms drawn per frame in the results",
    params: &[ParamSpec {
        name: "cull",
        kind: ParamKind::Choice(&CULLS),
        default: "portals",
        help: "portals: the view wedge narrowed through doors; pvs: the eye room's potentially visible set; none: every room",
    }],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
