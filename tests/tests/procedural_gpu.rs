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
