//! `ambient-cubes` (16.15): a `grid`³ lattice of ambient cubes over the corner room, updated
//! from the scene every frame and looked up per pixel. The update is the book's: render the
//! objects around each cube into a small buffer — here the six `size`² faces of a cube map from
//! the cube's centre, the scene lit by the directional light with the kit's PCF shadow — and
//! downsample it to 1×1 per face: a compute pass takes each face colour as the cosine-weighted
//! hemisphere integral (1/π)∫L(ω)(ω·axis)dω over all six faces' texels (their exact solid
//! angles), the meaning of 13.16's ambient cube ([`crate::lighting::env::AmbientCube`]), so a
//! constant radiance gives itself. The lookup blends a cube's six colours by the squared
//! normal components, from the nearest cube (`lookup=nearest`) or trilinearly from the 8
//! around the point (the book's "one or several closest"); it stands in for the ambient term
//! over the G-buffer's PCF-shadowed direct light. Time turns the knot, and the cubes follow.
//!
//! The Vulkan code: a depth-only shadow map; one RGBA32F 2D-array image holding every cube's
//! faces (layer = cube·6 + face), rendered by one render pass per layer through a view of
//! that layer (a mirrored view matrix per face: cube maps are left-handed, so no culling),
//! the tracker declaring the array a colour-attachment write once and the render passes'
//! external dependencies ordering the shared depth buffer between them; a compute dispatch
//! of (cubes, 6) workgroups reading the array and writing the face colours into a storage
//! buffer (compute write → fragment read at the composite: a derived barrier); `verify=on`
//! copies the radiance array to the host (`vkCmdCopyImageToBuffer`) so a test can project it
//! on the CPU.
use crate::error::{Error, Result};
use crate::lighting::env::{face_st_to_dir, CubeFace};
use crate::math::projection;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::gbuffer::{
    corner_camera, corner_scene, material_block, tan_half, GBuffer, GReads, SceneObject,
    CORNER_MATERIALS,
};
use crate::techniques::kit::shadow::{LightView, ShadowDesc, ShadowMap};
use crate::techniques::kit::{nearest_sampler, uniform_buffer, OutputPass, Transform};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Buffer, BufferDesc, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc,
    MemoryLocation, Pass, Pipeline, RenderPass, RenderPassDesc, Sampler, VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

pub const RADIANCE_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
/// The grid's first and last cube centres (world).
pub const GRID_LO: Vec3 = Vec3::new(-2.25, 0.5, -2.25);
pub const GRID_HI: Vec3 = Vec3::new(2.25, 2.5, 2.25);
/// The sky's radiance through the room's open sides, and the sky ambient on surfaces.
pub const SKY: [f32; 3] = [0.5, 0.55, 0.65];
const SKY_AMBIENT: f32 = 0.05;
/// The light's irradiance on a surface facing it.
pub const LIGHT_E: f32 = 1.0;
const SHADOW_MAP: u32 = 512;

const SHOWS: [&str; 3] = ["image", "ambient", "direct"];
const LOOKUPS: [&str; 2] = ["nearest", "trilinear"];

/// The cube centres, x fastest then y then z (index ((z·g) + y)·g + x).
pub fn cube_centres(grid: u32) -> Vec<Vec3> {
    let step = (GRID_HI - GRID_LO) / (grid.max(2) - 1) as f32;
    let mut out = Vec::new();
    for z in 0..grid {
        for y in 0..grid {
            for x in 0..grid {
                out.push(GRID_LO + step * Vec3::new(x as f32, y as f32, z as f32));
            }
        }
    }
    out
}

/// The directional light, as `rsm`'s.
pub fn cubes_light() -> Result<LightView> {
    super::rsm::rsm_light()
}

/// The view matrix that renders face `face` of a cube map at `centre` so that window texel
/// (i, j) sees [`crate::lighting::env::texel_dir`]`(face, i, j)` through a 90° Vulkan
/// perspective: eye (u, −v, −1) ↦ world du·u + dv·v + axis, with du, dv the face table's
/// derivatives — a reflection for three faces (cube maps are left-handed).
pub fn face_view(face: CubeFace, centre: Vec3) -> Mat4 {
    let base = face_st_to_dir(face, 0.5, 0.5);
    let du = (face_st_to_dir(face, 1.0, 0.5) - base).as_vec3();
    let dv = (face_st_to_dir(face, 0.5, 1.0) - base).as_vec3();
    let r = glam::Mat3::from_cols(du, -dv, -base.as_vec3());
    Mat4::from_mat3(r.transpose()) * Mat4::from_translation(-centre)
}

/// The View block of ch16/ambient-cubes.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewBlock {
    inv_view: [f32; 16],
    light_view_proj: [f32; 16],
    frustum: [f32; 4],
    to_light: [f32; 4],
    grid_lo: [f32; 4],
    grid_step: [f32; 4],
    shadow: [f32; 4],
}

struct AmbientCubes {
    shadow: ShadowMap,
    objects: Vec<SceneObject>,
    centres: Vec<Vec3>,
    radiance: Image,
    /// The faces' shared depth buffer (owned here: the framebuffers use its view).
    _cube_depth: Image,
    cube_pass: RenderPass,
    cube_fbs: Vec<Framebuffer>,
    cube_pipeline: Pipeline,
    cube_sets: DescriptorSets,
    cube_proj: Mat4,
    project: (Pipeline, DescriptorSets),
    faces: Buffer,
    host_radiance: Option<Buffer>,
    size: u32,
    gbuffer: GBuffer,
    composite: OutputPass,
    light: LightView,
    camera: Camera,
    aspect: f32,
    _buffers: [Buffer; 3],
    _sampler: Sampler,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "ambient-cubes";
    let ctx = setup.ctx;
    let p = setup.params;
    let grid = match p.int("grid") {
        2 => 2u32,
        3 => 3,
        n => {
            return Err(Error::Parameter(format!(
                "{name}: grid must be 2 or 3, not {n}"
            )))
        }
    };
    let size = u32::try_from(p.int("size"))
        .ok()
        .filter(|s| (2..=64).contains(s))
        .ok_or_else(|| Error::Parameter(format!("{name}: size must be 2..=64")))?;
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let lookup = LOOKUPS
        .iter()
        .position(|s| *s == p.text("lookup"))
        .unwrap_or(1) as u32;
    let verify = p.text("verify") == "on";
    let centres = cube_centres(grid);
    let layers = centres.len() as u32 * 6;
    let camera = corner_camera();
    let aspect = setup.aspect();
    let light = cubes_light()?;

    // --- The light's depth-only shadow map, sampled by the cube faces and the composite.
    let shadow = ShadowMap::new(
        setup,
        &ShadowDesc {
            name: &format!("{name}.shadow"),
            size: SHADOW_MAP,
            vert: "common/rsm.vert",
            frag: "common/shadow.frag",
            color_formats: &[],
            read_as: Access::FragmentShaderRead,
            depth_read_as: Access::FragmentShaderRead,
        },
    )?;
    let shadow_params = [0.002, 1.0, 1.5 * light.texel_area(SHADOW_MAP).sqrt(), 0.0];

    // --- The cubes' faces: one RGBA32F array layer each, rendered one render pass a layer.
    let mut usage = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
    if verify {
        usage |= vk::ImageUsageFlags::TRANSFER_SRC;
    }
    let radiance = Image::new(
        ctx,
        ImageDesc::new_2d_array(size, size, layers, RADIANCE_FORMAT, usage),
        &format!("{name}.radiance"),
    )?;
    let cube_depth = Image::new(
        ctx,
        ImageDesc::new_2d(
            size,
            size,
            vk::Format::D32_SFLOAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
        ),
        &format!("{name}.cube-depth"),
    )?;
    let cube_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.cube"),
            vec![
                Attachment::color("face", RADIANCE_FORMAT, [SKY[0], SKY[1], SKY[2], 1.0])
                    .before(Access::ColorAttachmentWrite),
                // Every layer's pass clears it; the external dependency orders the previous
                // pass's depth writes before this one's.
                Attachment::depth("depth", vk::Format::D32_SFLOAT)
                    .before(Access::DepthAttachmentWrite),
            ],
        ),
    )?;
    let extent = vk::Extent2D {
        width: size,
        height: size,
    };
    let cube_fbs = (0..layers)
        .map(|l| {
            let view = radiance.layer_view(0, l)?;
            cube_pass.framebuffer(
                &[view, cube_depth.view()],
                extent,
                &format!("{name}.cube.fb{l}"),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let cube_pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.cube"),
            &["common/gbuffer.vert", "ch16/ambient-radiance.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::NONE)
        .depth(),
        cube_pass.raw,
        0,
    )?;
    let materials = uniform_buffer(
        ctx,
        &material_block(&CORNER_MATERIALS),
        &format!("{name}.materials"),
    )?;
    let t = light.to_light;
    let mut light_block = light.view_proj().to_cols_array().to_vec();
    light_block.extend_from_slice(&[t.x, t.y, t.z, LIGHT_E]);
    light_block.extend_from_slice(&[SKY_AMBIENT, SKY_AMBIENT, SKY_AMBIENT, 0.0]);
    light_block.extend_from_slice(&shadow_params);
    let light_uniform = uniform_buffer(ctx, &light_block, &format!("{name}.light"))?;
    let sampler = nearest_sampler(ctx, name)?;
    let cube_sets = cube_pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.cube.set0"))?;
    cube_pipeline
        .layout
        .write_buffer(cube_sets.first()?, 0, 0, &materials)?;
    cube_pipeline.layout.write_image(
        cube_sets.first()?,
        0,
        1,
        shadow.depth.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    cube_pipeline
        .layout
        .write_buffer(cube_sets.first()?, 0, 2, &light_uniform)?;
    let cube_proj = projection::vulkan::perspective(std::f32::consts::FRAC_PI_2, 1.0, 0.05, 30.0)
        .ok_or_else(|| Error::Parameter(format!("{name}: bad cube projection")))?;

    // --- The projection to six colours a cube: host-visible for `results`.
    let faces = Buffer::new(
        ctx,
        BufferDesc::new(u64::from(layers) * 16, vk::BufferUsageFlags::STORAGE_BUFFER)
            .location(MemoryLocation::GpuToCpu),
        &format!("{name}.faces"),
    )?;
    let project = Pipeline::compute(ctx, &format!("{name}.project"), "ch16/ambient-project.comp")?;
    let project_sets = project
        .layout
        .allocate_sets(0, 1, &format!("{name}.project.set0"))?;
    project.layout.write_image(
        project_sets.first()?,
        0,
        0,
        radiance.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    project
        .layout
        .write_buffer(project_sets.first()?, 0, 1, &faces)?;
    let host_radiance = verify
        .then(|| {
            Buffer::new(
                ctx,
                BufferDesc::new(
                    u64::from(size * size * layers) * 16,
                    vk::BufferUsageFlags::TRANSFER_DST,
                )
                .location(MemoryLocation::GpuToCpu),
                &format!("{name}.radiance.host"),
            )
        })
        .transpose()?;

    // --- The camera's G-buffer and the composite.
    let gbuffer = GBuffer::new(
        setup,
        name,
        &CORNER_MATERIALS,
        GReads {
            color: Access::FragmentShaderRead,
            depth: Access::DepthAttachmentWrite,
        },
    )?;
    let composite = OutputPass::new_specialized(
        setup,
        &format!("{name}.composite"),
        "ch16/ambient-cubes.frag",
        &[&gbuffer.normal_depth, &gbuffer.albedo, &shadow.depth],
        &[(0, show), (1, lookup)],
    )?;
    composite.bind_buffer(3, &faces)?;
    let th = tan_half(&camera, aspect);
    let step = (GRID_HI - GRID_LO) / (grid - 1) as f32;
    let view_block = ViewBlock {
        inv_view: camera.view().inverse().to_cols_array(),
        light_view_proj: light.view_proj().to_cols_array(),
        frustum: [
            th[0],
            th[1],
            setup.extent.width as f32,
            setup.extent.height as f32,
        ],
        to_light: [t.x, t.y, t.z, LIGHT_E],
        grid_lo: [GRID_LO.x, GRID_LO.y, GRID_LO.z, p.f32("strength")],
        grid_step: [step.x, step.y, step.z, grid as f32],
        shadow: shadow_params,
    };
    let view = Buffer::with_data(
        ctx,
        bytemuck::bytes_of(&view_block),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.view"),
    )?;
    composite.bind_buffer(4, &view)?;
    Ok(Box::new(AmbientCubes {
        shadow,
        objects: corner_scene(ctx, name)?,
        centres,
        radiance,
        _cube_depth: cube_depth,
        cube_pass,
        cube_fbs,
        cube_pipeline,
        cube_sets,
        cube_proj,
        project: (project, project_sets),
        faces,
        host_radiance,
        size,
        gbuffer,
        composite,
        light,
        camera,
        aspect,
        _buffers: [materials, light_uniform, view],
        _sampler: sampler,
    }))
}

impl Technique for AmbientCubes {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        self.shadow
            .record(frame, "shadow", &self.objects, &self.light)?;

        // The update's render: every face of every cube, one render pass per layer.
        frame.begin(
            Pass::new("cube-faces")
                .image(&self.radiance, Access::ColorAttachmentWrite)
                .image(&self.shadow.depth, Access::FragmentShaderRead),
        )?;
        for (c, centre) in self.centres.iter().enumerate() {
            for face in CubeFace::ALL {
                let layer = c * 6 + face.index();
                let fb = self.cube_fbs.get(layer).ok_or_else(|| {
                    Error::Parameter(format!("ambient-cubes: no framebuffer for layer {layer}"))
                })?;
                self.cube_pass.begin(frame.cmd, fb);
                self.cube_pipeline.bind(frame.cmd, &self.cube_sets.sets);
                let vp = self.cube_proj * face_view(face, *centre);
                for o in &self.objects {
                    let model = (o.model)(frame.time);
                    // mv = the model: common/gbuffer.vert then hands the fragment stage world
                    // positions and normals.
                    self.cube_pipeline.push(
                        frame.cmd,
                        &Transform {
                            mvp: vp * model,
                            mv: model,
                        },
                    )?;
                    o.mesh.bind(d, frame.cmd);
                    // SAFETY: inside the layer's render pass with the pipeline and mesh bound.
                    unsafe { d.cmd_draw_indexed(frame.cmd, o.mesh.count, 1, 0, 0, o.material) };
                }
                self.cube_pass.end(frame.cmd);
            }
        }
        frame.end_pass();

        if let Some(host) = &self.host_radiance {
            frame.begin(
                Pass::new("radiance-readback")
                    .image(&self.radiance, Access::TransferRead)
                    .buffer(host, Access::TransferWrite),
            )?;
            let layers = self.centres.len() as u32 * 6;
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: layers,
                })
                .image_extent(vk::Extent3D {
                    width: self.size,
                    height: self.size,
                    depth: 1,
                });
            // SAFETY: outside a render pass; the image is TRANSFER_SRC_OPTIMAL (declared) and
            // the buffer holds every layer.
            unsafe {
                d.cmd_copy_image_to_buffer(
                    frame.cmd,
                    self.radiance.raw(),
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    host.raw(),
                    &[region],
                )
            };
            frame.end_pass();
            frame.sync(Pass::new("radiance.host").buffer(host, Access::HostRead))?;
        }

        // The update's downsampling: (cubes, 6) workgroups.
        frame.begin(
            Pass::new("project")
                .image(&self.radiance, Access::ComputeShaderRead)
                .buffer(&self.faces, Access::ComputeShaderWrite),
        )?;
        self.project.0.bind(frame.cmd, &self.project.1.sets);
        // SAFETY: outside a render pass with the compute pipeline bound.
        unsafe { d.cmd_dispatch(frame.cmd, self.centres.len() as u32, 6, 1) };
        frame.end_pass();

        let g = &self.gbuffer;
        g.record(
            frame,
            &self.objects,
            self.camera.view(),
            self.camera.projection_vulkan(self.aspect),
        )?;
        self.composite.record_with::<u32>(
            frame,
            "composite",
            &[&g.normal_depth, &g.albedo, &self.shadow.depth],
            &[&self.faces],
            None,
        )?;
        g.finish(frame)?;
        frame.sync(Pass::new("faces.host").buffer(&self.faces, Access::HostRead))
    }

    fn depth(&self) -> Option<&Image> {
        self.gbuffer.readback_depth()
    }

    fn results(&self) -> Option<serde_json::Value> {
        let bytes = self.faces.mapped()?;
        let faces: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(bytes.get(..self.centres.len() * 6 * 16)?);
        let mut out = serde_json::json!({
            "size": self.size,
            "centres": self.centres.iter().map(|c| c.to_array()).collect::<Vec<_>>(),
            "faces": faces.iter().map(|f| [f[0], f[1], f[2]]).collect::<Vec<_>>(),
        });
        if let Some(host) = &self.host_radiance {
            let texels: Vec<f32> = bytemuck::pod_collect_to_vec(host.mapped()?);
            out["radiance"] = serde_json::json!(texels);
        }
        Some(out)
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "ambient-cubes",
    section: "16.15",
    description: "ambient cubes: a grid of cubes, each updated every frame by rendering the lit scene into six small faces and a compute projection to six cosine-weighted colours, looked up per pixel (nearest or trilinear) as the ambient term; time turns the knot",
    params: &[
        ParamSpec {
            name: "grid",
            kind: ParamKind::Int { min: 2, max: 3 },
            default: "3",
            help: "cubes per axis (2 or 3: 8 or 27 cubes)",
        },
        ParamSpec {
            name: "size",
            kind: ParamKind::Int { min: 2, max: 64 },
            default: "16",
            help: "texels a side of each cube's faces (the update's small buffer)",
        },
        ParamSpec {
            name: "lookup",
            kind: ParamKind::Choice(&LOOKUPS),
            default: "trilinear",
            help: "the nearest cube, or the 8 around the point blended trilinearly",
        },
        super::float("strength", 0.0, 100.0, "1", "scale of the ambient term"),
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "image",
            help: "the image, the ambient cubes' colour, or the direct light",
        },
        ParamSpec {
            name: "verify",
            kind: ParamKind::Choice(&["off", "on"]),
            default: "off",
            help: "also copy every cube face's radiance to the host (for checks)",
        },
    ],
    msaa: Msaa::No("the G-buffer is single-sampled"),
    features: &[],
    create,
};
