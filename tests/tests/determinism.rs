//! Same technique, size, time and parameters give identical bytes: across two contexts, and
//! with either allocator backend.
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, rgba8};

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
