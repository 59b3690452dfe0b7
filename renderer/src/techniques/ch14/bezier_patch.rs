//! `bezier-patch` (14.6, Fig. 14.22): the book's 16 control points as one quad-domain patch,
//! tessellated by the control shader's levels and evaluated by a TES through the Bernstein
//! matrix, drawn as a wireframe by the tessellated pass of [`super::tessellation`]; eye
//! (3, 3, 4). [`capture_bezier`] runs the same evaluation with every generated point appended
//! to a storage buffer, for the check against `curves::surface::BezierPatch`.
use super::tessellation::{control_layout, create, level, Tess, TESS_FEATURES};
use crate::error::Result;
use crate::scene::Camera;
use crate::technique::{Interaction, Msaa, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::model_at;
use crate::vk::{Buffer, Context, GraphicsPipelineDesc};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};

/// The book's control points of Fig. 14.22, P_ij at index i + 4j.
pub const BEZIER_CONTROL: [[f32; 3]; 16] = [
    [-2.0, -2.0, 0.0],
    [-1.0, -2.0, 1.0],
    [1.0, -1.0, 2.0],
    [2.0, -2.0, 0.0],
    [-2.0, -1.0, 1.0],
    [-1.0, -1.0, 1.0],
    [2.0, 0.0, 1.0],
    [2.0, -1.0, 2.0],
    [-3.0, 0.0, 1.0],
    [-1.0, -1.5, 1.0],
    [0.0, 0.0, 0.0],
    [1.0, 1.0, 1.0],
    [-2.0, 2.0, 0.0],
    [-1.5, 3.0, 2.0],
    [1.0, 3.0, 2.0],
    [2.0, 2.0, 0.0],
];

/// The book's camera of Fig. 14.22: eye (3, 3, 4), looking at the origin, z up, 60°.
pub fn bezier_camera() -> Camera {
    Camera {
        eye: Vec3::new(3.0, 3.0, 4.0),
        ..Camera::book(3.0, 0.5, 20.0)
    }
}

/// The mvp of `bezier-patch` at `time` for an aspect ratio.
pub fn bezier_mvp(aspect: f32, time: f32) -> Mat4 {
    bezier_mvp_in(aspect, time, &Interaction::default())
}

/// [`bezier_mvp`] with the viewer's mouse.
fn bezier_mvp_in(aspect: f32, time: f32, mouse: &Interaction) -> Mat4 {
    let camera = bezier_camera();
    camera.projection_vulkan(aspect) * mouse.view(&camera) * model_at(0.3 * time)
}

fn create_bezier(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let aspect = setup.aspect();
    Ok(Box::new(create(
        setup,
        "bezier-patch",
        "ch14/bezier.tesc",
        "ch14/bezier.tese",
        &BEZIER_CONTROL,
        Vec4::splat(p.f32("outer")),
        Vec4::new(p.f32("inner"), p.f32("inner"), 0.0, 0.0),
        Box::new(move |t, mouse| bezier_mvp_in(aspect, t, mouse)),
    )?))
}

/// One point the capturing evaluation shader generated: its (u, v) and object-space position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TessPoint {
    pub uv: [f32; 2],
    pub position: Vec3,
}

/// Every point the tessellator generates for the Bezier patch at levels (`outer`, `inner`),
/// as the evaluation shader places them, read back from a storage buffer the shader appends
/// to (its invocation count first).
pub fn capture_bezier(
    ctx: &Context,
    outer: [f32; 4],
    inner: [f32; 2],
) -> Result<(u32, Vec<TessPoint>)> {
    let name = "bezier-patch.capture";
    // Room for every point of the largest levels (65 × 65), and more for repeats.
    let capacity: u32 = 4 * 65 * 65;
    let control = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&BEZIER_CONTROL),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.control-points"),
    )?;
    let push = Tess {
        mvp: Mat4::IDENTITY,
        outer: Vec4::from(outer),
        inner: Vec4::new(inner[0], inner[1], 0.0, 0.0),
    };
    let desc = GraphicsPipelineDesc::new(
        name,
        &[
            "ch14/patch.vert",
            "ch14/bezier.tesc",
            "ch14/bezier-capture.tese",
        ],
    )
    .vertex(control_layout())
    .patches(16);
    let bytes = super::capture(
        ctx,
        name,
        desc,
        super::CAPTURE_HEADER + u64::from(capacity) * 32,
        Some(capacity),
        |cmd, pipeline| {
            pipeline.push(cmd, &push)?;
            // SAFETY: inside the capture's render pass; the buffer outlives its submission.
            unsafe {
                ctx.device()
                    .cmd_bind_vertex_buffers(cmd, 0, &[control.raw()], &[0]);
                ctx.device().cmd_draw(cmd, 16, 1, 0, 0);
            }
            Ok(())
        },
    )?;
    let (count, records) = super::appended(&bytes, 32);
    let points = records
        .iter()
        .map(|c| {
            let v: [f32; 8] = bytemuck::pod_read_unaligned(c);
            TessPoint {
                uv: [v[0], v[1]],
                position: Vec3::new(v[4], v[5], v[6]),
            }
        })
        .collect();
    Ok((count, points))
}

pub(crate) const BEZIER_INFO: TechniqueInfo = TechniqueInfo {
    name: "bezier-patch",
    section: "14.6 (Fig. 14.22)",
    description: "the book's bicubic Bezier patch (16 control points) tessellated by TCS/TES, as a wireframe; eye (3,3,4)",
    params: &[
        level("inner", "8", "both inner levels (the book starts at 2)"),
        level("outer", "8", "all four outer levels (the book starts at 2)"),
    ],
    msaa: Msaa::Yes,
    features: TESS_FEATURES,
    create: create_bezier,
};
