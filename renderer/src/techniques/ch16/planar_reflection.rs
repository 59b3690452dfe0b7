//! `planar-reflection` (16.1, figs. 16.1–16.2): a hexagonal mirror in the floor under the
//! knot and two bodies. `mode=stencil`, the book's first method, in one render pass: the mirror
//! polygon marks the stencil (colour and depth writes off, ALWAYS with reference 0, increment
//! on depth pass); the scene is drawn with the reflected camera view·R (R the reflection in the
//! plane, [`crate::effects::mirror::reflection`], the light reflected too) where the stencil
//! EQUALs 1 (writes off, all ops KEEP); then, with the camera restored, the mirror's tint is
//! blended over it, the floor drawn where the stencil is not 1 and the scene itself. Book
//! erratum: its second step calls `glStencilTest` where `glStencilOp` is meant.
//! `mode=ripple`, the water variant: the reflected scene renders into a texture in a render
//! pass of its own, and the mirror polygon maps it projectively by mirrorMat =
//! T(0.5)·S(0.5)·Proj·MV of the reflected camera, perturbed by a 3D noise texture moving with
//! time.
//!
//! The Vulkan code: a D32_S8 (or D24_S8) attachment whose stencil aspect is cleared with the
//! depth; pipelines differing only in their stencil state, depth writes and colour write mask
//! (the mark pipeline writes no colour); the reflection's pipeline keeps the same winding as
//! the scene's (culling is off: R flips every triangle). In `ripple` mode the reflection
//! texture's seam, colour write → fragment sampled read, is derived by the tracker.
use crate::effects::mirror::reflection;
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{depth_image, uniform_buffer, MeshBuffers, Transform, DEPTH_FORMAT};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Blend, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::{DVec3, Mat4, Vec3, Vec4};

const MODES: [&str; 2] = ["stencil", "ripple"];
/// The mirror's radius and height (just above the floor z = 0).
pub const MIRROR: (f32, f32) = (2.6, 0.002);

/// A model matrix at a time.
type ModelAt = fn(f32) -> Mat4;

/// The camera: eye above the floor, looking down at the mirror.
pub fn mirror_camera() -> Camera {
    Camera {
        eye: Vec3::new(6.0, -6.5, 4.2),
        center: Vec3::new(0.0, 0.0, 0.7),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

/// The hexagonal mirror polygon in z = MIRROR.1 (a triangle fan from its centre).
fn hexagon() -> Mesh {
    let v = |x: f32, y: f32| Vertex {
        pos: [x, y, MIRROR.1],
        tex: [0.0, 0.0],
        normal: [0.0, 0.0, 1.0],
        tangent: [1.0, 0.0, 0.0],
        binormal: [0.0, 1.0, 0.0],
    };
    let mut vertices = vec![v(0.0, 0.0)];
    for k in 0..6 {
        let a = std::f32::consts::TAU * k as f32 / 6.0;
        vertices.push(v(MIRROR.0 * a.cos(), MIRROR.0 * a.sin()));
    }
    let indices = (0..6u32)
        .flat_map(|k| [0, 1 + k, 1 + (k + 1) % 6])
        .collect();
    Mesh {
        name: "mirror".into(),
        vertices,
        indices,
    }
}

fn stencil(
    compare: vk::CompareOp,
    pass: vk::StencilOp,
    reference: u32,
    write: u32,
) -> vk::StencilOpState {
    vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: pass,
        depth_fail_op: vk::StencilOp::KEEP,
        compare_op: compare,
        compare_mask: 0xff,
        write_mask: write,
        reference,
    }
}

struct Ripple {
    pass: RenderPass,
    fb: Framebuffer,
    image: Image,
    depth: Image,
    noise: Texture,
}

struct PlanarReflection {
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    depth: Image,
    objects: Vec<(MeshBuffers, ModelAt)>,
    ground: MeshBuffers,
    mirror: MeshBuffers,
    /// scene, floor (stencil ≠ 1), reflected (stencil = 1), mark, mirror tint or ripple; and
    /// in ripple mode the reflection into its texture.
    pipelines: Vec<Pipeline>,
    reflected_offscreen: Option<Pipeline>,
    sets: [DescriptorSets; 3],
    ripple: Option<Ripple>,
    camera: Camera,
    aspect: f32,
    _sampler: Sampler,
    _uniforms: [Buffer; 2],
    mirror_uniforms: Vec<Buffer>,
    noise_assumed: bool,
}

/// The mirror's tint (rgb, alpha) and, second, the time of the ripples.
const MIRROR_TINT: [f32; 8] = [0.12, 0.14, 0.18, 0.35, 0.0, 0.0, 0.0, 0.0];

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "planar-reflection";
    let ctx = setup.ctx;
    let ripple_mode = setup.params.text("mode") == "ripple";
    let ds_format = super::depth_stencil_format(setup, "planar-reflection")?;
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            name,
            vec![
                setup.output_attachment([0.55, 0.62, 0.72, 1.0]),
                Attachment::depth("depth-stencil", ds_format)
                    .stencil(
                        vk::AttachmentLoadOp::CLEAR,
                        vk::AttachmentStoreOp::DONT_CARE,
                    )
                    .before(Access::DepthAttachmentWrite),
            ],
        ),
    )?;
    let depth = Image::new(
        ctx,
        ImageDesc::new_2d(
            setup.extent.width,
            setup.extent.height,
            ds_format,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
        ),
        &format!("{name}.depth-stencil"),
    )?;
    let framebuffers = setup
        .outputs
        .iter()
        .enumerate()
        .map(|(i, o)| {
            render_pass.framebuffer(
                &[o.view(), depth.view()],
                setup.extent,
                &format!("{name}.fb{i}"),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let camera = mirror_camera();
    let r = reflection(DVec3::Z, f64::from(MIRROR.1)).as_mat4();
    let light_world = Vec4::new(-3.0, -4.0, 7.0, 1.0);
    let block = |light: Vec4| {
        let mut b = vec![light.x, light.y, light.z, 1.0];
        for c in [
            [0.55, 0.5, 0.42],
            [0.85, 0.35, 0.2],
            [0.3, 0.55, 0.8],
            [0.9, 0.8, 0.3],
            [1.0; 3],
            [1.0; 3],
            [1.0; 3],
            [1.0; 3],
        ] {
            b.extend_from_slice(&[c[0], c[1], c[2], 1.0]);
        }
        b
    };
    let scene_uniform = uniform_buffer(
        ctx,
        &block(camera.view() * light_world),
        &format!("{name}.scene"),
    )?;
    // The reflected scene is lit by the reflected light, in the reflected camera's eye space.
    let mirrored_uniform = uniform_buffer(
        ctx,
        &block(camera.view() * r * light_world),
        &format!("{name}.mirrored"),
    )?;
    // One per frame slot: the host writes the time into the slot's block (the frame loop has
    // waited for the slot's previous frame).
    let mirror_uniforms = (0..setup.outputs.len().max(1))
        .map(|i| uniform_buffer(ctx, &MIRROR_TINT, &format!("{name}.mirror.slot{i}")))
        .collect::<Result<Vec<_>>>()?;

    let scene_desc = |label: &str| {
        GraphicsPipelineDesc::new(
            &format!("{name}.{label}"),
            &["ch16/fog-scene.vert", "ch16/fog-scene.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE)
        .depth()
    };
    let keep = vk::StencilOp::KEEP;
    let not_mirror = stencil(vk::CompareOp::NOT_EQUAL, keep, 1, 0);
    let in_mirror = stencil(vk::CompareOp::EQUAL, keep, 1, 0);
    // Step 1 of the book: ALWAYS, reference 0, increment where the depth test passes.
    let mark = stencil(
        vk::CompareOp::ALWAYS,
        vk::StencilOp::INCREMENT_AND_CLAMP,
        0,
        0xff,
    );
    let rp = render_pass.raw;
    let mut pipelines = vec![
        Pipeline::graphics(ctx, &scene_desc("scene"), rp, 0)?,
        Pipeline::graphics(
            ctx,
            &scene_desc("floor").stencil(not_mirror, not_mirror),
            rp,
            0,
        )?,
        Pipeline::graphics(
            ctx,
            &scene_desc("reflected").stencil(in_mirror, in_mirror),
            rp,
            0,
        )?,
        Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.mark"),
                &["ch16/mirror.vert", "ch16/mirror-tint.frag"],
            )
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::NONE)
            .depth_test_only(vk::CompareOp::LESS)
            .blend(vec![Blend::NoColor])
            .stencil(mark, mark),
            rp,
            0,
        )?,
    ];
    let mirror_frag = if ripple_mode {
        "ch16/mirror.frag"
    } else {
        "ch16/mirror-tint.frag"
    };
    let mirror_desc = GraphicsPipelineDesc::new(
        &format!("{name}.mirror"),
        &["ch16/mirror.vert", mirror_frag],
    )
    .vertex(VertexLayout::mesh())
    .cull(vk::CullModeFlags::NONE)
    .depth();
    pipelines.push(Pipeline::graphics(
        ctx,
        &if ripple_mode {
            mirror_desc
        } else {
            mirror_desc.blend(vec![Blend::Alpha])
        },
        rp,
        0,
    )?);

    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )?;
    let (ripple, reflected_offscreen) = if ripple_mode {
        let image = Image::new(
            ctx,
            ImageDesc::new_2d(
                setup.extent.width,
                setup.extent.height,
                vk::Format::R8G8B8A8_SRGB,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
            ),
            &format!("{name}.reflection"),
        )?;
        let rdepth = depth_image(setup, &format!("{name}.reflection"))?;
        let pass = RenderPass::new(
            ctx,
            RenderPassDesc::single(
                &format!("{name}.reflection"),
                vec![
                    Attachment::color(
                        "reflection",
                        vk::Format::R8G8B8A8_SRGB,
                        [0.55, 0.62, 0.72, 1.0],
                    )
                    .before(Access::FragmentShaderRead)
                    .after(Access::FragmentShaderRead),
                    Attachment::depth("depth", DEPTH_FORMAT).before(Access::DepthAttachmentWrite),
                ],
            ),
        )?;
        let fb = pass.framebuffer(
            &[image.view(), rdepth.view()],
            setup.extent,
            &format!("{name}.reflection-fb"),
        )?;
        let noise = Texture::from_texels(
            ctx,
            ImageDesc::new_3d(
                32,
                32,
                32,
                vk::Format::R8G8B8A8_UNORM,
                vk::ImageUsageFlags::SAMPLED,
            ),
            &crate::texture::procedural::noise_volume(32, 3),
            &format!("{name}.noise"),
        )?;
        let p = Pipeline::graphics(ctx, &scene_desc("reflection"), pass.raw, 0)?;
        (
            Some(Ripple {
                pass,
                fb,
                image,
                depth: rdepth,
                noise,
            }),
            Some(p),
        )
    } else {
        (None, None)
    };
    let scene_sets = pipelines[0]
        .layout
        .allocate_sets(0, 1, &format!("{name}.scene.set0"))?;
    pipelines[0]
        .layout
        .write_buffer(scene_sets.first()?, 0, 0, &scene_uniform)?;
    let mirrored_sets =
        pipelines[2]
            .layout
            .allocate_sets(0, 1, &format!("{name}.mirrored.set0"))?;
    pipelines[2]
        .layout
        .write_buffer(mirrored_sets.first()?, 0, 0, &mirrored_uniform)?;
    let mirror_sets = pipelines[4].layout.allocate_sets(
        0,
        mirror_uniforms.len() as u32,
        &format!("{name}.mirror.set0"),
    )?;
    for (&ds, u) in mirror_sets.sets.iter().zip(&mirror_uniforms) {
        pipelines[4].layout.write_buffer(ds, 0, 0, u)?;
        if let Some(rip) = &ripple {
            for (binding, view) in [(1, rip.image.view()), (2, rip.noise.image.view())] {
                pipelines[4].layout.write_image(
                    ds,
                    0,
                    binding,
                    view,
                    Some(&sampler),
                    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                )?;
            }
        }
    }
    let list: [(Mesh, ModelAt); 3] = [
        (Mesh::knot(1.0, 4.0, 120, 30), |t| {
            Mat4::from_translation(Vec3::new(0.3, -0.6, 1.25))
                * Mat4::from_rotation_z(0.4 * t)
                * Mat4::from_rotation_x(0.6)
                * Mat4::from_scale(Vec3::splat(0.22))
        }),
        (
            Mesh::cube(Vec3::new(-0.5, -0.5, 0.0), Vec3::new(1.0, 1.0, 1.8)),
            |_| Mat4::from_translation(Vec3::new(2.2, 2.4, 0.0)),
        ),
        (Mesh::sphere(0.7, 48, 24), |_| {
            Mat4::from_translation(Vec3::new(-1.3, 1.1, 0.75))
        }),
    ];
    let objects = list
        .into_iter()
        .enumerate()
        .map(|(i, (m, f))| Ok((MeshBuffers::new(ctx, &m, &format!("{name}.object{i}"))?, f)))
        .collect::<Result<Vec<_>>>()?;
    let ground = Mesh::quad();
    Ok(Box::new(PlanarReflection {
        render_pass,
        framebuffers,
        depth,
        objects,
        ground: MeshBuffers::new(ctx, &ground, &format!("{name}.floor"))?,
        mirror: MeshBuffers::new(ctx, &hexagon(), &format!("{name}.mirror"))?,
        pipelines,
        reflected_offscreen,
        sets: [scene_sets, mirrored_sets, mirror_sets],
        ripple,
        camera,
        aspect: setup.aspect(),
        _sampler: sampler,
        _uniforms: [scene_uniform, mirrored_uniform],
        mirror_uniforms,
        noise_assumed: false,
    }))
}

impl PlanarReflection {
    /// The objects (index i + 1 for their colours: 0 is the floor) under `view`.
    fn draw_objects(&self, frame: &Frame, pipeline: &Pipeline, view: Mat4) -> Result<()> {
        let d = frame.ctx.device();
        let proj = self.camera.projection_vulkan(self.aspect);
        for (i, (mesh, model)) in self.objects.iter().enumerate() {
            let mv = view * model(frame.time);
            pipeline.push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
            mesh.bind(d, frame.cmd);
            // SAFETY: inside the render pass with `pipeline` and this mesh bound.
            unsafe { d.cmd_draw_indexed(frame.cmd, mesh.count, 1, 0, 0, i as u32 + 1) };
        }
        Ok(())
    }

    /// The camera's view (with the viewer's mouse) through the mirror: the mirror turns with
    /// the scene, so the reflection about it is view · R · Refl · R⁻¹ applied to the turned
    /// scene, i.e. view · Refl.
    fn reflected_view(&self, view: Mat4) -> Mat4 {
        view * reflection(DVec3::Z, f64::from(MIRROR.1)).as_mat4()
    }

    fn draw_mirror(&self, frame: &Frame, pipeline: &Pipeline) -> Result<()> {
        let d = frame.ctx.device();
        let proj = self.camera.projection_vulkan(self.aspect);
        let bias =
            Mat4::from_translation(Vec3::new(0.5, 0.5, 0.5)) * Mat4::from_scale(Vec3::splat(0.5));
        // The book's mirrorMat: T(0.5) S(0.5) Proj MV of the reflected camera.
        let view = frame.view(&self.camera);
        let mirror_mat = bias * proj * self.reflected_view(view);
        pipeline.push(
            frame.cmd,
            &Transform {
                mvp: proj * view,
                mv: mirror_mat,
            },
        )?;
        self.mirror.bind(d, frame.cmd);
        self.mirror.draw(d, frame.cmd);
        Ok(())
    }
}

impl Technique for PlanarReflection {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let view = frame.view(&self.camera);
        let proj = self.camera.projection_vulkan(self.aspect);
        let mut tint = MIRROR_TINT;
        tint[4] = frame.time;
        if let Some(u) = self.mirror_uniforms.get(frame.slot) {
            u.write(0, bytemuck::cast_slice(&tint))?;
        }
        if let (false, Some(rip)) = (self.noise_assumed, &self.ripple) {
            frame
                .tracker()
                .assume_image(&rip.noise.image, Access::FragmentShaderRead);
            self.noise_assumed = true;
        }
        if let (Some(rip), Some(p)) = (&self.ripple, &self.reflected_offscreen) {
            frame
                .begin(Pass::new("reflection").render_pass(&rip.pass, &[&rip.image, &rip.depth]))?;
            rip.pass.begin(frame.cmd, &rip.fb);
            p.bind(frame.cmd, &self.sets[1].sets);
            self.draw_objects(frame, p, self.reflected_view(view))?;
            rip.pass.end(frame.cmd);
            frame.end_pass();
        }
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "planar-reflection: no framebuffer for slot {}",
                frame.slot
            ))
        })?;
        let output = frame.output;
        let mut pass = Pass::new("shade");
        if let Some(rip) = &self.ripple {
            pass = pass.image(&rip.image, Access::FragmentShaderRead);
        }
        frame.begin(pass.render_pass(&self.render_pass, &[output, &self.depth]))?;
        self.render_pass.begin(frame.cmd, fb);
        let [scene, floor, reflected, mark, mirror] = [0, 1, 2, 3, 4].map(|i| &self.pipelines[i]);
        if self.ripple.is_none() {
            // 1. The mirror into the stencil; 2. the reflected scene where it is 1.
            mark.bind(frame.cmd, &self.sets[2].sets[..1]);
            self.draw_mirror(frame, mark)?;
            reflected.bind(frame.cmd, &self.sets[1].sets);
            self.draw_objects(frame, reflected, self.reflected_view(view))?;
        }
        // 3. The camera restored: the mirror (tinted, or the rippled reflection), the floor
        // around it, the scene.
        let slot_set = *self.sets[2].sets.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "planar-reflection: no mirror set for slot {}",
                frame.slot
            ))
        })?;
        mirror.bind(frame.cmd, &[slot_set]);
        self.draw_mirror(frame, mirror)?;
        floor.bind(frame.cmd, &self.sets[0].sets);
        let floor_mv = view * Mat4::from_scale(Vec3::new(10.0, 10.0, 1.0));
        floor.push(
            frame.cmd,
            &Transform {
                mvp: proj * floor_mv,
                mv: floor_mv,
            },
        )?;
        self.ground.bind(d, frame.cmd);
        // SAFETY: inside the render pass; the floor is object 0.
        unsafe { d.cmd_draw_indexed(frame.cmd, self.ground.count, 1, 0, 0, 0) };
        scene.bind(frame.cmd, &self.sets[0].sets);
        self.draw_objects(frame, scene, view)?;
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "planar-reflection",
    section: "16.1",
    description: "a polygonal mirror: the reflected camera clipped by the stencil (the book's two steps), or rendered to a texture and projected with noise ripples",
    params: &[ParamSpec {
        name: "mode",
        kind: ParamKind::Choice(&MODES),
        default: "stencil",
        help: "the stencil-clipped mirror, or the rippled reflection by render-to-texture",
    }],
    msaa: Msaa::No("one depth/stencil attachment carries the mirror's mask"),
    features: &[],
    create,
};
