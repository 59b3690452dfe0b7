//! `cube-map` (9.10): a cube-map texture, seen from inside and as a reflection. The six faces
//! are a CPU-built environment ([`environment_cube`]: sky, sun and a checkered ground) uploaded
//! into one `CUBE_COMPATIBLE` image of six layers with one copy, sampled through a `CUBE` view
//! as `samplerCube`.
//!
//! One render pass, two pipelines. The inside of the cube (the book's first example) is the
//! cube [−1, 1]³ drawn around the eye with the view's rotation only, its object-space position
//! the lookup direction and its depth forced to the far plane (`gl_Position.xyww`), with no
//! depth test or write. Over it, the object (`--set object=knot|sphere`) reflects the cube map:
//! world-space position and normal (the normal by the inverse transpose of the model matrix,
//! the book's `nm`), the incident direction from the eye, `reflect`, one lookup. The book's
//! shader mixes eye and world space and passes the to-eye vector where `reflect` wants the
//! incident one (see ch09/reflect.frag); this is the corrected form. `--set show=inside` draws
//! the inside alone.
//!
//! [`environment_cube`]: crate::texture::procedural::environment_cube
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    book_knot, knot_camera, model_at, uniform_buffer, DepthPass, MeshBuffers, Transform,
};
use crate::texture::Texture;
use crate::vk::{
    Buffer, GraphicsPipelineDesc, Image, ImageDesc, Pipeline, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat3, Mat4, Vec3};

/// Texels along each face's edge.
pub const CUBE_FACE: u32 = 256;
/// The sphere of `object=sphere`: radius and tessellation.
pub const MIRROR_SPHERE: (f32, u32, u32) = (2.5, 96, 48);

/// The camera: the knot's (eye (5, 5, 5)).
pub fn cube_map_camera() -> Camera {
    knot_camera()
}

/// The view-projection of the inside of the cube: the camera's rotation only.
pub fn skybox_matrix(camera: &Camera, aspect: f32) -> Mat4 {
    let rotation = Mat4::from_mat3(Mat3::from_mat4(camera.view()));
    camera.projection_vulkan(aspect) * rotation
}

struct CubeMap {
    pass: DepthPass,
    sky: Pipeline,
    sky_sets: crate::vk::pipeline::DescriptorSets,
    box_mesh: MeshBuffers,
    mirror: Option<(Pipeline, crate::vk::pipeline::DescriptorSets, MeshBuffers)>,
    camera: Camera,
    aspect: f32,
    _eye: Buffer,
    _environment: (Texture, Sampler),
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "cube-map";
    let ctx = setup.ctx;
    let pass = DepthPass::new(setup, name, [0.0, 0.0, 0.0, 1.0])?;
    let texels = crate::texture::procedural::environment_cube(CUBE_FACE);
    let environment = Texture::from_texels(
        ctx,
        ImageDesc::new_cube(
            CUBE_FACE,
            vk::Format::R8G8B8A8_SRGB,
            vk::ImageUsageFlags::SAMPLED,
        ),
        &texels,
        &format!("{name}.environment"),
    )?;
    // One level: bilinear within a face (the seams between faces are filtered across by
    // the cube sampler, as in OpenGL's seamless cube maps).
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default()
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )?;
    // The inside: no depth test or write, drawn first; it covers every pixel.
    let sky = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.inside"),
            &["ch09/skybox.vert", "ch09/skybox.frag"],
        )
        .samples(setup.samples)
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE),
        pass.render_pass.raw,
        0,
    )?;
    let sky_sets = sky
        .layout
        .allocate_sets(0, 1, &format!("{name}.inside.set0"))?;
    sky.layout.write_image(
        sky_sets.first()?,
        0,
        1,
        environment.image.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    let box_mesh = MeshBuffers::new(
        ctx,
        &Mesh::cube(Vec3::splat(-1.0), Vec3::splat(2.0)),
        &format!("{name}.box"),
    )?;
    let camera = cube_map_camera();
    let eye = uniform_buffer(
        ctx,
        &camera.eye.extend(1.0).to_array(),
        &format!("{name}.eye"),
    )?;
    let mirror = if setup.params.text("show") == "inside" {
        None
    } else {
        let mesh = match setup.params.text("object") {
            "sphere" => {
                let (r, slices, stacks) = MIRROR_SPHERE;
                Mesh::sphere(r, slices, stacks)
            }
            _ => book_knot(),
        };
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.reflect"),
                &["ch09/reflect.vert", "ch09/reflect.frag"],
            )
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth(),
            pass.render_pass.raw,
            0,
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.reflect.set0"))?;
        pipeline.layout.write_buffer(sets.first()?, 0, 0, &eye)?;
        pipeline.layout.write_image(
            sets.first()?,
            0,
            1,
            environment.image.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
        Some((
            pipeline,
            sets,
            MeshBuffers::new(ctx, &mesh, &format!("{name}.object"))?,
        ))
    };
    Ok(Box::new(CubeMap {
        pass,
        sky,
        sky_sets,
        box_mesh,
        mirror,
        camera,
        aspect: setup.aspect(),
        _eye: eye,
        _environment: (environment, sampler),
    }))
}

impl Technique for CubeMap {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.pass.begin(frame, "shade")?;
        let d = frame.ctx.device();
        self.sky.bind(frame.cmd, &self.sky_sets.sets);
        self.sky.push(
            frame.cmd,
            &Transform {
                mvp: skybox_matrix(&self.camera, self.aspect),
                mv: Mat4::IDENTITY,
            },
        )?;
        self.box_mesh.bind(d, frame.cmd);
        self.box_mesh.draw(d, frame.cmd);
        if let Some((pipeline, sets, mesh)) = &self.mirror {
            let model = model_at(frame.time);
            let mvp = self.camera.projection_vulkan(self.aspect) * frame.view(&self.camera) * model;
            pipeline.bind(frame.cmd, &sets.sets);
            pipeline.push(frame.cmd, &Transform { mvp, mv: model })?;
            mesh.bind(d, frame.cmd);
            mesh.draw(d, frame.cmd);
        }
        self.pass.end(frame);
        Ok(())
    }
    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }
}

const SHOWS: [&str; 2] = ["reflection", "inside"];
const OBJECTS: [&str; 2] = ["knot", "sphere"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "cube-map",
    section: "9.10",
    description: "a cube map seen from inside (a sky box) and reflected by the knot (or a sphere)",
    params: &[
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "reflection",
            help: "the reflecting object over the inside of the cube, or the inside alone",
        },
        ParamSpec {
            name: "object",
            kind: ParamKind::Choice(&OBJECTS),
            default: "knot",
            help: "what reflects the cube map",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
