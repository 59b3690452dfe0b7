//! The validation hook catches a deliberately invalid call, and a multi-frame run with frames in
//! flight (synchronization validation on) stays clean.
use renderer::frames::FrameLoop;
use renderer::technique::{find, Params};
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context};

#[test]
fn an_invalid_call_is_caught() {
    let ctx = context(AllocatorKind::Gpu);
    assert_clean(&ctx);
    // maxAnisotropy above the device limit with anisotropy enabled: VUID-VkSamplerCreateInfo-anisotropyEnable-01071.
    let info = vk::SamplerCreateInfo::default()
        .anisotropy_enable(true)
        .max_anisotropy(ctx.limits().max_sampler_anisotropy * 4.0);
    // SAFETY: a deliberately invalid (but harmless) create info; the sampler is destroyed at once.
    unsafe {
        if let Ok(s) = ctx.device().create_sampler(&info, None) {
            ctx.device().destroy_sampler(s, None);
        }
    }
    let m = ctx.take_validation_messages();
    assert!(
        m.iter()
            .any(|m| m.contains("01071") || m.contains("maxAnisotropy")),
        "expected a validation error, got {m:?}"
    );
}

#[test]
fn frames_in_flight_are_clean_under_synchronization_validation() {
    let ctx = context(AllocatorKind::Gpu);
    for name in ["torus-lit", "interpolation"] {
        let info = find(name).unwrap();
        let params = Params::new(info, &[]).unwrap();
        let mut fl = FrameLoop::new(
            &ctx,
            info,
            &params,
            vk::Extent2D {
                width: 64,
                height: 48,
            },
            FileFormat::Png.color_format(),
            true,
        )
        .unwrap();
        let mut n = 0;
        for i in 0..6 {
            n += fl.submit(i as f32 * 0.1).unwrap().iter().count();
        }
        n += fl.finish().unwrap().len();
        assert_eq!(n, 6);
        drop(fl);
        assert_clean(&ctx);
    }
}
