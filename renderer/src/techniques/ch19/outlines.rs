//! `outlines` (19.1, with 14.2's fins): the toon (or Gooch) knot with ink outlines, two ways.
//! `method=screen` is the book's: "run edge-detect filters on the depth buffer and, if
//! possible, the normal buffer" — a scene pass writes the shaded colour and (unit eye-space
//! normal, z_eye) into two targets, and a full-screen pass inks where the Sobel gradient of
//! z_eye relative to |z_eye| passes `depth` (silhouettes, depth steps) or a neighbour's normal
//! turns past 1 − cos = `normal` (creases), `width` pixels apart. `method=fins` draws the
//! contour fins of 14.2 (ch14/fins.vert + fins.geom: quads extruded `fin-size` along the
//! silhouette's normals) in ink around the shaded surface, in one pass. The book's text
//! places the filters in "Chapter 16"; they are ch. 15's.
//!
//! The Vulkan code: screen — one render pass with two colour attachments (RGBA8, RGBA16F) and
//! depth, both colour targets then sampled by the edge pass (the seam a derived barrier);
//! fins — a vertex, geometry and fragment pipeline into the output and depth
//! (`geometryShader`; without it `method=fins` is refused and `screen` still runs).
use super::{npr_scene, PAPER};
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    index_buffers, model_at, uniform_buffer, DepthPass, OutputPass, Transform, MESH_PARAMS,
};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Buffer, Feature, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec4};

const INK: [f32; 4] = [0.05, 0.04, 0.04, 1.0];
const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
const NORMAL_DEPTH_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// The fins pipeline's push block (ch14/contour.glsl): eye-space transform and projection.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FinsPush {
    mv: Mat4,
    proj: Mat4,
}

struct Screen {
    targets: [Image; 2],
    depth: Image,
    pass: RenderPass,
    fb: Framebuffer,
    pipeline: Pipeline,
    sets: DescriptorSets,
    edges: OutputPass,
    push: [f32; 8],
}

struct Fins {
    pass: DepthPass,
    pipeline: Pipeline,
    sets: DescriptorSets,
}

enum Method {
    Screen(Box<Screen>),
    Fins(Box<Fins>),
}

struct Outlines {
    method: Method,
    camera: crate::scene::Camera,
    aspect: f32,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    _material: Buffer,
}

impl Outlines {
    fn draw(&self, frame: &Frame) {
        // SAFETY: inside a render pass with a pipeline bound; the buffers live as long as self.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, 0);
        }
    }
}

impl Technique for Outlines {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let mv = frame.view(&self.camera) * model_at(frame.time);
        let proj = self.camera.projection_vulkan(self.aspect);
        match &self.method {
            Method::Screen(s) => {
                let [shaded, normal_depth] = &s.targets;
                frame.begin(
                    Pass::new("scene").render_pass(&s.pass, &[shaded, normal_depth, &s.depth]),
                )?;
                s.pass.begin(frame.cmd, &s.fb);
                s.pipeline.bind(frame.cmd, &s.sets.sets);
                s.pipeline
                    .push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
                self.draw(frame);
                s.pass.end(frame.cmd);
                frame.end_pass();
                s.edges
                    .record(frame, "edges", &[shaded, normal_depth], Some(&s.push))
            }
            Method::Fins(f) => {
                f.pass.begin(frame, "fins")?;
                f.pipeline.bind(frame.cmd, &f.sets.sets);
                f.pipeline.push(frame.cmd, &FinsPush { mv, proj })?;
                self.draw(frame);
                f.pass.end(frame);
                Ok(())
            }
        }
    }

    fn depth(&self) -> Option<&Image> {
        match &self.method {
            Method::Fins(f) => f.pass.depth(),
            Method::Screen(_) => None,
        }
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "outlines";
    let ctx = setup.ctx;
    let p = setup.params;
    let (mesh, camera, light) = npr_scene(setup)?;
    let shading = u32::from(p.text("shading") == "gooch");
    let (vertices, indices, index_count) = index_buffers(
        ctx,
        bytemuck::cast_slice(&mesh.vertices),
        &mesh.indices,
        name,
    )?;
    let light = Vec4::new(light.x, light.y, light.z, 1.0);
    let method = if p.text("method") == "fins" {
        if !ctx.features().has(Feature::GeometryShader) {
            return Err(Error::Unsupported(format!(
                "{name}: method=fins needs geometryShader, which '{}' lacks (method=screen does not)",
                ctx.device_name()
            )));
        }
        let material = uniform_buffer(
            ctx,
            &[light.x, light.y, light.z, 1.0, INK[0], INK[1], INK[2], 1.0],
            &format!("{name}.material"),
        )?;
        let pass = DepthPass::new(setup, name, PAPER)?;
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                name,
                &["ch14/fins.vert", "ch14/fins.geom", "ch19/outline-fins.frag"],
            )
            .vertex(VertexLayout::mesh())
            .specialize(0, p.f32("fin-size").to_bits())
            .specialize(1, shading)
            .samples(setup.samples)
            .depth(),
            pass.render_pass.raw,
            0,
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.set0"))?;
        pipeline
            .layout
            .write_buffer(sets.first()?, 0, 0, &material)?;
        (
            Method::Fins(Box::new(Fins {
                pass,
                pipeline,
                sets,
            })),
            material,
        )
    } else {
        let material = uniform_buffer(
            ctx,
            &[light.x, light.y, light.z, 1.0],
            &format!("{name}.material"),
        )?;
        let (w, h) = (setup.extent.width, setup.extent.height);
        let target = |format, label: &str| {
            Image::new(
                ctx,
                ImageDesc::new_2d(
                    w,
                    h,
                    format,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
                ),
                &format!("{name}.{label}"),
            )
        };
        let targets = [
            target(COLOR_FORMAT, "shaded")?,
            target(NORMAL_DEPTH_FORMAT, "normal-depth")?,
        ];
        let depth = Image::new(
            ctx,
            ImageDesc::new_2d(
                w,
                h,
                DEPTH_FORMAT,
                vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
            ),
            &format!("{name}.depth"),
        )?;
        // Between frames both targets are where the edge pass left them: sampled.
        let pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                &format!("{name}.scene"),
                vec![
                    Attachment::color("shaded", COLOR_FORMAT, PAPER)
                        .before(Access::FragmentShaderRead),
                    Attachment::color("normal-depth", NORMAL_DEPTH_FORMAT, [0.0; 4])
                        .before(Access::FragmentShaderRead),
                    Attachment::depth("depth", DEPTH_FORMAT).before(Access::DepthAttachmentWrite),
                ],
            ),
        )?;
        let fb = pass.framebuffer(
            &[targets[0].view(), targets[1].view(), depth.view()],
            setup.extent,
            &format!("{name}.scene.fb"),
        )?;
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.scene"),
                &["common/mesh.vert", "ch19/outline-scene.frag"],
            )
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .blend(vec![crate::vk::Blend::Opaque, crate::vk::Blend::Opaque])
            .specialize(0, shading)
            .depth(),
            pass.raw,
            0,
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.scene.set0"))?;
        pipeline
            .layout
            .write_buffer(sets.first()?, 0, 0, &material)?;
        let edges = OutputPass::new(
            setup,
            &format!("{name}.edges"),
            "ch19/outline-edges.frag",
            &[&targets[0], &targets[1]],
        )?;
        let width = p.int("width").clamp(1, 4) as f32;
        let push = [
            p.f32("depth"),
            p.f32("normal"),
            width,
            0.0,
            INK[0],
            INK[1],
            INK[2],
            1.0,
        ];
        (
            Method::Screen(Box::new(Screen {
                targets,
                depth,
                pass,
                fb,
                pipeline,
                sets,
                edges,
                push,
            })),
            material,
        )
    };
    let (method, material) = method;
    Ok(Box::new(Outlines {
        method,
        camera,
        aspect: setup.aspect(),
        vertices,
        indices,
        index_count,
        _material: material,
    }))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "outlines",
    section: "19.1 (with 14.2)",
    description: "toon or Gooch shading with ink outlines: edge detection on the depth and normal buffers in screen space, or 14.2's geometry-shader contour fins",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        ParamSpec {
            name: "method",
            kind: ParamKind::Choice(&["screen", "fins"]),
            default: "screen",
            help: "screen: depth and normal edge detection (the book's); fins: 14.2's contour fins (geometryShader)",
        },
        ParamSpec {
            name: "shading",
            kind: ParamKind::Choice(&["toon", "gooch"]),
            default: "toon",
            help: "the surface: 19.1's toon or 19.3's Gooch",
        },
        super::float("depth", 0.0, 10.0, "0.25", "screen: the relative depth gradient that makes an edge"),
        super::float("normal", 0.0, 2.0, "0.4", "screen: 1 - cos of the normal turn that makes a crease"),
        ParamSpec {
            name: "width",
            kind: ParamKind::Int { min: 1, max: 4 },
            default: "1",
            help: "screen: the edge kernel's spacing in pixels (line width)",
        },
        super::float("fin-size", 0.0, 2.0, "0.08", "fins: the fins' length along the silhouette normal (eye units)"),
    ],
    msaa: Msaa::No("the screen method's targets are single-sampled and read texel for texel"),
    features: &[],
    create,
};
