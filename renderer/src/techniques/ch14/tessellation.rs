//! `tess-triangle` and `bezier-patch` (14.6): the tessellation stages. A `PATCH_LIST` draw
//! whose vertex shader only forwards control points; a control shader (TCS) that copies them
//! and sets `gl_TessLevelOuter`/`gl_TessLevelInner` from push constants; the fixed tessellator;
//! an evaluation shader (TES) that places each generated point. Both draw wireframes
//! (`VK_POLYGON_MODE_LINE`, the `fillModeNonSolid` feature), so the tessellation itself is the
//! picture.
//!
//! `tess-triangle` is the book's simple TES (a triangle patch, the barycentric combination of
//! its 3 vertices) with every level and all three spacings as parameters; a spacing is an
//! execution mode of the TES module, so each is its own file around one shared body.
//! `bezier-patch` is Fig. 14.22: the book's 16 control points, a quad-domain TES evaluating the
//! bicubic Bezier patch through the Bernstein matrix, eye (3, 3, 4). [`capture_bezier`] runs
//! the same evaluation with every generated point appended to a storage buffer, for the check
//! against `curves::surface::BezierPatch`; the counts of generated points and triangles are
//! checked against [`crate::raster::tessellator`].
use super::DepthPass;
use crate::error::{Error, Result};
use crate::raster::tessellator::Spacing;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::model_at;
use crate::vk::{Buffer, Context, Feature, GraphicsPipelineDesc, Image, Pipeline, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec3, Vec4};

/// Push constants of ch14/tess.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Tess {
    mvp: Mat4,
    outer: Vec4,
    inner: Vec4,
}

/// The patch of `tess-triangle`, in clip space (identity transform; Vulkan's y points down).
pub const TESS_TRIANGLE: [[f32; 3]; 3] = [[-0.85, 0.75, 0.5], [0.85, 0.75, 0.5], [0.0, -0.85, 0.5]];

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

/// The TES file of `tess-triangle` for a spacing.
fn triangle_tese(spacing: Spacing) -> &'static str {
    match spacing {
        Spacing::Equal => "ch14/tess-triangle-equal.tese",
        Spacing::FractionalEven => "ch14/tess-triangle-fractional-even.tese",
        Spacing::FractionalOdd => "ch14/tess-triangle-fractional-odd.tese",
    }
}

struct Tessellated {
    pass: DepthPass,
    pipeline: Pipeline,
    control: Buffer,
    points: u32,
    outer: Vec4,
    inner: Vec4,
    /// The clip-space transform at `time`.
    mvp: Box<dyn Fn(f32) -> Mat4>,
}

#[allow(clippy::too_many_arguments)]
fn create(
    setup: &Setup,
    name: &'static str,
    tesc: &str,
    tese: &str,
    control: &[[f32; 3]],
    outer: Vec4,
    inner: Vec4,
    mvp: Box<dyn Fn(f32) -> Mat4>,
) -> Result<Tessellated> {
    let pass = DepthPass::new(setup, name, [0.08, 0.09, 0.12, 1.0])?;
    let pipeline = Pipeline::graphics(
        setup.ctx,
        &GraphicsPipelineDesc::new(name, &["ch14/patch.vert", tesc, tese, "ch14/wire.frag"])
            .vertex(control_layout())
            .patches(control.len() as u32)
            .polygon_mode(vk::PolygonMode::LINE)
            .samples(setup.samples)
            .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let buffer = Buffer::with_data(
        setup.ctx,
        bytemuck::cast_slice(control),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.control-points"),
    )?;
    Ok(Tessellated {
        pass,
        pipeline,
        control: buffer,
        points: control.len() as u32,
        outer,
        inner,
        mvp,
    })
}

impl Technique for Tessellated {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.pass.begin(frame, "tessellate")?;
        self.pipeline.bind(frame.cmd, &[]);
        let push = Tess {
            mvp: (self.mvp)(frame.time),
            outer: self.outer,
            inner: self.inner,
        };
        self.pipeline.push(frame.cmd, &push)?;
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.control.raw()], &[0]);
            d.cmd_draw(frame.cmd, self.points, 1, 0, 0);
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

fn create_triangle(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let spacing = Spacing::from_name(p.text("spacing")).ok_or_else(|| {
        Error::Parameter(format!(
            "tess-triangle: unknown spacing '{}'",
            p.text("spacing")
        ))
    })?;
    let outer = Vec4::new(p.f32("outer0"), p.f32("outer1"), p.f32("outer2"), 0.0);
    let inner = Vec4::new(p.f32("inner"), 0.0, 0.0, 0.0);
    Ok(Box::new(create(
        setup,
        "tess-triangle",
        "ch14/tess-triangle.tesc",
        triangle_tese(spacing),
        &TESS_TRIANGLE,
        outer,
        inner,
        Box::new(|_| Mat4::IDENTITY),
    )?))
}

/// The mvp of `bezier-patch` at `time` for an aspect ratio.
pub fn bezier_mvp(aspect: f32, time: f32) -> Mat4 {
    let camera = bezier_camera();
    camera.projection_vulkan(aspect) * camera.view() * model_at(0.3 * time)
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
        Box::new(move |t| bezier_mvp(aspect, t)),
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

/// One vec3 control point a vertex.
fn control_layout() -> VertexLayout {
    VertexLayout {
        stride: 12,
        attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
    }
}

const fn level(name: &'static str, default: &'static str, help: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float {
            min: 0.0,
            max: 64.0,
        },
        default,
        help,
    }
}

const TRIANGLE_FEATURES: &[Feature] = &[Feature::TessellationShader, Feature::FillModeNonSolid];

pub(crate) const TRIANGLE_INFO: TechniqueInfo = TechniqueInfo {
    name: "tess-triangle",
    section: "14.6",
    description: "one triangle patch through the simple TCS/TES (barycentric), every level and spacing as parameters, as a wireframe",
    params: &[
        level("inner", "5", "gl_TessLevelInner[0]"),
        level("outer0", "4", "gl_TessLevelOuter[0] (the edge u = 0)"),
        level("outer1", "6", "gl_TessLevelOuter[1] (the edge v = 0)"),
        level("outer2", "8", "gl_TessLevelOuter[2] (the edge w = 0)"),
        ParamSpec {
            name: "spacing",
            kind: ParamKind::Choice(&Spacing::NAMES),
            default: "equal",
            help: "the TES's spacing: equal_spacing, fractional_even_spacing or fractional_odd_spacing",
        },
    ],
    msaa: Msaa::Yes,
    features: TRIANGLE_FEATURES,
    create: create_triangle,
};

pub(crate) const BEZIER_INFO: TechniqueInfo = TechniqueInfo {
    name: "bezier-patch",
    section: "14.6 (Fig. 14.22)",
    description: "the book's bicubic Bezier patch (16 control points) tessellated by TCS/TES, as a wireframe; eye (3,3,4)",
    params: &[
        level("inner", "8", "both inner levels (the book starts at 2)"),
        level("outer", "8", "all four outer levels (the book starts at 2)"),
    ],
    msaa: Msaa::Yes,
    features: TRIANGLE_FEATURES,
    create: create_bezier,
};
