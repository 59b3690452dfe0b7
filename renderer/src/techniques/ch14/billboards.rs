//! `billboards` (14.2) and the sprite pass `sun-quads` shares: quads grown from points by a
//! geometry shader. One
//! vertex buffer of the book's three points (xyz, size in w), `POINT_LIST` topology, a
//! geometry shader taking `points` and emitting two triangles (6 vertices) each, push
//! constants shared by the vertex and geometry stages (one range, both stage bits).
//!
//! `billboards` spans each quad by the up and right vectors as the book sets them, up =
//! (1, 0, 0) and right = (0, 1, 0), added to the clip-space position with w kept (so the quad
//! is `size / w` in normalized device coordinates, whatever the view); `sun-quads` spans it by
//! f = normalize(v + sun), the bisector of the direction to the camera and the sun, and
//! g = normalize(f × sun). [`billboard_quads`] and [`sun_quads`] are the same equations on
//! the CPU, against which a test checks the pixels each sprite covers.
use super::DepthPass;
use crate::error::Result;
use crate::technique::{Frame, Interaction, Msaa, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{knot_camera, model_at};
use crate::vk::{Buffer, Feature, GraphicsPipelineDesc, Image, Pipeline, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};

/// The book's billboards: position xyz and size w.
pub const BILLBOARDS: [[f32; 4]; 3] = [
    [0.0, -1.0, 0.0, 1.0],
    [1.0, 0.0, 0.0, 2.0],
    [0.0, 1.0, 1.0, 3.0],
];

/// The book's eye for the billboards, (5, 5, 5) (the camera of 9.9).
pub const BILLBOARD_EYE: Vec3 = Vec3::new(5.0, 5.0, 5.0);

/// The book's up and right uniforms (its `upDir`, `sideDir`).
const UP: Vec3 = Vec3::new(1.0, 0.0, 0.0);
const RIGHT: Vec3 = Vec3::new(0.0, 1.0, 0.0);

/// Push constants of ch14/sprites.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Sprites {
    mvp: Mat4,
    a: Vec4,
    b: Vec4,
}

/// The clip-space corners of each billboard, in the geometry shader's emission order
/// (triangle 1: p−u−r, p−u+r, p+u+r; triangle 2: p+u+r, p+u−r, p−u−r).
pub fn billboard_quads(mvp: Mat4) -> Vec<[Vec4; 6]> {
    BILLBOARDS
        .iter()
        .map(|b| {
            let c = mvp * Vec4::new(b[0], b[1], b[2], 1.0);
            let size = 0.5 * b[3];
            quad(c, UP * size, RIGHT * size)
        })
        .collect()
}

/// Corners p + x·second + y·first for (x, y) in the shaders' order.
pub(super) fn quad(c: Vec4, first: Vec3, second: Vec3) -> [Vec4; 6] {
    let p = c.truncate();
    let at = |x: f32, y: f32| (p + x * second + y * first).extend(c.w);
    [
        at(-1.0, -1.0),
        at(1.0, -1.0),
        at(1.0, 1.0),
        at(1.0, 1.0),
        at(-1.0, 1.0),
        at(-1.0, -1.0),
    ]
}

/// The mvp of both techniques at `time`: the knot's camera (eye (5,5,5), 60°), the object
/// turning as every mesh technique's.
pub fn sprite_mvp(aspect: f32, time: f32) -> Mat4 {
    sprite_mvp_in(aspect, time, &Interaction::default())
}

/// [`sprite_mvp`] with the viewer's mouse.
fn sprite_mvp_in(aspect: f32, time: f32, mouse: &Interaction) -> Mat4 {
    let camera = knot_camera();
    camera.projection_vulkan(aspect) * mouse.view(&camera) * model_at(time)
}

pub(super) struct Sprite {
    pass: DepthPass,
    pipeline: Pipeline,
    points: Buffer,
    aspect: f32,
    /// (a, b) of the push constants.
    vectors: (Vec4, Vec4),
}

pub(super) fn create(
    setup: &Setup,
    name: &'static str,
    geom: &str,
    vectors: (Vec4, Vec4),
) -> Result<Sprite> {
    let pass = DepthPass::new(setup, name, [0.1, 0.1, 0.12, 1.0])?;
    let layout = VertexLayout {
        stride: 16,
        attributes: vec![(0, vk::Format::R32G32B32A32_SFLOAT, 0)],
    };
    let pipeline = Pipeline::graphics(
        setup.ctx,
        &GraphicsPipelineDesc::new(name, &["ch14/sprite.vert", geom, "ch14/sprite.frag"])
            .vertex(layout)
            .topology(vk::PrimitiveTopology::POINT_LIST)
            .samples(setup.samples)
            .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let points = Buffer::with_data(
        setup.ctx,
        bytemuck::cast_slice(&BILLBOARDS),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.points"),
    )?;
    Ok(Sprite {
        pass,
        pipeline,
        points,
        aspect: setup.aspect(),
        vectors,
    })
}

impl Technique for Sprite {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.pass.begin(frame, "sprites")?;
        self.pipeline.bind(frame.cmd, &[]);
        let push = Sprites {
            mvp: sprite_mvp_in(self.aspect, frame.time, frame.interaction()),
            a: self.vectors.0,
            b: self.vectors.1,
        };
        self.pipeline.push(frame.cmd, &push)?;
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.points.raw()], &[0]);
            d.cmd_draw(frame.cmd, BILLBOARDS.len() as u32, 1, 0, 0);
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

fn create_billboards(setup: &Setup) -> Result<Box<dyn Technique>> {
    Ok(Box::new(create(
        setup,
        "billboards",
        "ch14/billboards.geom",
        (UP.extend(0.0), RIGHT.extend(0.0)),
    )?))
}

pub(crate) const BILLBOARDS_INFO: TechniqueInfo = TechniqueInfo {
    name: "billboards",
    section: "14.2",
    description: "the book's 3 billboards (sizes 1, 2, 3) grown from points by a geometry shader with its up/right vectors; eye (5,5,5)",
    params: &[],
    msaa: Msaa::Yes,
    features: &[Feature::GeometryShader],
    create: create_billboards,
};
