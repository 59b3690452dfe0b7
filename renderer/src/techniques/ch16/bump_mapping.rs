//! `bump-mapping` (16.4, fig. 16.10): the bump-mapped box. A height field (the luminance of the
//! procedural fieldstone) becomes a tangent-space normal map encoded as (16.2); each vertex
//! gets its tangent frame by (16.4)–(16.9) with the intended Gram–Schmidt
//! ([`crate::effects::bump::vertex_frames`]; the printed (16.9) is garbled); the vertex shader
//! takes the vectors to the light and the eye into tangent space and the fragment shader
//! decodes the normal (16.3) and lights with it. `--set show=flat` lights the same frame with
//! the unperturbed normal, `show=normals` shows the decoded normals; `object=knot` bumps the
//! book's knot (shared vertices: frames summed over the triangles around each).
//!
//! The Vulkan code: one render pass (colour + depth), one pipeline whose vertex input is the
//! whole 56-byte vertex (position, texcoord, normal, tangent, binormal), a uniform block and two
//! sampled images: the normal map in R8G8B8A8_UNORM (it holds vectors, not colours: no sRGB
//! decode) and the diffuse map in R8G8B8A8_SRGB, both mip-mapped. The show mode is a
//! specialization constant. The tangent-space vector math is checked against the CPU by the
//! `effects-check` kernel (`--set function=tangent`).
use crate::effects::bump::{encode_normal, height_normal, vertex_frames};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    book_knot, model_at, uniform_buffer, DepthPass, MeshBuffers, Transform,
};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Buffer, GraphicsPipelineDesc, Image, Pipeline, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{DVec2, DVec3, Vec3};

/// Size of the normal and diffuse maps.
pub const MAP_SIZE: u32 = 256;
const SHOWS: [&str; 3] = ["bump", "flat", "normals"];
const OBJECTS: [&str; 2] = ["box", "knot"];

struct BumpMapping {
    pass: DepthPass,
    pipeline: Pipeline,
    sets: DescriptorSets,
    mesh: MeshBuffers,
    camera: Camera,
    aspect: f32,
    textures: [Texture; 2],
    _sampler: Sampler,
    _uniform: Buffer,
    uploaded: bool,
}

/// The normal map of the fieldstone's luminance as heights, `depth` texture units deep.
pub fn fieldstone_normal_map(diffuse: &image::RgbaImage, depth: f64) -> image::RgbaImage {
    let (w, h) = diffuse.dimensions();
    let lum = |x: i64, y: i64| {
        let p = diffuse.get_pixel(
            x.rem_euclid(i64::from(w)) as u32,
            y.rem_euclid(i64::from(h)) as u32,
        );
        (0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])) / 255.0
    };
    image::RgbaImage::from_fn(w, h, |x, y| {
        let n = height_normal(&lum, i64::from(x), i64::from(y), (w, h), depth);
        let c = encode_normal(n) * 255.0;
        image::Rgba([c.x.round() as u8, c.y.round() as u8, c.z.round() as u8, 255])
    })
}

/// Writes the book's per-vertex tangent frames into `mesh`.
pub fn with_book_tangents(mut mesh: Mesh) -> Mesh {
    let d3 = |a: [f32; 3]| Vec3::from(a).as_dvec3();
    let pos: Vec<DVec3> = mesh.vertices.iter().map(|v| d3(v.pos)).collect();
    let uv: Vec<DVec2> = mesh
        .vertices
        .iter()
        .map(|v| glam::Vec2::from(v.tex).as_dvec2())
        .collect();
    let normal: Vec<DVec3> = mesh.vertices.iter().map(|v| d3(v.normal)).collect();
    let frames = vertex_frames(&pos, &uv, &normal, &mesh.indices);
    for (v, f) in mesh.vertices.iter_mut().zip(frames) {
        v.tangent = f.t.as_vec3().to_array();
        v.binormal = f.b.as_vec3().to_array();
        v.normal = f.n.as_vec3().to_array();
    }
    mesh
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "bump-mapping";
    let ctx = setup.ctx;
    let p = setup.params;
    let pass = DepthPass::new(setup, name, [0.05, 0.05, 0.08, 1.0])?;
    let (mesh, camera, repeat) = match p.text("object") {
        "knot" => (book_knot(), crate::techniques::kit::knot_camera(), 8.0),
        _ => (
            Mesh::cube(Vec3::splat(-1.0), Vec3::splat(2.0)),
            Camera::book(2.6, 0.5, 20.0),
            1.0,
        ),
    };
    let mesh = with_book_tangents(mesh);
    let diffuse = crate::texture::procedural::fieldstone(MAP_SIZE, MAP_SIZE, 7);
    let normals = fieldstone_normal_map(&diffuse, f64::from(p.f32("depth")));
    let textures = [
        Texture::from_rgba8(ctx, &normals, false, &format!("{name}.normal-map"))?,
        Texture::from_rgba8(ctx, &diffuse, true, &format!("{name}.diffuse-map"))?,
    ];
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default().anisotropy(8),
        &format!("{name}.sampler"),
    )?;
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch16/bump.vert", "ch16/bump.frag"])
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth()
            .specialize(0, show),
        pass.render_pass.raw,
        0,
    )?;
    let light = camera.view() * glam::Vec4::new(4.0, 6.0, 8.0, 1.0);
    let uniform = uniform_buffer(
        ctx,
        &[
            light.x,
            light.y,
            light.z,
            1.0,
            p.f32("power"),
            repeat,
            0.0,
            0.0,
        ],
        &format!("{name}.uniform"),
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let ds = sets.first()?;
    pipeline.layout.write_buffer(ds, 0, 0, &uniform)?;
    for (k, t) in textures.iter().enumerate() {
        pipeline.layout.write_image(
            ds,
            0,
            1 + k as u32,
            t.image.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
    }
    Ok(Box::new(BumpMapping {
        pass,
        pipeline,
        sets,
        mesh: MeshBuffers::new(ctx, &mesh, &format!("{name}.mesh"))?,
        camera,
        aspect: setup.aspect(),
        textures,
        _sampler: sampler,
        _uniform: uniform,
        uploaded: false,
    }))
}

impl Technique for BumpMapping {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        if !self.uploaded {
            for t in &self.textures {
                frame
                    .tracker()
                    .assume_image(&t.image, Access::FragmentShaderRead);
            }
            self.uploaded = true;
        }
        self.pass.begin(frame, "shade")?;
        let d = frame.ctx.device();
        let mv = frame.view(&self.camera) * model_at(frame.time);
        let mvp = self.camera.projection_vulkan(self.aspect) * mv;
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        self.pipeline.push(frame.cmd, &Transform { mvp, mv })?;
        self.mesh.bind(d, frame.cmd);
        self.mesh.draw(d, frame.cmd);
        self.pass.end(frame);
        Ok(())
    }
    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "bump-mapping",
    section: "16.4",
    description: "the bump-mapped box (fig. 16.10): a normal map (16.2)/(16.3), tangent frames (16.4)-(16.9), lighting in tangent space",
    params: &[
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "bump",
            help: "bump-mapped, flat (the unperturbed normal) or the decoded normals",
        },
        ParamSpec {
            name: "object",
            kind: ParamKind::Choice(&OBJECTS),
            default: "box",
            help: "the book's box or its knot",
        },
        ParamSpec {
            name: "depth",
            kind: ParamKind::Float { min: 0.0, max: 0.2 },
            default: "0.02",
            help: "depth of the relief in texture units (the height map's scale)",
        },
        ParamSpec {
            name: "power",
            kind: ParamKind::Float { min: 1.0, max: 512.0 },
            default: "30",
            help: "specular power",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn book_tangents_of_the_box_are_its_face_frames() {
        // Mesh::cube builds each face's (t, n × t, n) directly; (16.4)-(16.9) must find them.
        let cube = Mesh::cube(Vec3::splat(-1.0), Vec3::splat(2.0));
        let book = with_book_tangents(cube.clone());
        for (a, b) in cube.vertices.iter().zip(&book.vertices) {
            for (x, y) in [
                (a.tangent, b.tangent),
                (a.binormal, b.binormal),
                (a.normal, b.normal),
            ] {
                assert!(
                    (Vec3::from(x) - Vec3::from(y)).length() < 1e-6,
                    "{x:?} vs {y:?}"
                );
            }
        }
    }

    #[test]
    fn normal_map_of_a_flat_image_is_straight_up() {
        let flat = image::RgbaImage::from_pixel(8, 8, image::Rgba([90, 90, 90, 255]));
        let n = fieldstone_normal_map(&flat, 0.05);
        // (16.2) of (0, 0, 1) is (0.5, 0.5, 1) -> (128, 128, 255).
        assert!(n.pixels().all(|p| p.0 == [128, 128, 255, 255]));
    }
}
