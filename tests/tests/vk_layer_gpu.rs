//! The Vulkan layer's second-half features on the GPU, each checked by what it computes, with
//! the Khronos validation layer and synchronization validation on (any message fails):
//! - indirect draws and dispatches whose commands a compute shader wrote, synchronized by the
//!   pass tracker, drawing per-instance vertex data (binding 1, input rate INSTANCE);
//! - transform feedback capturing a vertex shader's outputs (compared with the CPU), the counter
//!   drawing them again with `vkCmdDrawIndirectByteCountEXT`, and a second vertex stream;
//! - 4x MSAA resolved by the render pass: edge pixels hold the fraction of covered samples;
//! - a depth attachment bound read-only and read as an input attachment in the same subpass;
//! - storage buffers and images read and written in every graphics stage (vertex,
//!   tessellation control and evaluation, geometry, fragment), merged by the tracker;
//! - 3D images written by a compute shader, 2D arrays rendered layered by a geometry shader and
//!   one layer through a layer view.
use renderer::vk::passes::Seam;
use renderer::vk::readback::Readback;
use renderer::vk::render_pass::Framebuffer;
use renderer::vk::{
    vk, Access, AllocatorKind, Attachment, Buffer, BufferDesc, Context, GraphicsPipelineDesc,
    Image, ImageDesc, MemoryLocation, Pass, Pipeline, Pixels, RenderPass, RenderPassDesc, Subpass,
    SubpassDependency, Tracker, TransformFeedback, VertexLayout,
};
use tests::{assert_clean, context, rgba32f, rgba8};

const RGBA8: vk::Format = vk::Format::R8G8B8A8_UNORM;
const N: u32 = 32;

fn bytes_f32(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn u32s(b: &[u8]) -> Vec<u32> {
    b.chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

fn f32s(b: &[u8]) -> Vec<f32> {
    b.chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Push constants of test/pc.vert: up to six clip-space vertices and one color.
fn pc(vertices: &[[f32; 4]], color: [f32; 4]) -> [f32; 28] {
    let mut out = [0.0; 28];
    for (i, v) in vertices.iter().take(6).enumerate() {
        out[4 * i..4 * i + 4].copy_from_slice(v);
    }
    out[24..].copy_from_slice(&color);
    out
}

/// The two triangles of the rectangle x0..x1, y0..y1 (clip space) at depth z.
fn rect(x0: f32, y0: f32, x1: f32, y1: f32, z: f32) -> [[f32; 4]; 6] {
    [
        [x0, y0, z, 1.0],
        [x1, y0, z, 1.0],
        [x1, y1, z, 1.0],
        [x0, y0, z, 1.0],
        [x1, y1, z, 1.0],
        [x0, y1, z, 1.0],
    ]
}

fn host_buffer(ctx: &Context, size: u64, usage: vk::BufferUsageFlags, name: &str) -> Buffer {
    let b = Buffer::new(
        ctx,
        BufferDesc::new(size, usage).location(MemoryLocation::GpuToCpu),
        name,
    )
    .unwrap();
    b.write(0, &vec![0u8; size as usize]).unwrap();
    b
}

/// A color target of `n`² texels that a render pass leaves in TransferRead for a readback.
fn target(ctx: &Context, n: u32, format: vk::Format, name: &str) -> Image {
    Image::new(
        ctx,
        ImageDesc::new_2d(
            n,
            n,
            format,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
        name,
    )
    .unwrap()
}

fn framebuffer(rp: &RenderPass, views: &[vk::ImageView], n: u32, name: &str) -> Framebuffer {
    rp.framebuffer(
        views,
        vk::Extent2D {
            width: n,
            height: n,
        },
        name,
    )
    .unwrap()
}

/// The barrier the tracker derived for `resource` at the seam of `pass`.
fn barrier<'a>(
    log: &'a [Seam],
    pass: &str,
    resource: &str,
) -> &'a renderer::vk::passes::DerivedBarrier {
    log.iter()
        .find(|s| s.pass == pass)
        .unwrap_or_else(|| panic!("no seam '{pass}'"))
        .barriers
        .iter()
        .find(|b| b.resource == resource)
        .unwrap_or_else(|| panic!("no barrier for '{resource}' before '{pass}'"))
}

/// A compute shader writes a VkDrawIndirectCommand (6 vertices, 3 instances) and a
/// VkDispatchIndirectCommand (5 groups); a second compute shader is dispatched from it and the
/// draw reads it, each synchronized by the tracker. The draw takes a unit quad per vertex and
/// (offset, color) per instance from binding 1: exactly three quads appear, in their colors —
/// the fourth instance in the buffer is not drawn because the GPU-written count says 3.
#[test]
fn indirect_draw_and_dispatch_written_by_a_compute_shader() {
    let ctx = context(AllocatorKind::Gpu);
    let color = target(&ctx, N, RGBA8, "indirect.target");
    let rp = RenderPass::new(
        &ctx,
        RenderPassDesc::single(
            "indirect.pass",
            vec![Attachment::color("target", RGBA8, [0.0, 0.0, 0.0, 1.0])
                .after(Access::TransferRead)],
        ),
    )
    .unwrap();
    let fb = framebuffer(&rp, &[color.view()], N, "indirect.fb");
    let write = Pipeline::compute(&ctx, "indirect.write", "test/indirect.comp").unwrap();
    let fill = Pipeline::compute(&ctx, "indirect.fill", "test/indirect-fill.comp").unwrap();
    let per_instance = VertexLayout {
        stride: 40,
        attributes: vec![
            (1, vk::Format::R32G32_SFLOAT, 0),
            (2, vk::Format::R32G32B32A32_SFLOAT, 8),
            // Not read by the shader: left out of the pipeline.
            (3, vk::Format::R32G32B32A32_SFLOAT, 24),
        ],
    };
    let draw = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("indirect.draw", &["test/instanced.vert", "test/color.frag"])
            .vertex(VertexLayout {
                stride: 8,
                attributes: vec![(0, vk::Format::R32G32_SFLOAT, 0)],
            })
            .instanced(per_instance),
        rp.raw,
        0,
    )
    .unwrap();

    let commands = host_buffer(
        &ctx,
        32,
        vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::INDIRECT_BUFFER,
        "indirect.commands",
    );
    let filled = host_buffer(
        &ctx,
        64 * 4,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        "indirect.filled",
    );
    // A quad of 8×8 pixels (0.5 in clip space) as two triangles.
    let quad = [
        0.0, 0.0, 0.5, 0.0, 0.5, 0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.5f32,
    ];
    let quad = Buffer::with_data(
        &ctx,
        &bytes_f32(&quad),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        "indirect.quad",
    )
    .unwrap();
    // (offset, color, unused) per instance; the 4th is beyond the GPU-written instance count.
    let instances: [([f32; 2], [f32; 4]); 4] = [
        ([-0.75, -0.75], [1.0, 0.0, 0.0, 1.0]),
        ([0.0, -0.75], [0.0, 1.0, 0.0, 1.0]),
        ([-0.75, 0.0], [0.0, 0.0, 1.0, 1.0]),
        ([0.25, 0.25], [1.0, 1.0, 1.0, 1.0]),
    ];
    let inst: Vec<f32> = instances
        .iter()
        .flat_map(|(o, c)| o.iter().chain(c).copied().chain([9.0; 4]))
        .collect();
    let inst = Buffer::with_data(
        &ctx,
        &bytes_f32(&inst),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        "indirect.instances",
    )
    .unwrap();
    let wsets = write
        .layout
        .allocate_sets(0, 1, "indirect.write.sets")
        .unwrap();
    let wset = wsets.first().unwrap();
    write.layout.write_buffer(wset, 0, 0, &commands).unwrap();
    let fsets = fill
        .layout
        .allocate_sets(0, 1, "indirect.fill.sets")
        .unwrap();
    let fset = fsets.first().unwrap();
    fill.layout.write_buffer(fset, 0, 0, &filled).unwrap();
    let readback = Readback::new(&ctx, N, N, RGBA8, "indirect.readback").unwrap();

    let mut tracker = Tracker::new();
    tracker.start_log();
    let d = ctx.device();
    ctx.one_shot("indirect", |cmd| {
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("write commands").buffer(&commands, Access::ComputeShaderWrite),
        )?;
        write.bind(cmd, &[wset]);
        write.push(cmd, &[6u32, 3, 5])?;
        // SAFETY: cmd is recording with the compute pipeline and its set bound.
        unsafe { d.cmd_dispatch(cmd, 1, 1, 1) };

        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("indirect dispatch")
                .buffer(&commands, Access::IndirectRead)
                .buffer(&filled, Access::ComputeShaderWrite),
        )?;
        fill.bind(cmd, &[fset]);
        // SAFETY: the dispatch command lies at byte 16 of the buffer.
        unsafe { d.cmd_dispatch_indirect(cmd, commands.raw(), 16) };

        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("indirect draw")
                .buffer(&commands, Access::IndirectRead)
                .render_pass(&rp, &[&color]),
        )?;
        rp.begin(cmd, &fb);
        draw.bind(cmd, &[]);
        // SAFETY: inside the render pass with the instanced pipeline bound.
        unsafe {
            d.cmd_bind_vertex_buffers(cmd, 0, &[quad.raw(), inst.raw()], &[0, 0]);
            d.cmd_draw_indirect(cmd, commands.raw(), 0, 1, 16);
        }
        rp.end(cmd);

        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("host")
                .buffer(&commands, Access::HostRead)
                .buffer(&filled, Access::HostRead),
        )?;
        readback.record(&ctx, cmd, &color);
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);

    let log = tracker.take_log();
    let b = barrier(&log, "indirect dispatch", "indirect.commands");
    assert_eq!(b.src_stage, vk::PipelineStageFlags::COMPUTE_SHADER);
    assert_eq!(b.src_access, vk::AccessFlags::SHADER_WRITE);
    assert_eq!(b.dst_stage, vk::PipelineStageFlags::DRAW_INDIRECT);
    assert_eq!(b.dst_access, vk::AccessFlags::INDIRECT_COMMAND_READ);
    assert!(
        log.iter()
            .find(|s| s.pass == "indirect draw")
            .is_some_and(|s| s.barriers.is_empty()),
        "the second indirect read needs no barrier"
    );

    assert_eq!(
        u32s(commands.mapped().unwrap())[..7],
        [6, 3, 0, 0, 5, 1, 1],
        "the commands the compute shader wrote"
    );
    let values = u32s(filled.mapped().unwrap());
    for (i, v) in values.iter().enumerate() {
        let want = if i < 40 { i as u32 + 1 } else { 0 };
        assert_eq!(*v, want, "invocation {i} of the 5 indirect groups of 8");
    }

    let img = rgba8(readback.pixels().unwrap());
    // Quad i covers pixels [x0, x0+8) × [y0, y0+8), x0 = (offset + 1) · 16.
    let inside = |x: u32, y: u32, i: usize| {
        let (o, _) = instances[i];
        let (x0, y0) = (((o[0] + 1.0) * 16.0) as u32, ((o[1] + 1.0) * 16.0) as u32);
        (x0..x0 + 8).contains(&x) && (y0..y0 + 8).contains(&y)
    };
    for (x, y, p) in img.enumerate_pixels() {
        let want = match (0..3).find(|&i| inside(x, y, i)) {
            Some(i) => instances[i].1.map(|c| (c * 255.0) as u8),
            None => [0, 0, 0, 255],
        };
        assert_eq!(p.0, want, "pixel ({x}, {y})");
    }
}

/// Transform feedback: the vertex shader's three positions are captured (rasterizer discard),
/// equal the CPU's evaluation of the same expression, the counter holds 3 · 16 bytes, and a
/// byte-count draw renders the captured triangle from that counter. Where the device has
/// geometry streams, a geometry shader's stream 1 is captured as well.
#[test]
fn transform_feedback_captures_vertex_outputs() {
    let ctx = context(AllocatorKind::Gpu);
    assert_eq!(
        ctx.transform_feedback().is_some(),
        ctx.features().transform_feedback
    );
    let Ok(xfb) = TransformFeedback::new(&ctx) else {
        eprintln!(
            "{}: no VK_EXT_transform_feedback, skipped",
            ctx.device_name()
        );
        return;
    };
    assert!(xfb.properties().max_transform_feedback_buffers >= 1);

    // Capture: a render pass without attachments, a vertex shader only, rasterizer discard.
    let capture_rp = RenderPass::new(&ctx, RenderPassDesc::single("xfb.capture", vec![])).unwrap();
    let capture_fb = framebuffer(&capture_rp, &[], N, "xfb.capture.fb");
    let capture = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("xfb.capture", &["test/xfb.vert"])
            .rasterizer_discard()
            .blend(vec![]),
        capture_rp.raw,
        0,
    )
    .unwrap();
    let color = target(&ctx, N, RGBA8, "xfb.target");
    let rp = RenderPass::new(
        &ctx,
        RenderPassDesc::single(
            "xfb.draw",
            vec![Attachment::color("target", RGBA8, [0.0, 0.0, 0.0, 1.0])
                .after(Access::TransferRead)],
        ),
    )
    .unwrap();
    let fb = framebuffer(&rp, &[color.view()], N, "xfb.draw.fb");
    let replay = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("xfb.replay", &["test/captured.vert", "test/white.frag"])
            .vertex(VertexLayout {
                stride: 16,
                attributes: vec![(0, vk::Format::R32G32B32A32_SFLOAT, 0)],
            }),
        rp.raw,
        0,
    )
    .unwrap();
    let captured = host_buffer(
        &ctx,
        64,
        vk::BufferUsageFlags::TRANSFORM_FEEDBACK_BUFFER_EXT | vk::BufferUsageFlags::VERTEX_BUFFER,
        "xfb.captured",
    );
    let counter = host_buffer(
        &ctx,
        16,
        vk::BufferUsageFlags::TRANSFORM_FEEDBACK_COUNTER_BUFFER_EXT
            | vk::BufferUsageFlags::INDIRECT_BUFFER,
        "xfb.counter",
    );
    let readback = Readback::new(&ctx, N, N, RGBA8, "xfb.readback").unwrap();
    let (scale, offset) = ([0.7f32, 0.6], [0.1f32, -0.05]);
    let byte_count_draw = xfb.properties().transform_feedback_draw == vk::TRUE;

    let mut tracker = Tracker::new();
    tracker.start_log();
    let d = ctx.device();
    ctx.one_shot("xfb", |cmd| {
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("capture")
                .buffer(&captured, Access::TransformFeedbackWrite)
                .buffer(&counter, Access::TransformFeedbackCounterWrite)
                .render_pass(&capture_rp, &[]),
        )?;
        capture_rp.begin(cmd, &capture_fb);
        capture.bind(cmd, &[]);
        capture.push(cmd, &[scale[0], scale[1], offset[0], offset[1]])?;
        xfb.bind_buffers(cmd, 0, &[(&captured, 0, 48)])?;
        xfb.begin(cmd, 0, &[])?;
        // SAFETY: inside the render pass, capture pipeline bound.
        unsafe { d.cmd_draw(cmd, 3, 1, 0, 0) };
        xfb.end(cmd, 0, &[Some((&counter, 0))])?;
        capture_rp.end(cmd);

        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("replay")
                .buffer(&captured, Access::VertexBufferRead)
                .buffer(&counter, Access::TransformFeedbackCounterRead)
                .render_pass(&rp, &[&color]),
        )?;
        rp.begin(cmd, &fb);
        replay.bind(cmd, &[]);
        // SAFETY: inside the render pass, replay pipeline bound.
        unsafe { d.cmd_bind_vertex_buffers(cmd, 0, &[captured.raw()], &[0]) };
        if byte_count_draw {
            xfb.draw_indirect_byte_count(cmd, 1, 0, &counter, 0, 0, 16)?;
        } else {
            // SAFETY: as above.
            unsafe { d.cmd_draw(cmd, 3, 1, 0, 0) };
        }
        rp.end(cmd);

        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("host")
                .buffer(&captured, Access::HostRead)
                .buffer(&counter, Access::HostRead),
        )?;
        readback.record(&ctx, cmd, &color);
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);

    let log = tracker.take_log();
    let b = barrier(&log, "replay", "xfb.captured");
    assert_eq!(b.src_stage, vk::PipelineStageFlags::TRANSFORM_FEEDBACK_EXT);
    assert_eq!(b.src_access, vk::AccessFlags::TRANSFORM_FEEDBACK_WRITE_EXT);
    assert_eq!(b.dst_stage, vk::PipelineStageFlags::VERTEX_INPUT);
    let b = barrier(&log, "replay", "xfb.counter");
    assert_eq!(
        b.src_access,
        vk::AccessFlags::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT
    );

    // The CPU evaluation of test/xfb.vert.
    let base = [[-1.0f32, -1.0], [1.0, -0.5], [-0.25, 1.0]];
    let cpu: Vec<[f32; 4]> = base
        .iter()
        .enumerate()
        .map(|(i, b)| {
            [
                b[0] * scale[0] + offset[0],
                b[1] * scale[1] + offset[1],
                0.125 * i as f32,
                1.0,
            ]
        })
        .collect();
    let gpu = f32s(&captured.mapped().unwrap()[..48]);
    for (i, want) in cpu.iter().enumerate() {
        for c in 0..4 {
            let got = gpu[4 * i + c];
            assert!(
                (got - want[c]).abs() <= 1e-6,
                "vertex {i} component {c}: captured {got}, CPU {}",
                want[c]
            );
        }
    }
    assert_eq!(
        u32s(counter.mapped().unwrap())[0],
        48,
        "the counter holds the bytes captured"
    );

    // The replayed triangle: its centroid is white, a far corner is not.
    let img = rgba8(readback.pixels().unwrap());
    let to_px = |v: f32| ((v + 1.0) * 0.5 * N as f32) as u32;
    let cx = (cpu.iter().map(|v| v[0]).sum::<f32>()) / 3.0;
    let cy = (cpu.iter().map(|v| v[1]).sum::<f32>()) / 3.0;
    assert_eq!(img.get_pixel(to_px(cx), to_px(cy)).0, [255; 4]);
    assert_eq!(img.get_pixel(N - 1, 0).0, [0, 0, 0, 255]);
    let white = img.pixels().filter(|p| p.0 == [255; 4]).count();
    assert!(white > 100, "only {white} pixels of the replayed triangle");

    if ctx.features().geometry_streams {
        second_stream(&ctx, &xfb);
    } else {
        eprintln!(
            "{}: no geometryStreams, stream 1 not tested",
            ctx.device_name()
        );
    }
}

/// A geometry shader emitting to stream 0 and stream 1; stream 1 is captured.
fn second_stream(ctx: &Context, xfb: &TransformFeedback) {
    let rp = RenderPass::new(ctx, RenderPassDesc::single("xfb.streams", vec![])).unwrap();
    let fb = framebuffer(&rp, &[], N, "xfb.streams.fb");
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new("xfb.streams", &["test/pc.vert", "test/streams.geom"])
            .topology(vk::PrimitiveTopology::POINT_LIST)
            .rasterizer_discard()
            .blend(vec![]),
        rp.raw,
        0,
    )
    .unwrap();
    let captured = host_buffer(
        ctx,
        48,
        vk::BufferUsageFlags::TRANSFORM_FEEDBACK_BUFFER_EXT,
        "xfb.stream1",
    );
    let points = [
        [0.1, 0.2, 0.3, 1.0],
        [-0.4, 0.5, 0.25, 1.0],
        [0.6, -0.7, 0.5, 1.0f32],
    ];
    let mut tracker = Tracker::new();
    ctx.one_shot("xfb.streams", |cmd| {
        tracker.seam(
            ctx,
            cmd,
            &Pass::new("capture stream 1")
                .buffer(&captured, Access::TransformFeedbackWrite)
                .render_pass(&rp, &[]),
        )?;
        rp.begin(cmd, &fb);
        pipeline.bind(cmd, &[]);
        pipeline.push(cmd, &pc(&points, [0.0; 4]))?;
        xfb.bind_buffers(cmd, 0, &[(&captured, 0, vk::WHOLE_SIZE)])?;
        xfb.begin(cmd, 0, &[])?;
        // SAFETY: inside the render pass, pipeline bound.
        unsafe { ctx.device().cmd_draw(cmd, 3, 1, 0, 0) };
        xfb.end(cmd, 0, &[])?;
        rp.end(cmd);
        tracker.seam(
            ctx,
            cmd,
            &Pass::new("host").buffer(&captured, Access::HostRead),
        )
    })
    .unwrap();
    assert_clean(ctx);
    let got = f32s(captured.mapped().unwrap());
    for (i, p) in points.iter().enumerate() {
        for c in 0..4 {
            assert_eq!(got[4 * i + c], 2.0 * p[c], "stream 1 vertex {i}[{c}]");
        }
    }
}

/// The standard 4x sample positions (Vulkan's standardSampleLocations).
const SAMPLES_4X: [(f32, f32); 4] = [
    (0.375, 0.125),
    (0.875, 0.375),
    (0.125, 0.625),
    (0.625, 0.875),
];

/// 4x MSAA resolved by the render pass into a single-sampled image: every pixel holds the
/// fraction of its four samples the triangle covers (k/4 of white, from a CPU coverage test at
/// the standard sample positions), so edge pixels are in between and interior pixels full.
#[test]
fn msaa_resolve_averages_the_samples() {
    let ctx = context(AllocatorKind::Gpu);
    let counts = ctx.framebuffer_sample_counts();
    assert!(counts.contains(vk::SampleCountFlags::TYPE_1 | vk::SampleCountFlags::TYPE_4));
    assert!(ctx.max_sample_count().as_raw() >= 4, "Vulkan guarantees 4x");

    let ms = Image::new(
        &ctx,
        ImageDesc::new_2d(N, N, RGBA8, vk::ImageUsageFlags::COLOR_ATTACHMENT).samples(4),
        "msaa.samples",
    )
    .unwrap();
    assert_eq!(ms.samples(), vk::SampleCountFlags::TYPE_4);
    let resolved = target(&ctx, N, RGBA8, "msaa.resolved");
    let desc = RenderPassDesc::single(
        "msaa",
        vec![
            Attachment::color("samples", RGBA8, [0.0, 0.0, 0.0, 1.0])
                .samples(4)
                .resolve_to(1)
                .store(vk::AttachmentStoreOp::DONT_CARE),
            Attachment::color("resolved", RGBA8, [0.0; 4])
                .load(vk::AttachmentLoadOp::DONT_CARE)
                .after(Access::TransferRead),
        ],
    );
    assert_eq!(
        desc.subpasses[0].colors,
        vec![0],
        "the resolve target is not a color"
    );
    let rp = RenderPass::new(&ctx, desc).unwrap();
    let fb = framebuffer(&rp, &[ms.view(), resolved.view()], N, "msaa.fb");
    let pipeline = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("msaa.triangle", &["test/pc.vert", "test/color.frag"])
            .samples(4),
        rp.raw,
        0,
    )
    .unwrap();
    // A triangle with edges of several slopes, in pixels.
    let tri = [(4.3f32, 3.1f32), (28.7, 9.9), (11.2, 29.4)];
    let clip: Vec<[f32; 4]> = tri
        .iter()
        .map(|&(x, y)| [x / N as f32 * 2.0 - 1.0, y / N as f32 * 2.0 - 1.0, 0.0, 1.0])
        .collect();
    let readback = Readback::new(&ctx, N, N, RGBA8, "msaa.readback").unwrap();
    let mut tracker = Tracker::new();
    ctx.one_shot("msaa", |cmd| {
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("msaa").render_pass(&rp, &[&ms, &resolved]),
        )?;
        rp.begin(cmd, &fb);
        pipeline.bind(cmd, &[]);
        pipeline.push(cmd, &pc(&clip, [1.0; 4]))?;
        // SAFETY: inside the render pass, pipeline bound.
        unsafe { ctx.device().cmd_draw(cmd, 3, 1, 0, 0) };
        rp.end(cmd);
        readback.record(&ctx, cmd, &resolved);
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);
    let img = rgba8(readback.pixels().unwrap());

    // Signed distance (in pixels) of p from each edge, positive inside.
    let edge = |p: (f32, f32), a: (f32, f32), b: (f32, f32)| {
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let cross = ex * (p.1 - a.1) - ey * (p.0 - a.0);
        cross / (ex * ex + ey * ey).sqrt()
    };
    let orient = edge(tri[2], tri[0], tri[1]).signum();
    let mut partial = 0;
    let mut full = 0;
    let mut checked = 0;
    for (x, y, p) in img.enumerate_pixels() {
        let mut covered = 0;
        let mut ambiguous = false;
        for (sx, sy) in SAMPLES_4X {
            let s = (x as f32 + sx, y as f32 + sy);
            let d = [
                orient * edge(s, tri[0], tri[1]),
                orient * edge(s, tri[1], tri[2]),
                orient * edge(s, tri[2], tri[0]),
            ];
            // Vertices snap to the sub-pixel grid: samples this close to an edge may go either way.
            ambiguous |= d.iter().any(|v| v.abs() < 0.02);
            covered += d.iter().all(|&v| v > 0.0) as u32;
        }
        let v = p[0];
        match covered {
            0 if !ambiguous => assert_eq!(v, 0, "pixel ({x}, {y}) is outside"),
            4 if !ambiguous => {
                assert_eq!(v, 255, "pixel ({x}, {y}) is inside");
                full += 1;
            }
            _ => partial += (v > 0 && v < 255) as u32,
        }
        if ctx.limits().standard_sample_locations == vk::TRUE && !ambiguous {
            let want = covered as f32 * 255.0 / 4.0;
            assert!(
                (v as f32 - want).abs() <= 1.5,
                "pixel ({x}, {y}): {covered}/4 samples covered, resolved to {v}, expected {want}"
            );
            checked += 1;
        }
        assert_eq!(p[0], p[1], "grey: all channels resolve alike");
    }
    assert!(full > 100, "only {full} interior pixels");
    assert!(
        partial > 20,
        "only {partial} edge pixels with intermediate coverage"
    );
    eprintln!("msaa: {full} full, {partial} partial pixels; {checked} compared with CPU coverage");
}

/// Subpass 0 writes depth 0.25 over the left half; subpass 1 binds the same depth attachment
/// read-only (DEPTH_STENCIL_READ_ONLY_OPTIMAL) for a GREATER test at z = 0.5 and reads it as an
/// input attachment: the left half shows the depth it read (0.25), the right half (depth 1, the
/// test fails) keeps the clear color.
#[test]
fn read_only_depth_is_also_an_input_attachment() {
    let ctx = context(AllocatorKind::Gpu);
    let f32x4 = vk::Format::R32G32B32A32_SFLOAT;
    let depth_format = vk::Format::D32_SFLOAT;
    let color = target(&ctx, N, f32x4, "rodepth.color");
    let depth = Image::new(
        &ctx,
        ImageDesc::new_2d(
            N,
            N,
            depth_format,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::INPUT_ATTACHMENT,
        ),
        "rodepth.depth",
    )
    .unwrap();
    let desc = RenderPassDesc {
        name: "rodepth".into(),
        attachments: vec![
            Attachment::color("color", f32x4, [0.0, 0.0, 1.0, 1.0]).after(Access::TransferRead),
            Attachment::depth("depth", depth_format),
        ],
        subpasses: vec![
            Subpass {
                colors: vec![],
                depth: Some(1),
                inputs: vec![],
            },
            Subpass {
                colors: vec![0],
                depth: Some(1),
                inputs: vec![1],
            },
        ],
        dependencies: vec![SubpassDependency {
            src: 0,
            dst: 1,
            from: Access::DepthAttachmentWrite,
            to: Access::DepthStencilReadOnly,
        }],
    };
    assert!(!desc.depth_read_only(0));
    assert!(desc.depth_read_only(1));
    assert_eq!(
        desc.depth_layout(1),
        vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL
    );
    let rp = RenderPass::new(&ctx, desc).unwrap();
    let fb = framebuffer(&rp, &[color.view(), depth.view()], N, "rodepth.fb");
    let write_depth = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("rodepth.write", &["test/pc.vert"])
            .depth()
            .blend(vec![]),
        rp.raw,
        0,
    )
    .unwrap();
    let read_depth = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("rodepth.read", &["test/pc.vert", "test/depth-input.frag"])
            .depth_test_only(vk::CompareOp::GREATER),
        rp.raw,
        1,
    )
    .unwrap();
    let sets = read_depth
        .layout
        .allocate_sets(0, 1, "rodepth.sets")
        .unwrap();
    let set = sets.first().unwrap();
    read_depth
        .layout
        .write_image(
            set,
            0,
            0,
            depth.view(),
            None,
            vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
        )
        .unwrap();
    let readback = Readback::new(&ctx, N, N, f32x4, "rodepth.readback").unwrap();
    let mut tracker = Tracker::new();
    let d = ctx.device();
    ctx.one_shot("rodepth", |cmd| {
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("read-only depth").render_pass(&rp, &[&color, &depth]),
        )?;
        rp.begin(cmd, &fb);
        write_depth.bind(cmd, &[]);
        write_depth.push(cmd, &pc(&rect(-1.0, -1.0, 0.0, 1.0, 0.25), [0.0; 4]))?;
        // SAFETY: inside subpass 0 with its pipeline bound.
        unsafe {
            d.cmd_draw(cmd, 6, 1, 0, 0);
            d.cmd_next_subpass(cmd, vk::SubpassContents::INLINE);
        }
        read_depth.bind(cmd, &[set]);
        read_depth.push(cmd, &pc(&rect(-1.0, -1.0, 1.0, 1.0, 0.5), [0.0; 4]))?;
        // SAFETY: inside subpass 1 with its pipeline and set bound.
        unsafe { d.cmd_draw(cmd, 6, 1, 0, 0) };
        rp.end(cmd);
        readback.record(&ctx, cmd, &color);
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);
    let img = rgba32f(readback.pixels().unwrap());
    for (x, y, p) in img.enumerate_pixels() {
        let want = if x < N / 2 {
            [0.25, 0.0, 0.0, 1.0]
        } else {
            [0.0, 0.0, 1.0, 1.0]
        };
        for c in 0..4 {
            assert!(
                (p[c] - want[c]).abs() < 1e-6,
                "pixel ({x}, {y}): {:?}, expected {want:?}",
                p.0
            );
        }
    }
}

/// One pipeline with all five graphics stages, each using storage: the vertex shader reads the
/// patch corners, the control shader its levels, the evaluation shader an offset (all storage
/// buffers), the geometry and fragment shaders count primitives and fragments in one storage
/// buffer (declared twice in the pass: the tracker merges both stages), and the fragment shader
/// marks its pixel in a storage image. The counts and marks equal the 16×16 square expected.
#[test]
fn storage_in_every_graphics_stage() {
    let ctx = context(AllocatorKind::Gpu);
    let f = ctx.features();
    if !(f.geometry_shader
        && f.tessellation_shader
        && f.vertex_pipeline_stores
        && f.fragment_stores)
    {
        eprintln!("{}: lacks a stage or stores, skipped", ctx.device_name());
        return;
    }
    let color = target(&ctx, N, RGBA8, "storage.color");
    let rp = RenderPass::new(
        &ctx,
        RenderPassDesc::single(
            "storage",
            vec![
                Attachment::color("color", RGBA8, [0.0, 0.0, 0.0, 1.0]).after(Access::TransferRead)
            ],
        ),
    )
    .unwrap();
    let fb = framebuffer(&rp, &[color.view()], N, "storage.fb");
    let shaders = ["vert", "tesc", "tese", "geom", "frag"].map(|e| format!("test/storage.{e}"));
    let names: Vec<&str> = shaders.iter().map(String::as_str).collect();
    let pipeline = Pipeline::graphics(
        &ctx,
        &GraphicsPipelineDesc::new("storage", &names).patches(4),
        rp.raw,
        0,
    )
    .unwrap();
    let counts_binding = pipeline.layout.interface.sets[&0]
        .iter()
        .find(|b| b.binding == 3)
        .expect("binding 3");
    assert_eq!(
        counts_binding.stages,
        vk::ShaderStageFlags::GEOMETRY | vk::ShaderStageFlags::FRAGMENT
    );

    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    // The corners are moved by the offset the evaluation shader adds: the square ends up at
    // clip -0.5..0.5, pixels 8..24.
    let corners = [
        -0.75, -0.75, 0.0, 1.0, 0.25, -0.75, 0.0, 1.0, 0.25, 0.25, 0.0, 1.0, -0.75, 0.25, 0.0,
        1.0f32,
    ];
    let corners =
        Buffer::with_data(&ctx, &bytes_f32(&corners), storage, "storage.corners").unwrap();
    let levels =
        Buffer::with_data(&ctx, &bytes_f32(&[1.0, 1.0]), storage, "storage.levels").unwrap();
    let shift = Buffer::with_data(
        &ctx,
        &bytes_f32(&[0.25, 0.25, 0.0, 0.0]),
        storage,
        "storage.offset",
    )
    .unwrap();
    let counts = host_buffer(&ctx, 8, storage, "storage.counts");
    let marks = Image::new(
        &ctx,
        ImageDesc::new_2d(
            N,
            N,
            vk::Format::R32_SFLOAT,
            vk::ImageUsageFlags::STORAGE
                | vk::ImageUsageFlags::TRANSFER_DST
                | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
        "storage.marks",
    )
    .unwrap();
    let sets = pipeline.layout.allocate_sets(0, 1, "storage.sets").unwrap();
    let set = sets.first().unwrap();
    for (b, buf) in [&corners, &levels, &shift, &counts].into_iter().enumerate() {
        pipeline.layout.write_buffer(set, 0, b as u32, buf).unwrap();
    }
    pipeline
        .layout
        .write_image(set, 0, 4, marks.view(), None, vk::ImageLayout::GENERAL)
        .unwrap();
    let color_rb = Readback::new(&ctx, N, N, RGBA8, "storage.color.readback").unwrap();
    let marks_rb =
        Readback::new(&ctx, N, N, vk::Format::R32_SFLOAT, "storage.marks.readback").unwrap();

    let mut tracker = Tracker::new();
    for b in [&corners, &levels, &shift] {
        tracker.assume_buffer(b, Access::HostWrite);
    }
    tracker.start_log();
    let d = ctx.device();
    ctx.one_shot("storage", |cmd| {
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("clear marks").image(&marks, Access::TransferWrite),
        )?;
        // SAFETY: marks is in TRANSFER_DST_OPTIMAL after the seam.
        unsafe {
            d.cmd_clear_color_image(
                cmd,
                marks.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &vk::ClearColorValue { float32: [0.0; 4] },
                &[marks.desc().full_range()],
            )
        };
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("draw")
                .buffer(&corners, Access::VertexShaderRead)
                .buffer(&levels, Access::TessellationControlShaderRead)
                .buffer(&shift, Access::TessellationEvaluationShaderRead)
                .buffer(&counts, Access::GeometryShaderWrite)
                .buffer(&counts, Access::FragmentShaderWrite)
                .image(&marks, Access::FragmentShaderWrite)
                .render_pass(&rp, &[&color]),
        )?;
        rp.begin(cmd, &fb);
        pipeline.bind(cmd, &[set]);
        // SAFETY: inside the render pass with the pipeline and its set bound.
        unsafe { d.cmd_draw(cmd, 4, 1, 0, 0) };
        rp.end(cmd);
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("read")
                .buffer(&counts, Access::HostRead)
                .image(&marks, Access::TransferRead),
        )?;
        marks_rb.record(&ctx, cmd, &marks);
        color_rb.record(&ctx, cmd, &color);
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);

    let log = tracker.take_log();
    let b = barrier(&log, "draw", "storage.marks");
    assert_eq!(
        b.layouts,
        Some((
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            vk::ImageLayout::GENERAL
        ))
    );
    assert_eq!(b.dst_stage, vk::PipelineStageFlags::FRAGMENT_SHADER);
    let b = barrier(&log, "read", "storage.counts");
    assert_eq!(
        b.src_stage,
        vk::PipelineStageFlags::GEOMETRY_SHADER | vk::PipelineStageFlags::FRAGMENT_SHADER,
        "both writers of the buffer are waited for"
    );
    assert_eq!(b.dst_stage, vk::PipelineStageFlags::HOST);
    let draw = log.iter().find(|s| s.pass == "draw").expect("seam 'draw'");
    assert!(
        draw.barriers.iter().all(|b| b.resource != "storage.counts"),
        "the first use of the counts needs no barrier (one use, merged)"
    );

    let c = u32s(counts.mapped().unwrap());
    assert_eq!(
        c[0], 2,
        "primitives through the geometry shader (a quad at levels 1)"
    );
    assert_eq!(c[1], 256, "fragments of the 16x16 square");
    let inside = |x: u32, y: u32| (8..24).contains(&x) && (8..24).contains(&y);
    match marks_rb.pixels().unwrap() {
        Pixels::Depth { values, .. } => {
            for (i, v) in values.iter().enumerate() {
                let (x, y) = (i as u32 % N, i as u32 / N);
                let want = if inside(x, y) { 1.0 } else { 0.0 };
                assert_eq!(*v, want, "mark at ({x}, {y})");
            }
        }
        other => panic!("unexpected readback {:?}", other.dimensions()),
    }
    let img = rgba8(color_rb.pixels().unwrap());
    for (x, y, p) in img.enumerate_pixels() {
        let want = if inside(x, y) {
            [0, 255, 0, 255]
        } else {
            [0, 0, 0, 255]
        };
        assert_eq!(p.0, want, "pixel ({x}, {y})");
    }
}

/// A 3D image filled by a compute shader through its `3D` view and read back slice by slice;
/// a 2D array of three layers rendered in one pass by a geometry shader choosing `gl_Layer`
/// (a layered framebuffer over the array view), then one layer cleared again through a
/// `layer_view`, leaving the others as they were.
#[test]
fn volumes_and_layered_arrays() {
    let ctx = context(AllocatorKind::Gpu);
    let vol = Image::new(
        &ctx,
        ImageDesc::new_3d(
            4,
            4,
            4,
            RGBA8,
            vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
        "volume",
    )
    .unwrap();
    assert_eq!(vol.desc().view_type(), vk::ImageViewType::TYPE_3D);
    assert!(vol.array_view().is_err(), "a 3D image has no array view");
    let fill = Pipeline::compute(&ctx, "volume.fill", "test/volume.comp").unwrap();
    let sets = fill.layout.allocate_sets(0, 1, "volume.sets").unwrap();
    let set = sets.first().unwrap();
    fill.layout
        .write_image(set, 0, 0, vol.view(), None, vk::ImageLayout::GENERAL)
        .unwrap();
    let slices: Vec<Readback> = (0..4)
        .map(|z| Readback::new(&ctx, 4, 4, RGBA8, &format!("volume.slice{z}")).unwrap())
        .collect();

    let layers = Image::new(
        &ctx,
        ImageDesc::new_2d_array(
            16,
            16,
            3,
            RGBA8,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
        "layers",
    )
    .unwrap();
    assert_eq!(layers.desc().view_type(), vk::ImageViewType::TYPE_2D_ARRAY);
    let layered = ctx.features().geometry_shader;
    let rp = RenderPass::new(
        &ctx,
        RenderPassDesc::single(
            "layered",
            vec![Attachment::color("layers", RGBA8, [0.0, 0.0, 0.0, 1.0])
                .after(Access::TransferRead)],
        ),
    )
    .unwrap();
    let extent = layers.extent();
    let fb = rp
        .framebuffer_layered(&[layers.view()], extent, 3, "layered.fb")
        .unwrap();
    let pipeline = layered.then(|| {
        Pipeline::graphics(
            &ctx,
            &GraphicsPipelineDesc::new(
                "layered",
                &["test/pc.vert", "test/layered.geom", "test/color.frag"],
            ),
            rp.raw,
            0,
        )
        .unwrap()
    });
    // Clears layer 1 to white through a 2D view of that layer alone.
    let white = [1.0f32; 4];
    let one = RenderPass::new(
        &ctx,
        RenderPassDesc::single(
            "one layer",
            vec![Attachment::color("layer 1", RGBA8, white)
                .before(Access::TransferRead)
                .after(Access::TransferRead)],
        ),
    )
    .unwrap();
    let one_fb = one
        .framebuffer(&[layers.layer_view(0, 1).unwrap()], extent, "one-layer.fb")
        .unwrap();
    assert!(layers.layer_view(0, 3).is_err(), "there is no layer 3");
    let rb = |name: &str| Readback::new(&ctx, 16, 16, RGBA8, name).unwrap();
    let first: Vec<Readback> = (0..3).map(|l| rb(&format!("layers.first{l}"))).collect();
    let after: Vec<Readback> = (0..3).map(|l| rb(&format!("layers.after{l}"))).collect();

    let mut tracker = Tracker::new();
    let d = ctx.device();
    ctx.one_shot("volumes and layers", |cmd| {
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("fill volume").image(&vol, Access::ComputeShaderWrite),
        )?;
        fill.bind(cmd, &[set]);
        // SAFETY: the compute pipeline and its set are bound.
        unsafe { d.cmd_dispatch(cmd, 1, 1, 1) };
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("copy volume").image(&vol, Access::TransferRead),
        )?;
        for (z, r) in slices.iter().enumerate() {
            r.record_layer(&ctx, cmd, &vol, z as u32);
        }

        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("layered").render_pass(&rp, &[&layers]),
        )?;
        rp.begin(cmd, &fb);
        if let Some(p) = &pipeline {
            p.bind(cmd, &[]);
            let full = [
                [-1.0, -1.0, 0.0, 1.0],
                [3.0, -1.0, 0.0, 1.0],
                [-1.0, 3.0, 0.0, 1.0],
            ];
            p.push(cmd, &pc(&full, [0.0; 4]))?;
            // SAFETY: inside the render pass with the pipeline bound.
            unsafe { d.cmd_draw(cmd, 3, 1, 0, 0) };
        }
        rp.end(cmd);
        for (l, r) in first.iter().enumerate() {
            r.record_layer(&ctx, cmd, &layers, l as u32);
        }
        tracker.seam(
            &ctx,
            cmd,
            &Pass::new("one layer").render_pass(&one, &[&layers]),
        )?;
        one.begin(cmd, &one_fb);
        one.end(cmd);
        for (l, r) in after.iter().enumerate() {
            r.record_layer(&ctx, cmd, &layers, l as u32);
        }
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);

    for (z, r) in slices.iter().enumerate() {
        let img = rgba8(r.pixels().unwrap());
        for (x, y, p) in img.enumerate_pixels() {
            let want = [x as f32, y as f32, z as f32].map(|c| c / 4.0 * 255.0);
            for c in 0..3 {
                assert!(
                    (p[c] as f32 - want[c]).abs() <= 1.0,
                    "volume texel ({x}, {y}, {z}): {:?}",
                    p.0
                );
            }
            assert_eq!(p[3], 255);
        }
    }
    let solid = |r: &Readback| {
        let img = rgba8(r.pixels().unwrap());
        let p0 = img.get_pixel(0, 0).0;
        assert!(
            img.pixels().all(|p| p.0 == p0),
            "a layer of more than one color"
        );
        p0
    };
    let expected = if layered {
        [[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255]]
    } else {
        [[0, 0, 0, 255]; 3]
    };
    for l in 0..3 {
        assert_eq!(
            solid(&first[l]),
            expected[l],
            "layer {l} after the layered pass"
        );
    }
    assert_eq!(
        solid(&after[0]),
        expected[0],
        "layer 0 untouched by the layer view"
    );
    assert_eq!(
        solid(&after[1]),
        [255; 4],
        "layer 1 cleared through its view"
    );
    assert_eq!(
        solid(&after[2]),
        expected[2],
        "layer 2 untouched by the layer view"
    );
}
