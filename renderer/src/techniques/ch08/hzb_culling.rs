//! `hzb-culling` (8.4 on the GPU): hierarchical-z occlusion culling of many instances with no
//! CPU round trip. Per frame:
//! 1. `occluders`: the walls into the output and a depth buffer that is stored;
//! 2. `pyramid`: compute dispatches build the z-pyramid of that depth in one R32F storage
//!    image (level 0 = the depth, each next level the max of 2×2 cells, sizes ⌈n/2⌉ like
//!    `raster::zpyramid`, levels side by side in the atlas), one dispatch a level with a
//!    compute-write → compute-read barrier between them (derived by the tracker);
//! 3. `cull`: one invocation per instance tests its bounding box against the pyramid
//!    (ch08/hzb-cull.comp: the level where the screen rectangle spans ≤ 2×2 cells, hidden iff
//!    its nearest depth is farther than all of them) and appends a `VkDrawIndexedIndirectCommand`
//!    (firstInstance = the instance) and bumps a count in a buffer the frame zeroed with
//!    `vkCmdFillBuffer`;
//! 4. `instances`: a second render pass loading colour and depth draws the survivors with one
//!    `vkCmdDrawIndexedIndirectCount` (drawIndirectCount). Without that feature, every instance
//!    keeps its own command with `instanceCount` 0 or 1, drawn by one `vkCmdDrawIndexedIndirect`
//!    of N draws (multiDrawIndirect).
//!
//! `--set occluders=k` renders only the `k` walls that subtend the largest angles from the eye
//! into the pyramid (8.1.4 occluder selection, `visibility::occluders`), the others with the
//! instances. `--set draw=multi` takes that second path on any device. `--set instances=` (1..=100000,
//! seeded positions); `--set cull=false` draws every instance through the same indirect path
//! (the bench's baseline). The results give the number drawn and each instance's verdict,
//! which the test checks against `raster::zpyramid` on the same walls.
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{
    lit_material, nearest_sampler, uniform_buffer, MeshBuffers, DEPTH_FORMAT,
};
use crate::util::SplitMix64;
use crate::vk::{
    Access, Attachment, Buffer, BufferDesc, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc,
    MemoryLocation, Pass, Pipeline, RenderPass, RenderPassDesc, Sampler, VertexLayout,
};
use ash::vk;
use glam::{Vec3, Vec4};

/// The most instances a frame may have.
pub const MAX_HZB_INSTANCES: u32 = 100_000;
/// Most pyramid levels (a 32768-pixel side).
const MAX_LEVELS: usize = 16;
const ATLAS_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
const SEED: u64 = 0x0804_0804;

/// The instances: (centre, radius) of spheres scattered over a field behind the walls,
/// seeded; instance `i` is the same whatever the count.
pub fn hzb_instances(n: u32) -> Vec<Vec4> {
    let mut rng = SplitMix64::new(SEED);
    (0..n)
        .map(|_| {
            let (x, y) = (rng.range(-45.0, 45.0), rng.range(-5.0, 80.0));
            let r = rng.range(0.3, 0.9);
            Vec4::new(x, y, r, r)
        })
        .collect()
}

/// The walls and the ground, as boxes (min, max).
pub fn hzb_occluders() -> Vec<(Vec3, Vec3)> {
    vec![
        (Vec3::new(-30.0, -12.0, 0.0), Vec3::new(-3.0, -11.0, 9.0)),
        (Vec3::new(3.0, -10.0, 0.0), Vec3::new(30.0, -9.0, 7.0)),
        (Vec3::new(-14.0, 12.0, 0.0), Vec3::new(14.0, 13.0, 12.0)),
        (Vec3::new(-50.0, -5.0, -1.0), Vec3::new(50.0, 85.0, 0.0)),
    ]
}

/// The walls among [`hzb_occluders`] (the last box is the ground, always an occluder).
pub const HZB_WALLS: usize = 3;

/// Wall `i`'s footprint in the plan: the segment along its long side through its middle.
pub fn hzb_wall_plan(i: usize) -> Option<(glam::Vec2, glam::Vec2)> {
    let (lo, hi) = *hzb_occluders().get(i)?;
    let c = (lo + hi) * 0.5;
    Some(if hi.x - lo.x >= hi.y - lo.y {
        (glam::Vec2::new(lo.x, c.y), glam::Vec2::new(hi.x, c.y))
    } else {
        (glam::Vec2::new(c.x, lo.y), glam::Vec2::new(c.x, hi.y))
    })
}

/// The boxes rendered into the pyramid when `k` walls are wanted (0: all): the `k` walls
/// subtending the largest angles from the eye (8.1.4, `visibility::occluders::select`), and
/// the ground. Ascending indices into [`hzb_occluders`].
pub fn hzb_selected_occluders(k: usize) -> Vec<usize> {
    let all = hzb_occluders().len();
    if k == 0 || k >= HZB_WALLS {
        return (0..all).collect();
    }
    let eye = hzb_camera().eye;
    let plans: Vec<_> = (0..HZB_WALLS).filter_map(hzb_wall_plan).collect();
    let mut chosen = crate::visibility::occluders::select(glam::Vec2::new(eye.x, eye.y), &plans, k);
    chosen.extend(HZB_WALLS..all);
    chosen.sort_unstable();
    chosen
}

/// Low behind the walls, looking over the field.
pub fn hzb_camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, -34.0, 11.0),
        center: Vec3::new(0.0, 12.0, 0.0),
        up: Vec3::Z,
        fovy_degrees: 60.0,
        near: 0.5,
        far: 200.0,
    }
}

/// The instance mesh: a sphere of radius 0.5 (scaled by each instance's radius).
pub fn hzb_mesh() -> Mesh {
    Mesh::sphere(0.5, 12, 8)
}

/// `(width, height)` of each pyramid level over a `w × h` depth buffer, level 0 first.
pub fn hzb_level_sizes(w: u32, h: u32) -> Vec<(u32, u32)> {
    let mut out = vec![(w.max(1), h.max(1))];
    while let Some(&(lw, lh)) = out.last() {
        if (lw == 1 && lh == 1) || out.len() == MAX_LEVELS {
            break;
        }
        out.push((lw.div_ceil(2), lh.div_ceil(2)));
    }
    out
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct CullBlock {
    view_proj: [f32; 16],
    info: [i32; 4],
    draw: [u32; 4],
    levels: [[i32; 4]; MAX_LEVELS],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ReducePush {
    src_offset: [i32; 2],
    src_size: [i32; 2],
    dst_offset: [i32; 2],
    dst_size: [i32; 2],
    from_depth: i32,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct DrawPush {
    view_proj: [f32; 16],
    view: [f32; 16],
}

struct HzbCulling {
    depth: Image,
    atlas: Image,
    occluder_pass: RenderPass,
    occluder_fbs: Vec<Framebuffer>,
    instance_pass: RenderPass,
    instance_fbs: Vec<Framebuffer>,
    walls_pipeline: Pipeline,
    walls_sets: crate::vk::pipeline::DescriptorSets,
    /// The walls pipeline of the instance pass (walls that are not occluders).
    late_walls: (Pipeline, crate::vk::pipeline::DescriptorSets),
    walls: Vec<MeshBuffers>,
    /// Whether each wall goes into the pyramid (else it is drawn with the instances).
    occluding: Vec<bool>,
    reduce: Pipeline,
    reduce_sets: crate::vk::pipeline::DescriptorSets,
    cull: Pipeline,
    cull_sets: crate::vk::pipeline::DescriptorSets,
    draw: Pipeline,
    draw_sets: crate::vk::pipeline::DescriptorSets,
    sphere: MeshBuffers,
    instances: Buffer,
    commands: Buffer,
    count: Buffer,
    visible: Buffer,
    cull_block: Buffer,
    levels: Vec<(u32, u32, u32, u32)>,
    n: u32,
    culling: bool,
    compact: bool,
    extent: vk::Extent2D,
    assumed: bool,
    _materials: [Buffer; 2],
    _sampler: Sampler,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "hzb-culling";
    let ctx = setup.ctx;
    let features = ctx.features();
    let compact = features.draw_indirect_count && setup.params.text("draw") != "multi";
    let multi = features.multi_draw_indirect && features.draw_indirect_first_instance;
    if !(compact || multi) {
        return Err(Error::Unsupported(format!(
            "hzb-culling needs drawIndirectCount, or multiDrawIndirect and drawIndirectFirstInstance, which this device ({}) lacks",
            ctx.device_name()
        )));
    }
    let n = u32::try_from(setup.params.int("instances"))
        .map_err(|_| Error::Parameter("hzb-culling: bad instance count".into()))?
        .clamp(1, MAX_HZB_INSTANCES);
    let (w, h) = (setup.extent.width, setup.extent.height);
    let depth = Image::new(
        ctx,
        ImageDesc::new_2d(
            w,
            h,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        )
        .samples(setup.samples),
        &format!("{name}.depth"),
    )?;
    if setup.samples > 1 {
        return Err(Error::Parameter(
            "hzb-culling: the pyramid reads the depth texel by texel; it renders single-sampled"
                .into(),
        ));
    }
    let sizes = hzb_level_sizes(w, h);
    // Level 0 at the origin, the others in a column to its right.
    let mut levels = Vec::new();
    let (mut y, mut atlas_w) = (0u32, w);
    for (k, &(lw, lh)) in sizes.iter().enumerate() {
        if k == 0 {
            levels.push((0, 0, lw, lh));
        } else {
            levels.push((w, y, lw, lh));
            y += lh;
            atlas_w = atlas_w.max(w + lw);
        }
    }
    let atlas = Image::new(
        ctx,
        ImageDesc::new_2d(
            atlas_w,
            h.max(y),
            ATLAS_FORMAT,
            vk::ImageUsageFlags::STORAGE,
        ),
        &format!("{name}.pyramid"),
    )?;
    // Pass 1 clears and stores depth for the pyramid; pass 2 loads both attachments.
    let clear = [0.6, 0.7, 0.85, 1.0];
    let output = setup.output_attachment(clear);
    let occluder_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.occluders"),
            vec![
                output,
                Attachment::depth("depth", DEPTH_FORMAT)
                    .store(vk::AttachmentStoreOp::STORE)
                    .before(Access::DepthAttachmentWrite),
            ],
        ),
    )?;
    let instance_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.instances"),
            vec![
                setup
                    .output_attachment(clear)
                    .load(vk::AttachmentLoadOp::LOAD),
                Attachment::depth("depth", DEPTH_FORMAT)
                    .load(vk::AttachmentLoadOp::LOAD)
                    .before(Access::ComputeShaderRead),
            ],
        ),
    )?;
    let fbs = |rp: &RenderPass, label: &str| {
        setup
            .outputs
            .iter()
            .enumerate()
            .map(|(i, out)| {
                rp.framebuffer(
                    &[out.view(), depth.view()],
                    setup.extent,
                    &format!("{name}.{label}.fb{i}"),
                )
            })
            .collect::<Result<Vec<_>>>()
    };
    let occluder_fbs = fbs(&occluder_pass, "occluders")?;
    let instance_fbs = fbs(&instance_pass, "instances")?;

    let camera = hzb_camera();
    let light = Vec3::new(20.0, -40.0, 50.0);
    let material = |front: [f32; 3], label: &str| {
        let m = lit_material(
            &camera,
            light,
            [0.2, 0.8, 0.25, 30.0],
            front,
            [0.3, 0.3, 0.3],
        );
        uniform_buffer(ctx, &m, &format!("{name}.{label}.material"))
    };
    let materials = [
        material([0.62, 0.6, 0.58], "walls")?,
        material([0.85, 0.35, 0.2], "instances")?,
    ];
    // One walls pipeline per render pass: the two passes' external dependencies differ, which
    // makes them incompatible for a pipeline.
    let walls_for =
        |rp: &RenderPass, label: &str| -> Result<(Pipeline, crate::vk::pipeline::DescriptorSets)> {
            let p = Pipeline::graphics(
                ctx,
                &GraphicsPipelineDesc::new(
                    &format!("{name}.{label}"),
                    &["common/mesh.vert", "common/lit.frag"],
                )
                .vertex(VertexLayout::mesh())
                .cull(vk::CullModeFlags::BACK)
                .depth(),
                rp.raw,
                0,
            )?;
            let sets = p
                .layout
                .allocate_sets(0, 1, &format!("{name}.{label}.set0"))?;
            p.layout.write_buffer(sets.first()?, 0, 0, &materials[0])?;
            Ok((p, sets))
        };
    let (walls_pipeline, walls_sets) = walls_for(&occluder_pass, "walls")?;
    let late_walls = walls_for(&instance_pass, "late-walls")?;
    let chosen = hzb_selected_occluders(setup.params.int("occluders").max(0) as usize);
    let occluding: Vec<bool> = (0..hzb_occluders().len())
        .map(|i| chosen.contains(&i))
        .collect();
    let walls = hzb_occluders()
        .iter()
        .enumerate()
        .map(|(i, (lo, hi))| {
            MeshBuffers::new(ctx, &Mesh::cube(*lo, *hi - *lo), &format!("{name}.wall{i}"))
        })
        .collect::<Result<Vec<_>>>()?;

    let sampler = nearest_sampler(ctx, name)?;
    let reduce = Pipeline::compute(ctx, &format!("{name}.reduce"), "ch08/hzb-reduce.comp")?;
    let reduce_sets = reduce
        .layout
        .allocate_sets(0, 1, &format!("{name}.reduce.set0"))?;
    reduce.layout.write_image(
        reduce_sets.first()?,
        0,
        0,
        depth.view(),
        Some(&sampler),
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    )?;
    reduce.layout.write_image(
        reduce_sets.first()?,
        0,
        1,
        atlas.view(),
        None,
        vk::ImageLayout::GENERAL,
    )?;

    let spheres = hzb_instances(n);
    let instances = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&spheres),
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &format!("{name}.instances"),
    )?;
    let commands = Buffer::new(
        ctx,
        BufferDesc::new(
            u64::from(n.max(1)) * 20,
            vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER,
        ),
        &format!("{name}.commands"),
    )?;
    let count = Buffer::new(
        ctx,
        BufferDesc::new(
            4,
            vk::BufferUsageFlags::STORAGE_BUFFER
                | vk::BufferUsageFlags::INDIRECT_BUFFER
                | vk::BufferUsageFlags::TRANSFER_DST,
        )
        .location(MemoryLocation::GpuToCpu),
        &format!("{name}.count"),
    )?;
    let visible = Buffer::new(
        ctx,
        BufferDesc::new(
            u64::from(n.max(1)) * 4,
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )
        .location(MemoryLocation::GpuToCpu),
        &format!("{name}.visible"),
    )?;
    let sphere = MeshBuffers::new(ctx, &hzb_mesh(), &format!("{name}.sphere"))?;
    let mut block = CullBlock {
        view_proj: (camera.projection_vulkan(setup.aspect()) * camera.view()).to_cols_array(),
        info: [w as i32, h as i32, levels.len() as i32, n as i32],
        draw: [
            sphere.count,
            u32::from(setup.params.bool("cull")),
            u32::from(compact),
            0,
        ],
        levels: [[0; 4]; MAX_LEVELS],
    };
    for (k, &(x, y, lw, lh)) in levels.iter().enumerate() {
        block.levels[k] = [x as i32, y as i32, lw as i32, lh as i32];
    }
    let cull_block = Buffer::with_data(
        ctx,
        bytemuck::bytes_of(&block),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.cull-block"),
    )?;
    let cull = Pipeline::compute(ctx, &format!("{name}.cull"), "ch08/hzb-cull.comp")?;
    let cull_sets = cull
        .layout
        .allocate_sets(0, 1, &format!("{name}.cull.set0"))?;
    let cs = cull_sets.first()?;
    cull.layout
        .write_image(cs, 0, 0, atlas.view(), None, vk::ImageLayout::GENERAL)?;
    cull.layout.write_buffer(cs, 0, 1, &cull_block)?;
    cull.layout.write_buffer(cs, 0, 2, &instances)?;
    cull.layout.write_buffer(cs, 0, 3, &commands)?;
    cull.layout.write_buffer(cs, 0, 4, &count)?;
    cull.layout.write_buffer(cs, 0, 5, &visible)?;

    let draw = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.draw"),
            &["ch08/hzb-instance.vert", "common/lit.frag"],
        )
        .vertex(VertexLayout::mesh())
        .cull(vk::CullModeFlags::BACK)
        .depth(),
        instance_pass.raw,
        0,
    )?;
    let draw_sets = draw
        .layout
        .allocate_sets(0, 1, &format!("{name}.draw.set0"))?;
    draw.layout
        .write_buffer(draw_sets.first()?, 0, 0, &materials[1])?;
    draw.layout
        .write_buffer(draw_sets.first()?, 0, 2, &instances)?;
    Ok(Box::new(HzbCulling {
        depth,
        atlas,
        occluder_pass,
        occluder_fbs,
        instance_pass,
        instance_fbs,
        walls_pipeline,
        walls_sets,
        late_walls,
        walls,
        occluding,
        reduce,
        reduce_sets,
        cull,
        cull_sets,
        draw,
        draw_sets,
        sphere,
        instances,
        commands,
        count,
        visible,
        cull_block,
        levels,
        n,
        culling: setup.params.bool("cull"),
        compact,
        extent: setup.extent,
        assumed: false,
        _materials: materials,
        _sampler: sampler,
    }))
}

impl HzbCulling {
    /// Draws the walls that are (`occluding`) or are not occluders; pipeline bound.
    fn draw_walls(&self, d: &ash::Device, cmd: vk::CommandBuffer, occluding: bool) {
        for (w, &o) in self.walls.iter().zip(&self.occluding) {
            if o == occluding {
                w.bind(d, cmd);
                // SAFETY: inside a render pass of the walls pipeline's compatible passes.
                unsafe { d.cmd_draw_indexed(cmd, w.count, 1, 0, 0, 0) };
            }
        }
    }
}

impl Technique for HzbCulling {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let cmd = frame.cmd;
        let slot = frame.slot;
        let camera = hzb_camera();
        let aspect = self.extent.width as f32 / self.extent.height.max(1) as f32;
        let view = frame.view(&camera);
        let vp = camera.projection_vulkan(aspect) * view;
        if !self.assumed {
            // Uploaded at creation: their upload made them visible to every reader.
            frame
                .tracker()
                .assume_buffer(&self.instances, Access::AnyRead);
            frame
                .tracker()
                .assume_buffer(&self.cull_block, Access::AnyRead);
            self.assumed = true;
        }

        // 1. The occluders.
        let fb = self.occluder_fbs.get(slot).ok_or_else(|| {
            Error::Parameter(format!("hzb-culling: no framebuffer for slot {slot}"))
        })?;
        let output = frame.output;
        frame.begin(
            Pass::new("occluders").render_pass(&self.occluder_pass, &[output, &self.depth]),
        )?;
        self.occluder_pass.begin(cmd, fb);
        self.walls_pipeline.bind(cmd, &self.walls_sets.sets);
        self.walls_pipeline.push(
            cmd,
            &crate::techniques::kit::Transform { mvp: vp, mv: view },
        )?;
        self.draw_walls(d, cmd, true);
        self.occluder_pass.end(cmd);
        frame.end_pass();

        // 2. The pyramid, a dispatch per level.
        frame.begin(
            Pass::new("pyramid")
                .image(&self.depth, Access::ComputeShaderRead)
                .image(&self.atlas, Access::ComputeShaderWrite),
        )?;
        self.reduce.bind(cmd, &self.reduce_sets.sets);
        for k in 0..self.levels.len() {
            if k > 0 {
                // The level just written is read by the next dispatch: write → read barrier.
                frame.sync(
                    Pass::new("pyramid.level").image(&self.atlas, Access::ComputeShaderWrite),
                )?;
            }
            let (dx, dy, dw, dh) = self.levels[k];
            let (sx, sy, sw, sh) = if k == 0 {
                (0, 0, 0, 0)
            } else {
                self.levels[k - 1]
            };
            let push = ReducePush {
                src_offset: [sx as i32, sy as i32],
                src_size: [sw as i32, sh as i32],
                dst_offset: [dx as i32, dy as i32],
                dst_size: [dw as i32, dh as i32],
                from_depth: i32::from(k == 0),
            };
            self.reduce.push(cmd, &push)?;
            // SAFETY: compute pipeline bound, outside a render pass.
            unsafe { d.cmd_dispatch(cmd, dw.div_ceil(8), dh.div_ceil(8), 1) };
        }
        frame.end_pass();

        // 3. The cull: zero the count, one invocation per instance.
        frame.begin(Pass::new("cull").buffer(&self.count, Access::TransferWrite))?;
        // SAFETY: outside a render pass; the count buffer is a transfer destination.
        unsafe { d.cmd_fill_buffer(cmd, self.count.raw(), 0, 4, 0) };
        frame.sync(
            Pass::new("cull.dispatch")
                .image(&self.atlas, Access::ComputeShaderWrite)
                .buffer(&self.instances, Access::ComputeShaderRead)
                .buffer(&self.cull_block, Access::ComputeShaderRead)
                .buffer(&self.count, Access::ComputeShaderWrite)
                .buffer(&self.commands, Access::ComputeShaderWrite)
                .buffer(&self.visible, Access::ComputeShaderWrite),
        )?;
        self.cull.bind(cmd, &self.cull_sets.sets);
        // SAFETY: compute pipeline bound, outside a render pass.
        unsafe { d.cmd_dispatch(cmd, self.n.div_ceil(64).max(1), 1, 1) };
        frame.end_pass();

        // 4. The survivors.
        let fb = self.instance_fbs.get(slot).ok_or_else(|| {
            Error::Parameter(format!("hzb-culling: no framebuffer for slot {slot}"))
        })?;
        frame.begin(
            Pass::new("instances")
                .buffer(&self.commands, Access::IndirectRead)
                .buffer(&self.count, Access::IndirectRead)
                .buffer(&self.visible, Access::HostRead)
                .buffer(&self.instances, Access::VertexShaderRead)
                .render_pass(&self.instance_pass, &[output, &self.depth]),
        )?;
        self.instance_pass.begin(cmd, fb);
        self.draw.bind(cmd, &self.draw_sets.sets);
        self.draw.push(
            cmd,
            &DrawPush {
                view_proj: vp.to_cols_array(),
                view: view.to_cols_array(),
            },
        )?;
        self.sphere.bind(d, cmd);
        // SAFETY: inside the render pass; the command and count buffers were written by the
        // cull dispatch, made visible to indirect reads by this pass's barrier.
        unsafe {
            if self.compact {
                d.cmd_draw_indexed_indirect_count(
                    cmd,
                    self.commands.raw(),
                    0,
                    self.count.raw(),
                    0,
                    self.n,
                    20,
                );
            } else {
                d.cmd_draw_indexed_indirect(cmd, self.commands.raw(), 0, self.n, 20);
            }
        }
        // The walls that were not occluders, with the instances.
        if self.occluding.iter().any(|o| !o) {
            let (p, sets) = &self.late_walls;
            p.bind(cmd, &sets.sets);
            p.push(
                cmd,
                &crate::techniques::kit::Transform { mvp: vp, mv: view },
            )?;
            self.draw_walls(d, cmd, false);
        }
        self.instance_pass.end(cmd);
        frame.end_pass();
        Ok(())
    }

    fn results(&self) -> Option<serde_json::Value> {
        let bytes = self.visible.mapped()?;
        let visible: Vec<u32> = bytes
            .chunks_exact(4)
            .take(self.n as usize)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        let count = self
            .count
            .mapped()
            .and_then(|b| b.get(..4))
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]));
        Some(serde_json::json!({
            "instances": self.n,
            "cull": self.culling,
            "draw_indirect_count": self.compact,
            "drawn": visible.iter().filter(|&&v| v != 0).count(),
            "draw_count": if self.compact { count } else { None },
            "visible": visible,
        }))
    }
}

const DRAWS: [&str; 2] = ["count", "multi"];

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "hzb-culling",
    section: "8.4",
    description: "a z-pyramid of the occluders' depth built by compute, instance boxes culled against it on the GPU, survivors drawn by vkCmdDrawIndexedIndirectCount",
    params: &[
        ParamSpec {
            name: "instances",
            kind: ParamKind::Int {
                min: 1,
                max: MAX_HZB_INSTANCES as i64,
            },
            default: "4096",
            help: "spheres scattered behind the walls (seeded)",
        },
        ParamSpec {
            name: "occluders",
            kind: ParamKind::Int { min: 0, max: 3 },
            default: "0",
            help: "walls rendered into the pyramid, chosen by subtended angle (8.1.4); 0: all; the others are drawn after the cull",
        },
        ParamSpec {
            name: "draw",
            kind: ParamKind::Choice(&DRAWS),
            default: "count",
            help: "count: compacted commands and vkCmdDrawIndexedIndirectCount (where the device has drawIndirectCount); multi: one command per instance, instanceCount 0 or 1, vkCmdDrawIndexedIndirect",
        },
        ParamSpec {
            name: "cull",
            kind: ParamKind::Bool,
            default: "true",
            help: "test against the pyramid, or draw every instance through the same path",
        },
    ],
    msaa: Msaa::No("the pyramid reads the occluders' depth texel by texel"),
    features: &[],
    create,
};
