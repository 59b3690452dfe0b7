//! `contour-fins` (14.2, Fig. 14.11–14.12): the torus with its contour line extruded by a
//! geometry shader. The vertex shader leaves positions in eye space (the geometry shader
//! projects), with the eye-space normal n and v = normalize(eye − p); the geometry shader
//! (triangles in, `triangle_strip` of up to 9 vertices out) re-emits every triangle and, where
//! f = (v, n) changes sign across the triangle (tolerance EPS = 0.001), finds the contour
//! points on its edges by linear interpolation and emits a quad standing on that segment along
//! the interpolated normals, `fin-size` long. The fin length is a specialization constant.
//!
//! The rule lives in one GLSL include (`ch14/contour.glsl`) used by the drawing shader and by a
//! capturing one (`fins-capture.geom`: the same rule, its results stored per triangle into a
//! storage buffer, rasterization discarded); [`capture_fins`] runs the latter and
//! [`contour_points`], the same rule in Rust, so a test compares every triangle's contour points.
use super::DepthPass;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::technique::{
    Frame, Interaction, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo,
};
use crate::techniques::kit::{book_torus, mesh_or_obj, model_at, torus_camera, MESH_PARAMS};
use crate::vk::{Buffer, Context, Feature, GraphicsPipelineDesc, Image, Pipeline, VertexLayout};
use ash::vk;
use glam::{Mat3, Mat4, Vec3};

/// The book's tolerance on the sign of (v, n).
pub const FIN_EPS: f32 = 0.001;

/// Push constants of ch14/contour.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Fins {
    mv: Mat4,
    proj: Mat4,
}

/// What the rule finds on one triangle: how many contour points, and the first two with their
/// fin vectors (finSize · unit interpolated normal), in eye space; zero where `count` < 2.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FinRecord {
    pub count: u32,
    pub points: [Vec3; 2],
    pub fins: [Vec3; 2],
}

fn sign_with_tolerance(v: f32) -> i32 {
    if v > FIN_EPS {
        1
    } else if v < -FIN_EPS {
        -1
    } else {
        0
    }
}

/// The book's contour rule on one triangle, given eye-space positions, normals (as the vertex
/// shader outputs them, not normalized) and unit directions to the eye. Returns the record and
/// f = (v, n) at each vertex. Edges are tried in the book's order 01, 02, 12; where f_i = f_j
/// (both within tolerance of 0) the book's t = f_j / (f_j − f_i) is 0/0 and the midpoint is
/// taken instead.
pub fn contour_points(
    pos: [Vec3; 3],
    nrm: [Vec3; 3],
    view: [Vec3; 3],
    fin_size: f32,
) -> (FinRecord, [f32; 3]) {
    let f = [
        view[0].dot(nrm[0]),
        view[1].dot(nrm[1]),
        view[2].dot(nrm[2]),
    ];
    let s = f.map(sign_with_tolerance);
    let mut rec = FinRecord::default();
    if s.iter().all(|&x| x == 1) || s.iter().all(|&x| x == -1) {
        return (rec, f);
    }
    let mut found: Vec<(Vec3, Vec3)> = Vec::with_capacity(3);
    for (i, j) in [(0usize, 1usize), (0, 2), (1, 2)] {
        if s[i] * s[j] <= 0 {
            let t = if f[j] == f[i] {
                0.5
            } else {
                f[j] / (f[j] - f[i])
            };
            let p = pos[j].lerp(pos[i], t);
            let n = fin_size * nrm[j].lerp(nrm[i], t).normalize();
            found.push((p, n));
        }
    }
    rec.count = found.len() as u32;
    for (k, (p, n)) in found.iter().take(2).enumerate() {
        rec.points[k] = *p;
        rec.fins[k] = *n;
    }
    (rec, f)
}

/// The eye-space inputs of the rule for triangle `t` of `mesh` under `mv`, as fins.vert
/// computes them.
fn triangle_inputs(mesh: &Mesh, mv: Mat4, t: usize) -> ([Vec3; 3], [Vec3; 3], [Vec3; 3]) {
    let nm = Mat3::from_mat4(mv).inverse().transpose();
    let mut pos = [Vec3::ZERO; 3];
    let mut nrm = [Vec3::ZERO; 3];
    let mut view = [Vec3::ZERO; 3];
    for k in 0..3 {
        let v = &mesh.vertices[mesh.indices[3 * t + k] as usize];
        pos[k] = mv.transform_point3(Vec3::from(v.pos));
        nrm[k] = nm * Vec3::from(v.normal);
        view[k] = (-pos[k]).normalize();
    }
    (pos, nrm, view)
}

/// The rule applied to every triangle of `mesh` on the CPU: records and f values.
pub fn contour_points_of(mesh: &Mesh, mv: Mat4, fin_size: f32) -> Vec<(FinRecord, [f32; 3])> {
    (0..mesh.indices.len() / 3)
        .map(|t| {
            let (p, n, v) = triangle_inputs(mesh, mv, t);
            contour_points(p, n, v, fin_size)
        })
        .collect()
}

/// The technique's eye-space transform at `time`: the torus camera's view times the turning
/// model.
pub fn fins_mv(time: f32) -> Mat4 {
    fins_mv_in(time, &Interaction::default())
}

/// [`fins_mv`] with the viewer's mouse.
fn fins_mv_in(time: f32, mouse: &Interaction) -> Mat4 {
    mouse.view(&torus_camera()) * model_at(time)
}

/// The pipeline of the contour rule: fins.vert, then `geom`, then `frag` (drawing, with a
/// depth test) or nothing (capturing).
fn fins_desc(
    name: &str,
    geom: &str,
    frag: Option<&str>,
    fin_size: f32,
    samples: u32,
) -> GraphicsPipelineDesc {
    let mut shaders = vec!["ch14/fins.vert", geom];
    shaders.extend(frag);
    let desc = GraphicsPipelineDesc::new(name, &shaders)
        .vertex(VertexLayout::mesh())
        .specialize(0, fin_size.to_bits())
        .samples(samples);
    if frag.is_some() {
        desc.depth()
    } else {
        desc
    }
}

/// Every triangle's contour points as the capturing geometry shader finds them (GPU) and as
/// [`contour_points`] does (CPU, with each triangle's f values), for `mesh` under `mv` and
/// `proj`.
#[allow(clippy::type_complexity)]
pub fn capture_fins(
    ctx: &Context,
    mesh: &Mesh,
    mv: Mat4,
    fin_size: f32,
) -> Result<(Vec<FinRecord>, Vec<(FinRecord, [f32; 3])>)> {
    let name = "contour-fins.capture";
    let triangles = mesh.indices.len() / 3;
    if triangles == 0 {
        return Err(Error::Parameter(format!(
            "{name}: the mesh has no triangles"
        )));
    }
    let (vertices, indices, count) = super::mesh_buffers(ctx, mesh, name)?;
    let push = Fins {
        mv,
        proj: Mat4::IDENTITY,
    };
    // One record a triangle, at gl_PrimitiveIDIn: nothing is emitted, nothing drawn.
    let bytes = super::capture(
        ctx,
        name,
        fins_desc(name, "ch14/fins-capture.geom", None, fin_size, 1),
        triangles as u64 * 64,
        None,
        |cmd, pipeline| {
            pipeline.push(cmd, &push)?;
            // SAFETY: inside the capture's render pass; the buffers outlive its submission.
            unsafe {
                let d = ctx.device();
                d.cmd_bind_vertex_buffers(cmd, 0, &[vertices.raw()], &[0]);
                d.cmd_bind_index_buffer(cmd, indices.raw(), 0, vk::IndexType::UINT32);
                d.cmd_draw_indexed(cmd, count, 1, 0, 0, 0);
            }
            Ok(())
        },
    )?;
    let gpu = bytes
        .chunks_exact(64)
        .map(|c| {
            let v: [f32; 16] = bytemuck::pod_read_unaligned(c);
            let count = v[3] as u32;
            let n = count.min(2) as usize;
            let mut rec = FinRecord {
                count,
                ..FinRecord::default()
            };
            let vec = |k: usize| Vec3::new(v[4 * k], v[4 * k + 1], v[4 * k + 2]);
            if count > 0 {
                rec.points[..n].copy_from_slice(&[vec(0), vec(1)][..n]);
                rec.fins[..n].copy_from_slice(&[vec(2), vec(3)][..n]);
            }
            rec
        })
        .collect();
    Ok((gpu, contour_points_of(mesh, mv, fin_size)))
}

struct ContourFins {
    pass: DepthPass,
    pipeline: Pipeline,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    aspect: f32,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "contour-fins";
    let mesh = mesh_or_obj(setup, book_torus)?;
    let pass = DepthPass::new(setup, name, [0.08, 0.08, 0.1, 1.0])?;
    let pipeline = Pipeline::graphics(
        setup.ctx,
        &fins_desc(
            name,
            "ch14/fins.geom",
            Some("ch14/fins.frag"),
            setup.params.f32("fin-size"),
            setup.samples,
        ),
        pass.render_pass.raw,
        0,
    )?;
    let (vertices, indices, index_count) = super::mesh_buffers(setup.ctx, &mesh, name)?;
    Ok(Box::new(ContourFins {
        pass,
        pipeline,
        vertices,
        indices,
        index_count,
        aspect: setup.aspect(),
    }))
}

impl Technique for ContourFins {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.pass.begin(frame, "fins")?;
        self.pipeline.bind(frame.cmd, &[]);
        let push = Fins {
            mv: fins_mv_in(frame.time, frame.interaction()),
            proj: torus_camera().projection_vulkan(self.aspect),
        };
        self.pipeline.push(frame.cmd, &push)?;
        // SAFETY: inside the render pass; the buffers live as long as self.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, 0);
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "contour-fins",
    section: "14.2 (Fig. 14.12)",
    description: "the torus with its contour line extruded into fins by a geometry shader (EPS 0.001, fin-size)",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            name: "fin-size",
            kind: ParamKind::Float { min: 0.0, max: 2.0 },
            default: "0.25",
            help: "length of the fins along the interpolated normal (eye-space units)",
        },
    ],
    msaa: Msaa::Yes,
    features: &[Feature::GeometryShader],
    create,
};
