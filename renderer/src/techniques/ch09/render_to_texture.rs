//! `render-to-texture` (9.12): the book's framebuffer object as a Vulkan render pass whose colour
//! attachment is later sampled. Pass 1 (`knot`) renders the textured knot (`createKnot(1, 4,
//! 120, 30)`, rotateX(time), eye (7, 7, 7)) into a 512×512 colour image with its own depth
//! buffer, cleared to black; pass 2 (`shade`) draws the cube [−1, 1]³ from eye (2.5, 2.5, 2.5)
//! on a grey clear, each face textured with the whole target. The seam between the two is not
//! written by hand: pass 1's attachment leaves the image as a colour-attachment write, pass 2
//! declares a fragment-shader read, and the tracker records the one image barrier (layout
//! COLOR_ATTACHMENT_OPTIMAL → SHADER_READ_ONLY_OPTIMAL, colour-output → fragment-shader); the
//! next frame's pass 1 declares the way back (`before(FragmentShaderRead)`). `ashlar explain
//! render-to-texture` prints both.
//!
//! `--set show=texture` draws the target itself over the output instead of the cube (texel for
//! texel at 512×512), which is how the test reads it back. The book's FBO has a 24-bit depth
//! buffer; this one is D32_SFLOAT like every depth buffer of the project, and the target has
//! one mip level (pass 2 samples it bilinearly).
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    book_knot, index_buffers, texture_or_file, Geometry, MeshScene, OutputPass, SceneOptions,
    Transform, DEPTH_FORMAT, TEXTURE_PARAM,
};
use crate::texture::Texture;
use crate::vk::sync::Access;
use crate::vk::{
    Attachment, Buffer, BufferDesc, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc,
    MemoryLocation, Pass, Pipeline, RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// The FBO's size in the book.
pub const RTT_SIZE: u32 = 512;
/// sRGB, like the output: the knot's colours are stored encoded and decoded when sampled, so
/// filtering in pass 2 happens in linear space.
pub const RTT_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
/// Pass 2's clear colour (the book's grey).
pub const RTT_GREY: [f32; 4] = [0.5, 0.5, 0.5, 1.0];

/// Pass 1's camera: eye (7, 7, 7) looking at the origin, z up.
pub fn rtt_knot_camera() -> Camera {
    Camera {
        eye: Vec3::splat(7.0),
        center: Vec3::ZERO,
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

/// Pass 1's model: the book's rotateX(getTime()).
pub fn rtt_knot_model(time: f32) -> Mat4 {
    Mat4::from_rotation_x(time)
}

/// Pass 2's camera: eye (2.5, 2.5, 2.5).
pub fn rtt_cube_camera() -> Camera {
    Camera {
        eye: Vec3::splat(2.5),
        center: Vec3::ZERO,
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

/// Pass 2's model: the book turns the cube by the mouse (9.8); headless, it turns slowly about
/// z so each side face comes into view.
pub fn rtt_cube_model(time: f32) -> Mat4 {
    Mat4::from_rotation_z(0.3 * time)
}

/// The cube of pass 2: `createBox((−1, −1, −1), (2, 2, 2))`, each face with 0..1 texcoords.
pub fn rtt_cube() -> Mesh {
    Mesh::cube(Vec3::splat(-1.0), Vec3::splat(2.0))
}

/// Pass 1: the knot into the target.
struct KnotPass {
    render_pass: RenderPass,
    framebuffer: Framebuffer,
    depth: Image,
    pipeline: Pipeline,
    sets: crate::vk::pipeline::DescriptorSets,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    _material: Buffer,
    _texture: (Texture, Sampler),
}

/// What pass 2 shows.
enum Show {
    Cube(Box<MeshScene>),
    Texture(Box<TargetShow>),
}

/// `show=texture`: the target drawn over the output.
struct TargetShow {
    target: Image,
    pass: OutputPass,
}

struct RenderToTexture {
    knot: KnotPass,
    show: Show,
    extent: vk::Extent2D,
}

fn knot_pass(setup: &Setup, target: &Image) -> Result<KnotPass> {
    let name = "render-to-texture.knot";
    let ctx = setup.ctx;
    let extent = vk::Extent2D {
        width: RTT_SIZE,
        height: RTT_SIZE,
    };
    let depth = Image::new(
        ctx,
        ImageDesc::new_2d(
            RTT_SIZE,
            RTT_SIZE,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
        ),
        &format!("{name}.depth"),
    )?;
    // Between frames the target is where pass 2 left it: sampled by a fragment shader.
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            name,
            vec![
                Attachment::color("target", RTT_FORMAT, [0.0, 0.0, 0.0, 1.0])
                    .before(Access::FragmentShaderRead),
                Attachment::depth("depth", DEPTH_FORMAT).before(Access::DepthAttachmentWrite),
            ],
        ),
    )?;
    let framebuffer = render_pass.framebuffer(
        &[target.view(), depth.view()],
        extent,
        &format!("{name}.fb"),
    )?;
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["common/mesh.vert", "ch09/textured.frag"])
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth(),
        render_pass.raw,
        0,
    )?;
    let mesh = book_knot();
    let (vertices, indices, index_count) =
        index_buffers(ctx, mesh.vertex_bytes(), &mesh.indices, name)?;
    // The knot of 9.10: its texture repeated (1, 4).
    let repeat: [f32; 4] = [1.0, 4.0, 0.0, 0.0];
    let material = Buffer::new(
        ctx,
        BufferDesc::new(16, vk::BufferUsageFlags::UNIFORM_BUFFER)
            .location(MemoryLocation::CpuToGpu),
        &format!("{name}.material"),
    )?;
    material.write(0, bytemuck::cast_slice(&repeat))?;
    let texture = texture_or_file(setup)?;
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default().anisotropy(8),
        &format!("{name}.sampler"),
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let ds = sets.first()?;
    pipeline.layout.write_buffer(ds, 0, 0, &material)?;
    pipeline.layout.write_image(
        ds,
        0,
        1,
        texture.image.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    Ok(KnotPass {
        render_pass,
        framebuffer,
        depth,
        pipeline,
        sets,
        vertices,
        indices,
        index_count,
        _material: material,
        _texture: (texture, sampler),
    })
}

fn show_texture(setup: &Setup, target: Image) -> Result<Show> {
    let pass = OutputPass::new(
        setup,
        "render-to-texture.show",
        "ch09/show-texture.frag",
        &[&target],
    )?;
    Ok(Show::Texture(Box::new(TargetShow { target, pass })))
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let ctx = setup.ctx;
    let target = Image::new(
        ctx,
        ImageDesc::new_2d(
            RTT_SIZE,
            RTT_SIZE,
            RTT_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        ),
        "render-to-texture.target",
    )?;
    let knot = knot_pass(setup, &target)?;
    let show = if setup.params.text("show") == "texture" {
        show_texture(setup, target)?
    } else {
        let cube = rtt_cube();
        let opts = SceneOptions {
            model: rtt_cube_model,
            clear: RTT_GREY,
            // Bilinear from the one level: the test samples the same way on the CPU.
            sampler: SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
            texture_rendered: true,
            ..SceneOptions::default()
        };
        let repeat: [f32; 4] = [1.0, 1.0, 0.0, 0.0];
        Show::Cube(Box::new(MeshScene::with_options(
            "render-to-texture",
            setup,
            Geometry::from(&cube),
            rtt_cube_camera(),
            "ch09/textured.frag",
            bytemuck::cast_slice(&repeat),
            Some(Texture { image: target }),
            opts,
        )?))
    };
    Ok(Box::new(RenderToTexture {
        knot,
        show,
        extent: setup.extent,
    }))
}

impl RenderToTexture {
    fn target(&self) -> Result<&Image> {
        match &self.show {
            Show::Cube(s) => s.texture_image().ok_or_else(|| {
                Error::Parameter("render-to-texture: the cube lost its texture".into())
            }),
            Show::Texture(s) => Ok(&s.target),
        }
    }

    fn record_knot(&self, frame: &mut Frame) -> Result<()> {
        let k = &self.knot;
        let target = self.target()?;
        frame.begin(Pass::new("knot").render_pass(&k.render_pass, &[target, &k.depth]))?;
        k.render_pass.begin(frame.cmd, &k.framebuffer);
        let camera = rtt_knot_camera();
        let mv = camera.view() * rtt_knot_model(frame.time);
        let transform = Transform {
            mvp: camera.projection_vulkan(1.0) * mv,
            mv,
        };
        k.pipeline.bind(frame.cmd, &k.sets.sets);
        k.pipeline.push(frame.cmd, &transform)?;
        let d = frame.ctx.device();
        // SAFETY: inside the render pass; the buffers live as long as self.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[k.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, k.indices.raw(), 0, vk::IndexType::UINT32);
            d.cmd_draw_indexed(frame.cmd, k.index_count, 1, 0, 0, 0);
        }
        k.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

impl Technique for RenderToTexture {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.record_knot(frame)?;
        match &mut self.show {
            Show::Cube(scene) => scene.record(frame),
            Show::Texture(s) => {
                let size = [self.extent.width as f32, self.extent.height as f32];
                s.pass.record(frame, "show", &[&s.target], Some(&size))
            }
        }
    }
    fn depth(&self) -> Option<&Image> {
        match &self.show {
            Show::Cube(s) => s.depth(),
            Show::Texture(_) => None,
        }
    }
}

const SHOWS: [&str; 2] = ["cube", "texture"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "render-to-texture",
    section: "9.12",
    description: "the textured knot rendered into a 512x512 colour+depth target, then a cube textured with it on grey",
    params: &[
        TEXTURE_PARAM,
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "cube",
            help: "the cube textured with the target, or the target itself",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
