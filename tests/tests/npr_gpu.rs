//! Chapter 19 on the GPU: the GLSL twins of `renderer::lighting::npr` against the Rust
//! functions (a compute shader over a grid of n·l, n·h, n·v and noise values), and each
//! technique's rendered frame (float capture) against the book's equations: toon pixels take
//! only the quantised colours, Gooch pixels lie on the cool–warm line plus a white highlight,
//! watercolour pixels keep blue = 1 with red = green in [0.4, 1], and toon-ramp looks its map
//! up at u = 0.2 + n·l and the knot's depth range.
use glam::{Vec3, Vec4};
use renderer::lighting::npr;
use renderer::techniques::ch19::PAPER;
use renderer::vk::sync::global_barrier;
use renderer::vk::{
    vk, Access, AllocatorKind, Buffer, BufferDesc, FileFormat, MemoryLocation, Pipeline,
};
use tests::{context, render, rgba32f};

const SLOTS: usize = 5;

fn run_twins(ctx: &renderer::vk::Context, args: &[Vec4]) -> Vec<Vec4> {
    let bytes: Vec<u8> = args
        .iter()
        .flat_map(|v| v.to_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    let pipeline = Pipeline::compute(ctx, "npr-twins", "ch19/npr-twins.comp").unwrap();
    let input = Buffer::with_data(
        ctx,
        &bytes,
        vk::BufferUsageFlags::STORAGE_BUFFER,
        "npr-twins.args",
    )
    .unwrap();
    let output = Buffer::new(
        ctx,
        BufferDesc::new(
            (bytes.len() * SLOTS) as u64,
            vk::BufferUsageFlags::STORAGE_BUFFER,
        )
        .location(MemoryLocation::GpuToCpu),
        "npr-twins.results",
    )
    .unwrap();
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, "npr-twins.sets")
        .unwrap();
    let set = sets.first().unwrap();
    pipeline.layout.write_buffer(set, 0, 0, &input).unwrap();
    pipeline.layout.write_buffer(set, 0, 1, &output).unwrap();
    let groups = (args.len() as u32).div_ceil(64);
    ctx.one_shot("npr-twins.dispatch", |cmd| {
        pipeline.bind(cmd, &[set]);
        // SAFETY: cmd is recording with the compute pipeline and its set bound.
        unsafe { ctx.device().cmd_dispatch(cmd, groups, 1, 1) };
        global_barrier(ctx, cmd, Access::ComputeShaderWrite, Access::HostRead);
        Ok(())
    })
    .unwrap();
    let mapped = output.mapped().expect("GpuToCpu memory is mapped");
    mapped
        .chunks_exact(16)
        .map(|c| {
            let f = |j: usize| f32::from_le_bytes([c[j], c[j + 1], c[j + 2], c[j + 3]]);
            Vec4::new(f(0), f(4), f(8), f(12))
        })
        .collect()
}

#[test]
fn glsl_npr_twins_match_the_rust_functions() {
    let ctx = context(AllocatorKind::Gpu);
    // n.l and n.h on a grid that includes the quantisation steps and both signs.
    let levels = [
        -1.0, -0.3, 0.0, 0.1, 0.199, 0.2, 0.3, 0.499, 0.5, 0.6, 0.799, 0.8, 0.85, 0.98, 0.986, 1.0,
    ];
    let mut args = Vec::new();
    for &nl in &levels {
        for &nh in &levels {
            for nv in [-0.2f32, 0.3, 1.0] {
                for ns in [0.0f32, 0.37, 1.0] {
                    args.push(Vec4::new(nl, nh, nv, ns));
                }
            }
        }
    }
    let gpu = run_twins(&ctx, &args);
    tests::assert_clean(&ctx);
    let c = npr::GOOCH_COLOUR;
    let (al, be, p) = (npr::GOOCH_ALPHA, npr::GOOCH_BETA, npr::GOOCH_SPEC_POWER);
    let mut worst = 0.0f32;
    for (i, a) in args.iter().enumerate() {
        let (nl, nh, nv, ns) = (a.x, a.y, a.z, a.w);
        let want = [
            Vec3::new(
                npr::toon_diffuse(nl),
                npr::toon_specular(nh.max(0.0).powf(npr::TOON_SPEC_POWER)),
                0.0,
            ),
            npr::gooch(nl, nh, c, al, be, p),
            npr::gooch_1998(nl, nh, c, al, be, p),
            npr::watercolor(nl, nh, nv, ns, false),
            npr::watercolor(nl, nh, nv, ns, true),
        ];
        for (k, w) in want.iter().enumerate() {
            let g = gpu[i * SLOTS + k].truncate();
            let d = (g - *w).abs().max_element();
            worst = worst.max(d);
            assert!(
                d <= 1e-5 * w.abs().max_element().max(1.0),
                "slot {k} at {a}: cpu {w}, gpu {g}"
            );
        }
    }
    eprintln!(
        "npr twins: {} cases × {SLOTS}, worst |err| {worst:e}",
        args.len()
    );
}

/// The object's pixels of a float capture (those that are not the paper background).
fn object_pixels(name: &str, sets: &[(&str, &str)]) -> Vec<Vec3> {
    let ctx = context(AllocatorKind::Gpu);
    let img = rgba32f(render(&ctx, name, sets, 96, FileFormat::Exr, 0.7));
    let paper = Vec3::new(PAPER[0], PAPER[1], PAPER[2]);
    let px: Vec<Vec3> = img
        .pixels()
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .filter(|c| (*c - paper).abs().max_element() > 1e-4)
        .collect();
    assert!(px.len() > 1500, "{name}: only {} object pixels", px.len());
    px
}

#[test]
fn toon_pixels_take_only_the_quantised_colours() {
    let colours: Vec<Vec3> = [0.2, 0.5, 0.8, 1.0]
        .iter()
        .flat_map(|&q| [0.0, 1.0].map(|s| q * npr::TOON_DIFFUSE + s * npr::TOON_SPECULAR))
        .collect();
    for quantise in ["branches", "ramp"] {
        let px = object_pixels("toon", &[("quantise", quantise)]);
        let mut seen = [0usize; 8];
        for c in &px {
            // The 8-bit ramp holds 0.2, 0.5, 0.8 to within half a code.
            let tol = if quantise == "ramp" {
                2.5 / 255.0
            } else {
                1e-5
            };
            let k = colours
                .iter()
                .position(|q| (*q - *c).abs().max_element() <= tol)
                .unwrap_or_else(|| panic!("{quantise}: pixel {c} is no quantised colour"));
            seen[k] += 1;
        }
        // The light shows every diffuse band and the highlight.
        for q in 0..4 {
            assert!(
                seen[2 * q] + seen[2 * q + 1] > 0,
                "{quantise}: band {q} missing: {seen:?}"
            );
        }
        assert!(
            seen.iter().skip(1).step_by(2).sum::<usize>() > 0,
            "no highlight: {seen:?}"
        );
    }
}

#[test]
fn gooch_pixels_lie_on_the_cool_warm_line() {
    let mut weights = Vec::new();
    for model in ["book", "1998"] {
        let px = object_pixels("gooch", &[("model", model)]);
        let mut ws = Vec::new();
        for c in &px {
            // c = w·cool + (1 − w)·warm + s: R = G, R − B = 0.45(1 − 2w), R + B = 1.65 + 2s.
            assert!((c.x - c.y).abs() < 1e-5, "{model}: {c}");
            let w = 0.5 - (c.x - c.z) / 0.9;
            let s = (c.x + c.z - 1.65) / 2.0;
            assert!(
                (-1e-4..=1.0 + 1e-4).contains(&w) && s >= -1e-4,
                "{model}: {c}: w {w}, s {s}"
            );
            ws.push((w, s));
        }
        weights.push(ws);
    }
    // The same pixels: the 1998 weighting is the book's mirrored, w → 1 − w, same highlight.
    assert_eq!(weights[0].len(), weights[1].len());
    let (mut lo, mut hi) = (1.0f32, 0.0f32);
    for (b, o) in weights[0].iter().zip(&weights[1]) {
        assert!(
            (b.0 + o.0 - 1.0).abs() < 1e-4 && (b.1 - o.1).abs() < 1e-4,
            "{b:?} {o:?}"
        );
        lo = lo.min(b.0);
        hi = hi.max(b.0);
    }
    // The book's cool weight (1 + n.l)/2 spans the lit and unlit sides.
    assert!(lo < 0.3 && hi > 0.95, "weights {lo}..{hi}");
}

#[test]
fn watercolor_keeps_blue_at_one_and_red_equal_to_green() {
    for variant in ["book", "soft"] {
        let px = object_pixels("watercolor", &[("variant", variant)]);
        let mut darkest = 1.0f32;
        for c in &px {
            assert!((c.z - 1.0).abs() < 1e-5, "{variant}: {c}");
            assert!(
                (c.x - c.y).abs() < 1e-5 && c.x >= 0.4 - 1e-5 && c.x <= 1.0 + 1e-5,
                "{variant}: {c}"
            );
            darkest = darkest.min(c.x);
        }
        assert!(
            darkest < 0.8,
            "{variant}: the strokes show (darkest {darkest})"
        );
    }
}

#[test]
fn toon_ramp_looks_up_offset_diffuse_and_the_depth_range() {
    // A map whose red is u and green is v: the frame shows the lookup coordinates.
    let dir = std::env::temp_dir().join(format!("ashlar-toon-ramp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("uv.png");
    image::RgbaImage::from_fn(256, 256, |x, y| image::Rgba([x as u8, y as u8, 0, 255]))
        .save(&path)
        .unwrap();
    let px = object_pixels("toon-ramp", &[("texture", path.to_str().unwrap())]);
    std::fs::remove_dir_all(&dir).ok();
    let (mut gmin, mut gmax, mut rmin) = (1.0f32, 0.0f32, 1.0f32);
    for c in &px {
        rmin = rmin.min(c.x);
        gmin = gmin.min(c.y);
        gmax = gmax.max(c.y);
    }
    // u = 0.2 + max(n.l, 0) never falls below the offset (less half a texel of filtering).
    assert!(rmin >= 0.2 - 2.0 / 255.0, "u min {rmin}");
    // v is the window depth over the range of a sphere about the knot: inside [0, 1], and
    // the knot's own depths cover most of it.
    assert!(
        gmin >= 0.0 && gmax <= 1.0 && gmax - gmin > 0.6,
        "v range {gmin}..{gmax}"
    );
}

#[test]
fn outlines_separate_the_toon_knot_from_the_paper_with_ink() {
    let ctx = context(AllocatorKind::Gpu);
    let paper = Vec3::new(PAPER[0], PAPER[1], PAPER[2]);
    let ink = Vec3::new(0.05, 0.04, 0.04);
    let toon: Vec<Vec3> = [0.2, 0.5, 0.8, 1.0]
        .iter()
        .flat_map(|&q| [0.0, 1.0].map(|s| q * npr::TOON_DIFFUSE + s * npr::TOON_SPECULAR))
        .collect();
    for method in ["screen", "fins"] {
        let img = rgba32f(render(
            &ctx,
            "outlines",
            &[("method", method)],
            96,
            FileFormat::Exr,
            0.7,
        ));
        let (w, h) = img.dimensions();
        let at = |x: u32, y: u32| {
            let p = img.get_pixel(x, y);
            Vec3::new(p[0], p[1], p[2])
        };
        // The screen method's shaded target is RGBA8: its toon colours are 8-bit.
        let tol = if method == "screen" {
            1.5 / 255.0
        } else {
            1e-5
        };
        let kind = |c: Vec3| {
            if (c - paper).abs().max_element() <= tol {
                0
            } else if (c - ink).abs().max_element() <= tol {
                1
            } else if toon.iter().any(|q| {
                (q.min(Vec3::ONE) - c).abs().max_element() <= tol
                    || (*q - c).abs().max_element() <= tol
            }) {
                2
            } else {
                panic!("{method}: pixel {c} is neither paper, ink nor a toon colour")
            }
        };
        let mut inked = 0;
        for y in 0..h {
            for x in 0..w {
                let k = kind(at(x, y));
                inked += (k == 1) as u32;
                if method == "screen" && k == 0 {
                    // Paper never touches the shaded knot: ink lies between.
                    for (dx, dy) in [(-1i32, 0i32), (1, 0), (0, -1), (0, 1)] {
                        let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                        if nx >= 0 && ny >= 0 && (nx as u32) < w && (ny as u32) < h {
                            assert_ne!(
                                kind(at(nx as u32, ny as u32)),
                                2,
                                "{method}: paper at ({x}, {y}) touches the knot"
                            );
                        }
                    }
                }
            }
        }
        assert!(inked > 100, "{method}: only {inked} ink pixels");
    }
}
