//! The validation hook catches a deliberately invalid call, and a multi-frame run with frames in
//! flight (synchronization validation on) stays clean.
use renderer::frames::{render_once, FrameLoop, FrameResult, Readout};
use renderer::technique::Params;
use renderer::techniques::find;
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context, rgba8};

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
    for readout in [Readout::Off, Readout::Copy, Readout::Auto] {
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
                readout,
                true,
            )
            .unwrap();
            let mut n = 0;
            for i in 0..6 {
                n += fl.submit(i as f32 * 0.1).unwrap().iter().count();
            }
            n += fl.finish().unwrap().len();
            assert_eq!(n, 6, "{name} {readout:?}");
            drop(fl);
            assert_clean(&ctx);
        }
    }
}

/// An in-place frame the host still holds is not rendered over: frames held one submission
/// (as an encoder thread holds them) match a fresh single render of the same time.
#[test]
fn held_in_place_frames_are_not_overwritten() {
    let ctx = context(AllocatorKind::Gpu);
    let info = find("torus-lit").unwrap();
    let params = Params::new(info, &[]).unwrap();
    let extent = vk::Extent2D {
        width: 75,
        height: 50,
    };
    let format = FileFormat::Png.color_format();
    let mut fl = FrameLoop::new(&ctx, info, &params, extent, format, Readout::Auto, false).unwrap();
    if fl.readout() != Readout::InPlace {
        eprintln!("in-place readout unsupported on this device; nothing to test");
        return;
    }
    let time = |i: u64| i as f32 * 0.37;
    let mut held: Vec<FrameResult> = Vec::new();
    for i in 0..7 {
        if let Some(r) = fl.submit(time(i)).unwrap() {
            held.push(r);
        }
        // Keep the newest two, as two encoder threads would.
        if held.len() > 2 {
            check(held.remove(0), &ctx, info, &params, extent, format, time);
        }
    }
    held.extend(fl.finish().unwrap());
    for r in held {
        check(r, &ctx, info, &params, extent, format, time);
    }
    drop(fl);
    assert_clean(&ctx);

    fn check(
        r: FrameResult,
        ctx: &renderer::vk::Context,
        info: &renderer::technique::TechniqueInfo,
        params: &Params,
        extent: vk::Extent2D,
        format: vk::Format,
        time: impl Fn(u64) -> f32,
    ) {
        let held = rgba8(r.image.unwrap().into_pixels().unwrap());
        let fresh = rgba8(
            render_once(
                ctx,
                info,
                params,
                extent,
                format,
                time(r.index),
                Readout::Copy,
            )
            .unwrap(),
        );
        assert!(
            held.as_raw() == fresh.as_raw(),
            "frame {} changed while the host held it",
            r.index
        );
    }
}
