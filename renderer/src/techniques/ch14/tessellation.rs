//! `tess-triangle` (14.6) and the tessellated pass `bezier-patch` shares: the tessellation stages. A `PATCH_LIST` draw
//! whose vertex shader only forwards control points; a control shader (TCS) that copies them
//! and sets `gl_TessLevelOuter`/`gl_TessLevelInner` from push constants; the fixed tessellator;
//! an evaluation shader (TES) that places each generated point. Both draw wireframes
//! (`VK_POLYGON_MODE_LINE`, the `fillModeNonSolid` feature), so the tessellation itself is the
//! picture.
//!
//! `tess-triangle` is the book's simple TES (a triangle patch, the barycentric combination of
//! its 3 vertices) with every level and all three spacings as parameters; a spacing is an
//! execution mode of the TES module, so each is its own file around one shared body.
//! [`super::bezier_patch`] draws the book's Bezier patch through the same pass.
use super::DepthPass;
use crate::error::{Error, Result};
use crate::raster::tessellator::Spacing;
use crate::technique::{
    Frame, Interaction, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo,
};
use crate::vk::{Buffer, Feature, GraphicsPipelineDesc, Image, Pipeline, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec4};

/// Push constants of ch14/tess.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(super) struct Tess {
    pub(super) mvp: Mat4,
    pub(super) outer: Vec4,
    pub(super) inner: Vec4,
}

/// The patch of `tess-triangle`, in clip space (identity transform; Vulkan's y points down).
pub const TESS_TRIANGLE: [[f32; 3]; 3] = [[-0.85, 0.75, 0.5], [0.85, 0.75, 0.5], [0.0, -0.85, 0.5]];

/// The TES file of `tess-triangle` for a spacing.
fn triangle_tese(spacing: Spacing) -> &'static str {
    match spacing {
        Spacing::Equal => "ch14/tess-triangle-equal.tese",
        Spacing::FractionalEven => "ch14/tess-triangle-fractional-even.tese",
        Spacing::FractionalOdd => "ch14/tess-triangle-fractional-odd.tese",
    }
}

/// The clip transform at a time, with the viewer's mouse.
type MvpAt = Box<dyn Fn(f32, &Interaction) -> Mat4>;

pub(super) struct Tessellated {
    pass: DepthPass,
    pipeline: Pipeline,
    control: Buffer,
    points: u32,
    outer: Vec4,
    inner: Vec4,
    /// The clip-space transform at `time`.
    mvp: MvpAt,
}

#[allow(clippy::too_many_arguments)]
pub(super) fn create(
    setup: &Setup,
    name: &'static str,
    tesc: &str,
    tese: &str,
    control: &[[f32; 3]],
    outer: Vec4,
    inner: Vec4,
    mvp: MvpAt,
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
            mvp: (self.mvp)(frame.time, frame.interaction()),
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
        Box::new(|_, _| Mat4::IDENTITY),
    )?))
}

/// One vec3 control point a vertex.
pub(super) fn control_layout() -> VertexLayout {
    VertexLayout {
        stride: 12,
        attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
    }
}

pub(super) const fn level(
    name: &'static str,
    default: &'static str,
    help: &'static str,
) -> ParamSpec {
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

pub(super) const TESS_FEATURES: &[Feature] =
    &[Feature::TessellationShader, Feature::FillModeNonSolid];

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
    features: TESS_FEATURES,
    create: create_triangle,
};
