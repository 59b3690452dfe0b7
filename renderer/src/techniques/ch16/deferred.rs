//! `deferred` (16.13): deferred shading of many point lights.
//!
//! A geometry pass writes the book's G-buffer — layout A (Fig. 16.31: eye-space position and
//! normal), B (Fig. 16.32: + diffuse colour and specular power) or C (Fig. 16.34: z_eye, the
//! two-component normal and k_s, then colour and power) — and a lighting pass reads it back and
//! shades every pixel with `lights` point lights (`renderer::lighting::deferred` is the CPU twin
//! of common/deferred.glsl). Layout C rebuilds the eye-space point from the ray through the pixel
//! (Fig. 16.33): from the depth buffer by (16.31) with a full-screen lighting pass, from its
//! stored z_eye with light volumes (there the depth buffer is the stencil pass's attachment).
//!
//! What the Vulkan code shows, switched at run time (`--set path=...`, as Vulkan-Samples'
//! subpasses sample):
//! - `subpasses`: ONE render pass with two subpasses. The G-buffer images are color attachments
//!   of subpass 0 and input attachments (`subpassLoad`) of subpass 1, joined by a BY_REGION
//!   subpass dependency; they are never stored (STORE_OP_DONT_CARE), which is what lets a tiler
//!   keep them on chip. (With the transparency trick, a composite render pass follows.)
//! - `passes`: two render passes (three with the transparency trick). The G-buffer is stored,
//!   then sampled (`texelFetch`); the barrier between them (color-attachment write ->
//!   fragment-shader read, with the layout change) is derived by the pass tracker from the
//!   lighting pass's declared reads (`ashlar explain deferred --set path=passes` prints it).
//!
//! Lighting (`--set lighting=...`): `fullscreen` draws one triangle whose fragment shader loops
//! over every light (a storage buffer); `volumes` draws, per light, a sphere circumscribing its
//! radius twice — a stencil-only pass (no colour, no depth writes) counting back faces that fail
//! the depth test up and front faces down (Fig. 16.35), then the lit pass on back faces where
//! the stencil is non-zero, adding by blending and zeroing the stencil for the next light. The
//! light's falloff is exactly zero at its radius, so both give the same image.
//!
//! Transparency (`--set transparency=on`, the book's trick at the end of 16.13): after the opaque
//! scene the geometry pass draws a transparent sphere (`alpha`, its own colour) whose fragments
//! are discarded on even rows (`gl_FragCoord.y`, rows counted from the top), so the G-buffer
//! holds the transparent surface on odd rows and the opaque surface behind it on even rows. Its
//! own pipeline carries the discard, so the opaque draws keep their early depth test. Alpha is
//! kept in the G-buffer: layouts A and B put it in the normal target's free w (1 on opaque
//! surfaces); layout C has no free channel, so its k_s channel holds k_s >= 0 on opaque surfaces
//! and -alpha on the transparent one (whose k_s is then the constant `TRANSPARENT_KS`, as the
//! book lets k_s share its channel with a material index). Layout A stores no colour: alpha < 1
//! also marks the transparent material, whose colour comes from the `View` block. The lighting
//! lights every pixel as usual, but into a lit image (RGBA at the G-buffer's precision) instead
//! of the output, with the G-buffer's alpha in its alpha channel — the book's composite reads
//! `c.a` from that colour map. A composite pass then blends each pixel c (alpha a) with its
//! neighbour c2 (alpha a2) ONE ROW UP THE SCREEN, which has the other parity: mix(c, c2, a2) if
//! a2 < 1 - EPS (c2 is the transparent surface over c), else mix(c2, c, a) if a < 1 - EPS,
//! else c. The book's (0, 1) offset is in OpenGL's y-up window coordinates, i.e. the pixel
//! above; in Vulkan's y-down framebuffer that is (0, -1). Its formulas are right (GLSL's
//! mix(x, y, t) = x(1 - t) + yt puts weight alpha on the transparent colour either way); its
//! listing drops the final `else` (ERRATUM in ch16/composite.frag).
//!
//! The composite is a render pass of its own on both paths. `subpassLoad` reads only the
//! fragment's own pixel (and a BY_REGION dependency promises no more), but the composite needs
//! the pixel above, so a third subpass cannot read it as an input attachment. A third subpass
//! could sample the lit image through a descriptor with a non-BY_REGION dependency, but that
//! forces the whole lit image out of tile memory between subpasses — a render-pass boundary in
//! all but name — so the code says so plainly: the lit image is stored and sampled
//! (`texelFetch`), and the composite declares `Access::FragmentShaderRead` on it, from which
//! the tracker derives the barrier (`ashlar explain deferred --set transparency=on`). Because
//! alpha travels in the lit image, the G-buffer itself stays transient on the subpasses path.
//! `transparency=interlaced` (debug) runs the same passes with the composite copying the lit
//! image, alpha included, so the two rows it blends can be seen (and tested).
use crate::error::{Error, Result};
use crate::lighting::deferred::{book_lights, light_sphere_scale, lights_to_gpu};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Blend, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, RenderPass, RenderPassDesc, Sampler, SamplerDesc, Subpass, SubpassDependency,
    VertexLayout,
};
use ash::vk;
use glam::{Mat4, Vec3};

/// Segments of the light-volume sphere.
const SPHERE_SLICES: u32 = 16;
const SPHERE_STACKS: u32 = 8;
/// The ground plane's height and half-size (world units, y up).
pub const GROUND_Y: f32 = -1.3;
const GROUND_HALF: f32 = 6.0;
/// Seed of the deterministic lights.
pub const LIGHT_SEED: u32 = 16;
/// The transparent sphere of the transparency trick (world units): in front of the knot, over
/// the knot and the ground.
pub const TRANSPARENT_CENTER: Vec3 = Vec3::new(-0.6, 0.25, 2.3);
pub const TRANSPARENT_RADIUS: f32 = 0.7;
/// Its diffuse colour, and its (k_s, power) in layouts B and C (ch16/view.glsl); layout A shades
/// every surface with k_s 0.7 and power 40.
pub const TRANSPARENT_ALBEDO: Vec3 = Vec3::new(0.25, 0.55, 1.0);
pub const TRANSPARENT_SPECULAR: (f32, f32) = (0.7, 70.0);
const TRANSPARENT_SLICES: u32 = 128;
const TRANSPARENT_STACKS: u32 = 64;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Layout {
    A,
    B,
    C,
}

/// `--set transparency=...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Transparency {
    Off,
    /// The book's trick: the transparent sphere on odd rows, then the composite pass.
    On,
    /// The same G-buffer and lighting, the composite copying the lit image (alpha included).
    Interlaced,
}

/// The camera: y up, looking down at the knot on the ground.
pub fn deferred_camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 3.6, 6.4),
        center: Vec3::new(0.0, -0.4, 0.0),
        up: Vec3::Y,
        fovy_degrees: 50.0,
        near: 0.5,
        far: 30.0,
    }
}

/// The knot's model matrix at `time`: lying on its side (z up -> y up), turning about y.
pub fn knot_model(time: f32) -> Mat4 {
    Mat4::from_rotation_y(0.3 * time)
        * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2)
        * Mat4::from_scale(Vec3::splat(0.5))
}

/// The ground: a square at y = GROUND_Y whose texcoords are world (x, z), so the G-buffer's
/// checkerboard is in world units.
pub fn ground_mesh() -> Mesh {
    let mut m = Mesh::quad();
    for v in &mut m.vertices {
        let (x, y) = (v.pos[0] * GROUND_HALF, v.pos[1] * GROUND_HALF);
        // quad() lies in z = 0 facing +z: map (x, y) to world (x, -y) at height GROUND_Y.
        v.pos = [x, GROUND_Y, -y];
        v.tex = [x, -y];
        v.normal = [0.0, 1.0, 0.0];
        v.tangent = [1.0, 0.0, 0.0];
        v.binormal = [0.0, 0.0, -1.0];
    }
    m.name = "ground".into();
    m
}

/// The ground's albedo at world (x, z): the twin of ch16/gbuffer.glsl's checkerboard.
pub fn ground_albedo(x: f32, z: f32) -> Vec3 {
    if (x.floor() as i32 + z.floor() as i32) & 1 == 0 {
        Vec3::splat(0.75)
    } else {
        Vec3::splat(0.35)
    }
}

/// The ground's (k_s, power) in ch16/gbuffer.glsl.
pub const GROUND_SPECULAR: (f32, f32) = (0.3, 20.0);

/// Push constants of ch16/light-common.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LightPush {
    proj: Mat4,
    mode: u32,
    light: u32,
    count: u32,
    pad: f32,
}

/// Uniform block `View` of ch16/light.glsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewBlock {
    inv_proj: Mat4,
    params: [f32; 4],
    /// The transparent surface: rgb colour, alpha.
    transparent: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Transform {
    mvp: Mat4,
    mv: Mat4,
}

/// Push constants of ch16/composite.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct CompositePush {
    blend: u32,
}

/// The lighting pipelines: one full-screen pass, or the volumes' three.
enum Lighting {
    Fullscreen {
        pipeline: Pipeline,
        sets: DescriptorSets,
    },
    Volumes(Box<Volumes>),
}

/// The light-volume pipelines: ambient base, stencil marking, lit sphere (Fig. 16.35).
struct Volumes {
    base: Pipeline,
    base_sets: DescriptorSets,
    stencil: Pipeline,
    stencil_sets: DescriptorSets,
    light: Pipeline,
    light_sets: DescriptorSets,
    sphere_vertices: Buffer,
    sphere_indices: Buffer,
    sphere_index_count: u32,
}

/// The transparency trick: the transparent sphere's G-buffer pipeline and draw, the lit image
/// the lighting pass writes instead of the output, and the composite pass that reads it.
struct Trick {
    geometry: Pipeline,
    geometry_sets: DescriptorSets,
    first_index: u32,
    index_count: u32,
    lit: Image,
    pass: RenderPass,
    /// One per slot, over the outputs.
    fbs: Vec<Framebuffer>,
    pipeline: Pipeline,
    sets: DescriptorSets,
    blend: bool,
}

struct Deferred {
    subpasses: bool,
    gbuffer: Vec<Image>,
    depth: Image,
    /// subpasses: the one render pass; passes: the G-buffer pass.
    main_pass: RenderPass,
    /// passes: the lighting pass.
    light_pass: Option<RenderPass>,
    /// subpasses: one per slot (one over the lit image with the trick); passes: one.
    main_fbs: Vec<Framebuffer>,
    /// passes: one per slot (one over the lit image with the trick).
    light_fbs: Vec<Framebuffer>,
    geometry: Pipeline,
    lighting: Lighting,
    _lights: Buffer,
    light_count: u32,
    _view: Buffer,
    _sampler: Option<Sampler>,
    vertices: Buffer,
    indices: Buffer,
    knot_indices: u32,
    ground_indices: u32,
    camera: Camera,
    aspect: f32,
    trick: Option<Trick>,
}

fn stencil_depth_format(setup: &Setup) -> Result<vk::Format> {
    super::depth_stencil_format(setup, "deferred: lighting=volumes")
}

fn check_blendable(setup: &Setup, format: vk::Format) -> Result<()> {
    // SAFETY: a plain query on a valid physical device.
    let props = unsafe {
        setup
            .ctx
            .instance()
            .get_physical_device_format_properties(setup.ctx.physical_device(), format)
    };
    if props.optimal_tiling_features.contains(
        vk::FormatFeatureFlags::COLOR_ATTACHMENT_BLEND | vk::FormatFeatureFlags::SAMPLED_IMAGE,
    ) {
        Ok(())
    } else {
        Err(Error::Unsupported(format!(
            "deferred: lighting=volumes with transparency adds lights into a {format:?} image, which this device cannot blend or sample"
        )))
    }
}

fn stencil_op(
    depth_fail: vk::StencilOp,
    pass: vk::StencilOp,
    compare: vk::CompareOp,
) -> vk::StencilOpState {
    vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: pass,
        depth_fail_op: depth_fail,
        compare_op: compare,
        compare_mask: 0xff,
        write_mask: 0xff,
        reference: 0,
    }
}

/// A geometry-pass pipeline writing `targets` G-buffer images with `frag` (subpass 0 of `pass`).
fn geometry_pipeline(
    ctx: &crate::vk::Context,
    name: &str,
    frag: &str,
    targets: usize,
    pass: &RenderPass,
) -> Result<Pipeline> {
    Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch16/gbuffer.vert", frag])
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth()
            .blend(vec![Blend::Opaque; targets]),
        pass.raw,
        0,
    )
}

/// The `count` lights of [`book_lights`] (seed [`LIGHT_SEED`]) in eye space, as the storage
/// buffer `{name}.lights` the lighting shaders index. `deferred` and
/// `light-prepass` light the same scene with it.
pub(super) fn lights_buffer(
    ctx: &crate::vk::Context,
    name: &str,
    count: u32,
    camera: &Camera,
) -> Result<Buffer> {
    let gpu_lights = lights_to_gpu(&book_lights(count as usize, LIGHT_SEED), camera.view());
    Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&gpu_lights),
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &format!("{name}.lights"),
    )
}

fn create_deferred(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "deferred";
    let ctx = setup.ctx;
    let p = setup.params;
    let layout = match p.text("layout") {
        "a" => Layout::A,
        "b" => Layout::B,
        _ => Layout::C,
    };
    let volumes = p.text("lighting") == "volumes";
    let subpasses = p.text("path") != "passes";
    let light_count = u32::try_from(p.int("lights"))
        .ok()
        .filter(|n| (1..=1024).contains(n))
        .ok_or_else(|| Error::Parameter(format!("{name}: lights must be 1..=1024")))?;
    // Layout C with a full-screen pass reads z from the depth buffer (16.31).
    let depth_z = layout == Layout::C && !volumes;
    let transparency = match p.text("transparency") {
        "on" => Transparency::On,
        "interlaced" => Transparency::Interlaced,
        _ => Transparency::Off,
    };
    let trick = transparency != Transparency::Off;
    let alpha = p.f32("alpha");
    if !(0.05..=0.95).contains(&alpha) {
        return Err(Error::Parameter(format!(
            "{name}: alpha must be in 0.05..=0.95"
        )));
    }

    // --- Images: the G-buffer targets and the depth (+ stencil) buffer.
    let gformat = if p.text("gbuffer") == "32f" {
        vk::Format::R32G32B32A32_SFLOAT
    } else {
        vk::Format::R16G16B16A16_SFLOAT
    };
    let targets = match layout {
        Layout::A | Layout::C => 2,
        Layout::B => 3,
    };
    let read_usage = if subpasses {
        vk::ImageUsageFlags::INPUT_ATTACHMENT
    } else {
        vk::ImageUsageFlags::SAMPLED
    };
    let (w, h) = (setup.extent.width, setup.extent.height);
    let gbuffer = (0..targets)
        .map(|i| {
            Image::new(
                ctx,
                ImageDesc::new_2d(
                    w,
                    h,
                    gformat,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | read_usage,
                ),
                &format!("{name}.gbuffer{i}"),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let depth_format = if volumes {
        stencil_depth_format(setup)?
    } else {
        vk::Format::D32_SFLOAT
    };
    let mut depth_usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT;
    if depth_z {
        depth_usage |= read_usage;
    }
    let depth = Image::new(
        ctx,
        ImageDesc::new_2d(w, h, depth_format, depth_usage),
        &format!("{name}.depth"),
    )?;
    // The trick's lit image, at the G-buffer's precision: colour and the G-buffer's alpha.
    if trick && volumes {
        check_blendable(setup, gformat)?;
    }
    let lit = trick
        .then(|| {
            Image::new(
                ctx,
                ImageDesc::new_2d(
                    w,
                    h,
                    gformat,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
                ),
                &format!("{name}.lit"),
            )
        })
        .transpose()?;

    // --- Render passes. The G-buffer's state between frames: read by the lighting (input
    // attachment or sampled); the depth's: the lighting's depth/stencil use, or its read.
    let g_read = if subpasses {
        Access::InputAttachmentRead
    } else {
        Access::FragmentShaderRead
    };
    let depth_state = if depth_z {
        g_read
    } else {
        Access::DepthAttachmentWrite
    };
    let gbuffer_attachment = |i: usize| {
        let a = Attachment::color(["gbuffer0", "gbuffer1", "gbuffer2"][i], gformat, [0.0; 4])
            .before(g_read);
        if subpasses {
            // Never leaves the render pass: a tiler keeps it on chip.
            a.store(vk::AttachmentStoreOp::DONT_CARE).after(g_read)
        } else {
            a
        }
    };
    let depth_attachment = {
        let a = Attachment::depth("depth", depth_format).before(depth_state);
        let a = if volumes {
            a.stencil(
                vk::AttachmentLoadOp::CLEAR,
                vk::AttachmentStoreOp::DONT_CARE,
            )
        } else {
            a
        };
        if subpasses {
            a.after(depth_state)
        } else {
            // Stored for the lighting pass (its depth test, or its read of z).
            a.store(vk::AttachmentStoreOp::STORE)
                .after(Access::DepthAttachmentWrite)
        }
    };
    let clear = [0.02, 0.025, 0.04, 1.0];
    // What the lighting writes: the output, or the trick's lit image. The composite pass read
    // the lit image last (the previous frame); the lighting pass leaves it as written, and the
    // composite pass declares its read, from which the tracker derives the barrier.
    let light_target = || {
        if trick {
            Attachment::color("lit", gformat, clear).before(Access::FragmentShaderRead)
        } else {
            setup.output_attachment(clear)
        }
    };
    let (main_pass, light_pass) = if subpasses {
        // Attachments: 0 output (or lit), 1.. G-buffer, last depth.
        let mut attachments = vec![light_target()];
        attachments.extend((0..targets).map(gbuffer_attachment));
        attachments.push(depth_attachment);
        let d = targets + 1;
        let mut inputs: Vec<usize> = (1..=targets).collect();
        if depth_z {
            inputs.push(d);
        }
        let mut dependencies = vec![SubpassDependency {
            src: 0,
            dst: 1,
            from: Access::ColorAttachmentWrite,
            to: Access::InputAttachmentRead,
        }];
        if depth_z {
            dependencies.push(SubpassDependency {
                src: 0,
                dst: 1,
                from: Access::DepthAttachmentWrite,
                to: Access::InputAttachmentRead,
            });
        }
        if volumes {
            dependencies.push(SubpassDependency {
                src: 0,
                dst: 1,
                from: Access::DepthAttachmentWrite,
                to: Access::DepthAttachmentWrite,
            });
        }
        let desc = RenderPassDesc {
            name: format!("{name}.subpasses"),
            attachments,
            subpasses: vec![
                Subpass {
                    colors: (1..=targets).collect(),
                    depth: Some(d),
                    inputs: Vec::new(),
                },
                Subpass {
                    colors: vec![0],
                    depth: volumes.then_some(d),
                    inputs,
                },
            ],
            dependencies,
        };
        (RenderPass::new(ctx, desc)?, None)
    } else {
        let mut attachments: Vec<Attachment> = (0..targets)
            .map(gbuffer_attachment)
            .map(|a| a.after(Access::ColorAttachmentWrite))
            .collect();
        attachments.push(depth_attachment);
        let g = RenderPass::new(
            ctx,
            RenderPassDesc::single(&format!("{name}.gbuffer"), attachments),
        )?;
        let mut attachments = vec![light_target()];
        if volumes {
            attachments.push(
                Attachment::depth("depth", depth_format)
                    .load(vk::AttachmentLoadOp::LOAD)
                    .stencil(
                        vk::AttachmentLoadOp::CLEAR,
                        vk::AttachmentStoreOp::DONT_CARE,
                    )
                    .before(Access::DepthAttachmentWrite)
                    .after(Access::DepthAttachmentWrite),
            );
        }
        let l = RenderPass::new(
            ctx,
            RenderPassDesc::single(&format!("{name}.lighting"), attachments),
        )?;
        (g, Some(l))
    };
    let light_subpass = u32::from(subpasses);
    // The trick's composite: a render pass of its own even on the subpasses path, because it
    // reads the pixel above (see the module doc).
    let composite_pass = trick
        .then(|| {
            RenderPass::new(
                ctx,
                RenderPassDesc::single(
                    &format!("{name}.composite"),
                    vec![setup.output_attachment(clear)],
                ),
            )
        })
        .transpose()?;

    // --- Framebuffers.
    let gviews: Vec<vk::ImageView> = gbuffer.iter().map(|g| g.view()).collect();
    // The lighting's colour target: one per slot (the outputs), or the one lit image.
    let light_views: Vec<vk::ImageView> = match &lit {
        Some(l) => vec![l.view()],
        None => setup.outputs.iter().map(|o| o.view()).collect(),
    };
    let (main_fbs, light_fbs) = if subpasses {
        let fbs = light_views
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let mut views = vec![*o];
                views.extend(&gviews);
                views.push(depth.view());
                main_pass.framebuffer(&views, setup.extent, &format!("{name}.fb{i}"))
            })
            .collect::<Result<Vec<_>>>()?;
        (fbs, Vec::new())
    } else {
        let mut views = gviews.clone();
        views.push(depth.view());
        let g = main_pass.framebuffer(&views, setup.extent, &format!("{name}.gbuffer.fb"))?;
        let lp = light_pass
            .as_ref()
            .ok_or_else(|| Error::Pipeline(format!("{name}: no lighting pass")))?;
        let fbs = light_views
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let mut views = vec![*o];
                if volumes {
                    views.push(depth.view());
                }
                lp.framebuffer(&views, setup.extent, &format!("{name}.lighting.fb{i}"))
            })
            .collect::<Result<Vec<_>>>()?;
        (vec![g], fbs)
    };

    // --- The geometry pass's pipeline and the scene (knot, then ground) in one buffer pair.
    let layout_name = match layout {
        Layout::A => "a",
        Layout::B => "b",
        Layout::C => "c",
    };
    let geometry = geometry_pipeline(
        ctx,
        &format!("{name}.geometry"),
        &format!("ch16/gbuffer-{layout_name}.frag"),
        targets,
        &main_pass,
    )?;
    let knot = Mesh::knot(1.0, 4.0, 120, 30);
    let ground = ground_mesh();
    let mut vertices = knot.vertices.clone();
    let mut indices = knot.indices.clone();
    let base = u32::try_from(vertices.len())
        .map_err(|_| Error::Parameter(format!("{name}: mesh too large")))?;
    vertices.extend_from_slice(&ground.vertices);
    indices.extend(ground.indices.iter().map(|i| i + base));
    // The trick's transparent sphere after them (drawn translated to TRANSPARENT_CENTER).
    let sphere_first = indices.len();
    if trick {
        let sphere = Mesh::sphere(TRANSPARENT_RADIUS, TRANSPARENT_SLICES, TRANSPARENT_STACKS);
        let base = u32::try_from(vertices.len())
            .map_err(|_| Error::Parameter(format!("{name}: mesh too large")))?;
        vertices.extend_from_slice(&sphere.vertices);
        indices.extend(sphere.indices.iter().map(|i| i + base));
    }
    let sphere_count = indices.len() - sphere_first;
    let scene = Mesh {
        name: "deferred-scene".into(),
        vertices,
        indices,
    };
    scene.validate()?;
    let vertices = Buffer::with_data(
        ctx,
        scene.vertex_bytes(),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.vertices"),
    )?;
    let indices = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&scene.indices),
        vk::BufferUsageFlags::INDEX_BUFFER,
        &format!("{name}.indices"),
    )?;

    // --- Lights (eye space: the camera and the lights are fixed) and the view block.
    let camera = deferred_camera();
    let aspect = setup.aspect();
    let lights = lights_buffer(ctx, name, light_count, &camera)?;
    let proj = camera.projection_vulkan(aspect);
    let view_block = ViewBlock {
        inv_proj: proj.inverse(),
        params: [camera.near, camera.far, w as f32, h as f32],
        transparent: TRANSPARENT_ALBEDO.extend(alpha).to_array(),
    };
    let view = Buffer::with_data(
        ctx,
        bytemuck::bytes_of(&view_block),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.view"),
    )?;

    // --- The lighting pipelines and their descriptor sets.
    let path_name = if subpasses { "subpass" } else { "sampled" };
    let frag = match layout {
        Layout::C if depth_z => format!("ch16/light-c-depth-{path_name}.frag"),
        Layout::C => format!("ch16/light-c-stored-{path_name}.frag"),
        _ => format!("ch16/light-{layout_name}-{path_name}.frag"),
    };
    let sampler = (!subpasses || trick)
        .then(|| {
            Sampler::new(
                ctx,
                // texelFetch ignores filtering, but the depth format need not support LINEAR.
                SamplerDesc::default()
                    .filter(vk::Filter::NEAREST)
                    .mipmap(vk::SamplerMipmapMode::NEAREST)
                    .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
                &format!("{name}.sampler"),
            )
        })
        .transpose()?;
    // Input attachments take no sampler.
    let g_sampler = if subpasses { None } else { sampler.as_ref() };
    let rp = light_pass.as_ref().unwrap_or(&main_pass);
    let write_sets = |pipeline: &Pipeline, label: &str| -> Result<DescriptorSets> {
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.{label}.set0"))?;
        let ds = sets.first()?;
        let has = |b: u32| {
            pipeline
                .layout
                .interface
                .sets
                .get(&0)
                .is_some_and(|set| set.iter().any(|x| x.binding == b))
        };
        for (i, g) in gbuffer.iter().enumerate() {
            if has(i as u32) {
                pipeline.layout.write_image(
                    ds,
                    0,
                    i as u32,
                    g.view(),
                    g_sampler,
                    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                )?;
            }
        }
        if has(3) {
            pipeline.layout.write_image(
                ds,
                0,
                3,
                depth.view(),
                g_sampler,
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )?;
        }
        if has(4) {
            pipeline.layout.write_buffer(ds, 0, 4, &lights)?;
        }
        if has(5) {
            pipeline.layout.write_buffer(ds, 0, 5, &view)?;
        }
        Ok(sets)
    };
    let lighting = if volumes {
        let base = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.ambient"),
                &["common/fullscreen.vert", &frag],
            ),
            rp.raw,
            light_subpass,
        )?;
        let sphere = Mesh::sphere(
            light_sphere_scale(1.0, SPHERE_SLICES, SPHERE_STACKS),
            SPHERE_SLICES,
            SPHERE_STACKS,
        );
        // Fig. 16.35: back faces behind the surface count up, front faces behind it down;
        // the pixels left non-zero are inside the light's sphere.
        let stencil = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(&format!("{name}.stencil"), &["ch16/volume.vert"])
                .vertex(VertexLayout::mesh())
                .depth_test_only(vk::CompareOp::LESS)
                .blend(vec![Blend::NoColor])
                .stencil(
                    stencil_op(
                        vk::StencilOp::DECREMENT_AND_WRAP,
                        vk::StencilOp::KEEP,
                        vk::CompareOp::ALWAYS,
                    ),
                    stencil_op(
                        vk::StencilOp::INCREMENT_AND_WRAP,
                        vk::StencilOp::KEEP,
                        vk::CompareOp::ALWAYS,
                    ),
                ),
            rp.raw,
            light_subpass,
        )?;
        // The lit pass: back faces (never clipped by the near plane), where the stencil is set;
        // passing zeroes it for the next light.
        let lit = stencil_op(
            vk::StencilOp::KEEP,
            vk::StencilOp::ZERO,
            vk::CompareOp::NOT_EQUAL,
        );
        let light = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(&format!("{name}.light"), &["ch16/volume.vert", &frag])
                .vertex(VertexLayout::mesh())
                .cull(vk::CullModeFlags::FRONT)
                .blend(vec![Blend::Additive])
                .stencil(lit, lit),
            rp.raw,
            light_subpass,
        )?;
        let sphere_index_count = u32::try_from(sphere.indices.len())
            .map_err(|_| Error::Parameter(format!("{name}: sphere too large")))?;
        Lighting::Volumes(Box::new(Volumes {
            base_sets: write_sets(&base, "ambient")?,
            stencil_sets: write_sets(&stencil, "stencil")?,
            light_sets: write_sets(&light, "light")?,
            base,
            stencil,
            light,
            sphere_vertices: Buffer::with_data(
                ctx,
                sphere.vertex_bytes(),
                vk::BufferUsageFlags::VERTEX_BUFFER,
                &format!("{name}.sphere.vertices"),
            )?,
            sphere_indices: Buffer::with_data(
                ctx,
                bytemuck::cast_slice(&sphere.indices),
                vk::BufferUsageFlags::INDEX_BUFFER,
                &format!("{name}.sphere.indices"),
            )?,
            sphere_index_count,
        }))
    } else {
        let pipeline = Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.lighting"),
                &["common/fullscreen.vert", &frag],
            ),
            rp.raw,
            light_subpass,
        )?;
        Lighting::Fullscreen {
            sets: write_sets(&pipeline, "lighting")?,
            pipeline,
        }
    };
    let count = |n: usize| {
        u32::try_from(n).map_err(|_| Error::Parameter(format!("{name}: mesh too large")))
    };

    // --- The trick: the transparent surface's G-buffer writer (the opaque one has no discard,
    // so its depth test stays early), and the composite pipeline reading the lit image.
    let trick = match (lit, composite_pass) {
        (Some(lit), Some(pass)) => {
            let geometry = geometry_pipeline(
                ctx,
                &format!("{name}.geometry.transparent"),
                &format!("ch16/gbuffer-{layout_name}-transparent.frag"),
                targets,
                &main_pass,
            )?;
            let geometry_sets = geometry.layout.allocate_sets(
                0,
                1,
                &format!("{name}.geometry.transparent.set0"),
            )?;
            geometry
                .layout
                .write_buffer(geometry_sets.first()?, 0, 5, &view)?;
            let fbs = setup
                .outputs
                .iter()
                .enumerate()
                .map(|(i, o)| {
                    pass.framebuffer(
                        &[o.view()],
                        setup.extent,
                        &format!("{name}.composite.fb{i}"),
                    )
                })
                .collect::<Result<Vec<_>>>()?;
            let pipeline = Pipeline::graphics(
                ctx,
                &GraphicsPipelineDesc::new(
                    &format!("{name}.composite"),
                    &["common/fullscreen.vert", "ch16/composite.frag"],
                ),
                pass.raw,
                0,
            )?;
            let sets = pipeline
                .layout
                .allocate_sets(0, 1, &format!("{name}.composite.set0"))?;
            let s = sampler
                .as_ref()
                .ok_or_else(|| Error::Pipeline(format!("{name}: no sampler for the composite")))?;
            pipeline.layout.write_image(
                sets.first()?,
                0,
                0,
                lit.view(),
                Some(s),
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )?;
            Some(Trick {
                geometry,
                geometry_sets,
                first_index: count(sphere_first)?,
                index_count: count(sphere_count)?,
                lit,
                pass,
                fbs,
                pipeline,
                sets,
                blend: transparency == Transparency::On,
            })
        }
        _ => None,
    };
    Ok(Box::new(Deferred {
        subpasses,
        gbuffer,
        depth,
        main_pass,
        light_pass,
        main_fbs,
        light_fbs,
        geometry,
        lighting,
        _lights: lights,
        light_count,
        _view: view,
        _sampler: sampler,
        vertices,
        indices,
        knot_indices: count(knot.indices.len())?,
        ground_indices: count(ground.indices.len())?,
        camera,
        aspect,
        trick,
    }))
}

impl Deferred {
    /// The geometry pass's draws: the knot (material 0) and the ground (material 1).
    fn draw_scene(&self, frame: &Frame) -> Result<()> {
        let d = frame.ctx.device();
        // The lights stay where set-up put them in eye space: the viewer's drag turns the
        // scene under them.
        let view = frame.view(&self.camera);
        let proj = self.camera.projection_vulkan(self.aspect);
        self.geometry.bind(frame.cmd, &[]);
        // SAFETY: inside the geometry (sub)pass; the buffers live as long as self.
        unsafe {
            d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
        }
        for (model, first, count, material) in [
            (knot_model(frame.time), 0, self.knot_indices, 0),
            (Mat4::IDENTITY, self.knot_indices, self.ground_indices, 1),
        ] {
            let mv = view * model;
            self.geometry
                .push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
            // SAFETY: as above; firstInstance carries the material index.
            unsafe { d.cmd_draw_indexed(frame.cmd, count, 1, first, 0, material) };
        }
        if let Some(t) = &self.trick {
            // After the opaque scene, depth-tested against it: on odd rows its front faces
            // replace the G-buffer where they are nearer; even rows keep the surface behind.
            t.geometry.bind(frame.cmd, &t.geometry_sets.sets);
            let mv = view * Mat4::from_translation(TRANSPARENT_CENTER);
            t.geometry
                .push(frame.cmd, &Transform { mvp: proj * mv, mv })?;
            // SAFETY: as above (the buffers stay bound across the pipeline change).
            unsafe { d.cmd_draw_indexed(frame.cmd, t.index_count, 1, t.first_index, 0, 2) };
        }
        Ok(())
    }

    /// The trick's composite pass: reads the lit image (the declared read from which the
    /// tracker derives its barrier) and writes this slot's output.
    fn composite(&self, frame: &mut Frame) -> Result<()> {
        let Some(t) = &self.trick else {
            return Ok(());
        };
        let output = frame.output;
        let fb = t.fbs.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!("deferred: no framebuffer for slot {}", frame.slot))
        })?;
        frame.begin(
            Pass::new("composite")
                .image(&t.lit, Access::FragmentShaderRead)
                .render_pass(&t.pass, &[output]),
        )?;
        t.pass.begin(frame.cmd, fb);
        t.pipeline.bind(frame.cmd, &t.sets.sets);
        t.pipeline.push(
            frame.cmd,
            &CompositePush {
                blend: u32::from(t.blend),
            },
        )?;
        // SAFETY: inside the composite pass; three vertices from gl_VertexIndex.
        unsafe { frame.ctx.device().cmd_draw(frame.cmd, 3, 1, 0, 0) };
        t.pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }

    /// The lighting (sub)pass's draws.
    fn draw_lighting(&self, frame: &Frame) -> Result<()> {
        let d = frame.ctx.device();
        let mut push = LightPush {
            proj: self.camera.projection_vulkan(self.aspect),
            mode: 0,
            light: 0,
            count: self.light_count,
            pad: 0.0,
        };
        match &self.lighting {
            Lighting::Fullscreen { pipeline, sets } => {
                pipeline.bind(frame.cmd, &sets.sets);
                pipeline.push(frame.cmd, &push)?;
                // SAFETY: inside the lighting (sub)pass; three vertices from gl_VertexIndex.
                unsafe { d.cmd_draw(frame.cmd, 3, 1, 0, 0) };
            }
            Lighting::Volumes(v) => {
                let Volumes {
                    base,
                    base_sets,
                    stencil,
                    stencil_sets,
                    light,
                    light_sets,
                    sphere_vertices,
                    sphere_indices,
                    sphere_index_count,
                } = v.as_ref();
                push.mode = 1;
                base.bind(frame.cmd, &base_sets.sets);
                base.push(frame.cmd, &push)?;
                // SAFETY: as above; the ambient base (or the background) under every pixel.
                unsafe {
                    d.cmd_draw(frame.cmd, 3, 1, 0, 0);
                    d.cmd_bind_vertex_buffers(frame.cmd, 0, &[sphere_vertices.raw()], &[0]);
                    d.cmd_bind_index_buffer(
                        frame.cmd,
                        sphere_indices.raw(),
                        0,
                        vk::IndexType::UINT32,
                    );
                }
                push.mode = 2;
                for i in 0..self.light_count {
                    push.light = i;
                    stencil.bind(frame.cmd, &stencil_sets.sets);
                    stencil.push(frame.cmd, &push)?;
                    // SAFETY: as above; the sphere buffers live as long as self.
                    unsafe { d.cmd_draw_indexed(frame.cmd, *sphere_index_count, 1, 0, 0, 0) };
                    light.bind(frame.cmd, &light_sets.sets);
                    light.push(frame.cmd, &push)?;
                    // SAFETY: as above.
                    unsafe { d.cmd_draw_indexed(frame.cmd, *sphere_index_count, 1, 0, 0, 0) };
                }
            }
        }
        Ok(())
    }
}

impl Technique for Deferred {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        // The lighting writes the output, or the trick's one lit image.
        let (target, slot) = match &self.trick {
            Some(t) => (&t.lit, 0),
            None => (frame.output, frame.slot),
        };
        let g: Vec<&Image> = self.gbuffer.iter().collect();
        if self.subpasses {
            let fb = self.main_fbs.get(slot).ok_or_else(|| {
                Error::Parameter(format!("deferred: no framebuffer for slot {}", frame.slot))
            })?;
            let mut images = vec![target];
            images.extend(&g);
            images.push(&self.depth);
            // One render pass, timed per subpass: "gbuffer" then "lighting", the same passes
            // as the separate-passes path reports.
            frame.begin(Pass::new("gbuffer").render_pass(&self.main_pass, &images))?;
            self.main_pass.begin(frame.cmd, fb);
            self.draw_scene(frame)?;
            // Subpass 0 is done; subpass 1 reads its results as input attachments.
            frame.next_subpass("lighting")?;
            self.draw_lighting(frame)?;
            self.main_pass.end(frame.cmd);
            frame.end_pass();
            return self.composite(frame);
        }
        let light_pass = self
            .light_pass
            .as_ref()
            .ok_or_else(|| Error::Pipeline("deferred: no lighting pass".into()))?;
        let fb = self.light_fbs.get(slot).ok_or_else(|| {
            Error::Parameter(format!("deferred: no framebuffer for slot {}", frame.slot))
        })?;
        let mut images = g.clone();
        images.push(&self.depth);
        frame.begin(Pass::new("gbuffer").render_pass(&self.main_pass, &images))?;
        self.main_pass.begin(frame.cmd, &self.main_fbs[0]);
        self.draw_scene(frame)?;
        self.main_pass.end(frame.cmd);
        frame.end_pass();

        // The lighting pass declares what it reads; the tracker derives the barrier.
        let mut pass = Pass::new("lighting");
        for gi in &g {
            pass = pass.image(gi, Access::FragmentShaderRead);
        }
        let volumes = matches!(self.lighting, Lighting::Volumes(_));
        let mut attachments = vec![target];
        if volumes {
            attachments.push(&self.depth);
        } else if self
            .depth
            .desc()
            .usage
            .contains(vk::ImageUsageFlags::SAMPLED)
        {
            pass = pass.image(&self.depth, Access::FragmentShaderRead);
        }
        frame.begin(pass.render_pass(light_pass, &attachments))?;
        light_pass.begin(frame.cmd, fb);
        self.draw_lighting(frame)?;
        light_pass.end(frame.cmd);
        frame.end_pass();
        self.composite(frame)
    }
}

const fn choice(
    name: &'static str,
    choices: &'static [&'static str],
    default: &'static str,
    help: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Choice(choices),
        default,
        help,
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "deferred",
    section: "16.13",
    description: "deferred shading: the book's G-buffer layouts A, B, C written by a geometry pass, many point lights by a full-screen pass or light volumes with the stencil pass of Fig. 16.35, as subpasses of one render pass or as separate passes; optionally the book's transparency trick (a transparent sphere on alternate G-buffer rows and a composite pass); time turns the knot",
    params: &[
        choice("layout", &["a", "b", "c"], "c", "G-buffer layout (Figs. 16.31, 16.32, 16.34)"),
        ParamSpec {
            name: "lights",
            kind: ParamKind::Int { min: 1, max: 1024 },
            default: "64",
            help: "point lights (deterministic positions and colours)",
        },
        choice(
            "lighting",
            &["fullscreen", "volumes"],
            "fullscreen",
            "one full-screen pass over every light, or a stencil-marked sphere per light",
        ),
        choice(
            "path",
            &["subpasses", "passes"],
            "subpasses",
            "one render pass with input attachments, or two render passes with a derived barrier",
        ),
        choice(
            "gbuffer",
            &["16f", "32f"],
            "16f",
            "G-buffer precision: RGBA16F (the book's) or RGBA32F",
        ),
        choice(
            "transparency",
            &["off", "on", "interlaced"],
            "off",
            "the book's transparency trick: a transparent sphere on odd rows of the G-buffer, blended with the row above by a composite pass; interlaced: the lit image before blending (debug)",
        ),
        ParamSpec {
            name: "alpha",
            kind: ParamKind::Float {
                min: 0.05,
                max: 0.95,
            },
            default: "0.5",
            help: "opacity of the transparent sphere (transparency=on)",
        },
    ],
    msaa: Msaa::No("a multisampled G-buffer would need per-sample lighting (sample-rate shading); not implemented"),
    features: &[],
    create: create_deferred,
};
