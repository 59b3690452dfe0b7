//! Chapter 18 on the GPU against `renderer::procedural`: the fractals' escape index per pixel
//! (`colouring=count`, a float capture: R = index + 1, 0 inside) against the CPU orbit of the
//! same plane point in the same precision, on the fragment and the compute path, at the
//! book's whole-set view and at a deep zoom where float and double differ.
use renderer::procedural::fractal::{julia, mandelbrot, PlaneView};
use renderer::techniques::ch18::DEFAULT_JULIA_C as _C;
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{context, render, rgba32f};

const N: u32 = 64;

/// The GPU's escape indices (None inside) for the given settings.
fn gpu_counts(name: &str, sets: &[(&str, &str)]) -> Vec<Option<u32>> {
    let ctx = context(AllocatorKind::Gpu);
    let mut all = vec![("colouring", "count")];
    all.extend_from_slice(sets);
    let img = rgba32f(render(&ctx, name, &all, N, FileFormat::Exr, 0.0));
    img.pixels()
        .map(|p| {
            let v = p[0];
            assert!(
                v >= 0.0 && v.fract() == 0.0,
                "{name}: count {v} is not an integer"
            );
            (v > 0.0).then(|| v as u32 - 1)
        })
        .collect()
}

struct View<'a> {
    sets: Vec<(&'a str, &'a str)>,
    plane: PlaneView,
    iterations: u32,
}

fn cpu_counts(julia_c: Option<(f64, f64)>, v: &View, double: bool) -> Vec<Option<u32>> {
    let mut out = Vec::new();
    for y in 0..N {
        for x in 0..N {
            let e = if double {
                let (px, py) = v.plane.point_f64(x, y, N, N);
                match julia_c {
                    Some(c) => julia(px, py, c, v.iterations, 2.0),
                    None => mandelbrot(px, py, v.iterations, 2.0),
                }
            } else {
                let (px, py) = v.plane.point_f32(x, y, N, N);
                match julia_c {
                    Some(c) => julia(px, py, (c.0 as f32, c.1 as f32), v.iterations, 2.0),
                    None => mandelbrot(px, py, v.iterations, 2.0),
                }
            };
            out.push(e.index);
        }
    }
    out
}

fn differing(a: &[Option<u32>], b: &[Option<u32>]) -> usize {
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

#[test]
fn fractal_escape_indices_equal_the_cpu_orbits_in_float_and_double() {
    let whole = View {
        sets: vec![],
        plane: PlaneView {
            centre: (-0.6, 0.0),
            span: 2.6,
        },
        iterations: 100,
    };
    let deep = View {
        sets: vec![
            ("centre-x", "-0.743643887037151"),
            ("centre-y", "0.13182590420533"),
            ("span", "2e-9"),
            ("iterations", "2000"),
        ],
        plane: PlaneView {
            centre: (-0.743_643_887_037_151, 0.131_825_904_205_33),
            span: 2e-9,
        },
        iterations: 2000,
    };
    for (label, view) in [("whole set", &whole), ("deep zoom", &deep)] {
        let mut per_precision = Vec::new();
        for precision in ["float", "double"] {
            let cpu = cpu_counts(None, view, precision == "double");
            for path in ["fragment", "compute"] {
                let mut sets = view.sets.clone();
                sets.push(("precision", precision));
                sets.push(("path", path));
                let gpu = gpu_counts("mandelbrot", &sets);
                let d = differing(&gpu, &cpu);
                eprintln!(
                    "mandelbrot {label} {precision} {path}: {d} of {} pixels differ from the CPU",
                    gpu.len()
                );
                // Operation for operation the same arithmetic: equal but for a rare
                // last-bit difference in a division-free orbit (none seen on lavapipe).
                assert!(
                    d * 1000 <= gpu.len(),
                    "{label} {precision} {path}: {d} differ"
                );
            }
            per_precision.push(cpu);
        }
        let fd = differing(&per_precision[0], &per_precision[1]);
        eprintln!("mandelbrot {label}: float and double differ at {fd} pixels");
        if label == "deep zoom" {
            assert!(
                fd * 2 > per_precision[0].len(),
                "the zoom shows float's limit: {fd}"
            );
        }
    }
    // Julia with its default c.
    let jv = View {
        sets: vec![],
        plane: PlaneView {
            centre: (0.0, 0.0),
            span: 3.0,
        },
        iterations: 100,
    };
    for precision in ["float", "double"] {
        let cpu = cpu_counts(Some(_C), &jv, precision == "double");
        let gpu = gpu_counts("julia", &[("precision", precision)]);
        let d = differing(&gpu, &cpu);
        assert!(d * 1000 <= gpu.len(), "julia {precision}: {d} differ");
        assert!(cpu.iter().any(|e| e.is_none()) && cpu.iter().any(|e| e.is_some()));
    }
}

/// Runs ch18/procedural-twins.comp over `args`: 6 vec4 results per argument.
fn procedural_twins(
    perlin: &renderer::procedural::noise::Perlin,
    cells: &renderer::procedural::cellular::Cellular,
    args: &[glam::Vec4],
) -> Vec<glam::Vec4> {
    use renderer::vk::sync::global_barrier;
    use renderer::vk::{vk, Access, Buffer, BufferDesc, MemoryLocation, Pipeline};
    let ctx = context(AllocatorKind::Gpu);
    let words = |w: Vec<u32>| -> Vec<u8> { w.into_iter().flat_map(u32::to_le_bytes).collect() };
    let arg_bytes: Vec<u8> = args
        .iter()
        .flat_map(|v| v.to_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let tables =
        Buffer::with_data(&ctx, &words(perlin.table_words()), storage, "twins.tables").unwrap();
    let points =
        Buffer::with_data(&ctx, &words(cells.buffer_words()), storage, "twins.points").unwrap();
    let input = Buffer::with_data(&ctx, &arg_bytes, storage, "twins.args").unwrap();
    let output = Buffer::new(
        &ctx,
        BufferDesc::new((arg_bytes.len() * 6) as u64, storage).location(MemoryLocation::GpuToCpu),
        "twins.results",
    )
    .unwrap();
    let pipeline =
        Pipeline::compute(&ctx, "procedural-twins", "ch18/procedural-twins.comp").unwrap();
    let sets = pipeline.layout.allocate_sets(0, 1, "twins.sets").unwrap();
    let set = sets.first().unwrap();
    for (b, buf) in [&tables, &points, &input, &output].into_iter().enumerate() {
        pipeline.layout.write_buffer(set, 0, b as u32, buf).unwrap();
    }
    let groups = (args.len() as u32).div_ceil(64);
    ctx.one_shot("twins.dispatch", |cmd| {
        pipeline.bind(cmd, &[set]);
        // SAFETY: cmd is recording with the compute pipeline and its set bound.
        unsafe { ctx.device().cmd_dispatch(cmd, groups, 1, 1) };
        global_barrier(&ctx, cmd, Access::ComputeShaderWrite, Access::HostRead);
        Ok(())
    })
    .unwrap();
    tests::assert_clean(&ctx);
    let mapped = output.mapped().expect("GpuToCpu memory is mapped");
    mapped
        .chunks_exact(16)
        .map(|c| {
            let f = |j: usize| f32::from_le_bytes([c[j], c[j + 1], c[j + 2], c[j + 3]]);
            glam::Vec4::new(f(0), f(4), f(8), f(12))
        })
        .collect()
}

#[test]
fn glsl_noise_and_cellular_twins_match_the_rust_functions() {
    use glam::{Vec2, Vec4};
    use renderer::procedural::cellular::{Cellular, Metric};
    use renderer::procedural::noise::Perlin;
    let perlin = Perlin::book();
    let cells = Cellular::new(8, 3);
    let mut rng = renderer::util::SplitMix64::new(17);
    let mut args: Vec<Vec4> = (0..3000)
        .map(|_| {
            Vec4::new(
                rng.range(-40.0, 40.0),
                rng.range(-40.0, 40.0),
                rng.range(-40.0, 40.0),
                rng.range(-10.0, 10.0),
            )
        })
        .collect();
    // Lattice points, cell corners and the feature points themselves.
    args.extend([
        Vec4::ZERO,
        Vec4::new(3.0, -2.0, 7.0, 1.0),
        Vec4::new(0.5, 0.5, 0.5, 0.5),
    ]);
    args.extend(cells.points.iter().map(|p| Vec4::new(p.x, p.y, 0.25, 0.0)));
    let gpu = procedural_twins(&perlin, &cells, &args);
    let mut worst = [0.0f32; 6];
    for (i, a) in args.iter().enumerate() {
        let p3 = a.truncate();
        let want = [
            Vec4::new(
                perlin.noise2(Vec2::new(a.x, a.y)),
                perlin.noise(p3),
                perlin.noise4(*a),
                perlin.fbm(p3, 6),
            ),
            Vec4::new(perlin.turbulence(p3, 6), 0.0, 0.0, 0.0),
            perlin.noise4c(p3),
            f3(cells.f123(Vec2::new(a.x, a.y), Metric::Euclidean)),
            f3(cells.f123(Vec2::new(a.x, a.y), Metric::Manhattan)),
            f3(cells.f123(Vec2::new(a.x, a.y), Metric::Minkowski(3.0))),
        ];
        for (k, w) in want.iter().enumerate() {
            let g = gpu[i * 6 + k];
            let d = (g - *w).abs().max_element();
            worst[k] = worst[k].max(d);
            assert!(d <= 1e-5, "slot {k} at {a}: cpu {w}, gpu {g}");
        }
    }
    eprintln!(
        "procedural twins over {} points, worst |err| per slot: {worst:?}",
        args.len()
    );
}

fn f3(f: [f32; 3]) -> glam::Vec4 {
    glam::Vec4::new(f[0], f[1], f[2], 0.0)
}

/// A float capture of `name`'s grey value at every pixel (R).
fn grey(name: &str, sets: &[(&str, &str)]) -> Vec<f32> {
    let ctx = context(AllocatorKind::Gpu);
    let img = rgba32f(render(&ctx, name, sets, N, FileFormat::Exr, 0.0));
    img.pixels().map(|p| p[0]).collect()
}

#[test]
fn noise_frames_are_the_books_sums_at_every_pixel() {
    use glam::{Vec2, Vec3};
    use renderer::procedural::noise::Perlin;
    let perlin = Perlin::book();
    let f = 8.0f32;
    for (show, dims) in [
        ("noise", "2"),
        ("noise", "3"),
        ("fbm", "3"),
        ("turbulence", "3"),
        ("turbulence", "4"),
    ] {
        let gpu = grey(
            "noise",
            &[
                ("show", show),
                ("dims", dims),
                ("frequency", "8"),
                ("octaves", "5"),
            ],
        );
        let mut worst = 0.0f32;
        for (i, g) in gpu.iter().enumerate() {
            let uv = Vec2::new((i as u32 % N) as f32 + 0.5, (i as u32 / N) as f32 + 0.5) / N as f32;
            let sample = |freq: f32| match dims {
                "2" => perlin.noise2(uv * freq),
                "4" => perlin.noise4((uv * freq).extend(0.5).extend(0.0)),
                _ => perlin.noise(Vec3::new(uv.x * freq, uv.y * freq, 0.0)),
            };
            let octaves = if show == "noise" { 1 } else { 5 };
            let sum: f32 = (0..octaves)
                .map(|o| {
                    let k = 2f32.powi(o);
                    let n = sample(f * k);
                    if show == "turbulence" {
                        n.abs() / k
                    } else {
                        n / k
                    }
                })
                .sum();
            let want = if show == "turbulence" {
                sum
            } else {
                0.5 + 0.5 * sum
            }
            .clamp(0.0, 1.0);
            worst = worst.max((g - want).abs());
        }
        eprintln!("noise {show} {dims}D: worst |gpu - cpu| {worst:e}");
        assert!(worst < 2e-5, "{show} {dims}D: {worst}");
    }
}

#[test]
fn cellular_frames_are_f1_f2_and_their_combinations_at_every_pixel() {
    use glam::Vec2;
    use renderer::procedural::cellular::{Cellular, Combination, Metric};
    use renderer::procedural::noise::Perlin;
    // The technique seeds its points with the tables' first permutation entry.
    let cells = Cellular::new(8, Perlin::book().perm[0] as u64);
    let cases = [
        ("f1", "euclidean", Combination::F1, Metric::Euclidean),
        (
            "f2-f1",
            "manhattan",
            Combination::F2MinusF1,
            Metric::Manhattan,
        ),
        (
            "broken-tiles",
            "minkowski",
            Combination::BrokenTiles {
                scale: 4.0,
                bias: 0.05,
            },
            Metric::Minkowski(3.0),
        ),
        ("blobs", "euclidean", Combination::Blobs, Metric::Euclidean),
        (
            "product",
            "euclidean",
            Combination::Product,
            Metric::Euclidean,
        ),
    ];
    for (show, metric, combo, m) in cases {
        let gpu = grey(
            "cellular",
            &[
                ("show", show),
                ("metric", metric),
                ("cells", "8"),
                ("tiles", "2"),
            ],
        );
        let mut worst = 0.0f32;
        for (i, g) in gpu.iter().enumerate() {
            let uv = Vec2::new((i as u32 % N) as f32 + 0.5, (i as u32 / N) as f32 + 0.5) / N as f32;
            // Brute force over every point: an independent search.
            let f = cells.f123_brute(uv * 2.0, m).map(|d| d * 8.0);
            let want = combo.eval(f).clamp(0.0, 1.0);
            worst = worst.max((g - want).abs());
        }
        eprintln!("cellular {show} {metric}: worst |gpu - brute force| {worst:e}");
        assert!(worst < 1e-4, "{show} {metric}: {worst}");
    }
}

#[test]
fn organic_shaders_mix_the_books_colours() {
    let ctx = context(AllocatorKind::Gpu);
    // Variant 1: (1 − cel)²·diffuse·red + spec·white, so G = B = spec ≤ 1 and R ≥ G.
    let img = rgba32f(render(
        &ctx,
        "organic",
        &[("variant", "1")],
        N,
        FileFormat::Exr,
        0.0,
    ));
    let mut lit = 0;
    for p in img.pixels() {
        assert!((p[1] - p[2]).abs() < 1e-6 && p[0] + 1e-6 >= p[1], "{p:?}");
        lit += (p[1] > 0.05) as u32;
    }
    assert!(lit > 0, "some highlight");
    // Variant 2: (f(t) + f(2t), 0, 0)·diffuse + 0.5·spec·(1, 1, 0): blue is 0, R ≥ G.
    let img = rgba32f(render(
        &ctx,
        "organic",
        &[("variant", "2")],
        N,
        FileFormat::Exr,
        0.3,
    ));
    for p in img.pixels() {
        assert!(
            p[2].abs() < 1e-6 && p[0] + 1e-6 >= p[1] && p[1] <= 0.5 + 1e-6,
            "{p:?}"
        );
    }
}

#[test]
fn solid_textures_from_the_compute_volume_match_the_analytic_noise() {
    let ctx = context(AllocatorKind::Gpu);
    let bg = renderer::techniques::ch18::PAPER_GREY;
    for name in ["marble", "wood", "erosion", "clouds", "procedural-water"] {
        let tex = rgba32f(render(
            &ctx,
            name,
            &[("source", "texture")],
            N,
            FileFormat::Exr,
            0.4,
        ));
        let ana = rgba32f(render(
            &ctx,
            name,
            &[("source", "analytic")],
            N,
            FileFormat::Exr,
            0.4,
        ));
        let (mut sum, mut count, mut worst, mut coverage_differs) =
            (0.0f64, 0usize, 0.0f32, 0usize);
        for (a, b) in tex.pixels().zip(ana.pixels()) {
            let is_bg = |p: &image::Rgba<f32>| (0..3).all(|c| (p[c] - bg[c]).abs() < 1e-5);
            if is_bg(a) != is_bg(b) {
                coverage_differs += 1;
                continue;
            }
            if is_bg(a) {
                continue;
            }
            if name == "erosion" {
                // f·(diff·(0.5, 0, 0) + spec·(0.7, 0.7, 0)): no blue, red ≥ green.
                for p in [a, b] {
                    assert!(p[2].abs() < 1e-6 && p[0] + 1e-6 >= p[1], "{name}: {p:?}");
                }
            }
            let d = (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0f32, f32::max);
            sum += d as f64;
            count += 1;
            worst = worst.max(d);
        }
        let mean = sum / count.max(1) as f64;
        eprintln!("{name}: texture vs analytic over {count} pixels: mean {mean:.4}, worst {worst:.4}, coverage differs at {coverage_differs}");
        assert!(count > 500, "{name}: {count} object pixels");
        // The volume's trilinear interpolation of the noise is the only difference. Erosion's
        // cut and its 0.3-wide smoothstep amplify it near the threshold (and a pixel cut in
        // one image shows the inside in the other), so only its coverage is compared.
        if name == "erosion" {
            assert!(
                coverage_differs * 10 < count,
                "{name}: coverage differs at {coverage_differs}"
            );
        } else if name == "procedural-water" {
            // A displaced silhouette pixel may flip between water and sky.
            assert!(mean < 0.01, "{name}: mean {mean}");
        } else {
            assert!(
                mean < 0.01 && worst < 0.1 && coverage_differs == 0,
                "{name}: mean {mean}, worst {worst}"
            );
        }
    }
}

#[test]
fn lsystem_figures_have_the_closed_form_segment_counts_and_fit_the_frame() {
    use renderer::techniques::ch18::lsystem_segments;
    for (system, n, count) in [
        ("koch-island", 2, 4 * 64),
        ("dragon", 10, 1024),
        ("tree", 4, 625),
        ("tree-3d", 3, 125),
    ] {
        let (segs, _) = lsystem_segments(system, Some(n), 0.0, 1).unwrap();
        assert_eq!(segs.len(), count, "{system}");
        for s in &segs {
            assert!(
                s.a.length() <= 1.0 + 1e-4 && s.b.length() <= 1.0 + 1e-4,
                "{system}: framed"
            );
        }
    }
    assert!(lsystem_segments("no-such", None, 0.0, 1).is_err());
    assert!(!lsystem_segments("stochastic-plant", Some(4), 0.1, 3)
        .unwrap()
        .0
        .is_empty());
}
