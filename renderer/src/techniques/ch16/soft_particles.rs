//! `soft-particles` (16.3, figs. 16.5–16.7): a particle system of textured billboards rising
//! through a scene, built either from four vertices a sprite (`billboard=quad`, the book's
//! variant A) or from one point a particle by a geometry shader (`billboard=gs`, variant B:
//! points in, a 6-vertex strip out). Big particles cut by the scene's surfaces show hard edges
//! (fig. 16.6, `soft=false`); soft particles fade where they near the scene by the book's
//! d = min(0.5, |d1 − d2|·0.3), alpha *= d·c.r, with d1 the scene's linear depth from a copy of
//! the depth buffer and d2 the fragment's (fig. 16.7, `soft=true`). The system is a pure
//! function of time ([`crate::effects::particles`]): the host writes the frame's particles into
//! the slot's vertex buffer, which the frame loop has waited for.
//!
//! The Vulkan code: as `layered-fog`, a scene pass storing depth, `vkCmdCopyImage` of its depth
//! aspect into a sampled texture, and a particle pass that loads the colour and binds the same
//! depth read-only (the depth test cuts hard particles; the copy feeds the soft fade), alpha
//! blended without depth writes; per-slot host-visible vertex buffers; one pipeline per
//! variant, the soft fade a specialization constant; a static index buffer of quads for the
//! 4-vertex variant, a point list for the geometry shader.
use super::overlay::DepthOverlay;
use crate::effects::particles::particle;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, MeshBuffers, Transform};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Blend, Buffer, BufferDesc, Feature, GraphicsPipelineDesc, Image, MemoryLocation, Pass,
    Pipeline, Sampler, VertexLayout,
};
use ash::vk;
use glam::{Mat3, Mat4, Vec3};

const BILLBOARDS: [&str; 2] = ["quad", "gs"];

/// One vertex of a sprite (or, for the geometry shader, the particle itself).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SpriteVertex {
    pos: [f32; 3],
    corner: [f32; 2],
    size: f32,
    color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ParticlePush {
    vp: [f32; 16],
    right: [f32; 4],
    up: [f32; 4],
}

/// The camera near the plume.
pub fn particles_camera() -> Camera {
    Camera {
        eye: Vec3::new(3.2, -3.6, 1.9),
        center: Vec3::new(0.0, 0.0, 1.0),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.1,
        far: 100.0,
    }
}

struct SoftParticles {
    passes: DepthOverlay,
    scene: (Pipeline, DescriptorSets),
    sprites: (Pipeline, DescriptorSets),
    objects: Vec<(MeshBuffers, Mat4)>,
    slots: Vec<Buffer>,
    quad_indices: Option<Buffer>,
    count: u32,
    spin: f32,
    camera: Camera,
    aspect: f32,
    texture: Texture,
    uploaded: bool,
    _samplers: [Sampler; 2],
    _uniforms: [Buffer; 2],
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "soft-particles";
    let ctx = setup.ctx;
    let p = setup.params;
    let gs = p.text("billboard") == "gs";
    if gs && !ctx.features().has(Feature::GeometryShader) {
        return Err(Error::Unsupported(
            "soft-particles: billboard=gs needs the geometryShader feature".into(),
        ));
    }
    let passes = DepthOverlay::new(setup, name, [0.3, 0.33, 0.4, 1.0])?;
    let camera = particles_camera();
    let light = camera.view() * glam::Vec4::new(-3.0, -5.0, 6.0, 1.0);
    let mut block = vec![light.x, light.y, light.z, 1.0];
    for c in [[0.45, 0.45, 0.42], [0.35, 0.5, 0.7], [0.7, 0.7, 0.65]] {
        block.extend_from_slice(&[c[0], c[1], c[2], 1.0]);
    }
    block.resize(4 + 8 * 4, 1.0);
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

    let layout = VertexLayout {
        stride: std::mem::size_of::<SpriteVertex>() as u32,
        attributes: vec![
            (0, vk::Format::R32G32B32_SFLOAT, 0),
            (1, vk::Format::R32G32_SFLOAT, 12),
            (2, vk::Format::R32_SFLOAT, 20),
            (3, vk::Format::R32G32B32A32_SFLOAT, 24),
        ],
    };
    let soft = u32::from(p.bool("soft"));
    let stages: &[&str] = if gs {
        &[
            "ch16/particle-point.vert",
            "ch16/particle.geom",
            "ch16/particle.frag",
        ]
    } else {
        &["ch16/particle-quad.vert", "ch16/particle.frag"]
    };
    let mut desc = GraphicsPipelineDesc::new(&format!("{name}.sprites"), stages)
        .vertex(layout)
        .cull(vk::CullModeFlags::NONE)
        .depth_test_only(vk::CompareOp::LESS)
        .blend(vec![Blend::Alpha])
        .specialize(0, soft);
    if gs {
        desc = desc.topology(vk::PrimitiveTopology::POINT_LIST);
    }
    let sprites = Pipeline::graphics(ctx, &desc, passes.overlay_pass.raw, 0)?;
    let texture = Texture::from_rgba8(
        ctx,
        &crate::texture::procedural::fire_sprite(128),
        false,
        &format!("{name}.sprite"),
    )?;
    let sampler = crate::techniques::kit::nearest_sampler(ctx, name)?;
    let linear = Sampler::new(
        ctx,
        crate::vk::SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.linear"),
    )?;
    let planes = uniform_buffer(
        ctx,
        &[camera.near, camera.far, 0.0, 0.0],
        &format!("{name}.planes"),
    )?;
    let sets = sprites
        .layout
        .allocate_sets(0, 1, &format!("{name}.sprites.set0"))?;
    let ds = sets.first()?;
    sprites.layout.write_image(
        ds,
        0,
        0,
        texture.image.view(),
        Some(&linear),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    sprites.layout.write_image(
        ds,
        0,
        1,
        passes.depth_copy.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    sprites.layout.write_buffer(ds, 0, 2, &planes)?;

    let count = p.int("count") as u32;
    let per = if gs { 1 } else { 4 };
    let bytes = u64::from(count * per) * std::mem::size_of::<SpriteVertex>() as u64;
    let slots = (0..setup.outputs.len().max(1))
        .map(|i| {
            Buffer::new(
                ctx,
                BufferDesc::new(bytes, vk::BufferUsageFlags::VERTEX_BUFFER)
                    .location(MemoryLocation::CpuToGpu),
                &format!("{name}.slot{i}.particles"),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let quad_indices = if gs {
        None
    } else {
        let idx: Vec<u32> = (0..count)
            .flat_map(|k| [0, 1, 2, 0, 2, 3].map(|j| 4 * k + j))
            .collect();
        Some(Buffer::with_data(
            ctx,
            bytemuck::cast_slice(&idx),
            vk::BufferUsageFlags::INDEX_BUFFER,
            &format!("{name}.quad-indices"),
        )?)
    };
    let objects = vec![
        (
            MeshBuffers::new(ctx, &Mesh::quad(), &format!("{name}.ground"))?,
            Mat4::from_scale(Vec3::new(6.0, 6.0, 1.0)),
        ),
        (
            MeshBuffers::new(
                ctx,
                &Mesh::cube(Vec3::ZERO, Vec3::new(0.9, 0.9, 1.1)),
                &format!("{name}.box"),
            )?,
            Mat4::from_translation(Vec3::new(0.15, 0.1, 0.0)),
        ),
        (
            MeshBuffers::new(
                ctx,
                &Mesh::cube(Vec3::ZERO, Vec3::new(3.0, 0.3, 2.6)),
                &format!("{name}.wall"),
            )?,
            Mat4::from_translation(Vec3::new(-1.5, 0.9, 0.0)),
        ),
    ];
    Ok(Box::new(SoftParticles {
        passes,
        scene: (scene, scene_sets),
        sprites: (sprites, sets),
        objects,
        slots,
        quad_indices,
        count,
        spin: p.f32("spin"),
        camera,
        aspect: setup.aspect(),
        texture,
        uploaded: false,
        _samplers: [sampler, linear],
        _uniforms: [scene_uniform, planes],
    }))
}

impl SoftParticles {
    /// The frame's particles, as the variant's vertices.
    fn vertices(&self, time: f32) -> Vec<SpriteVertex> {
        let per: &[[f32; 2]] = if self.quad_indices.is_some() {
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        } else {
            &[[0.0, 0.0]]
        };
        (0..self.count)
            .flat_map(|i| {
                let q = particle(i, self.count, f64::from(time));
                let v = SpriteVertex {
                    pos: q.pos.as_vec3().to_array(),
                    corner: [0.0, 0.0],
                    size: q.size as f32,
                    color: q.color.map(|c| c as f32),
                };
                per.iter().map(move |&corner| SpriteVertex { corner, ..v })
            })
            .collect()
    }
}

impl Technique for SoftParticles {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        if !self.uploaded {
            frame
                .tracker()
                .assume_image(&self.texture.image, Access::FragmentShaderRead);
            self.uploaded = true;
        }
        let slot = frame.slot;
        let missing = || Error::Parameter(format!("soft-particles: nothing for slot {slot}"));
        let vb = self.slots.get(slot).ok_or_else(missing)?;
        vb.write(0, bytemuck::cast_slice(&self.vertices(frame.time)))?;
        let d = frame.ctx.device();
        let view = frame.view(&self.camera);
        let proj = self.camera.projection_vulkan(self.aspect);
        self.passes.begin_scene(frame)?;
        self.scene.0.bind(frame.cmd, &self.scene.1.sets);
        for (i, (mesh, model)) in self.objects.iter().enumerate() {
            let mv = view * *model;
            self.scene
                .0
                .push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
            mesh.bind(d, frame.cmd);
            // SAFETY: inside the render pass; firstInstance picks the object's colour.
            unsafe { d.cmd_draw_indexed(frame.cmd, mesh.count, 1, 0, 0, i as u32) };
        }
        self.passes.copy_and_begin_overlay(
            frame,
            Pass::new("particles").image(&self.texture.image, Access::FragmentShaderRead),
        )?;
        let rot = Mat3::from_mat4(view).transpose();
        let push = ParticlePush {
            vp: (proj * view).to_cols_array(),
            right: (rot * Vec3::X).extend(frame.time).to_array(),
            up: (rot * Vec3::Y).extend(self.spin).to_array(),
        };
        self.sprites.0.bind(frame.cmd, &self.sprites.1.sets);
        self.sprites.0.push(frame.cmd, &push)?;
        // SAFETY: inside the render pass; the slot's buffer holds this frame's particles.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[vb.raw()], &[0]);
            match &self.quad_indices {
                Some(ib) => {
                    d.cmd_bind_index_buffer(frame.cmd, ib.raw(), 0, vk::IndexType::UINT32);
                    d.cmd_draw_indexed(frame.cmd, 6 * self.count, 1, 0, 0, 0);
                }
                None => d.cmd_draw(frame.cmd, self.count, 1, 0, 0),
            }
        }
        self.passes.end_overlay(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.passes.depth()
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "soft-particles",
    section: "16.3",
    description: "a particle system of billboards (4 vertices or a geometry shader) through a scene, hard or soft (the book's depth fade)",
    params: &[
        ParamSpec {
            name: "billboard",
            kind: ParamKind::Choice(&BILLBOARDS),
            default: "quad",
            help: "four vertices a sprite (variant A) or a point grown by a geometry shader (B)",
        },
        ParamSpec {
            name: "soft",
            kind: ParamKind::Bool,
            default: "true",
            help: "fade particles near the scene's surfaces (16.3's soft particles)",
        },
        ParamSpec {
            name: "count",
            kind: ParamKind::Int { min: 1, max: 100_000 },
            default: "160",
            help: "particles",
        },
        ParamSpec {
            name: "spin",
            kind: ParamKind::Float { min: -10.0, max: 10.0 },
            default: "0.3",
            help: "turn of the system about the vertical per second (the book's 1)",
        },
    ],
    msaa: Msaa::No("the depth buffer is copied into a single-sampled texture for the soft fade"),
    features: &[],
    create,
};
