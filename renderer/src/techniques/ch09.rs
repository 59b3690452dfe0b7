//! Chapter 9, "Modern OpenGL: the beginning", as Vulkan.
//!
//! - `triangle` (9.4): the smallest complete pipeline: one vertex buffer, a render pass with one
//!   cleared color attachment, a graphics pipeline with no descriptors, one draw.
//! - `interpolation` (9.6): an interleaved vertex buffer with two attributes (stride 6 floats,
//!   locations 0 and 1) and the rasterizer interpolating color across the triangle.
//! - `knot-textured` (9.9–9.10): a mesh with the book's vertex layout and index buffer, a depth
//!   attachment, push-constant transforms, a uniform block and a combined image sampler whose
//!   texture was uploaded and mip-mapped on the GPU; camera of 9.7–9.8.
use super::mesh_scene::{mesh_or_obj, texture_or_file, MeshScene};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::vk::{
    Buffer, Framebuffer, GraphicsPipelineDesc, Image, Pipeline, RenderPass, RenderPassDesc,
    VertexLayout,
};
use ash::vk;

/// 9.4's vertices, in OpenGL NDC (y up).
pub const TRIANGLE: [[f32; 3]; 3] = [[-1.0, -1.0, 0.0], [0.0, 1.0, 0.0], [1.0, -1.0, 0.0]];

/// 9.6's interleaved vertices: position then color.
pub const RGB_TRIANGLE: [[f32; 6]; 3] = [
    [-1.0, -1.0, 0.0, 1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0, 1.0, 0.0],
    [1.0, -1.0, 0.0, 0.0, 0.0, 1.0],
];

/// A single-pass technique drawing 3 vertices with no descriptors.
struct Flat {
    name: &'static str,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    pipeline: Pipeline,
    vertices: Buffer,
}

impl Flat {
    fn new(
        name: &'static str,
        setup: &Setup,
        shaders: [&str; 2],
        vertex: VertexLayout,
        data: &[u8],
    ) -> Result<Flat> {
        let ctx = setup.ctx;
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(name, vec![setup.output_attachment([0.0, 0.0, 0.0, 1.0])]),
        )?;
        let framebuffers = setup
            .outputs
            .iter()
            .enumerate()
            .map(|(i, o)| {
                render_pass.framebuffer(&[o.view()], setup.extent, &format!("{name}.fb{i}"))
            })
            .collect::<Result<Vec<_>>>()?;
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(name, &shaders).vertex(vertex),
            render_pass.raw,
            0,
        )?;
        let vertices = Buffer::with_data(
            ctx,
            data,
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &format!("{name}.vertices"),
        )?;
        Ok(Flat {
            name,
            render_pass,
            framebuffers,
            pipeline,
            vertices,
        })
    }
}

impl Technique for Flat {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        frame.begin_pass("draw")?;
        self.render_pass.begin(frame.cmd, fb);
        self.pipeline.bind(frame.cmd, &[]);
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe {
            frame
                .ctx
                .device()
                .cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0);
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

fn create_triangle(setup: &Setup) -> Result<Box<dyn Technique>> {
    let layout = VertexLayout {
        stride: 12,
        attributes: vec![(0, vk::Format::R32G32B32_SFLOAT, 0)],
    };
    Ok(Box::new(Flat::new(
        "triangle",
        setup,
        ["ch09/triangle.vert", "ch09/triangle.frag"],
        layout,
        bytemuck::cast_slice(&TRIANGLE),
    )?))
}

fn create_interpolation(setup: &Setup) -> Result<Box<dyn Technique>> {
    let layout = VertexLayout {
        stride: 24,
        attributes: vec![
            (0, vk::Format::R32G32B32_SFLOAT, 0),
            (1, vk::Format::R32G32B32_SFLOAT, 12),
        ],
    };
    Ok(Box::new(Flat::new(
        "interpolation",
        setup,
        ["ch09/interpolation.vert", "ch09/interpolation.frag"],
        layout,
        bytemuck::cast_slice(&RGB_TRIANGLE),
    )?))
}

struct KnotTextured(MeshScene);

impl Technique for KnotTextured {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.0.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        self.0.depth()
    }
}

/// The book's knot: createKnot(1, 4, 120, 30).
pub fn book_knot() -> Mesh {
    Mesh::knot(1.0, 4.0, 120, 30)
}

/// 9.9's camera: eye (5,5,5), 60°, near 0.5, far 20, z up.
pub fn knot_camera() -> Camera {
    Camera::book(5.0, 0.5, 20.0)
}

fn create_knot_textured(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = mesh_or_obj(setup, book_knot)?;
    let texture = texture_or_file(setup)?;
    let material: [f32; 4] = [
        setup.params.f32("repeat-u"),
        setup.params.f32("repeat-v"),
        0.0,
        0.0,
    ];
    Ok(Box::new(KnotTextured(MeshScene::new(
        "knot-textured",
        setup,
        &mesh,
        knot_camera(),
        "ch09/textured.frag",
        bytemuck::cast_slice(&material),
        Some(texture),
    )?)))
}

const MESH_PARAM: ParamSpec = ParamSpec {
    name: "mesh",
    kind: ParamKind::Path,
    default: "",
    help: "OBJ file drawn instead of the built-in mesh",
};
const TEXTURE_PARAM: ParamSpec = ParamSpec {
    name: "texture",
    kind: ParamKind::Path,
    default: "",
    help: "image file used instead of the procedural fieldstone",
};
pub(crate) const MESH_TEXTURE_PARAMS: [ParamSpec; 2] = [MESH_PARAM, TEXTURE_PARAM];

pub(crate) const TECHNIQUES: [TechniqueInfo; 3] = [
    TechniqueInfo {
        name: "triangle",
        section: "9.4",
        description: "the first program: a red triangle given in normalized device coordinates",
        params: &[],
        create: create_triangle,
    },
    TechniqueInfo {
        name: "interpolation",
        section: "9.6",
        description: "RGB triangle: per-vertex colors from an interleaved buffer, interpolated by the rasterizer",
        params: &[],
        create: create_interpolation,
    },
    TechniqueInfo {
        name: "knot-textured",
        section: "9.9-9.10",
        description: "the book's knot (1, 4, 120, 30) with its texture repeated x(1,4); time rotates it",
        params: &[
            MESH_PARAM,
            TEXTURE_PARAM,
            ParamSpec {
                name: "repeat-u",
                kind: ParamKind::Float { min: 0.0, max: 64.0 },
                default: "1",
                help: "texture repeat along the knot",
            },
            ParamSpec {
                name: "repeat-v",
                kind: ParamKind::Float { min: 0.0, max: 64.0 },
                default: "4",
                help: "texture repeat around the tube",
            },
        ],
        create: create_knot_textured,
    },
];
