//! The G-buffer of chapter 16's G-buffer family (SSAO 16.9, depth of field 16.10, ambient
//! cubes 16.15, reflective shadow maps 16.16, splatting 16.17), and the scene they share: the
//! corner of a room (floor, two walls) with a box, a sphere and the knot in it — creases for
//! ambient occlusion, depth for depth of field, coloured walls whose light bleeds for RSM.
//!
//! One render pass, one subpass, three attachments, all stored (their readers are later
//! passes that sample them, so every seam is a derived barrier). The formats:
//! - `normal-depth`, RGBA16F: the unit eye-space normal and z_eye (< 0; 0 = background). Half
//!   floats keep a normal to ~5e-4 and z_eye to 2^-11 of itself (3 mm at 6 units), enough to
//!   light a point rebuilt on its pixel's ray (Fig. 16.33) — the packing of the 16.14
//!   G-buffer (Fig. 16.36), which the book puts in one RGBA16F target for the same reason.
//! - `albedo`, RGBA8_UNORM: the diffuse colour (8 bits, as textures store it) and k_s.
//! - `depth`, D32_SFLOAT, sampled: SSAO linearises it by (16.20) at full precision.
//!
//! That is 16 bytes stored per pixel (`ashlar explain` prints each pass's attachment bytes);
//! the deferred layouts of 16.13 store 20 (C) to 28 (B).
use super::mesh_pass::{uniform_buffer, MeshBuffers, Transform};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Setup};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Blend, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, RenderPass, RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

pub const NORMAL_DEPTH_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
pub const ALBEDO_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const GDEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// The specular power of every surface (GBUFFER_POWER in common/gbuffer-kit.glsl).
pub const POWER: f32 = 40.0;
/// At most this many materials (the Materials block of common/gbuffer.frag).
pub const MAX_MATERIALS: usize = 8;

/// A surface: its diffuse colour and k_s, and optionally a checker of `second` on cells of
/// `cell` world units in object-space x/z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub albedo: Vec3,
    pub ks: f32,
    pub second: Vec3,
    pub cell: f32,
}

impl Material {
    pub const fn plain(albedo: Vec3, ks: f32) -> Material {
        Material {
            albedo,
            ks,
            second: albedo,
            cell: 0.0,
        }
    }

    /// The diffuse colour at object-space (x, z): the twin of common/gbuffer.frag.
    pub fn albedo_at(&self, x: f32, z: f32) -> Vec3 {
        if self.cell > 0.0 {
            let (i, j) = (
                (x / self.cell).floor() as i64,
                (z / self.cell).floor() as i64,
            );
            if (i + j) & 1 != 0 {
                return self.second;
            }
        }
        self.albedo
    }
}

/// A model matrix at a time.
pub type ModelAt = fn(f32) -> Mat4;

/// One draw of the geometry pass.
pub struct SceneObject {
    pub mesh: MeshBuffers,
    pub model: ModelAt,
    pub material: u32,
}

/// The corner scene (world units, y up): the room's floor (top at y = 0), back wall (front at
/// z = -3) and left wall (front at x = -3), and the box, as axis-aligned boxes (min, max) — the
/// analytic scene CPU checks ray-cast.
pub const CORNER_FLOOR: (Vec3, Vec3) = (Vec3::new(-3.0, -0.1, -3.0), Vec3::new(3.0, 0.0, 3.0));
pub const CORNER_BACK: (Vec3, Vec3) = (Vec3::new(-3.0, 0.0, -3.1), Vec3::new(3.0, 3.0, -3.0));
pub const CORNER_LEFT: (Vec3, Vec3) = (Vec3::new(-3.1, 0.0, -3.0), Vec3::new(-3.0, 3.0, 3.0));
pub const CORNER_BOX: (Vec3, Vec3) = (Vec3::new(-1.9, 0.0, -1.9), Vec3::new(-0.7, 1.2, -0.7));
/// The sphere: centre and radius.
pub const CORNER_SPHERE: (Vec3, f32) = (Vec3::new(1.2, 0.6, 0.9), 0.6);
/// The corner scene's materials: floor (checker), back wall, left wall (red), box, sphere, knot.
pub const CORNER_MATERIALS: [Material; 6] = [
    Material {
        albedo: Vec3::new(0.75, 0.75, 0.72),
        ks: 0.1,
        second: Vec3::new(0.45, 0.45, 0.43),
        cell: 0.75,
    },
    Material::plain(Vec3::new(0.8, 0.8, 0.78), 0.05),
    Material::plain(Vec3::new(0.8, 0.15, 0.1), 0.05),
    Material::plain(Vec3::new(0.3, 0.55, 0.85), 0.3),
    Material::plain(Vec3::new(0.9, 0.75, 0.3), 0.6),
    Material::plain(Vec3::new(0.35, 0.8, 0.4), 0.6),
];

/// The camera of the corner scene: the book's SSAO clip planes (zNear 0.1, zFar 100).
pub fn corner_camera() -> Camera {
    Camera {
        eye: Vec3::new(2.6, 2.4, 5.2),
        center: Vec3::new(-0.6, 0.7, -0.9),
        up: Vec3::Y,
        fovy_degrees: 50.0,
        near: 0.1,
        far: 100.0,
    }
}

/// The knot's model matrix at `time`: standing above the floor at the back, turning about y.
pub fn corner_knot_model(time: f32) -> Mat4 {
    Mat4::from_translation(Vec3::new(1.0, 1.1, -1.6))
        * Mat4::from_rotation_y(0.35 * time)
        * Mat4::from_scale(Vec3::splat(0.22))
}

fn aabb_mesh(b: (Vec3, Vec3)) -> Mesh {
    Mesh::cube(b.0, b.1 - b.0)
}

/// The corner scene's draws, material `i` being [`CORNER_MATERIALS`]`[i]`.
pub fn corner_scene(ctx: &crate::vk::Context, name: &str) -> Result<Vec<SceneObject>> {
    let list: [(Mesh, ModelAt); 6] = [
        (aabb_mesh(CORNER_FLOOR), |_| Mat4::IDENTITY),
        (aabb_mesh(CORNER_BACK), |_| Mat4::IDENTITY),
        (aabb_mesh(CORNER_LEFT), |_| Mat4::IDENTITY),
        (aabb_mesh(CORNER_BOX), |_| Mat4::IDENTITY),
        (Mesh::sphere(CORNER_SPHERE.1, 64, 32), |_| {
            Mat4::from_translation(CORNER_SPHERE.0)
        }),
        (Mesh::knot(1.0, 4.0, 160, 32), corner_knot_model),
    ];
    list.into_iter()
        .enumerate()
        .map(|(i, (mesh, model))| {
            Ok(SceneObject {
                mesh: MeshBuffers::new(ctx, &mesh, &format!("{name}.object{i}"))?,
                model,
                material: i as u32,
            })
        })
        .collect()
}

/// The Materials block of common/gbuffer.frag.
pub fn material_block(materials: &[Material]) -> Vec<f32> {
    let mut albedo = vec![0.0f32; 4 * MAX_MATERIALS];
    let mut second = vec![0.0f32; 4 * MAX_MATERIALS];
    for (i, m) in materials.iter().enumerate() {
        albedo[4 * i..4 * i + 4].copy_from_slice(&[m.albedo.x, m.albedo.y, m.albedo.z, m.ks]);
        second[4 * i..4 * i + 4].copy_from_slice(&[m.second.x, m.second.y, m.second.z, m.cell]);
    }
    albedo.extend(second);
    albedo
}

/// How the G-buffer's images are read after the geometry pass (by the passes of the same
/// frame, so the next frame's geometry pass finds them so).
#[derive(Clone, Copy, Debug)]
pub struct GReads {
    pub color: Access,
    pub depth: Access,
}

impl GReads {
    /// Every target sampled by fragment shaders.
    pub const SAMPLED: GReads = GReads {
        color: Access::FragmentShaderRead,
        depth: Access::FragmentShaderRead,
    };
}

pub struct GBuffer {
    name: String,
    pub normal_depth: Image,
    pub albedo: Image,
    pub depth: Image,
    render_pass: RenderPass,
    framebuffer: Framebuffer,
    pipeline: Pipeline,
    sets: DescriptorSets,
    _materials: Buffer,
    depth_output: bool,
}

impl GBuffer {
    /// The G-buffer at the output's extent, its geometry pipeline over `materials`.
    pub fn new(
        setup: &Setup,
        name: &str,
        materials: &[Material],
        reads: GReads,
    ) -> Result<GBuffer> {
        if materials.len() > MAX_MATERIALS {
            return Err(Error::Parameter(format!(
                "{name}: at most {MAX_MATERIALS} G-buffer materials"
            )));
        }
        let ctx = setup.ctx;
        let (w, h) = (setup.extent.width, setup.extent.height);
        let color_usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
        let normal_depth = Image::new(
            ctx,
            ImageDesc::new_2d(w, h, NORMAL_DEPTH_FORMAT, color_usage),
            &format!("{name}.gbuffer.normal-depth"),
        )?;
        let albedo = Image::new(
            ctx,
            ImageDesc::new_2d(w, h, ALBEDO_FORMAT, color_usage),
            &format!("{name}.gbuffer.albedo"),
        )?;
        let mut depth_usage =
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
        if setup.depth_output {
            depth_usage |= vk::ImageUsageFlags::TRANSFER_SRC;
        }
        let depth = Image::new(
            ctx,
            ImageDesc::new_2d(w, h, GDEPTH_FORMAT, depth_usage),
            &format!("{name}.gbuffer.depth"),
        )?;
        // With depth read back, the frame loop's copy is the depth's last use in a frame.
        let depth_before = if setup.depth_output {
            Access::TransferRead
        } else {
            reads.depth
        };
        let render_pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                &format!("{name}.gbuffer"),
                vec![
                    Attachment::color("normal-depth", NORMAL_DEPTH_FORMAT, [0.0; 4])
                        .before(reads.color),
                    Attachment::color("albedo", ALBEDO_FORMAT, [0.0; 4]).before(reads.color),
                    Attachment::depth("depth", GDEPTH_FORMAT)
                        .store(vk::AttachmentStoreOp::STORE)
                        .before(depth_before),
                ],
            ),
        )?;
        let framebuffer = render_pass.framebuffer(
            &[normal_depth.view(), albedo.view(), depth.view()],
            setup.extent,
            &format!("{name}.gbuffer.fb"),
        )?;
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.gbuffer"),
                &["common/gbuffer.vert", "common/gbuffer.frag"],
            )
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth()
            .blend(vec![Blend::Opaque; 2]),
            render_pass.raw,
            0,
        )?;
        let block = uniform_buffer(
            ctx,
            &material_block(materials),
            &format!("{name}.gbuffer.materials"),
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.gbuffer.set0"))?;
        pipeline.layout.write_buffer(sets.first()?, 0, 0, &block)?;
        Ok(GBuffer {
            name: name.to_string(),
            normal_depth,
            albedo,
            depth,
            render_pass,
            framebuffer,
            pipeline,
            sets,
            _materials: block,
            depth_output: setup.depth_output,
        })
    }

    /// The geometry pass `gbuffer`: every object at `time`, seen by `view` and `proj`.
    pub fn record(
        &self,
        frame: &mut Frame,
        objects: &[SceneObject],
        view: Mat4,
        proj: Mat4,
    ) -> Result<()> {
        let d = frame.ctx.device();
        frame.begin(Pass::new("gbuffer").render_pass(
            &self.render_pass,
            &[&self.normal_depth, &self.albedo, &self.depth],
        ))?;
        self.render_pass.begin(frame.cmd, &self.framebuffer);
        self.pipeline.bind(frame.cmd, &self.sets.sets);
        for o in objects {
            let mv = view * (o.model)(frame.time);
            self.pipeline
                .push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
            o.mesh.bind(d, frame.cmd);
            // firstInstance carries the material index (common/gbuffer.vert).
            // SAFETY: inside the render pass with the pipeline and this mesh bound.
            unsafe { d.cmd_draw_indexed(frame.cmd, o.mesh.count, 1, 0, 0, o.material) };
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }

    /// At the end of a frame whose depth is read back: the depth to TransferRead (a derived
    /// barrier), where the frame loop's copy expects it.
    pub fn finish(&self, frame: &mut Frame) -> Result<()> {
        if self.depth_output {
            frame.sync(
                Pass::new(&format!("{}.depth-readback", self.name))
                    .image(&self.depth, Access::TransferRead),
            )?;
        }
        Ok(())
    }

    /// The depth buffer, when the frame loop reads it back.
    pub fn readback_depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }

    /// The images in attachment order.
    pub fn images(&self) -> [&Image; 3] {
        [&self.normal_depth, &self.albedo, &self.depth]
    }
}

/// (aspect·tan(fovy/2), tan(fovy/2)) of `camera` at `aspect`: the frustum ray's slopes
/// `eyeFromZ` of common/gbuffer-kit.glsl takes.
pub fn tan_half(camera: &Camera, aspect: f32) -> [f32; 2] {
    let t = (camera.fovy_degrees.to_radians() * 0.5).tan();
    [aspect * t, t]
}
