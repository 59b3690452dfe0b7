//! Every technique past its first frame: several frames with every frame slot reused, so the
//! state each resource is left in is the state the next frame declares it in (a first frame
//! alone starts from UNDEFINED and cannot show a wrong "before" state), validation-clean.
use renderer::bench::{bench, BenchOptions};
use renderer::technique::Params;
use renderer::techniques::registry;
use renderer::vk::{vk, AllocatorKind};
use tests::{assert_clean, context};

#[test]
fn every_technique_runs_several_frames_cleanly() {
    let ctx = context(AllocatorKind::Gpu);
    let opts = BenchOptions {
        extent: vk::Extent2D {
            width: 32,
            height: 32,
        },
        frames: 4,
        warmup: 2,
        ..BenchOptions::default()
    };
    for info in registry() {
        if !info.missing_features(&ctx).is_empty() {
            eprintln!("{}: skipped, the device lacks a feature", info.name);
            continue;
        }
        let params = Params::new(info, &[]).unwrap();
        let r = bench(&ctx, info, &params, &opts).unwrap_or_else(|e| panic!("{}: {e}", info.name));
        assert_eq!(r.frames, 4, "{}", info.name);
        assert_clean(&ctx);
    }
}
