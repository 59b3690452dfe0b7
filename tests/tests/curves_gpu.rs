//! The `curves` technique draws what the CPU evaluates (11.3–11.5): every curve strip of
//! `curve_scene` is found in the rendered image at its evaluated points, and every pixel of a
//! curve's color lies on that curve's polyline. Validation on.
use renderer::color::transfer::srgb_encode;
use renderer::techniques::ch11::{curve_scene, CurveParams, Strip, StripKind};
use renderer::vk::{vk, AllocatorKind, FileFormat};
use tests::{context, render, rgba8};

const N: u32 = 256;
const TIME: f32 = 0.5;

fn srgb8(c: [f32; 3]) -> [u8; 3] {
    c.map(|v| (srgb_encode(v) * 255.0).round() as u8)
}

fn close(a: &[u8], b: [u8; 3]) -> bool {
    (0..3).all(|i| a[i].abs_diff(b[i]) <= 2)
}

fn distance_to_polyline(p: [f32; 2], pts: &[[f32; 2]]) -> f32 {
    pts.windows(2)
        .map(|w| {
            let (a, b) = (glam::Vec2::from(w[0]), glam::Vec2::from(w[1]));
            let p = glam::Vec2::from(p);
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + ab * t).distance(p)
        })
        .fold(f32::INFINITY, f32::min)
}

/// Fraction of the strip's points with a pixel of its color, or of one of the `covering`
/// colors drawn after it, in the 3×3 neighbourhood.
fn found_fraction(img: &image::RgbaImage, s: &Strip, covering: &[[u8; 3]]) -> f64 {
    let want = srgb8(s.color);
    let seen = |p: &[u8]| close(p, want) || covering.iter().any(|&c| close(p, c));
    let hits = s
        .points
        .iter()
        .filter(|&&[x, y]| {
            let (cx, cy) = (x.round() as i64, y.round() as i64);
            (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (px, py) = (cx + dx, cy + dy);
                    px >= 0
                        && py >= 0
                        && px < N as i64
                        && py < N as i64
                        && seen(&img.get_pixel(px as u32, py as u32).0)
                })
            })
        })
        .count();
    hits as f64 / s.points.len() as f64
}

/// (pixels of the strip's color, those farther than 1.5 px from its polyline).
fn pixels_off_curve(img: &image::RgbaImage, s: &Strip) -> (usize, usize) {
    let want = srgb8(s.color);
    let mut pixels = 0;
    let mut off = 0;
    for (x, y, p) in img.enumerate_pixels() {
        if close(&p.0, want) {
            pixels += 1;
            if distance_to_polyline([x as f32, y as f32], &s.points) > 1.5 {
                off += 1;
            }
        }
    }
    (pixels, off)
}

fn params(tension: f64) -> CurveParams {
    CurveParams {
        samples: 256,
        tension,
        weight: 4.0,
        time: TIME as f64,
    }
}

#[test]
fn curves_are_drawn_where_the_cpu_evaluates_them() {
    let ctx = context(AllocatorKind::Gpu);
    let img = rgba8(render(&ctx, "curves", &[], N, FileFormat::Png, TIME));
    let extent = vk::Extent2D {
        width: N,
        height: N,
    };
    let strips = curve_scene(extent, &params(0.5)).unwrap();
    let curves: Vec<&Strip> = strips
        .iter()
        .filter(|s| s.kind == StripKind::Curve)
        .collect();
    assert_eq!(
        curves.len(),
        8,
        "bezier, 2 b-splines, circle, 3 nurbs, catmull-rom"
    );
    for (i, s) in curves.iter().enumerate() {
        // Where curves cross or run close, the one drawn later covers the earlier.
        let later: Vec<[u8; 3]> = curves[i + 1..].iter().map(|c| srgb8(c.color)).collect();
        let own = found_fraction(&img, s, &[]);
        let covered = found_fraction(&img, s, &later);
        assert!(
            own >= 0.75,
            "curve {:?}: only {:.1}% drawn in its color",
            s.color,
            own * 100.0
        );
        assert!(
            covered >= 0.97,
            "curve {:?}: only {:.1}% drawn",
            s.color,
            covered * 100.0
        );
        // Every pixel of this color is on this curve (pixel centres within 1.5 px).
        let (pixels, off) = pixels_off_curve(&img, s);
        assert_eq!(
            off, 0,
            "curve {:?}: {off} of {pixels} pixels off it",
            s.color
        );
        assert!(pixels > 50, "curve {:?}: {pixels} pixels", s.color);
    }
    // The check is sharp: a Catmull–Rom spline of another tension is not what was drawn.
    let wrong = curve_scene(extent, &params(0.1)).unwrap();
    let cr = wrong.iter().rfind(|s| s.kind == StripKind::Curve).unwrap();
    let (_, off) = pixels_off_curve(&img, cr);
    assert!(
        off > 15,
        "tension 0.1 matched the τ = 0.5 image ({off} pixels off)"
    );
}

/// Only the de Casteljau construction is rewritten per frame, in the region of the slot being
/// recorded: every frame of a sequence (more frames than slots) equals a single render at its
/// time.
#[test]
fn a_sequence_equals_single_frames_at_the_same_times() {
    let ctx = context(AllocatorKind::Gpu);
    let info = renderer::techniques::find("curves").unwrap();
    let params = renderer::technique::Params::new(info, &[]).unwrap();
    let n = 64u32;
    let extent = vk::Extent2D {
        width: n,
        height: n,
    };
    let mut fl = renderer::frames::FrameLoop::new(
        &ctx,
        info,
        &params,
        extent,
        FileFormat::Png.color_format(),
        renderer::frames::Readout::Auto,
        false,
    )
    .unwrap();
    let times: Vec<f32> = (0..9).map(|i| i as f32 * 0.7).collect();
    // Frames read in place hold their slot until converted: take the pixels at once.
    let mut frames = Vec::new();
    let mut keep = |r: renderer::frames::FrameResult| {
        frames.push((r.index, rgba8(r.image.unwrap().into_pixels().unwrap())));
    };
    for &t in &times {
        if let Some(r) = fl.submit(t).unwrap() {
            keep(r);
        }
    }
    for r in fl.finish().unwrap() {
        keep(r);
    }
    drop(fl);
    tests::assert_clean(&ctx);
    assert_eq!(frames.len(), times.len());
    let mut distinct = std::collections::HashSet::new();
    for (index, seq) in frames {
        let t = times[index as usize];
        let single = rgba8(render(&ctx, "curves", &[], n, FileFormat::Png, t));
        assert!(
            seq == single,
            "frame at t = {t} differs from a single render"
        );
        distinct.insert(seq.into_raw());
    }
    assert!(distinct.len() > 5, "the construction does not move");
}
