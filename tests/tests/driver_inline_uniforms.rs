//! A driver bug and how ashlar avoids it (issue 13, item 2).
//!
//! lavapipe (Mesa 22.3, Debian 12's `mesa-vulkan-drivers`) "inlines uniforms": when a shader's
//! control flow (an `if`, a `switch`, a loop bound) depends on a value loaded from a uniform
//! buffer at a constant offset, the driver specializes the shader on the buffer's current value
//! whenever the buffer's descriptor set is bound, compiling a new variant every time. The
//! variants are never freed (heaptrack: 239 MB still allocated at exit after 300 frames of the
//! `lighting` technique), so a technique that binds its set once a frame grew by ~1 MB a frame
//! (`lighting`: 0.27 GB to over 3 GB in 3000 frames; `ibl` alike) and spent each frame
//! compiling: with `MESA_SHADER_CACHE_DISABLE=true` a 64x64 `lighting` frame took 55 ms
//! instead of 1 ms (the on-disk shader cache hid the compile, not the leak).
//!
//! The pattern that avoids it, and the better Vulkan anyway: a choice fixed for the pipeline's
//! life is a specialization constant (`layout(constant_id = N) const int`), so the pipeline is
//! compiled once with only the branch taken. `lighting` (the model) and `ibl` (the diffuse
//! source) do this now; `ashlar bench --soak` checks that every technique stays flat.
//!
//! `uniform_branch_recompiles_on_every_bind` is the standalone reproducer: one full-screen
//! triangle whose colour a `switch` on a uniform chooses, drawn with its set bound once a frame.
//! It is ignored by default because it fails on the affected driver; run it on a new driver
//! with `cargo test -p tests --test driver_inline_uniforms -- --ignored` to see whether the
//! bug is still there. The same shader with the choice as a specialization constant must stay
//! flat, and so must `lighting` and `ibl`; those tests run always.
//!
//! The resident set is process-wide, so the tests of this file take turns (`SERIAL`).
use renderer::frames::{FrameLoop, Readout};
use renderer::technique::Params;
use renderer::util::rss_bytes;
use renderer::vk::readback::Readback;
use renderer::vk::{
    vk, Access, AllocatorKind, Attachment, Buffer, Context, FileFormat, GraphicsPipelineDesc,
    Image, ImageDesc, Pass, Pipeline, RenderPass, RenderPassDesc, Tracker,
};
use std::sync::Mutex;
use tests::{assert_clean, context, rgba8};

static SERIAL: Mutex<()> = Mutex::new(());

const N: u32 = 16;
const RGBA8: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// Frames drawn before the resident set is first read (pools and caches fill up).
const WARMUP: u32 = 20;
const FRAMES: u32 = 200;
/// Most growth over FRAMES frames that counts as flat: the affected driver adds ~100 KB a frame
/// for the small shader of the reproducer (20 MB) and ~1 MB a frame for `lighting`.
const FLAT_BYTES: u64 = 8 << 20;

/// How the reproducer's shader chooses its branch.
#[derive(Clone, Copy)]
enum Choose {
    Uniform,
    Specialization,
}

/// Draws the reproducer's triangle `WARMUP + FRAMES` times, binding its descriptor set each
/// frame, and returns the resident-set growth over the last `FRAMES` frames and the colour.
fn draw_frames(ctx: &Context, choose: Choose, choice: i32) -> (u64, [u8; 4]) {
    let name = match choose {
        Choose::Uniform => "inline.uniform",
        Choose::Specialization => "inline.spec",
    };
    let target = Image::new(
        ctx,
        ImageDesc::new_2d(
            N,
            N,
            RGBA8,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
        ),
        name,
    )
    .unwrap();
    let rp = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            name,
            vec![Attachment::color("color", RGBA8, [0.0; 4]).after(Access::TransferRead)],
        ),
    )
    .unwrap();
    let fb = rp
        .framebuffer(
            &[target.view()],
            vk::Extent2D {
                width: N,
                height: N,
            },
            name,
        )
        .unwrap();
    let mut desc = GraphicsPipelineDesc::new(
        name,
        &["common/fullscreen.vert", "test/uniform-branch.frag"],
    );
    if let Choose::Specialization = choose {
        desc = desc.specialize(0, 1).specialize(1, choice as u32);
    }
    let pipeline = Pipeline::graphics(ctx, &desc, rp.raw, 0).unwrap();
    let block: Vec<u8> = [choice, 0, 0, 0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .chain([0.5f32, 0.0, 0.0, 0.0].iter().flat_map(|v| v.to_le_bytes()))
        .collect();
    let ubo = Buffer::with_data(
        ctx,
        &block,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.ubo"),
    )
    .unwrap();
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.sets"))
        .unwrap();
    let set = sets.first().unwrap();
    pipeline.layout.write_buffer(set, 0, 0, &ubo).unwrap();
    let readback = Readback::new(ctx, N, N, RGBA8, &format!("{name}.readback")).unwrap();
    let mut start = 0;
    for frame in 0..WARMUP + FRAMES {
        if frame == WARMUP {
            start = rss_bytes().expect("no /proc/self/status");
        }
        // Each frame waits for the last and clears the target from UNDEFINED: a new tracker.
        let mut tracker = Tracker::new();
        ctx.one_shot(name, |cmd| {
            tracker.seam(ctx, cmd, &Pass::new(name).render_pass(&rp, &[&target]))?;
            rp.begin(cmd, &fb);
            pipeline.bind(cmd, &[set]);
            // SAFETY: inside the render pass, pipeline and set bound.
            unsafe { ctx.device().cmd_draw(cmd, 3, 1, 0, 0) };
            rp.end(cmd);
            if frame + 1 == WARMUP + FRAMES {
                readback.record(ctx, cmd, &target);
            }
            Ok(())
        })
        .unwrap();
    }
    let grown = rss_bytes().unwrap().saturating_sub(start);
    assert_clean(ctx);
    let img = rgba8(readback.pixels().unwrap());
    (grown, img.get_pixel(N / 2, N / 2).0)
}

/// The colour of the reproducer's case `choice`.
fn expected(choice: i32) -> [u8; 4] {
    match choice {
        0 => [255, 0, 0, 255],
        1 => [0, 255, 0, 255],
        2 => [0, 0, 255, 255],
        3 => [255, 255, 0, 255],
        4 => [0, 255, 255, 255],
        _ => [255, 0, 255, 255],
    }
}

#[test]
#[ignore = "fails on lavapipe 22.3, which recompiles (and leaks) a uniform-dependent shader on every bind; run with --ignored on a new driver"]
fn uniform_branch_recompiles_on_every_bind() {
    let _turn = SERIAL.lock().unwrap_or_else(|p| p.into_inner());
    let ctx = context(AllocatorKind::Gpu);
    let (grown, color) = draw_frames(&ctx, Choose::Uniform, 3);
    assert_eq!(color, expected(3));
    eprintln!(
        "{}: uniform branch grew {} KiB over {FRAMES} frames ({} B/frame)",
        ctx.device_name(),
        grown / 1024,
        grown / u64::from(FRAMES)
    );
    assert!(
        grown < FLAT_BYTES,
        "the driver recompiles a shader whose branch a uniform chooses on every bind: {} KiB in {FRAMES} frames",
        grown / 1024
    );
}

#[test]
fn specialization_constant_branch_compiles_once() {
    let _turn = SERIAL.lock().unwrap_or_else(|p| p.into_inner());
    let ctx = context(AllocatorKind::Gpu);
    for choice in [1, 4] {
        let (grown, color) = draw_frames(&ctx, Choose::Specialization, choice);
        assert_eq!(color, expected(choice), "case {choice}");
        assert!(
            grown < FLAT_BYTES,
            "specialized case {choice} grew {} KiB over {FRAMES} frames",
            grown / 1024
        );
    }
}

/// Renders `name` for `WARMUP + FRAMES` frames without readback; the resident-set growth over
/// the last `FRAMES`.
fn technique_growth(ctx: &Context, name: &str, sets: &[(&str, &str)]) -> u64 {
    let info = renderer::techniques::find(name).unwrap();
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let params = Params::new(info, &sets).unwrap();
    let extent = vk::Extent2D {
        width: 32,
        height: 32,
    };
    let mut fl = FrameLoop::new(
        ctx,
        info,
        &params,
        extent,
        FileFormat::Png.color_format(),
        Readout::Off,
        false,
    )
    .unwrap();
    let mut start = 0;
    for i in 0..WARMUP + FRAMES {
        if i == WARMUP {
            fl.finish().unwrap();
            start = rss_bytes().unwrap();
        }
        fl.submit(i as f32 / 60.0).unwrap();
    }
    fl.finish().unwrap();
    let grown = rss_bytes().unwrap().saturating_sub(start);
    assert_clean(ctx);
    grown
}

/// `lighting` (every model a `switch` case) and `ibl` (two diffuse sources) grew ~1 MB a frame
/// while their choice was a uniform.
#[test]
fn lighting_and_ibl_compile_once() {
    let _turn = SERIAL.lock().unwrap_or_else(|p| p.into_inner());
    let ctx = context(AllocatorKind::Gpu);
    for (name, sets) in [
        ("lighting", vec![("model", "cook-torrance")]),
        ("lighting", vec![("model", "strauss")]),
        ("ibl", vec![("diffuse", "sh")]),
        ("ibl", vec![]),
    ] {
        let grown = technique_growth(&ctx, name, &sets);
        assert!(
            grown < FLAT_BYTES,
            "{name} {sets:?} grew {} KiB over {FRAMES} frames",
            grown / 1024
        );
    }
}
