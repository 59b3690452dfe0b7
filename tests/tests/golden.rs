//! Every registered technique at 256×256, validation on, against its reviewed golden image
//! (per-pixel tolerance 8/255, at most 0.5% outliers: see tests/src/lib.rs).
use renderer::technique::registry;
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{assert_golden, context, render, rgba8};

#[test]
fn every_technique_matches_its_golden() {
    let ctx = context(AllocatorKind::Gpu);
    for t in registry() {
        let img = rgba8(render(&ctx, t.name, &[], 256, FileFormat::Png, 0.5));
        assert_golden(t.name, &img);
    }
}
