//! `painter` (8.5.1, 8.5.2): priority ordering instead of a depth buffer, beside the z-buffer.
//! The scene is the book's failure case (Fig. 8.16): three bars lying along the sides of a
//! triangle, each rising along its length, so at every corner the bar that ends there lies
//! over the one that starts there: A over B, B over C, C over A. No order of the three is
//! right, so the painter's algorithm (polygons sorted by the eye-space depth of their centres,
//! or `--set key=min` of their nearest vertex, farthest first) gets at least one crossing
//! wrong. The BSP tree of the polygons (`spatial::bsp`, built once in object space; it cuts
//! the bars where their planes cross) drawn back to front from the eye (8.5.2) is a correct
//! painter for any eye. Both are drawn with no depth attachment at all, in the order the CPU
//! computed each frame; the third view is the z-buffer (depth test LESS, the same triangles in
//! submission order) as the reference. By default the output shows the three side by side
//! (painter | BSP | z-buffer, one viewport each); `--set order=painter|bsp|zbuffer` shows one.
//!
//! The Vulkan code shows one render pass with a depth attachment used by one of its two
//! pipelines only, viewports set per draw, and per-slot host-visible vertex buffers the CPU
//! rewrites with each frame's order (the frame loop has waited for the slot).
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::spatial::bsp::{BspTree, Polygon};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{DepthPass, LineVertex, Transform};
use crate::vk::{
    Buffer, BufferDesc, GraphicsPipelineDesc, Image, MemoryLocation, Pipeline, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// The scene's polygons (object space), each with its colour: three cyclically overlapping
/// bars and a floor below them.
pub fn painter_scene() -> Vec<(Polygon, [f32; 3])> {
    let colours = [[0.9, 0.25, 0.2], [0.25, 0.75, 0.3], [0.25, 0.4, 0.95]];
    let r = 4.0 / 3f32.sqrt();
    let corner = |k: usize| {
        let a = (90.0 + 120.0 * k as f32).to_radians();
        Vec3::new(r * a.cos(), r * a.sin(), 0.0)
    };
    let mut out = Vec::new();
    for (i, colour) in colours.into_iter().enumerate() {
        let (a, b) = (corner(i), corner((i + 1) % 3));
        let along = (b - a).normalize();
        let across = Vec3::Z.cross(along) * 0.35;
        // z rises from −0.5 at the bar's start corner to +0.5 at its end corner, and on past
        // both ends (the bars overhang the corners by 1.2).
        let at = |s: f32| {
            let p = a + along * s;
            Vec3::new(p.x, p.y, -0.5 + s / 4.0)
        };
        let (s0, s1) = (-1.2, 5.2);
        let v = vec![
            at(s0) - across,
            at(s1) - across,
            at(s1) + across,
            at(s0) + across,
        ];
        out.push((Polygon::new(v, i as u32), colour));
    }
    let f = 3.5;
    out.push((
        Polygon::new(
            vec![
                Vec3::new(-f, -f, -1.5),
                Vec3::new(f, -f, -1.5),
                Vec3::new(f, f, -1.5),
                Vec3::new(-f, f, -1.5),
            ],
            3,
        ),
        [0.55, 0.55, 0.5],
    ));
    out
}

/// The scene turns slowly about z.
pub fn painter_model(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.25 * time)
}

/// Above the scene, looking down at it.
pub fn painter_camera() -> Camera {
    Camera {
        eye: Vec3::new(1.0, -3.0, 8.0),
        center: Vec3::ZERO,
        up: Vec3::Y,
        fovy_degrees: 60.0,
        near: 0.5,
        far: 30.0,
    }
}

/// How the painter's algorithm keys a polygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PainterKey {
    /// The eye-space depth of the vertex average.
    Center,
    /// The eye-space depth of the nearest vertex.
    Min,
}

/// The painter's order of `polygons` under model-view `mv`: farthest key first (eye-space z
/// most negative), ties in input order.
pub fn painter_order(polygons: &[Polygon], mv: Mat4, key: PainterKey) -> Vec<usize> {
    let keys: Vec<f32> = polygons
        .iter()
        .map(|p| {
            let z = p.vertices.iter().map(|&v| mv.transform_point3(v).z);
            match key {
                // Distance grows as z falls: the nearest vertex has the largest z.
                PainterKey::Min => z.fold(f32::NEG_INFINITY, f32::max),
                PainterKey::Center => z.sum::<f32>() / p.vertices.len().max(1) as f32,
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..polygons.len()).collect();
    order.sort_by(|&a, &b| keys[a].total_cmp(&keys[b]));
    order
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum View {
    Painter,
    Bsp,
    ZBuffer,
}

struct Painter {
    pass: DepthPass,
    flat: Pipeline,
    depth_tested: Pipeline,
    polygons: Vec<Polygon>,
    colours: Vec<[f32; 3]>,
    bsp: BspTree,
    key: PainterKey,
    views: Vec<View>,
    /// One vertex buffer per frame slot, rewritten with each frame's orders.
    vertices: Vec<Buffer>,
    capacity: usize,
    extent: vk::Extent2D,
}

fn fan(p: &Polygon, colour: [f32; 3], out: &mut Vec<LineVertex>) {
    for i in 1..p.vertices.len().saturating_sub(1) {
        for v in [p.vertices[0], p.vertices[i], p.vertices[i + 1]] {
            out.push(LineVertex {
                pos: v.to_array(),
                color: colour,
            });
        }
    }
}

fn triangles(p: &Polygon) -> usize {
    p.vertices.len().saturating_sub(2)
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "painter";
    let ctx = setup.ctx;
    let pass = DepthPass::new(setup, name, [0.05, 0.05, 0.08, 1.0])?;
    let layout = || VertexLayout {
        stride: std::mem::size_of::<LineVertex>() as u32,
        attributes: vec![
            (0, vk::Format::R32G32B32_SFLOAT, 0),
            (1, vk::Format::R32G32B32_SFLOAT, 12),
        ],
    };
    let stages = ["common/lines3d.vert", "common/lines.frag"];
    // Priority orders: no depth test, no depth write; the order decides.
    let flat = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.ordered"), &stages)
            .samples(setup.samples)
            .vertex(layout())
            .cull(vk::CullModeFlags::NONE),
        pass.render_pass.raw,
        0,
    )?;
    let depth_tested = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.zbuffer"), &stages)
            .samples(setup.samples)
            .vertex(layout())
            .cull(vk::CullModeFlags::NONE)
            .depth(),
        pass.render_pass.raw,
        0,
    )?;
    let scene = painter_scene();
    let colours: Vec<[f32; 3]> = scene.iter().map(|(_, c)| *c).collect();
    let polygons: Vec<Polygon> = scene.into_iter().map(|(p, _)| p).collect();
    let bsp = BspTree::new(polygons.iter().cloned());
    let views = match setup.params.text("order") {
        "painter" => vec![View::Painter],
        "bsp" => vec![View::Bsp],
        "zbuffer" => vec![View::ZBuffer],
        _ => vec![View::Painter, View::Bsp, View::ZBuffer],
    };
    let mut pieces = 0;
    bsp.back_to_front(Vec3::ZERO, |p| pieces += triangles(p));
    let original: usize = polygons.iter().map(triangles).sum();
    let capacity = 3 * (pieces + 2 * original);
    let vertices = (0..setup.outputs.len().max(1))
        .map(|i| {
            Buffer::new(
                ctx,
                BufferDesc::new(
                    (capacity * std::mem::size_of::<LineVertex>()) as u64,
                    vk::BufferUsageFlags::VERTEX_BUFFER,
                )
                .location(MemoryLocation::CpuToGpu),
                &format!("{name}.slot{i}.vertices"),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let key = if setup.params.text("key") == "min" {
        PainterKey::Min
    } else {
        PainterKey::Center
    };
    Ok(Box::new(Painter {
        pass,
        flat,
        depth_tested,
        polygons,
        colours,
        bsp,
        key,
        views,
        vertices,
        capacity,
        extent: setup.extent,
    }))
}

impl Painter {
    /// Each view's triangles in drawing order, appended to `out`; returns each view's
    /// (first vertex, count).
    fn orders(&self, mv: Mat4, out: &mut Vec<LineVertex>) -> Vec<(View, u32, u32)> {
        let eye = mv.inverse().transform_point3(Vec3::ZERO);
        let mut ranges = Vec::new();
        for &view in &self.views {
            let first = out.len();
            match view {
                View::Painter => {
                    for i in painter_order(&self.polygons, mv, self.key) {
                        fan(&self.polygons[i], self.colours[i], out);
                    }
                }
                View::Bsp => {
                    self.bsp.back_to_front(eye, |p| {
                        let c = self.colours.get(p.id as usize).copied().unwrap_or([1.0; 3]);
                        fan(p, c, out)
                    });
                }
                View::ZBuffer => {
                    for (p, &c) in self.polygons.iter().zip(&self.colours) {
                        fan(p, c, out);
                    }
                }
            }
            ranges.push((view, first as u32, (out.len() - first) as u32));
        }
        ranges
    }
}

impl Technique for Painter {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let n = self.views.len() as u32;
        let (w, h) = (self.extent.width / n, self.extent.height);
        let mut camera = painter_camera();
        // A view narrower than it is tall keeps the scene's width in view.
        let aspect = w.max(1) as f32 / h.max(1) as f32;
        if aspect < 1.0 {
            let half = (camera.fovy_degrees.to_radians() * 0.5).tan() / aspect;
            camera.fovy_degrees = (2.0 * half.atan()).to_degrees();
        }
        let mv = frame.view(&camera) * painter_model(frame.time);
        let transform = Transform {
            mvp: camera.projection_vulkan(aspect) * mv,
            mv,
        };
        let mut data = Vec::with_capacity(self.capacity);
        let ranges = self.orders(mv, &mut data);
        if data.len() > self.capacity {
            return Err(Error::Parameter(format!(
                "painter: {} vertices for a buffer of {}",
                data.len(),
                self.capacity
            )));
        }
        let vb = self.vertices.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!("painter: no vertex buffer for slot {}", frame.slot))
        })?;
        vb.write(0, bytemuck::cast_slice(&data))?;
        self.pass.begin(frame, "shade")?;
        let d = frame.ctx.device();
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe { d.cmd_bind_vertex_buffers(frame.cmd, 0, &[vb.raw()], &[0]) };
        for (k, (view, first, count)) in ranges.into_iter().enumerate() {
            let pipeline = if view == View::ZBuffer {
                &self.depth_tested
            } else {
                &self.flat
            };
            pipeline.bind(frame.cmd, &[]);
            pipeline.push(frame.cmd, &transform)?;
            let x = k as u32 * w;
            let viewport = vk::Viewport {
                x: x as f32,
                y: 0.0,
                width: w as f32,
                height: h as f32,
                min_depth: 0.0,
                max_depth: 1.0,
            };
            let scissor = vk::Rect2D {
                offset: vk::Offset2D { x: x as i32, y: 0 },
                extent: vk::Extent2D {
                    width: w,
                    height: h,
                },
            };
            // SAFETY: as above; viewport and scissor are dynamic state of both pipelines.
            unsafe {
                d.cmd_set_viewport(frame.cmd, 0, &[viewport]);
                d.cmd_set_scissor(frame.cmd, 0, &[scissor]);
                d.cmd_draw(frame.cmd, count, 1, first, 0);
            }
        }
        self.pass.end(frame);
        Ok(())
    }
    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

const ORDERS: [&str; 4] = ["all", "painter", "bsp", "zbuffer"];
const KEYS: [&str; 2] = ["center", "min"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "painter",
    section: "8.5.1-8.5.2",
    description: "three cyclically overlapping bars: painter's order (wrong), BSP back-to-front (right) and the z-buffer, side by side",
    params: &[
        ParamSpec {
            name: "order",
            kind: ParamKind::Choice(&ORDERS),
            default: "all",
            help: "the three views side by side, or one of them over the whole output",
        },
        ParamSpec {
            name: "key",
            kind: ParamKind::Choice(&KEYS),
            default: "center",
            help: "the painter's sort key: depth of the polygon's centre or of its nearest vertex",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
