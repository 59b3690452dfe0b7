//! Chapter 17's kernels on the device, under the validation layer: every kernel on random and
//! adversarial inputs (all equal, sorted, reverse, N not a power of two, N = 1) against the
//! CPU, the multi-level paths at sizes that need them, and the figures the report derives.
use renderer::compute::{run, ComputeOptions, KernelRun};
use renderer::techniques::find_kernel;
use renderer::vk::{AllocatorKind, Context};
use tests::{assert_clean, context, rgba8};

const ONCE: ComputeOptions = ComputeOptions {
    repeat: 1,
    warmup: 0,
    peer: false,
};

fn kernel(ctx: &Context, name: &str, sets: &[(&str, String)]) -> KernelRun {
    let info = find_kernel(name).unwrap();
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    let r = run(ctx, info, &sets, &ONCE).unwrap_or_else(|e| panic!("{name} {sets:?}: {e}"));
    assert_clean(ctx);
    assert!(
        r.check.passed,
        "{name} {sets:?}: {} = {:e} > {:e} ({})",
        r.check.what, r.check.error, r.check.bound, r.check.detail
    );
    r
}

const PATTERNS: [&str; 4] = ["random", "equal", "sorted", "reverse"];

#[test]
fn sine_is_the_books_first_kernel() {
    let ctx = context(AllocatorKind::Gpu);
    for n in [1u32, 1025, 5000] {
        let r = kernel(&ctx, "sine", &[("n", n.to_string())]);
        // 17.2 prints buf[0] = 0 and buf[1024] = sin(3.1415926) ≈ 0.
        assert_eq!(r.results["buf[0]"].as_f64(), Some(0.0));
        if n > 1024 {
            assert!(r.results["buf[1024]"].as_f64().unwrap().abs() < 1e-3);
        }
    }
    // A workgroup size other than the book's, through the specialization constant.
    kernel(&ctx, "sine", &[("n", "777".into()), ("local", "64".into())]);
}

#[test]
fn saxpy_matches_the_cpu_on_every_pattern() {
    let ctx = context(AllocatorKind::Gpu);
    for p in PATTERNS {
        for n in [1u32, 1000] {
            let r = kernel(
                &ctx,
                "saxpy",
                &[
                    ("n", n.to_string()),
                    ("input", p.into()),
                    ("a", "-3".into()),
                ],
            );
            assert_eq!(r.work.bytes, 12.0 * f64::from(n));
            if p == "equal" {
                // x = y = 0.5: y = −3·0.5 + 0.5 = −1, exactly.
                assert_eq!(r.results["y[0..4]"][0].as_f64(), Some(-1.0));
            }
        }
    }
}

#[test]
fn sgemm_variants_match_the_cpu_sgemm_and_the_books_test() {
    let ctx = context(AllocatorKind::Gpu);
    for variant in [
        "naive",
        "tiled",
        "blocked",
        "blocked-shared",
        "blocked-image",
    ] {
        // 48 and 80: not multiples of the 64×64 blocks; 128: two blocks a side (partial
        // 256×256 blocks for blocked-image); 528: blocked-image's 32×64 block from N = 512,
        // partial workgroups on both axes.
        let sizes: &[u32] = if variant == "blocked-image" {
            &[16, 48, 80, 128, 528]
        } else {
            &[16, 48, 80, 128]
        };
        for &n in sizes {
            let r = kernel(
                &ctx,
                "sgemm",
                &[("n", n.to_string()), ("variant", variant.into())],
            );
            assert_eq!(r.work.flops, 2.0 * f64::from(n).powi(3));
        }
        // The book's host test: A = 2I, b[k] = i + j, so c[k] = 2(i + j) (exactly).
        let r = kernel(
            &ctx,
            "sgemm",
            &[
                ("n", "64".into()),
                ("variant", variant.into()),
                ("input", "book".into()),
            ],
        );
        assert_eq!(r.results["c[N-1][N-1]"].as_f64(), Some(2.0 * 126.0));
        assert_eq!(r.results["c[0][0]"].as_f64(), Some(0.0));
    }
}

#[test]
fn reductions_match_the_cpu_in_both_trees() {
    let ctx = context(AllocatorKind::Gpu);
    let mut modes = vec!["tree"];
    if ctx.subgroup().compute_arithmetic() {
        modes.push("subgroup");
    } else {
        eprintln!("no subgroup arithmetic in compute: the shared-memory tree only");
    }
    for mode in modes {
        for op in ["sum", "min", "max"] {
            for p in PATTERNS {
                // 1, a non-power of two in one workgroup, and 5000 (two levels).
                for n in [1u32, 1000, 5000] {
                    let r = kernel(
                        &ctx,
                        "reduce",
                        &[
                            ("n", n.to_string()),
                            ("op", op.into()),
                            ("mode", mode.into()),
                            ("input", p.into()),
                        ],
                    );
                    let v = r.results["value"].as_f64().unwrap();
                    match (p, op) {
                        // Sums of 0.5 are exact in fp32 at these sizes.
                        ("equal", "sum") => assert_eq!(v, 0.5 * f64::from(n)),
                        ("equal", _) => assert_eq!(v, 0.5),
                        ("sorted" | "reverse", "min") => assert_eq!(v, -1.0),
                        ("sorted" | "reverse", "max") if n > 1 => assert_eq!(v, 1.0),
                        _ => {}
                    }
                }
            }
        }
    }
    // Three levels: 2048² > 4.2M > 2048.
    let r = kernel(&ctx, "reduce", &[("n", "4200000".into())]);
    assert_eq!(r.results["levels"].as_u64(), Some(3));
}

#[test]
fn scans_match_the_cpu_at_every_level() {
    let ctx = context(AllocatorKind::Gpu);
    for kind in ["exclusive", "inclusive"] {
        for p in PATTERNS {
            for n in [1u32, 511, 512, 513, 5000] {
                let r = kernel(
                    &ctx,
                    "scan",
                    &[
                        ("n", n.to_string()),
                        ("kind", kind.into()),
                        ("input", p.into()),
                    ],
                );
                if p == "equal" {
                    // Every key 512: out[n − 1] = 512·(n − 1), or 512·n inclusive.
                    let last = 512 * u64::from(if kind == "inclusive" { n } else { n - 1 });
                    assert_eq!(r.results["out[n-1]"].as_u64(), Some(last));
                }
            }
        }
    }
    // Three levels (512² < 300000), inclusive.
    let r = kernel(
        &ctx,
        "scan",
        &[("n", "300000".into()), ("kind", "inclusive".into())],
    );
    assert_eq!(r.results["levels"].as_u64(), Some(3));
}

#[test]
fn histograms_match_the_cpu_count() {
    let ctx = context(AllocatorKind::Gpu);
    for mode in ["shared", "global"] {
        for p in PATTERNS {
            for (n, bins) in [(1u32, 1u32), (10_000, 256), (70_001, 4096), (3000, 7)] {
                kernel(
                    &ctx,
                    "histogram",
                    &[
                        ("n", n.to_string()),
                        ("bins", bins.to_string()),
                        ("mode", mode.into()),
                        ("input", p.into()),
                    ],
                );
            }
        }
    }
}

#[test]
fn bitonic_sort_matches_the_cpu_sort() {
    let ctx = context(AllocatorKind::Gpu);
    for p in PATTERNS {
        // 1, inside one block, one block exactly, and 3000 (padded to 4096: global steps).
        for n in [1u32, 300, 512, 3000] {
            let r = kernel(&ctx, "sort", &[("n", n.to_string()), ("input", p.into())]);
            let padded = r.results["padded"].as_u64().unwrap();
            assert!(padded >= 512 && padded.is_power_of_two() && padded >= u64::from(n));
        }
    }
}

#[test]
fn the_environment_precomputation_runs_as_a_kernel_with_timed_passes() {
    let ctx = context(AllocatorKind::Gpu);
    let r = kernel(&ctx, "environment", &[("env-size", "32".into())]);
    let names: Vec<&str> = r.passes.iter().map(|p| p.name.as_str()).collect();
    for pass in [
        "env.sky",
        "env.irradiance",
        "env.sh-project",
        "env.prefilter",
    ] {
        assert!(names.contains(&pass), "{names:?}");
    }
    assert!(r.passes.iter().all(|p| p.median_ms >= 0.0));
    assert!(r.median_ms > 0.0);
}

#[test]
fn the_report_has_medians_peers_and_json() {
    let ctx = context(AllocatorKind::Gpu);
    let info = find_kernel("sgemm").unwrap();
    let sets = vec![("n".to_string(), "64".to_string())];
    let opts = ComputeOptions {
        repeat: 3,
        warmup: 1,
        peer: true,
    };
    let r = run(&ctx, info, &sets, &opts).unwrap();
    assert_clean(&ctx);
    assert_eq!(r.runs_ms.len(), 3);
    let peer = r.peer.as_ref().expect("sgemm has a CPU peer");
    assert_eq!(peer.runs_ms.len(), 3);
    assert!(peer.name.contains("matrixmultiply"));
    let j = r.json();
    assert_eq!(j["kernel"], "sgemm");
    assert_eq!(j["params"]["variant"], "blocked");
    assert_eq!(j["check"]["passed"], true);
    // GFLOP/s is 2N³ over the median of the timed passes (readback excluded).
    let timed: f64 = r
        .passes
        .iter()
        .filter(|p| p.timed)
        .map(|p| p.name.as_str())
        .map(|n| if n == "sgemm-blocked" { 1.0 } else { 0.0 })
        .sum();
    assert_eq!(timed, 1.0, "{:?}", r.passes);
    let g = j["gflops"].as_f64().unwrap();
    assert!((g - 2.0 * 64f64.powi(3) / (r.median_ms * 1e6)).abs() <= 1e-9 * g.max(1.0));
    assert!(r.text().contains("GFLOP/s") && r.text().contains("passed"));
}

/// 17.5 on the CPU: the book's rule restores the whole old position, so an axis tested after a
/// reflecting one sees the old coordinate.
#[test]
fn the_interop_rule_is_the_books() {
    use glam::Vec3;
    use renderer::techniques::ch17::interop_step;
    // Free flight: x + dt·v, v + dt·(0, −0.07, 0).
    let (p, v) = interop_step(Vec3::ZERO, Vec3::new(0.1, 0.0, 0.0), 0.5);
    assert_eq!(p, Vec3::new(0.05, 0.0, 0.0));
    assert_eq!(v, Vec3::new(0.1, -0.035, 0.0));
    // x leaves the box: the old position comes back, vx flips, everything damps by 0.7.
    let (p, v) = interop_step(Vec3::new(0.69, 0.0, 0.0), Vec3::new(0.1, 0.0, 0.0), 0.5);
    assert_eq!(p, Vec3::new(0.69, 0.0, 0.0));
    assert!((v - Vec3::new(-0.07, -0.0245, 0.0)).length() < 1e-7, "{v}");
    // x and y both leave: after x restores the old position, y is tested at the old y (inside),
    // so only vx flips — the book's quirk.
    let (p, v) = interop_step(Vec3::new(0.69, -0.69, 0.0), Vec3::new(0.1, -0.1, 0.0), 0.5);
    assert_eq!(p, Vec3::new(0.69, -0.69, 0.0));
    assert!(v.x < 0.0 && v.y < 0.0, "{v}");
}

/// 17.5: the compute pass animating the vertex buffer in place agrees with the CPU step,
/// frame by frame, over 100 frames (12 steps a frame, 20 simulated seconds: floor, walls and
/// damping all happen), under synchronization validation.
#[test]
fn interop_particles_match_the_cpu_over_100_frames() {
    use renderer::techniques::ch17::{interop_frames, interop_initial, interop_step, INTEROP_DT};
    let ctx = context(AllocatorKind::Gpu);
    let n = 2048;
    let frames = interop_frames(&ctx, n, 100, 12).unwrap();
    assert_clean(&ctx);
    let (mut pos, mut vel) = interop_initial(n);
    let (mut worst, mut bounced) = (0.0f32, 0usize);
    for (f, (gp, gv)) in frames.iter().enumerate() {
        for _ in 0..12 {
            for (p, v) in pos.iter_mut().zip(vel.iter_mut()) {
                let (np, nv) = interop_step(*p, *v, INTEROP_DT);
                bounced += usize::from(np == *p);
                (*p, *v) = (np, nv);
            }
        }
        for i in 0..n as usize {
            worst = worst
                .max(gp[i].distance(pos[i]))
                .max(gv[i].distance(vel[i]));
        }
        assert!(worst <= 1e-6, "frame {}: worst {worst}", f + 1);
    }
    assert!(bounced > 1000, "only {bounced} reflections in 1200 steps");
    assert!(
        pos.iter().all(|p| p.abs().max_element() < 0.7),
        "every particle inside the box"
    );
    eprintln!("interop: 100 frames, {bounced} reflections, worst difference {worst:e}");
}

/// The draw reads what the compute pass wrote in the same frame: after 100 frames through the
/// frame loop, the lit pixels are where the CPU's particles project.
#[test]
fn the_interop_draw_shows_the_simulated_particles() {
    use renderer::techniques::ch17::{interop_mvp, interop_simulate_cpu, interop_steps_at};
    let ctx = context(AllocatorKind::Gpu);
    let (size, n) = (128u32, 2048u32);
    let mut fl = tests::frame_loop_with(
        &ctx,
        "particles-compute-interop",
        &[("count", "2048"), ("start", "0")],
        size,
        false,
    );
    let times: Vec<f32> = (1..=100).map(|k| k as f32 * 0.02).collect();
    for t in &times {
        fl.submit(*t).unwrap();
    }
    let last = fl.finish().unwrap().pop().unwrap();
    drop(fl);
    assert_clean(&ctx);
    let t = *times.last().unwrap();
    let img = rgba8(last.image.unwrap().into_pixels().unwrap());
    let (pos, _) = interop_simulate_cpu(n, interop_steps_at(t, 0.0, 10.0).unwrap());
    let mvp = interop_mvp(1.0, t);
    let lit = |x: i64, y: i64| {
        (0..size as i64).contains(&x)
            && (0..size as i64).contains(&y)
            && img.get_pixel(x as u32, y as u32)[0] > 60
    };
    let mut marks = vec![false; (size * size) as usize];
    let (mut inside, mut hit) = (0, 0);
    for p in &pos {
        let c = mvp * p.extend(1.0);
        let (x, y) = (
            ((c.x / c.w + 1.0) * 0.5 * size as f32).floor() as i64,
            ((c.y / c.w + 1.0) * 0.5 * size as f32).floor() as i64,
        );
        if !(0..size as i64).contains(&x) || !(0..size as i64).contains(&y) {
            continue;
        }
        inside += 1;
        marks[(y as u32 * size + x as u32) as usize] = true;
        if (-1..=1).any(|dy| (-1..=1).any(|dx| lit(x + dx, y + dy))) {
            hit += 1;
        }
    }
    assert!(inside > n as usize / 2, "{inside} particles in view");
    assert!(
        hit as f64 >= 0.99 * inside as f64,
        "{hit} of {inside} drawn"
    );
    let (mut lit_px, mut explained) = (0, 0);
    for y in 0..size as i64 {
        for x in 0..size as i64 {
            if lit(x, y) {
                lit_px += 1;
                let near = (-1..=1).any(|dy| {
                    (-1..=1).any(|dx| {
                        let (u, v) = (x + dx, y + dy);
                        (0..size as i64).contains(&u)
                            && (0..size as i64).contains(&v)
                            && marks[(v as u32 * size + u as u32) as usize]
                    })
                });
                explained += usize::from(near);
            }
        }
    }
    assert!(lit_px > 100, "{lit_px} lit pixels");
    assert!(
        explained as f64 >= 0.99 * lit_px as f64,
        "{explained} of {lit_px} lit pixels are near a CPU particle"
    );
}
