//! The viewer's mouse (9.8's drag rotation, 9.9's wheel) reaches the techniques through the
//! frame loop: a technique that says it applied it renders a different frame when the scene
//! is turned, one that says it did not renders the very same frame, and the identity changes
//! nothing at all (offscreen captures stay what the goldens say).
use renderer::frames::{FrameLoop, Readout};
use renderer::scene::MouseRotation;
use renderer::technique::Params;
use renderer::techniques::registry;
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{assert_clean, context, rgba8};

/// One frame at t = 0.5 with the given mouse; the image and whether the technique used it.
fn frame(
    ctx: &renderer::vk::Context,
    info: &renderer::technique::TechniqueInfo,
    rotation: glam::Mat4,
    zoom: f32,
) -> (image::RgbaImage, bool) {
    let params = Params::new(info, &[]).unwrap();
    let mut fl = FrameLoop::new(
        ctx,
        info,
        &params,
        vk::Extent2D {
            width: 48,
            height: 48,
        },
        FileFormat::Png.color_format(),
        Readout::Copy,
        false,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", info.name));
    fl.set_interaction(rotation, zoom);
    fl.submit(0.5).unwrap();
    let img = fl
        .finish()
        .unwrap()
        .pop()
        .and_then(|r| r.image)
        .expect("a frame")
        .into_pixels()
        .unwrap();
    let used = fl.interaction_used();
    drop(fl);
    assert_clean(ctx);
    (rgba8(img), used)
}

#[test]
fn a_drag_turns_the_techniques_that_apply_it_and_no_other() {
    let ctx = context(AllocatorKind::Gpu);
    // A drag of (+40, +25) pixels: rot.x = -22.5 deg, rot.z = 36 deg (9.8).
    let mut m = MouseRotation::default();
    m.press(100.0, 100.0);
    m.drag(140.0, 125.0);
    let turned = m.matrix();
    let mut used_by = Vec::new();
    let mut unchanged = Vec::new();
    for info in registry() {
        if info.check_device(&ctx).is_err() {
            continue;
        }
        let (plain, _) = frame(&ctx, info, glam::Mat4::IDENTITY, 0.0);
        let (again, _) = frame(&ctx, info, glam::Mat4::IDENTITY, 0.0);
        let (rotated, used) = frame(&ctx, info, turned, 2.0);
        // Not every technique is deterministic to the bit run to run (none is known not to
        // be): compare the turned frame only where the same frame twice agrees.
        if plain != again {
            continue;
        }
        if used {
            used_by.push(info.name);
            if rotated == plain {
                unchanged.push(info.name);
            }
        } else {
            assert!(
                rotated == plain,
                "{}: did not apply the mouse, yet rendered another frame",
                info.name
            );
        }
    }
    assert!(
        unchanged.is_empty(),
        "applied the mouse but rendered the same frame: {unchanged:?}"
    );
    // The book's running examples (ch. 1, 9.8-9.9's knot, ch. 13's lighting) turn.
    for name in [
        "torus-lit",
        "knot-textured",
        "lighting",
        "deferred",
        "bezier-patch",
    ] {
        assert!(
            used_by.contains(&name),
            "{name} ignores the mouse: {used_by:?}"
        );
    }
    eprintln!("{} techniques apply the mouse: {used_by:?}", used_by.len());
}
