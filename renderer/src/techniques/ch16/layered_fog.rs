//! `layered-fog` (16.2, figs. 16.3–16.4): fog filling the slab below the plane z = `height`,
//! over a scene of objects standing in it. The scene pass writes colour and depth; the depth is
//! copied into a texture; the fog pass draws the slab's top polygon with the depth test on (no
//! writes), and each fragment A finds the scene point B behind it in the copy, linearised by
//! (16.20), the distance through the fog by (16.1) (book erratum: its absolute value is
//! missing, [`crate::effects::fog::fog_distance`]) and its opacity by the book's linear law
//! or the exponential one its text names (`--set law=linear|exp`), blended over the scene.
//! `show=distance` writes the distance unblended, which a test checks against a CPU ray–slab
//! clip at every pixel.
//!
//! The Vulkan code: two render passes and a copy between them. The scene pass stores depth
//! and leaves it TRANSFER_SRC; `vkCmdCopyImage` copies its DEPTH aspect into a sampled D32 image;
//! the fog pass loads the output and the same depth as a read-only attachment (layout
//! DEPTH_STENCIL_READ_ONLY_OPTIMAL) for the test while sampling the copy. Every seam (depth
//! write → transfer read, transfer write → fragment read, the output's colour write → load) is
//! derived by the tracker; the law and the view are specialization constants.
use super::overlay::DepthOverlay;
use crate::error::Result;
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, MeshBuffers, Transform};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Blend, Buffer, GraphicsPipelineDesc, Image, Pass, Pipeline, Sampler, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

const LAWS: [&str; 2] = ["linear", "exp"];
const SHOWS: [&str; 2] = ["fog", "distance"];
/// The fog's colour.
pub const FOG_COLOR: [f32; 3] = [0.72, 0.74, 0.8];
/// Half the side of the ground and of the fog polygon.
const EXTENT: f32 = 12.0;

/// The camera: the book's zNear = 0.1 and zFar = 100, eye above the fog.
pub fn fog_camera() -> Camera {
    Camera {
        eye: Vec3::new(7.0, -7.0, 4.5),
        center: Vec3::new(0.0, 0.0, 0.3),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

/// A model matrix at a time.
type ModelAt = fn(f32) -> Mat4;

struct Object {
    mesh: MeshBuffers,
    model: ModelAt,
}

struct LayeredFog {
    passes: DepthOverlay,
    scene: (Pipeline, DescriptorSets),
    fog: (Pipeline, DescriptorSets),
    objects: Vec<Object>,
    polygon: MeshBuffers,
    height: f32,
    camera: Camera,
    aspect: f32,
    _sampler: Sampler,
    _uniforms: [Buffer; 2],
}

fn objects(ctx: &crate::vk::Context) -> Result<Vec<Object>> {
    let knot = Mesh::knot(1.0, 4.0, 120, 30);
    let list: [(Mesh, ModelAt); 5] = [
        (Mesh::quad(), |_| {
            Mat4::from_scale(Vec3::new(EXTENT, EXTENT, 1.0))
        }),
        (knot, |t| {
            Mat4::from_translation(Vec3::new(0.0, 0.0, 1.2))
                * Mat4::from_rotation_z(0.4 * t)
                * Mat4::from_scale(Vec3::splat(0.28))
        }),
        (
            Mesh::cube(Vec3::new(-0.5, -0.5, 0.0), Vec3::new(1.0, 1.0, 2.4)),
            |_| Mat4::from_translation(Vec3::new(3.0, 2.5, 0.0)),
        ),
        (Mesh::sphere(1.0, 48, 24), |_| {
            Mat4::from_translation(Vec3::new(-3.2, 1.8, 0.55))
        }),
        (
            Mesh::cube(Vec3::new(-0.6, -0.6, 0.0), Vec3::new(1.2, 1.2, 0.45)),
            |_| Mat4::from_translation(Vec3::new(2.0, -2.8, 0.0)),
        ),
    ];
    list.into_iter()
        .enumerate()
        .map(|(i, (m, model))| {
            Ok(Object {
                mesh: MeshBuffers::new(ctx, &m, &format!("layered-fog.object{i}"))?,
                model,
            })
        })
        .collect()
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "layered-fog";
    let ctx = setup.ctx;
    let p = setup.params;
    let passes = DepthOverlay::new(setup, name, [0.55, 0.6, 0.7, 1.0])?;
    let camera = fog_camera();
    let light = camera.view() * glam::Vec4::new(-4.0, -6.0, 9.0, 1.0);
    let mut block = vec![light.x, light.y, light.z, 1.0];
    for c in [
        [0.55, 0.5, 0.42],
        [0.85, 0.35, 0.2],
        [0.3, 0.55, 0.8],
        [0.9, 0.8, 0.3],
        [0.4, 0.75, 0.4],
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
    ] {
        block.extend_from_slice(&[c[0], c[1], c[2], 1.0]);
    }
    let scene_uniform = uniform_buffer(ctx, &block, &format!("{name}.scene-uniform"))?;
    let scene = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.scene"),
            &["ch16/fog-scene.vert", "ch16/fog-scene.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE)
        .depth(),
        passes.scene_pass.raw,
        0,
    )?;
    let scene_sets = scene
        .layout
        .allocate_sets(0, 1, &format!("{name}.scene.set0"))?;
    scene
        .layout
        .write_buffer(scene_sets.first()?, 0, 0, &scene_uniform)?;
    let law = LAWS.iter().position(|l| *l == p.text("law")).unwrap_or(0) as u32;
    let show = SHOWS.iter().position(|l| *l == p.text("show")).unwrap_or(0) as u32;
    let fog = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.fog"), &["ch16/fog.vert", "ch16/fog.frag"])
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::NONE)
            .depth_test_only(vk::CompareOp::LESS)
            .blend(vec![if show == 1 {
                Blend::Opaque
            } else {
                Blend::Alpha
            }])
            .specialize(0, law)
            .specialize(1, show),
        passes.overlay_pass.raw,
        0,
    )?;
    let fog_uniform = uniform_buffer(
        ctx,
        &[
            FOG_COLOR[0],
            FOG_COLOR[1],
            FOG_COLOR[2],
            1.0,
            p.f32("density"),
            camera.near,
            camera.far,
            0.0,
        ],
        &format!("{name}.fog-uniform"),
    )?;
    let sampler = crate::techniques::kit::nearest_sampler(ctx, name)?;
    let fog_sets = fog
        .layout
        .allocate_sets(0, 1, &format!("{name}.fog.set0"))?;
    fog.layout
        .write_buffer(fog_sets.first()?, 0, 0, &fog_uniform)?;
    fog.layout.write_image(
        fog_sets.first()?,
        0,
        1,
        passes.depth_copy.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    Ok(Box::new(LayeredFog {
        passes,
        scene: (scene, scene_sets),
        fog: (fog, fog_sets),
        objects: objects(ctx)?,
        polygon: MeshBuffers::new(ctx, &Mesh::quad(), &format!("{name}.polygon"))?,
        height: p.f32("height"),
        camera,
        aspect: setup.aspect(),
        _sampler: sampler,
        _uniforms: [scene_uniform, fog_uniform],
    }))
}

impl LayeredFog {
    fn transform(&self, model: Mat4) -> Transform {
        let mv = self.camera.view() * model;
        Transform {
            mvp: self.camera.projection_vulkan(self.aspect) * mv,
            mv,
        }
    }
}

impl Technique for LayeredFog {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        self.passes.begin_scene(frame)?;
        self.scene.0.bind(frame.cmd, &self.scene.1.sets);
        for (i, o) in self.objects.iter().enumerate() {
            self.scene
                .0
                .push(frame.cmd, &self.transform((o.model)(frame.time)))?;
            o.mesh.bind(d, frame.cmd);
            // firstInstance = the object's index: its colour in the uniform block.
            // SAFETY: inside the render pass with the scene pipeline and this mesh bound.
            unsafe { d.cmd_draw_indexed(frame.cmd, o.mesh.count, 1, 0, 0, i as u32) };
        }
        self.passes
            .copy_and_begin_overlay(frame, Pass::new("fog"))?;
        self.fog.0.bind(frame.cmd, &self.fog.1.sets);
        let polygon = Mat4::from_translation(Vec3::new(0.0, 0.0, self.height))
            * Mat4::from_scale(Vec3::new(EXTENT, EXTENT, 1.0));
        self.fog.0.push(frame.cmd, &self.transform(polygon))?;
        self.polygon.bind(d, frame.cmd);
        self.polygon.draw(d, frame.cmd);
        self.passes.end_overlay(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.passes.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "layered-fog",
    section: "16.2",
    description: "fog in the slab below a plane: depth copied to a texture, the slab's polygon drawn over the scene with (16.1) distances, linear or exponential law",
    params: &[
        ParamSpec {
            name: "law",
            kind: ParamKind::Choice(&LAWS),
            default: "linear",
            help: "the book's code (alpha = distance * density) or the exponential law of its text",
        },
        ParamSpec {
            name: "density",
            kind: ParamKind::Float { min: 0.0, max: 10.0 },
            default: "0.25",
            help: "fog density (per world unit)",
        },
        ParamSpec {
            name: "height",
            kind: ParamKind::Float { min: 0.0, max: 4.0 },
            default: "0.8",
            help: "height of the fog's top plane",
        },
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "fog",
            help: "the fogged scene, or (distance, alpha, B_z) unblended where the fog polygon is",
        },
    ],
    msaa: Msaa::No("the depth buffer is copied into a single-sampled texture for the fog pass"),
    features: &[],
    create,
};
