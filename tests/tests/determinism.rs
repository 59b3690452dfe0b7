//! Same technique, size, time and parameters give identical bytes: across two contexts, with
//! either allocator backend, and whether the frame is copied out or read in place.
use renderer::frames::Readout;
use renderer::techniques::registry;
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, render_with, rgba32f, rgba8};

#[test]
fn two_captures_are_byte_identical() {
    for name in ["torus-lit", "knot-textured"] {
        let a = rgba8(render(
            &context(AllocatorKind::Gpu),
            name,
            &[],
            128,
            FileFormat::Png,
            1.25,
        ));
        let b = rgba8(render(
            &context(AllocatorKind::Gpu),
            name,
            &[],
            128,
            FileFormat::Png,
            1.25,
        ));
        assert!(a.as_raw() == b.as_raw(), "{name}: two captures differ");
        let c = rgba8(render(
            &context(AllocatorKind::Gpu),
            name,
            &[],
            128,
            FileFormat::Png,
            2.0,
        ));
        assert!(
            a.as_raw() != c.as_raw(),
            "{name}: time does not change the picture"
        );
    }
}

#[test]
fn both_allocators_render_the_same_image() {
    for name in ["torus-lit", "triangle"] {
        let gpu_ctx = context(AllocatorKind::Gpu);
        let vma_ctx = context(AllocatorKind::Vma);
        assert_eq!(vma_ctx.allocator_kind(), AllocatorKind::Vma);
        let a = rgba8(render(&gpu_ctx, name, &[], 128, FileFormat::Png, 0.5));
        let b = rgba8(render(&vma_ctx, name, &[], 128, FileFormat::Png, 0.5));
        assert!(
            a.as_raw() == b.as_raw(),
            "{name}: gpu-allocator and VMA images differ"
        );
    }
}

/// The in-place readout (linear output image, row pitch of the driver's choosing) gives the
/// same bytes as the copy; 75 pixels wide so that rows are not a multiple of a typical pitch.
#[test]
fn in_place_and_copied_frames_are_identical() {
    let ctx = context(AllocatorKind::Gpu);
    if !ctx.unified_host_memory() {
        eprintln!("device memory is not host memory: no in-place readout to compare");
        return;
    }
    for t in registry() {
        // A device without a declared feature skips the technique, saying why.
        if let Err(e) = t.check_device(&ctx) {
            eprintln!("skipped: {e}");
            continue;
        }
        let copy = |f| render_with(&ctx, t.name, &[], 75, f, 0.5, Readout::Copy);
        let auto = |f| render_with(&ctx, t.name, &[], 75, f, 0.5, Readout::InPlace);
        assert!(
            rgba8(copy(FileFormat::Png)).as_raw() == rgba8(auto(FileFormat::Png)).as_raw(),
            "{}: in-place and copied PNG frames differ",
            t.name
        );
        assert!(
            rgba32f(copy(FileFormat::Exr)).as_raw() == rgba32f(auto(FileFormat::Exr)).as_raw(),
            "{}: in-place and copied float frames differ",
            t.name
        );
    }
}
