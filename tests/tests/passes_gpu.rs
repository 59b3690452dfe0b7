//! The pass tracker (renderer/src/vk/passes.rs) on a real device, validation on: the barriers
//! it derives are the ones the synchronization rules call for (checked field by field against
//! the Vulkan spec's masks, not against its own output), a render pass whose attachment states
//! disagree with it is refused naming the pass and the image, and the crash markers are written
//! by the GPU.
use renderer::frames::{FrameLoop, Readout};
use renderer::technique::Params;
use renderer::techniques::find;
use renderer::vk::passes::Seam;
use renderer::vk::{
    vk, Access, AllocatorKind, Attachment, Buffer, BufferDesc, Image, ImageDesc, Pass, RenderPass,
    RenderPassDesc, Tracker,
};
use tests::{assert_clean, context};

fn image(ctx: &renderer::vk::Context, name: &str) -> Image {
    Image::new(
        ctx,
        ImageDesc::new_2d(
            8,
            8,
            vk::Format::R8G8B8A8_UNORM,
            vk::ImageUsageFlags::COLOR_ATTACHMENT
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::STORAGE,
        ),
        name,
    )
    .unwrap()
}

#[test]
fn derived_barriers_follow_the_synchronization_rules() {
    let ctx = context(AllocatorKind::Gpu);
    let img = image(&ctx, "test.image");
    let buf = Buffer::new(
        &ctx,
        BufferDesc::new(256, vk::BufferUsageFlags::STORAGE_BUFFER),
        "test.buffer",
    )
    .unwrap();
    let mut t = Tracker::new();
    t.start_log();
    ctx.one_shot("tracker", |cmd| {
        // First write: a layout transition from UNDEFINED, nothing to wait for.
        t.seam(
            &ctx,
            cmd,
            &Pass::new("write")
                .image(&img, Access::ComputeShaderWrite)
                .buffer(&buf, Access::ComputeShaderWrite),
        )?;
        // Read after write: both resources in ONE barrier.
        t.seam(
            &ctx,
            cmd,
            &Pass::new("read")
                .image(&img, Access::FragmentShaderRead)
                .buffer(&buf, Access::VertexShaderRead),
        )?;
        // Read after read, same layout: nothing.
        t.seam(
            &ctx,
            cmd,
            &Pass::new("read again").image(&img, Access::FragmentShaderRead),
        )?;
        // Write after read: an execution dependency only, plus the layout change.
        t.seam(
            &ctx,
            cmd,
            &Pass::new("overwrite").image(&img, Access::ComputeShaderWrite),
        )?;
        Ok(())
    })
    .unwrap();
    assert_clean(&ctx);
    let log: Vec<Seam> = t.take_log();
    assert_eq!(log.len(), 4);
    let first = &log[0].barriers;
    assert_eq!(
        first.len(),
        1,
        "the buffer's first write needs no barrier: {first:?}"
    );
    assert_eq!(
        first[0].layouts,
        Some((vk::ImageLayout::UNDEFINED, vk::ImageLayout::GENERAL))
    );
    assert!(first[0].src_access.is_empty());

    let raw = &log[1].barriers;
    assert_eq!(raw.len(), 2, "{raw:?}");
    let (i, b) = (&raw[0], &raw[1]);
    assert_eq!(i.src_stage, vk::PipelineStageFlags::COMPUTE_SHADER);
    assert_eq!(i.src_access, vk::AccessFlags::SHADER_WRITE);
    assert_eq!(i.dst_stage, vk::PipelineStageFlags::FRAGMENT_SHADER);
    assert_eq!(i.dst_access, vk::AccessFlags::SHADER_READ);
    assert_eq!(
        i.layouts,
        Some((
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL
        ))
    );
    assert_eq!(b.dst_stage, vk::PipelineStageFlags::VERTEX_SHADER);
    assert_eq!(b.layouts, None);

    assert!(log[2].barriers.is_empty(), "{:?}", log[2].barriers);

    let war = &log[3].barriers;
    assert_eq!(war.len(), 1);
    assert_eq!(war[0].src_stage, vk::PipelineStageFlags::FRAGMENT_SHADER);
    assert!(war[0].src_access.is_empty(), "reads make nothing available");
}

#[test]
fn a_render_pass_that_disagrees_with_the_tracker_is_refused() {
    let ctx = context(AllocatorKind::Gpu);
    let img = image(&ctx, "test.target");
    let rp = RenderPass::new(
        &ctx,
        RenderPassDesc::single(
            "test.pass",
            vec![
                Attachment::color("target", vk::Format::R8G8B8A8_UNORM, [0.0; 4])
                    .before(Access::FragmentShaderRead)
                    .after(Access::ColorAttachmentWrite),
            ],
        ),
    )
    .unwrap();
    let mut t = Tracker::new();
    t.assume_image(&img, Access::TransferRead);
    let mut err = None;
    ctx.one_shot("tracker", |cmd| {
        err = t
            .seam(&ctx, cmd, &Pass::new("draw").render_pass(&rp, &[&img]))
            .err();
        Ok(())
    })
    .unwrap();
    let e = err.expect("the mismatch must be refused").to_string();
    assert!(
        e.contains("'draw'") && e.contains("test.target") && e.contains("TransferRead"),
        "{e}"
    );
    // Reading what nothing wrote is refused too.
    let fresh = image(&ctx, "test.fresh");
    let mut err = None;
    ctx.one_shot("tracker", |cmd| {
        err = t
            .seam(
                &ctx,
                cmd,
                &Pass::new("sample").image(&fresh, Access::FragmentShaderRead),
            )
            .err();
        Ok(())
    })
    .unwrap();
    let e = err.expect("an unwritten read must be refused").to_string();
    assert!(e.contains("'sample'") && e.contains("test.fresh"), "{e}");
    assert_clean(&ctx);
}

#[test]
fn crash_markers_are_written_by_the_gpu() {
    let ctx = context(AllocatorKind::Gpu);
    let info = find("deferred").unwrap();
    for (path, last) in [("passes", "lighting"), ("subpasses", "lighting")] {
        let params = Params::new(info, &[("path".into(), path.into())]).unwrap();
        let mut fl = FrameLoop::new(
            &ctx,
            info,
            &params,
            vk::Extent2D {
                width: 32,
                height: 32,
            },
            vk::Format::R8G8B8A8_SRGB,
            Readout::Off,
            false,
        )
        .unwrap();
        fl.submit(0.0).unwrap();
        let frame = fl.finish().unwrap().pop().unwrap();
        // Both paths time the same passes (subpasses are timed one by one).
        let names: Vec<&str> = frame.passes.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["gbuffer", "lighting"], "{path}");
        // The finished frame began and ended both passes: the GPU reached past the last one.
        assert_eq!(fl.pass_reached(0), format!("after '{last}'"), "{path}");
        assert_clean(&ctx);
    }
}
