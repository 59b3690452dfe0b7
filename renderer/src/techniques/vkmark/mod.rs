//! vkmark's default scenes (the peer Vulkan benchmark), reproduced so that `ashlar bench --suite
//! vkmark` measures the same work vkmark does: the same vertex counts, shader math, camera and
//! projection rules, clear colours, blending and animation (read from vkmark's `src/scenes` and
//! `data/shaders`; the shaders here are this project's GLSL implementing the same equations).
//! Not a book chapter: these are the peer's scenes, kept in vkmark's own conventions (models
//! have y negated on load and the projection does not flip y, so vkmark's eye-space light
//! vectors apply as they are).
//!
//! Differences, by design: frames are offscreen (vkmark presents to a swapchain), every frame
//! is recorded again (vkmark records its command buffers once), the per-frame matrices are push
//! constants (vkmark: a uniform buffer per swapchain image), and the models and images are
//! built-in stand-ins with vkmark's triangle counts, bounds and sizes (`--set mesh=` takes an
//! OBJ conversion of vkmark's model, `--set texture=` its image).
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{depth_attachment, depth_image, ColorTarget};
use crate::texture::Texture;
use crate::vk::{
    Buffer, BufferDesc, Framebuffer, GraphicsPipelineDesc, Image, MemoryLocation, Pass, Pipeline,
    RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

mod data;
mod quad;

pub use data::{model_camera, stand_in, ModelCamera, StandIn};

/// One entry of vkmark's default benchmark list: vkmark's label, the technique and its options.
#[derive(Clone, Copy, Debug)]
pub struct SuiteEntry {
    /// As vkmark prints it: `[scene] option=value` or `[scene] <default>`.
    pub label: &'static str,
    pub technique: &'static str,
    pub sets: &'static [(&'static str, &'static str)],
}

/// vkmark's default benchmark list (src/default_benchmarks.cpp), in its order.
pub const VKMARK_SUITE: [SuiteEntry; 13] = [
    e(
        "[vertex] device-local=true",
        "vkmark-vertex",
        &[("device-local", "true")],
    ),
    e(
        "[vertex] device-local=false",
        "vkmark-vertex",
        &[("device-local", "false")],
    ),
    e(
        "[texture] anisotropy=0",
        "vkmark-texture",
        &[("anisotropy", "0")],
    ),
    e(
        "[texture] anisotropy=16",
        "vkmark-texture",
        &[("anisotropy", "16")],
    ),
    e(
        "[shading] shading=gouraud",
        "vkmark-shading",
        &[("shading", "gouraud")],
    ),
    e(
        "[shading] shading=blinn-phong-inf",
        "vkmark-shading",
        &[("shading", "blinn-phong-inf")],
    ),
    e(
        "[shading] shading=phong",
        "vkmark-shading",
        &[("shading", "phong")],
    ),
    e(
        "[shading] shading=cel",
        "vkmark-shading",
        &[("shading", "cel")],
    ),
    e(
        "[effect2d] kernel=edge",
        "vkmark-effect2d",
        &[("kernel", "edge")],
    ),
    e(
        "[effect2d] kernel=blur",
        "vkmark-effect2d",
        &[("kernel", "blur")],
    ),
    e("[desktop] <default>", "vkmark-desktop", &[]),
    e("[cube] <default>", "vkmark-cube", &[]),
    e("[clear] <default>", "vkmark-clear", &[]),
];

const fn e(
    label: &'static str,
    technique: &'static str,
    sets: &'static [(&'static str, &'static str)],
) -> SuiteEntry {
    SuiteEntry {
        label,
        technique,
        sets,
    }
}

/// The suites `ashlar bench --suite` knows.
pub fn suite(name: &str) -> Result<&'static [SuiteEntry]> {
    match name {
        "vkmark" => Ok(&VKMARK_SUITE),
        _ => Err(Error::Parameter(format!(
            "unknown suite '{name}'; valid: vkmark"
        ))),
    }
}

/// vkmark's score: the integer mean of the scenes' integer frames per second (each truncated,
/// as vkmark's `unsigned` arithmetic does).
pub fn score(fps: &[f64]) -> u64 {
    if fps.is_empty() {
        return 0;
    }
    let total: u64 = fps.iter().map(|f| f.max(0.0) as u64).sum();
    total / fps.len() as u64
}

/// The per-frame push constants of the model scenes (vkmark/model.glsl).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Matrices {
    mvp: Mat4,
    mv: Mat4,
}

/// How a model scene's vertices are laid out and where they live.
struct VertexData<'a> {
    /// Interleaved floats, `components` per vertex.
    floats: &'a [f32],
    components: &'a [u32],
    interleave: bool,
    device_local: bool,
}

fn float_format(n: u32) -> vk::Format {
    match n {
        2 => vk::Format::R32G32_SFLOAT,
        3 => vk::Format::R32G32B32_SFLOAT,
        _ => vk::Format::R32G32B32A32_SFLOAT,
    }
}

/// A mesh drawn with `vkCmdDraw` (vkmark expands every mesh to 3 vertices a triangle) by one
/// pipeline, the modelview a function of time.
struct ModelScene {
    name: &'static str,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    depth: Option<Image>,
    depth_output: bool,
    pipeline: Pipeline,
    sets: Option<crate::vk::pipeline::DescriptorSets>,
    vertices: Buffer,
    /// One offset a binding (interleaved: one binding).
    offsets: Vec<u64>,
    count: u32,
    projection: Mat4,
    modelview: Box<dyn Fn(f32) -> Mat4>,
    _material: Buffer,
    _texture: Option<(Texture, Sampler)>,
}

struct ModelDesc<'a> {
    name: &'static str,
    shaders: [&'a str; 2],
    vertices: VertexData<'a>,
    clear: [f32; 4],
    depth: bool,
    diffuse: [f32; 4],
    texture: Option<(Texture, Sampler)>,
    specialization: Vec<(u32, u32)>,
    projection: Mat4,
    modelview: Box<dyn Fn(f32) -> Mat4>,
}

impl ModelScene {
    fn new(setup: &Setup, d: ModelDesc) -> Result<ModelScene> {
        let ctx = setup.ctx;
        let name = d.name;
        let color = ColorTarget::new(setup, name)?;
        let depth_att = d.depth.then(|| depth_attachment(setup));
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(name, color.attachments(setup, d.clear, depth_att)),
        )?;
        let depth = if d.depth {
            Some(depth_image(setup, name)?)
        } else {
            None
        };
        let framebuffers = color.framebuffers(setup, &render_pass, depth.as_ref(), name)?;
        let v = &d.vertices;
        let per_vertex: u32 = v.components.iter().sum();
        let count = (v.floats.len() as u32) / per_vertex.max(1);
        let mut attributes = Vec::new();
        let mut offset = 0;
        for (loc, &n) in (0u32..).zip(v.components) {
            attributes.push((loc, float_format(n), offset * 4));
            offset += n;
        }
        let layout = VertexLayout {
            stride: per_vertex * 4,
            attributes,
        };
        let mut desc = GraphicsPipelineDesc::new(name, &d.shaders)
            .samples(setup.samples)
            .vertex(layout)
            .cull(vk::CullModeFlags::BACK);
        if d.depth {
            desc = desc.depth();
        }
        if !v.interleave {
            desc = desc.planar();
        }
        for &(id, value) in &d.specialization {
            desc = desc.specialize(id, value);
        }
        let pipeline = Pipeline::graphics(ctx, &desc, render_pass.raw, 0)?;
        // Planar: [all of attribute 0][all of attribute 1]..., one binding offset each.
        let (bytes, offsets) = if v.interleave {
            (bytemuck::cast_slice(v.floats).to_vec(), vec![0u64])
        } else {
            let mut planar: Vec<f32> = Vec::with_capacity(v.floats.len());
            let mut offsets = Vec::new();
            let mut first = 0usize;
            for &n in v.components {
                offsets.push((planar.len() * 4) as u64);
                for i in 0..count as usize {
                    let at = i * per_vertex as usize + first;
                    planar.extend_from_slice(&v.floats[at..at + n as usize]);
                }
                first += n as usize;
            }
            (bytemuck::cast_slice(&planar).to_vec(), offsets)
        };
        let vertices = if v.device_local {
            Buffer::with_data(
                ctx,
                &bytes,
                vk::BufferUsageFlags::VERTEX_BUFFER,
                &format!("{name}.vertices"),
            )?
        } else {
            // vkmark's device-local=false: the host-visible buffer is drawn from directly.
            let b = Buffer::new(
                ctx,
                BufferDesc::new(bytes.len() as u64, vk::BufferUsageFlags::VERTEX_BUFFER)
                    .location(MemoryLocation::CpuToGpu),
                &format!("{name}.vertices"),
            )?;
            b.write(0, &bytes)?;
            b
        };
        let material = Buffer::with_data(
            ctx,
            bytemuck::cast_slice(&d.diffuse),
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            &format!("{name}.material"),
        )?;
        // The cube's shaders read no material: no descriptor set at all.
        let uses_set = pipeline.layout.interface.sets.contains_key(&0);
        let sets = if uses_set {
            Some(
                pipeline
                    .layout
                    .allocate_sets(0, 1, &format!("{name}.set0"))?,
            )
        } else {
            None
        };
        if let Some(ds) = sets.as_ref().map(|s| s.first()).transpose()? {
            pipeline.layout.write_buffer(ds, 0, 0, &material)?;
        }
        if let (Some((t, s)), Some(sets)) = (&d.texture, &sets) {
            let ds = sets.first()?;
            pipeline.layout.write_image(
                ds,
                0,
                1,
                t.image.view(),
                Some(s),
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )?;
        }
        Ok(ModelScene {
            name,
            render_pass,
            framebuffers,
            color,
            depth,
            depth_output: setup.depth_output,
            pipeline,
            sets,
            vertices,
            offsets,
            count,
            projection: d.projection,
            modelview: d.modelview,
            _material: material,
            _texture: d.texture,
        })
    }
}

impl Technique for ModelScene {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        let images = self.color.images(output, self.depth.as_ref());
        frame.begin(Pass::new("draw").render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(frame.cmd, fb);
        let mv = (self.modelview)(frame.time);
        let m = Matrices {
            mvp: self.projection * mv,
            mv,
        };
        match &self.sets {
            Some(s) => self.pipeline.bind(frame.cmd, &[s.first()?]),
            None => self.pipeline.bind(frame.cmd, &[]),
        }
        self.pipeline.push(frame.cmd, &m)?;
        let buffers = vec![self.vertices.raw(); self.offsets.len()];
        // SAFETY: inside the render pass; the buffer holds `count` vertices of every binding.
        unsafe {
            let d = frame.ctx.device();
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &buffers, &self.offsets);
            d.cmd_draw(frame.cmd, self.count, 1, 0, 0);
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        if self.depth_output {
            self.depth.as_ref()
        } else {
            None
        }
    }
}

/// The model scenes' rotation: 36°/s, one turn in vkmark's 10-second scene.
fn degrees(t: f32) -> f32 {
    36.0 * t
}

/// The model (`mesh=`) or the stand-in, in vkmark's coordinates (y negated), interleaved.
fn model_floats(setup: &Setup, which: StandIn, with_uv: bool) -> Result<Vec<f32>> {
    let path = setup.params.text("mesh");
    if path.is_empty() {
        Ok(stand_in(which, with_uv))
    } else {
        data::obj_floats(std::path::Path::new(path), with_uv)
    }
}

fn bool_param(setup: &Setup, name: &str) -> bool {
    setup.params.bool(name)
}

const MESH: ParamSpec = ParamSpec {
    name: "mesh",
    kind: ParamKind::Path,
    default: "",
    help: "OBJ drawn instead of the stand-in (e.g. vkmark's model converted to OBJ); framed by its bounding box as vkmark does",
};
const TEXTURE: ParamSpec = ParamSpec {
    name: "texture",
    kind: ParamKind::Path,
    default: "",
    help: "image used instead of the stand-in (e.g. vkmark's data/textures file)",
};
const INTERLEAVE: ParamSpec = ParamSpec {
    name: "interleave",
    kind: ParamKind::Bool,
    default: "true",
    help: "one interleaved vertex binding (false: one binding an attribute)",
};

fn create_vertex(setup: &Setup) -> Result<Box<dyn Technique>> {
    let floats = model_floats(setup, StandIn::Horse, false)?;
    let cam = model_camera(&floats, 6, 2.0);
    let aspect = setup.aspect();
    let translate = cam.translate;
    Ok(Box::new(ModelScene::new(
        setup,
        ModelDesc {
            name: "vkmark-vertex",
            shaders: ["vkmark/light-basic.vert", "vkmark/light-basic.frag"],
            vertices: VertexData {
                floats: &floats,
                components: &[3, 3],
                interleave: bool_param(setup, "interleave"),
                device_local: bool_param(setup, "device-local"),
            },
            clear: [0.0, 0.0, 0.0, 1.0],
            depth: true,
            diffuse: [0.7, 0.7, 0.7, 1.0],
            texture: None,
            specialization: Vec::new(),
            projection: cam.projection(aspect),
            modelview: Box::new(move |t| {
                Mat4::from_translation(translate)
                    * Mat4::from_axis_angle(Vec3::Y, degrees(t).to_radians())
            }),
        },
    )?))
}

fn create_texture(setup: &Setup) -> Result<Box<dyn Technique>> {
    let floats = model_floats(setup, StandIn::Cube3ds, true)?;
    let cam = model_camera(&floats, 8, 2.5);
    let p = setup.params;
    let filter = match p.text("texture-filter") {
        "nearest" => vk::Filter::NEAREST,
        _ => vk::Filter::LINEAR,
    };
    let aniso = u32::try_from(p.int("anisotropy")).unwrap_or(0);
    let texture = data::texture_or(
        setup,
        "texture",
        data::crate_texture,
        "vkmark-texture.crate",
    )?;
    let sampler = Sampler::new(
        setup.ctx,
        SamplerDesc::default()
            .filter(filter)
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .anisotropy(aniso)
            .max_lod(0.25),
        "vkmark-texture.sampler",
    )?;
    let aspect = setup.aspect();
    // vkmark: T(-cx, +cy, -(cz + 2.5 + r)) R(rot, -x) R(rot, y) R(rot, -z).
    let t = cam.translate;
    Ok(Box::new(ModelScene::new(
        setup,
        ModelDesc {
            name: "vkmark-texture",
            shaders: ["vkmark/light-basic-tex.vert", "vkmark/light-basic-tex.frag"],
            vertices: VertexData {
                floats: &floats,
                components: &[3, 3, 2],
                interleave: true,
                device_local: true,
            },
            clear: [0.0, 0.0, 0.0, 1.0],
            depth: true,
            diffuse: [0.7, 0.7, 0.7, 1.0],
            texture: Some((texture, sampler)),
            specialization: Vec::new(),
            projection: cam.projection(aspect),
            modelview: Box::new(move |time| {
                let r = degrees(time).to_radians();
                Mat4::from_translation(Vec3::new(t.x, -t.y, t.z))
                    * Mat4::from_axis_angle(Vec3::NEG_X, r)
                    * Mat4::from_axis_angle(Vec3::Y, r)
                    * Mat4::from_axis_angle(Vec3::NEG_Z, r)
            }),
        },
    )?))
}

fn create_shading(setup: &Setup) -> Result<Box<dyn Technique>> {
    let floats = model_floats(setup, StandIn::Cat, false)?;
    let cam = model_camera(&floats, 6, 2.0);
    let (vert, frag, mode) = match setup.params.text("shading") {
        "gouraud" => ("vkmark/light-basic.vert", "vkmark/light-basic.frag", 0),
        "blinn-phong-inf" => ("vkmark/light-advanced.vert", "vkmark/shading.frag", 1),
        "phong" => ("vkmark/light-advanced.vert", "vkmark/shading.frag", 2),
        _ => ("vkmark/light-advanced.vert", "vkmark/shading.frag", 3),
    };
    let aspect = setup.aspect();
    let translate = cam.translate;
    Ok(Box::new(ModelScene::new(
        setup,
        ModelDesc {
            name: "vkmark-shading",
            shaders: [vert, frag],
            vertices: VertexData {
                floats: &floats,
                components: &[3, 3],
                interleave: true,
                device_local: true,
            },
            clear: [0.0, 0.0, 0.0, 1.0],
            depth: true,
            diffuse: [0.0, 0.0, 0.7, 1.0],
            texture: None,
            specialization: vec![(0, mode)],
            projection: cam.projection(aspect),
            modelview: Box::new(move |t| {
                Mat4::from_translation(translate)
                    * Mat4::from_axis_angle(Vec3::Y, degrees(t).to_radians())
            }),
        },
    )?))
}

fn create_cube(setup: &Setup) -> Result<Box<dyn Technique>> {
    let floats = data::kmscube();
    let (w, h) = (setup.extent.width as f32, setup.extent.height as f32);
    let a = h / w;
    Ok(Box::new(ModelScene::new(
        setup,
        ModelDesc {
            name: "vkmark-cube",
            shaders: ["vkmark/cube.vert", "vkmark/light-basic.frag"],
            vertices: VertexData {
                floats: &floats,
                components: &[3, 3, 3],
                // vkmark's cube scene never asks for interleaving, and draws from host memory.
                interleave: false,
                device_local: false,
            },
            clear: [0.2, 0.2, 0.2, 1.0],
            depth: false,
            diffuse: [1.0; 4],
            texture: None,
            specialization: Vec::new(),
            projection: data::frustum_zo(-2.8, 2.8, -2.8 * a, 2.8 * a, 6.0, 10.0),
            modelview: Box::new(|t| {
                // t in units of 5 ms, as vkmark: 50, 100 and 30 degrees a second.
                let u = t * 200.0;
                let (rx, ry, rz) = (45.0 + 0.25 * u, 45.0 + 0.5 * u, 10.0 + 0.15 * u);
                Mat4::from_translation(Vec3::new(0.0, 0.0, -8.0))
                    * Mat4::from_rotation_x(f32::to_radians(rx))
                    * Mat4::from_rotation_y(f32::to_radians(ry))
                    * Mat4::from_rotation_z(f32::to_radians(rz))
            }),
        },
    )?))
}

pub(crate) const VERTEX: TechniqueInfo = TechniqueInfo {
    name: "vkmark-vertex",
    section: "vkmark",
    description: "vkmark's vertex scene: horse-sized mesh (7172 triangles), Gouraud, rotating",
    params: &[
        ParamSpec {
            name: "device-local",
            kind: ParamKind::Bool,
            default: "true",
            help: "vertices copied to device-local memory (false: drawn from host-visible memory)",
        },
        INTERLEAVE,
        MESH,
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_vertex,
};

pub(crate) const TEXTURE_INFO: TechniqueInfo = TechniqueInfo {
    name: "vkmark-texture",
    section: "vkmark",
    description:
        "vkmark's texture scene: the textured cube (12 triangles, 512x512 crate image) tumbling",
    params: &[
        ParamSpec {
            name: "anisotropy",
            kind: ParamKind::Int { min: 0, max: 16 },
            default: "0",
            help: "sampler anisotropy (0: off)",
        },
        ParamSpec {
            name: "texture-filter",
            kind: ParamKind::Choice(&["linear", "nearest"]),
            default: "linear",
            help: "magnification and minification filter",
        },
        MESH,
        TEXTURE,
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_texture,
};

pub(crate) const SHADING: TechniqueInfo = TechniqueInfo {
    name: "vkmark-shading",
    section: "vkmark",
    description: "vkmark's shading scene: cat-sized mesh (14348 triangles) in Gouraud, Blinn-Phong, Phong or cel shading",
    params: &[
        ParamSpec {
            name: "shading",
            kind: ParamKind::Choice(&["gouraud", "blinn-phong-inf", "phong", "cel"]),
            default: "gouraud",
            help: "vkmark's shading option",
        },
        MESH,
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_shading,
};

pub(crate) const CUBE: TechniqueInfo = TechniqueInfo {
    name: "vkmark-cube",
    section: "vkmark",
    description: "vkmark's cube scene: kmscube's vertex-coloured cube, no depth buffer",
    params: &[],
    msaa: Msaa::Yes,
    features: &[],
    create: create_cube,
};

/// Every vkmark scene, in vkmark's list order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    VERTEX,
    TEXTURE_INFO,
    SHADING,
    quad::EFFECT2D,
    quad::DESKTOP,
    CUBE,
    quad::CLEAR,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_score_is_vkmarks_integer_mean() {
        // vkmark's own run on lavapipe, 800x600: these 13 FPS gave "vkmark Score: 196".
        let fps = [
            194.0, 177.0, 150.0, 0.0, 107.0, 103.0, 82.0, 94.0, 96.0, 50.0, 76.0, 461.0, 969.0,
        ];
        assert_eq!(score(&fps), 196);
        assert_eq!(score(&[1.9, 1.9]), 1);
        assert_eq!(score(&[]), 0);
    }

    #[test]
    fn the_suite_names_registered_techniques_and_valid_options() {
        for e in VKMARK_SUITE {
            let t = TECHNIQUES
                .iter()
                .find(|t| t.name == e.technique)
                .unwrap_or_else(|| panic!("{}", e.technique));
            let sets: Vec<(String, String)> = e
                .sets
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect();
            crate::technique::Params::new(t, &sets).unwrap_or_else(|err| panic!("{err}"));
        }
        assert!(suite("glmark2").is_err());
    }
}
