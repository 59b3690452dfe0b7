//! Colour models (ch. 6): conversions per second of every `renderer::color` function over the
//! same 4096 inputs (a 16³ grid of [0, 1]³, mapped into each function's domain).
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::{Vec3, Vec4};
use renderer::color::{self, YCbCr, D65_WHITE};
use std::hint::black_box;
use std::time::Duration;

const N: u32 = 16;

/// The 16³ = 4096 points of [0, 1]³.
fn grid() -> Vec<Vec3> {
    let s = (N - 1) as f32;
    (0..N * N * N)
        .map(|i| {
            Vec3::new(
                (i % N) as f32 / s,
                (i / N % N) as f32 / s,
                (i / (N * N)) as f32 / s,
            )
        })
        .collect()
}

/// Benches `f` over `inputs`, one conversion per input.
fn run<T: Copy, R>(c: &mut Criterion, name: &str, inputs: &[T], f: impl Fn(T) -> R) {
    let mut g = c.benchmark_group("color");
    g.throughput(Throughput::Elements(inputs.len() as u64));
    g.sample_size(10)
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(300));
    g.bench_function(name, |b| {
        b.iter(|| {
            for &x in inputs {
                black_box(f(black_box(x)));
            }
        })
    });
    g.finish();
}

fn colour(c: &mut Criterion) {
    let unit = grid();
    let xyz: Vec<Vec3> = unit.iter().filter_map(|&v| color::rgb_to_xyz(v)).collect();
    let xyy: Vec<Vec3> = unit
        .iter()
        .map(|v| Vec3::new(v.x, 0.05 + 0.9 * v.y, v.z))
        .collect();
    let cmyk: Vec<Vec4> = unit.iter().map(|&v| color::rgb_to_cmyk(v)).collect();
    let hsv: Vec<color::Hsv> = unit.iter().map(|&v| color::rgb_to_hsv(v)).collect();
    let hsl: Vec<color::Hsl> = unit.iter().map(|&v| color::rgb_to_hsl(v)).collect();
    let scalars: Vec<f32> = unit
        .iter()
        .map(|v| v.x + v.y / 16.0 + v.z / 256.0)
        .collect();
    let lstar: Vec<f32> = scalars.iter().map(|x| 100.0 * x).collect();
    let yuv: Vec<Vec3> = unit.iter().map(|&v| color::rgb_to_yuv(v)).collect();
    let lab: Vec<Vec3> = xyz
        .iter()
        .filter_map(|&v| color::xyz_to_lab(v, D65_WHITE))
        .collect();
    let luv: Vec<Vec3> = xyz
        .iter()
        .filter_map(|&v| color::xyz_to_luv(v, D65_WHITE))
        .collect();
    let lab_pairs: Vec<(Vec3, Vec3)> = lab
        .iter()
        .zip(lab.iter().rev())
        .map(|(&a, &b)| (a, b))
        .collect();

    run(c, "rgb_to_xyz", &unit, color::rgb_to_xyz);
    run(c, "xyz_to_rgb", &xyz, color::xyz_to_rgb);
    run(c, "xyz_to_srgb_linear", &xyz, color::xyz_to_srgb_linear);
    run(c, "srgb_linear_to_xyz", &unit, color::srgb_linear_to_xyz);
    run(c, "xyz_to_xyy", &xyz, color::xyz_to_xyy);
    run(c, "xyy_to_xyz", &xyy, color::xyy_to_xyz);
    run(c, "rgb_to_cmy", &unit, color::rgb_to_cmy);
    run(c, "cmy_to_rgb", &unit, color::cmy_to_rgb);
    run(c, "cmy_to_cmyk", &unit, color::cmy_to_cmyk);
    run(c, "cmyk_to_cmy", &cmyk, color::cmyk_to_cmy);
    run(c, "rgb_to_cmyk", &unit, color::rgb_to_cmyk);
    run(c, "cmyk_to_rgb", &cmyk, color::cmyk_to_rgb);
    run(c, "rgb_to_hsv", &unit, color::rgb_to_hsv);
    run(c, "hsv_to_rgb", &hsv, color::hsv_to_rgb);
    run(c, "hsv_degrees_to_rgb", &unit, |v| {
        color::hsv_degrees_to_rgb(360.0 * v.x, v.y, v.z)
    });
    run(c, "hsv_normalized_to_rgb", &unit, |v| {
        color::hsv_normalized_to_rgb(v.x, v.y, v.z)
    });
    run(c, "rgb_to_hsl", &unit, color::rgb_to_hsl);
    run(c, "hsl_to_rgb", &hsl, color::hsl_to_rgb);
    run(c, "hsl_degrees_to_rgb", &unit, |v| {
        color::hsl_degrees_to_rgb(360.0 * v.x, v.y, v.z)
    });
    run(c, "power_gamma", &scalars, |x| color::power_gamma(x, 2.2));
    run(c, "power_gamma_inverse", &scalars, |x| {
        color::power_gamma_inverse(x, 2.2)
    });
    run(c, "rec709_oetf", &scalars, color::rec709_oetf);
    run(
        c,
        "rec709_oetf_inverse",
        &scalars,
        color::rec709_oetf_inverse,
    );
    run(c, "srgb_encode", &scalars, color::srgb_encode);
    run(c, "srgb_decode", &scalars, color::srgb_decode);
    run(c, "lightness", &scalars, color::lightness);
    run(c, "lightness_inverse", &lstar, color::lightness_inverse);
    run(c, "rgb_to_yuv", &unit, color::rgb_to_yuv);
    run(c, "yuv_to_rgb", &yuv, color::yuv_to_rgb);
    run(c, "yuv_to_rgb_book", &yuv, color::yuv_to_rgb_book);
    for (kind, name) in [
        (YCbCr::Bt601Video, "601_video"),
        (YCbCr::Bt601Full, "601_full"),
        (YCbCr::Bt709Video, "709_video"),
        (YCbCr::Bt709Full, "709_full"),
    ] {
        let rgb: Vec<Vec3> = match kind {
            YCbCr::Bt601Video | YCbCr::Bt709Video => unit
                .iter()
                .map(|&v| Vec3::splat(16.0) + 219.0 * v)
                .collect(),
            YCbCr::Bt601Full | YCbCr::Bt709Full => unit.clone(),
        };
        let ycc: Vec<Vec3> = rgb.iter().map(|&v| color::rgb_to_ycbcr(v, kind)).collect();
        run(c, &format!("rgb_to_ycbcr_{name}"), &rgb, |v| {
            color::rgb_to_ycbcr(v, kind)
        });
        run(c, &format!("ycbcr_to_rgb_{name}"), &ycc, |v| {
            color::ycbcr_to_rgb(v, kind)
        });
        if kind == YCbCr::Bt601Video {
            run(c, "ycbcr601_to_rgb_book", &ycc, color::ycbcr601_to_rgb_book);
        }
    }
    run(c, "xyz_to_lab", &xyz, |v| color::xyz_to_lab(v, D65_WHITE));
    run(c, "lab_to_xyz", &lab, |v| color::lab_to_xyz(v, D65_WHITE));
    run(c, "xyz_to_luv", &xyz, |v| color::xyz_to_luv(v, D65_WHITE));
    run(c, "luv_to_xyz", &luv, |v| color::luv_to_xyz(v, D65_WHITE));
    run(c, "delta_e_ab", &lab_pairs, |(a, b)| {
        color::delta_e_ab(a, b)
    });
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(300))
}

criterion_group! {
    name = benches;
    config = config();
    targets = colour
}
criterion_main!(benches);
