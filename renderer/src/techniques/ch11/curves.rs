//! - `curves` (11.3–11.5): a Bezier curve with its de Casteljau construction, clamped and
//!   uniform B-splines, the exact NURBS circle and a NURBS curve with one weight varied
//!   (Fig. 11.19), and a Catmull–Rom spline through its points, each over its control polygon.
//!   The curves are evaluated on the CPU (`renderer::curves`) and drawn as `LINE_STRIP`s: one
//!   vertex buffer, one pipeline, one `vkCmdDraw` per strip with its `firstVertex`.
//!
//! The Vulkan code: `LINE_STRIP` topology; the strips that move (the de Casteljau construction)
//! are rewritten each frame in this frame slot's region of one host-visible vertex buffer, so no
//! frame in flight sees its vertices change.
use crate::curves::bezier::Bezier;
use crate::curves::bspline::BSpline;
use crate::curves::catmull_rom::CatmullRom;
use crate::curves::nurbs::Nurbs;
use crate::curves::Curve;
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::ColorTarget;
use crate::vk::Pass;
use crate::vk::{
    Buffer, Framebuffer, GraphicsPipelineDesc, Pipeline, RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::DVec2;

/// What a strip of the `curves` technique shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StripKind {
    /// A control polygon or a de Casteljau construction polygon.
    Polygon,
    /// A marker cross at a control point or an evaluated point.
    Marker,
    /// An evaluated curve.
    Curve,
}

/// One `LINE_STRIP` of the `curves` technique, in pixel coordinates (y down, origin at the
/// top-left corner of the image).
#[derive(Clone, Debug, PartialEq)]
pub struct Strip {
    pub kind: StripKind,
    pub color: [f32; 3],
    pub points: Vec<[f32; 2]>,
    /// Changes with time (the de Casteljau construction): rewritten every frame, while the
    /// other strips are written once.
    pub moving: bool,
}

const POLYGON: [f32; 3] = [0.35, 0.35, 0.38];
const CONSTRUCTION: [f32; 3] = [0.25, 0.45, 0.25];
const MARKER: [f32; 3] = [0.9, 0.9, 0.9];
/// Curve colors; each is used once per panel, and no curve uses a polygon's color.
pub const BEZIER_COLOR: [f32; 3] = [1.0, 0.55, 0.1];
pub const CLAMPED_COLOR: [f32; 3] = [0.2, 0.9, 0.3];
pub const UNIFORM_COLOR: [f32; 3] = [0.2, 0.8, 1.0];
pub const CIRCLE_COLOR: [f32; 3] = [0.35, 0.45, 1.0];
pub const WEIGHT_COLORS: [[f32; 3]; 3] = [[0.9, 0.3, 0.9], [1.0, 1.0, 0.3], [1.0, 0.25, 0.25]];
pub const CATMULL_ROM_COLOR: [f32; 3] = [1.0, 0.45, 0.6];

/// The parameters of the `curves` scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveParams {
    /// Line segments per evaluated curve.
    pub samples: usize,
    /// Catmull–Rom tension τ.
    pub tension: f64,
    /// The varied weight of the NURBS curve's 4th point (Fig. 11.19); the other two curves
    /// use 1/4 and 1.
    pub weight: f64,
    /// Seconds: the de Casteljau construction runs at u = 0.5 + 0.4 sin(time).
    pub time: f64,
}

/// Maps panel `index` (0..4, row-major 2×2) coordinates in [-1, 1]² (y up) to pixels.
fn panel_mapper(extent: vk::Extent2D, index: usize) -> impl Fn(DVec2) -> [f32; 2] {
    let (w, h) = (extent.width as f64, extent.height as f64);
    let side = (w / 2.0).min(h / 2.0);
    let cx = w / 4.0 * (1 + 2 * (index % 2)) as f64;
    let cy = h / 4.0 * (1 + 2 * (index / 2)) as f64;
    let s = side * 0.45;
    move |p: DVec2| [(cx + p.x * s) as f32, (cy - p.y * s) as f32]
}

fn model_err(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Model(format!("curves: {what}: {e}"))
}

/// Control points of the Bezier panel.
const BEZIER_POINTS: [(f64, f64); 4] = [(-0.9, -0.7), (-0.55, 0.85), (0.45, 0.9), (0.9, -0.65)];

/// The moving strips of the Bezier panel at `time`: the de Casteljau polygons at
/// u = 0.5 + 0.4 sin(time), and the marker at p(u).
fn bezier_construction(extent: vk::Extent2D, time: f64) -> Result<[Vec<Strip>; 2]> {
    let map = panel_mapper(extent, 0);
    let pts = BEZIER_POINTS.map(|(x, y)| DVec2::new(x, y));
    let bezier = Bezier::cubic(pts).map_err(|e| model_err("bezier", e))?;
    let u = 0.5 + 0.4 * time.sin();
    let mut polygons = Vec::new();
    let mut level: Vec<DVec2> = pts.to_vec();
    while level.len() > 2 {
        level = level.windows(2).map(|w| w[0].lerp(w[1], u)).collect();
        polygons.push(Strip {
            kind: StripKind::Polygon,
            color: CONSTRUCTION,
            points: level.iter().map(|&q| map(q)).collect(),
            moving: true,
        });
    }
    let [x, y] = map(bezier.eval(u));
    let h = 3.0f32;
    let marker = [(h, h), (h, -h)]
        .map(|(dx, dy)| Strip {
            kind: StripKind::Marker,
            color: MARKER,
            points: vec![[x - dx, y - dy], [x + dx, y + dy]],
            moving: true,
        })
        .to_vec();
    Ok([polygons, marker])
}

/// The whole `curves` scene as strips, computed on the CPU; the technique draws exactly these.
pub fn curve_scene(extent: vk::Extent2D, p: &CurveParams) -> Result<Vec<Strip>> {
    let mut strips = Vec::new();
    let marker_half = 3.0f32;
    let polygon = |strips: &mut Vec<Strip>, map: &dyn Fn(DVec2) -> [f32; 2], pts: &[DVec2]| {
        strips.push(Strip {
            kind: StripKind::Polygon,
            color: POLYGON,
            points: pts.iter().map(|&q| map(q)).collect(),
            moving: false,
        });
        for &q in pts {
            let [x, y] = map(q);
            for (dx, dy) in [(marker_half, 0.0), (0.0, marker_half)] {
                strips.push(Strip {
                    kind: StripKind::Marker,
                    color: MARKER,
                    points: vec![[x - dx, y - dy], [x + dx, y + dy]],
                    moving: false,
                });
            }
        }
    };
    let curve = |map: &dyn Fn(DVec2) -> [f32; 2], c: &dyn Curve<DVec2>, color| Strip {
        kind: StripKind::Curve,
        color,
        points: c.polyline(p.samples).into_iter().map(map).collect(),
        moving: false,
    };

    // Panel 0: a cubic Bezier curve and its de Casteljau construction at u (11.3.1).
    let map = panel_mapper(extent, 0);
    polygon(
        &mut strips,
        &map,
        &BEZIER_POINTS.map(|(x, y)| DVec2::new(x, y)),
    );
    let [construction, point] = bezier_construction(extent, p.time)?;
    strips.extend(construction);
    let bezier = Bezier::cubic(BEZIER_POINTS.map(|(x, y)| DVec2::new(x, y)))
        .map_err(|e| model_err("bezier", e))?;
    strips.push(curve(&map, &bezier, BEZIER_COLOR));
    strips.extend(point);

    // Panel 1: clamped and uniform cubic B-splines over one polygon (11.5.1).
    let map = panel_mapper(extent, 1);
    let pts: Vec<DVec2> = [
        (-0.9, -0.6),
        (-0.6, 0.7),
        (-0.2, -0.3),
        (0.1, 0.8),
        (0.4, -0.8),
        (0.65, 0.6),
        (0.9, -0.2),
    ]
    .map(|(x, y)| DVec2::new(x, y))
    .to_vec();
    polygon(&mut strips, &map, &pts);
    let clamped = BSpline::clamped(pts.clone(), 3).map_err(|e| model_err("b-spline", e))?;
    let uniform = BSpline::uniform(pts, 3).map_err(|e| model_err("b-spline", e))?;
    strips.push(curve(&map, &clamped, CLAMPED_COLOR));
    strips.push(curve(&map, &uniform, UNIFORM_COLOR));

    // Panel 2: the exact NURBS circle from 9 control points, and a cubic NURBS whose middle
    // fourth point's weight takes 1/4, 1 and `weight` (11.5.2, Fig. 11.19).
    let map = panel_mapper(extent, 2);
    let circle = Nurbs::circle(DVec2::new(0.0, 0.35), 0.5).map_err(|e| model_err("nurbs", e))?;
    polygon(&mut strips, &map, circle.points());
    strips.push(curve(&map, &circle, CIRCLE_COLOR));
    let pts: Vec<DVec2> = [
        (-0.9, -0.95),
        (-0.45, -0.2),
        (0.0, -0.95),
        (0.45, -0.2),
        (0.9, -0.95),
    ]
    .map(|(x, y)| DVec2::new(x, y))
    .to_vec();
    polygon(&mut strips, &map, &pts);
    for (w, color) in [0.25, 1.0, p.weight].into_iter().zip(WEIGHT_COLORS) {
        let nurbs = Nurbs::clamped(pts.clone(), vec![1.0, 1.0, 1.0, w, 1.0], 3)
            .map_err(|e| model_err("nurbs", e))?;
        strips.push(curve(&map, &nurbs, color));
    }

    // Panel 3: a Catmull–Rom spline through its points (11.5.3); it spans P1..P(n-1).
    let map = panel_mapper(extent, 3);
    let pts: Vec<DVec2> = [
        (-0.95, 0.0),
        (-0.7, -0.6),
        (-0.3, 0.6),
        (0.0, -0.2),
        (0.3, 0.7),
        (0.7, -0.5),
        (0.95, 0.3),
    ]
    .map(|(x, y)| DVec2::new(x, y))
    .to_vec();
    polygon(&mut strips, &map, &pts);
    let cr = CatmullRom::with_tension(pts, p.tension).map_err(|e| model_err("catmull-rom", e))?;
    strips.push(curve(&map, &cr, CATMULL_ROM_COLOR));
    Ok(strips)
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LineVertex2 {
    pos: [f32; 2],
    color: [f32; 3],
}

struct Curves {
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    pipeline: Pipeline,
    vertices: Buffer,
    extent: vk::Extent2D,
    /// Vertices per slot region (the scene's size does not depend on time).
    per_slot: usize,
    /// (first vertex within a slot's region, count) of every strip.
    draws: Vec<(u32, u32)>,
    /// Indices into `draws` of the moving strips, in `bezier_construction` order.
    moving: Vec<usize>,
}

fn to_vertices(s: &Strip, extent: vk::Extent2D) -> impl Iterator<Item = LineVertex2> + '_ {
    let (w, h) = (extent.width as f32, extent.height as f32);
    // Pixel centres to NDC (Vulkan: y down, like the pixel rows).
    s.points.iter().map(move |&[x, y]| LineVertex2 {
        pos: [(x + 0.5) / w * 2.0 - 1.0, (y + 0.5) / h * 2.0 - 1.0],
        color: s.color,
    })
}

fn create_curves(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "curves";
    let ctx = setup.ctx;
    let params = CurveParams {
        samples: usize::try_from(setup.params.int("samples")).unwrap_or(1),
        tension: setup.params.f32("tension") as f64,
        weight: setup.params.f32("weight") as f64,
        time: 0.0,
    };
    // The output, or with --msaa a multisampled target the render pass resolves into it.
    let color = ColorTarget::new(setup, name)?;
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            name,
            color.attachments(setup, [0.02, 0.02, 0.025, 1.0], None),
        ),
    )?;
    let framebuffers = color.framebuffers(setup, &render_pass, None, name)?;
    let layout = VertexLayout {
        stride: std::mem::size_of::<LineVertex2>() as u32,
        attributes: vec![
            (0, vk::Format::R32G32_SFLOAT, 0),
            (1, vk::Format::R32G32B32_SFLOAT, 8),
        ],
    };
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch11/lines.vert", "common/lines.frag"])
            .vertex(layout)
            .samples(setup.samples)
            .topology(vk::PrimitiveTopology::LINE_STRIP),
        render_pass.raw,
        0,
    )?;
    // Every slot's region holds the whole scene, written here once; per frame only the
    // construction's vertices are rewritten, in the region of the slot being recorded (the
    // frame loop has waited for that slot's previous frame).
    let strips = curve_scene(setup.extent, &params)?;
    let mut draws = Vec::with_capacity(strips.len());
    let mut moving = Vec::new();
    let mut scene: Vec<LineVertex2> = Vec::new();
    for (i, s) in strips.iter().enumerate() {
        draws.push((scene.len() as u32, s.points.len() as u32));
        if s.moving {
            moving.push(i);
        }
        scene.extend(to_vertices(s, setup.extent));
    }
    let per_slot = scene.len();
    let slots = setup.outputs.len().max(1);
    let stride = std::mem::size_of::<LineVertex2>();
    let vertices = Buffer::new(
        ctx,
        crate::vk::BufferDesc::new(
            (per_slot * slots * stride) as u64,
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )
        .location(crate::vk::MemoryLocation::CpuToGpu),
        &format!("{name}.vertices"),
    )?;
    for slot in 0..slots {
        vertices.write(
            (slot * per_slot * stride) as u64,
            bytemuck::cast_slice(&scene),
        )?;
    }
    Ok(Box::new(Curves {
        render_pass,
        framebuffers,
        color,
        pipeline,
        vertices,
        extent: setup.extent,
        per_slot,
        draws,
        moving,
    }))
}

impl Technique for Curves {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!("curves: no framebuffer for slot {}", frame.slot))
        })?;
        let base = frame.slot * self.per_slot;
        let [polygons, marker] = bezier_construction(self.extent, frame.time as f64)?;
        let stride = std::mem::size_of::<LineVertex2>();
        for (s, &i) in polygons.iter().chain(&marker).zip(&self.moving) {
            let data: Vec<LineVertex2> = to_vertices(s, self.extent).collect();
            let first = base + self.draws[i].0 as usize;
            self.vertices
                .write((first * stride) as u64, bytemuck::cast_slice(&data))?;
        }
        let d = frame.ctx.device();
        let output = frame.output;
        let images = self.color.images(output, None);
        frame.begin(Pass::new("curves").render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &[]);
        // SAFETY: inside the render pass; the buffer lives as long as self and each draw
        // stays inside this slot's region.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            for &(first, count) in &self.draws {
                d.cmd_draw(frame.cmd, count, 1, base as u32 + first, 0);
            }
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "curves",
    section: "11.3-11.5",
    description: "Bezier (with its de Casteljau construction), clamped and uniform B-splines, the NURBS circle and a NURBS weight varied (Fig. 11.19), Catmull-Rom; each over its control polygon",
    params: &[
        ParamSpec {
            name: "samples",
            kind: ParamKind::Int { min: 2, max: 4096 },
            default: "256",
            help: "line segments per curve",
        },
        ParamSpec {
            name: "tension",
            kind: ParamKind::Float { min: 0.0, max: 1.0 },
            default: "0.5",
            help: "Catmull-Rom tension",
        },
        ParamSpec {
            name: "weight",
            kind: ParamKind::Float {
                min: 0.01,
                max: 100.0,
            },
            default: "4",
            help: "the varied NURBS weight (the other curves use 0.25 and 1)",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_curves,
};
