//! The GLSL twins of `renderer::color` (shaders-glsl/common/color.glsl) against the Rust
//! functions: a compute shader (ch06/color-twins.comp) evaluates every twin on a grid of
//! arguments (in-gamut, boundary, threshold and out-of-range values) and each result is
//! compared with the CPU.
//!
//! Tolerance per component: |gpu − cpu| ≤ 1e-5·|cpu| + 1e-6·scale, where scale is the
//! natural unit of that output (1 for [0, 1] quantities, 100 for L*, L*a*b*, L*u*v*, ΔE, 255
//! for 8-bit video-range codes, 360 for hue in degrees); hue is compared on the circle.
//! "Option" slots must agree on Some/None. The worst error per function is printed (run with
//! `--nocapture` to see it).
use glam::{Vec3, Vec4};
use renderer::color::{self, YCbCr, D65_WHITE};
use renderer::vk::sync::global_barrier;
use renderer::vk::{vk, Access, AllocatorKind, Buffer, BufferDesc, MemoryLocation, Pipeline};
use tests::{assert_clean, context};

/// Slots per item; must match `SLOTS` in ch06/color-twins.comp.
const SLOTS: usize = 40;
const LOCAL_SIZE: u32 = 64;

const NAMES: [&str; SLOTS] = [
    "rgb_to_xyz",
    "xyz_to_rgb",
    "xyz_to_srgb_linear",
    "srgb_linear_to_xyz",
    "xyz_to_xyy",
    "xyy_to_xyz",
    "rgb_to_cmy",
    "cmy_to_rgb",
    "cmy_to_cmyk",
    "cmyk_to_cmy",
    "rgb_to_hsv",
    "hsv_to_rgb",
    "hsv_normalized_to_rgb",
    "rgb_to_hsl",
    "hsl_to_rgb",
    "power_gamma",
    "power_gamma_inverse",
    "rec709_oetf",
    "rec709_oetf_inverse",
    "srgb_encode",
    "srgb_decode",
    "lightness",
    "lightness_inverse",
    "rgb_to_yuv",
    "yuv_to_rgb",
    "yuv_to_rgb_book",
    "rgb_to_ycbcr 601 video",
    "rgb_to_ycbcr 601 full",
    "rgb_to_ycbcr 709 video",
    "rgb_to_ycbcr 709 full",
    "ycbcr_to_rgb 601 video",
    "ycbcr_to_rgb 601 full",
    "ycbcr_to_rgb 709 video",
    "ycbcr_to_rgb 709 full",
    "ycbcr601_to_rgb_book",
    "xyz_to_lab",
    "lab_to_xyz",
    "xyz_to_luv",
    "luv_to_xyz",
    "delta_e_ab",
];

const KINDS: [YCbCr; 4] = [
    YCbCr::Bt601Video,
    YCbCr::Bt601Full,
    YCbCr::Bt709Video,
    YCbCr::Bt709Full,
];

/// Grid levels per channel: out of range, 0 and 1, the transfer-function thresholds (and a
/// value in the Rec.709 gap), interior values. 12³ = 1728 items.
const LEVELS: [f32; 12] = [
    -0.25,
    0.0,
    0.003_130_8,
    0.018,
    0.040_45,
    0.081,
    0.0811,
    0.2,
    0.5,
    0.75,
    1.0,
    1.25,
];

const GAMMAS: [f32; 4] = [0.45, 1.0, 2.2, 2.4];

/// The argument of slot `k` for grid point `g` of item `i`.
fn arg(k: usize, g: Vec3, i: usize) -> Vec4 {
    let hue = Vec3::new(360.0 * g.x, g.y, g.z);
    let video = Vec3::splat(16.0) + 219.0 * g;
    let video_ycc = Vec3::new(16.0 + 219.0 * g.x, 16.0 + 224.0 * g.y, 16.0 + 224.0 * g.z);
    let centred = Vec3::new(g.x, g.y - 0.5, g.z - 0.5);
    let lab = Vec3::new(100.0 * g.x, 200.0 * g.y - 100.0, 200.0 * g.z - 100.0);
    match k {
        9 => g.extend(LEVELS[(i * 7) % LEVELS.len()]),
        11 | 14 => hue.extend(0.0),
        15 | 16 => g.extend(GAMMAS[i % GAMMAS.len()]),
        22 => (100.0 * g).extend(0.0),
        24 | 25 | 31 | 33 => centred.extend(0.0),
        26 | 28 => video.extend(0.0),
        30 | 32 | 34 => video_ycc.extend(0.0),
        36 | 38 => lab.extend(0.0),
        39 => Vec3::new(100.0 * g.z, 200.0 * g.x - 100.0, 200.0 * g.y - 100.0).extend(0.0),
        _ => g.extend(0.0),
    }
}

fn some(v: Option<Vec3>) -> Vec4 {
    v.map_or(Vec4::ZERO, |v| v.extend(1.0))
}

/// The Rust twin of slot `k` in the shader's result layout; `item` holds all of the item's
/// arguments (ΔE reads slot 36's).
fn expected(k: usize, a: Vec4, item: &[Vec4]) -> Vec4 {
    let v = a.truncate();
    let one = |r: Vec3| r.extend(1.0);
    let flagged = |r: Vec3, defined: bool| r.extend(if defined { 1.0 } else { 0.0 });
    let w = D65_WHITE;
    match k {
        0 => one(color::rgb_to_xyz(v).expect("finite")),
        1 => one(color::xyz_to_rgb(v).expect("finite")),
        2 => one(color::xyz_to_srgb_linear(v).expect("finite")),
        3 => one(color::srgb_linear_to_xyz(v).expect("finite")),
        4 => some(color::xyz_to_xyy(v)),
        5 => some(color::xyy_to_xyz(v)),
        6 => one(color::rgb_to_cmy(v)),
        7 => one(color::cmy_to_rgb(v)),
        8 => color::cmy_to_cmyk(v),
        9 => one(color::cmyk_to_cmy(a)),
        10 => {
            let c = color::rgb_to_hsv(v);
            flagged(c.to_vec3(), c.h.is_some())
        }
        11 => one(color::hsv_degrees_to_rgb(v.x, v.y, v.z)),
        12 => one(color::hsv_normalized_to_rgb(v.x, v.y, v.z)),
        13 => {
            let c = color::rgb_to_hsl(v);
            flagged(c.to_vec3(), c.h.is_some())
        }
        14 => one(color::hsl_degrees_to_rgb(v.x, v.y, v.z)),
        15 => one(v.map(|x| color::power_gamma(x, a.w).expect("gamma > 0"))),
        16 => one(v.map(|x| color::power_gamma_inverse(x, a.w).expect("gamma > 0"))),
        17 => one(v.map(color::rec709_oetf)),
        18 => one(v.map(color::rec709_oetf_inverse)),
        19 => one(v.map(color::srgb_encode)),
        20 => one(v.map(color::srgb_decode)),
        21 => one(v.map(|x| color::lightness(x).expect("finite"))),
        22 => one(v.map(|x| color::lightness_inverse(x).expect("finite"))),
        23 => one(color::rgb_to_yuv(v)),
        24 => one(color::yuv_to_rgb(v)),
        25 => one(color::yuv_to_rgb_book(v)),
        26..=29 => one(color::rgb_to_ycbcr(v, KINDS[k - 26])),
        30..=33 => one(color::ycbcr_to_rgb(v, KINDS[k - 30])),
        34 => one(color::ycbcr601_to_rgb_book(v)),
        35 => one(color::xyz_to_lab(v, w).expect("finite")),
        36 => one(color::lab_to_xyz(v, w).expect("finite")),
        37 => some(color::xyz_to_luv(v, w)),
        38 => some(color::luv_to_xyz(v, w)),
        39 => Vec4::new(
            color::delta_e_ab(v, item[36].truncate()).expect("finite"),
            0.0,
            0.0,
            1.0,
        ),
        _ => unreachable!("slot {k}"),
    }
}

/// Natural unit of component `c` of slot `k` (see the module doc).
fn scale(k: usize, c: usize) -> f32 {
    match (k, c) {
        (10 | 13, 0) => 360.0,
        (21 | 35 | 37 | 39, _) => 100.0,
        (26 | 28 | 30 | 32 | 34, _) => 255.0,
        _ => 1.0,
    }
}

/// Slots whose w is a Some/None or hue-defined flag.
fn flagged(k: usize) -> bool {
    matches!(k, 4 | 5 | 10 | 13 | 37 | 38)
}

#[derive(Clone, Copy, Default)]
struct Worst {
    abs: f32,
    ratio: f32,
    at: Option<(Vec4, Vec4, Vec4)>,
}

#[test]
fn glsl_color_twins_match_the_rust_functions() {
    let ctx = context(AllocatorKind::Gpu);
    let n = LEVELS.len();
    let items = n * n * n;
    let args: Vec<Vec4> = (0..items)
        .flat_map(|i| {
            let g = Vec3::new(LEVELS[i % n], LEVELS[i / n % n], LEVELS[i / (n * n)]);
            (0..SLOTS).map(move |k| arg(k, g, i))
        })
        .collect();
    let bytes: Vec<u8> = args
        .iter()
        .flat_map(|v| v.to_array())
        .flat_map(f32::to_le_bytes)
        .collect();

    let pipeline = Pipeline::compute(&ctx, "color-twins", "ch06/color-twins.comp").unwrap();
    let input = Buffer::with_data(
        &ctx,
        &bytes,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        "color-twins.args",
    )
    .unwrap();
    let output = Buffer::new(
        &ctx,
        BufferDesc::new(bytes.len() as u64, vk::BufferUsageFlags::STORAGE_BUFFER)
            .location(MemoryLocation::GpuToCpu),
        "color-twins.results",
    )
    .unwrap();
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, "color-twins.sets")
        .unwrap();
    let set = sets.first().unwrap();
    pipeline.layout.write_buffer(set, 0, 0, &input).unwrap();
    pipeline.layout.write_buffer(set, 0, 1, &output).unwrap();
    let groups = (items as u32).div_ceil(LOCAL_SIZE);
    ctx.one_shot("color-twins.dispatch", |cmd| {
        pipeline.bind(cmd, &[set]);
        // SAFETY: cmd is recording with the compute pipeline and its set bound.
        unsafe { ctx.device().cmd_dispatch(cmd, groups, 1, 1) };
        // Shader writes → host reads of the mapped results.
        global_barrier(&ctx, cmd, Access::ComputeShaderWrite, Access::HostRead);
        Ok(())
    })
    .unwrap();
    let mapped = output.mapped().expect("GpuToCpu memory is mapped");
    let gpu: Vec<Vec4> = mapped
        .chunks_exact(16)
        .map(|c| {
            let f = |j: usize| f32::from_le_bytes([c[j], c[j + 1], c[j + 2], c[j + 3]]);
            Vec4::new(f(0), f(4), f(8), f(12))
        })
        .collect();
    assert_eq!(gpu.len(), args.len());

    let mut worst = [Worst::default(); SLOTS];
    let mut flag_mismatches = Vec::new();
    for (i, (item_args, item_gpu)) in args.chunks(SLOTS).zip(gpu.chunks(SLOTS)).enumerate() {
        for k in 0..SLOTS {
            let (a, g) = (item_args[k], item_gpu[k]);
            let c = expected(k, a, item_args);
            if flagged(k) && c.w != g.w {
                flag_mismatches.push(format!("{} item {i}: arg {a}, cpu {c}, gpu {g}", NAMES[k]));
                continue;
            }
            if flagged(k) && c.w == 0.0 && matches!(k, 4 | 5 | 37 | 38) {
                continue; // both None
            }
            let comps = if k == 8 { 4 } else { 3 };
            for j in 0..comps {
                let (cv, gv) = (c[j], g[j]);
                let mut d = (gv - cv).abs();
                if j == 0 && matches!(k, 10 | 13) {
                    d = d.min(360.0 - d); // hue on the circle
                }
                let tol = 1e-5 * cv.abs() + 1e-6 * scale(k, j);
                let ratio = if d.is_nan() { f32::INFINITY } else { d / tol };
                let w = &mut worst[k];
                if ratio > w.ratio || w.at.is_none() {
                    *w = Worst {
                        abs: d.max(w.abs),
                        ratio,
                        at: Some((a, c, g)),
                    };
                } else {
                    w.abs = w.abs.max(d);
                }
            }
        }
    }

    eprintln!(
        "device: {}; {items} items × {SLOTS} functions",
        ctx.device_name()
    );
    eprintln!(
        "{:<24} {:>12} {:>10}  worst case (arg → cpu / gpu)",
        "function", "max |err|", "err/tol"
    );
    let mut failures = Vec::new();
    for (k, w) in worst.iter().enumerate() {
        let (a, c, g) = w.at.unwrap_or_default();
        let line = format!(
            "{:<24} {:>12.3e} {:>10.3}  {a} → {c} / {g}",
            NAMES[k], w.abs, w.ratio
        );
        eprintln!("{line}");
        if w.ratio > 1.0 {
            failures.push(line);
        }
    }
    assert!(
        flag_mismatches.is_empty(),
        "{} Some/None or hue-defined mismatches:\n{}",
        flag_mismatches.len(),
        flag_mismatches.join("\n")
    );
    assert!(
        failures.is_empty(),
        "GPU twins outside tolerance:\n{}",
        failures.join("\n")
    );
    drop(sets);
    assert_clean(&ctx);
}
