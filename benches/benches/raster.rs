//! Raster algorithms (ch. 5 and the CPU side of ch. 8): Bresenham lines/s (8- and 4-connected),
//! triangles/s of the CPU reference rasterizer (z-buffer, perspective-correct attributes),
//! span flood fill pixels/s on a maze, z-pyramid build and box-test throughput, and the 8.2
//! ray caster's rays/s through each spatial index (the book's knot, 7200 triangles, 128x128).
use benches::Rng;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec4;
use renderer::raster::{
    flood_fill, line4_each, line8_each, Canvas, Connectivity, DepthFormat, PixelRect, Rasterizer,
    Vertex, ZPyramid,
};
use std::hint::black_box;
use std::time::Duration;

fn lines(c: &mut Criterion) {
    let mut rng = Rng(1);
    let segs: Vec<_> = (0..1000)
        .map(|_| {
            (
                (rng.below(1024), rng.below(1024)),
                (rng.below(1024), rng.below(1024)),
            )
        })
        .collect();
    let mut g = c.benchmark_group("raster/lines");
    g.throughput(Throughput::Elements(segs.len() as u64));
    g.bench_function("bresenham8 (1000 random in 1024x1024)", |b| {
        b.iter(|| {
            let mut acc = 0i64;
            for &(p, q) in &segs {
                line8_each(black_box(p), q, |x, y| acc += (x ^ y) as i64);
            }
            black_box(acc)
        })
    });
    g.bench_function("bresenham4 (1000 random in 1024x1024)", |b| {
        b.iter(|| {
            let mut acc = 0i64;
            for &(p, q) in &segs {
                line4_each(black_box(p), q, |x, y| acc += (x ^ y) as i64);
            }
            black_box(acc)
        })
    });
    g.finish();
}

/// 1000 random small triangles (edges up to ~12 px) over a 256×256 target, at random depths
/// and with w ∈ [1, 4] per vertex, so interpolation is genuinely perspective-correct.
fn small_triangles(n: usize) -> Vec<[Vertex<4>; 3]> {
    let mut rng = Rng(7);
    (0..n)
        .map(|_| {
            let (cx, cy) = (rng.f32() * 2.0 - 1.0, rng.f32() * 2.0 - 1.0);
            std::array::from_fn(|_| {
                let (x, y) = (cx + (rng.f32() - 0.5) * 0.1, cy + (rng.f32() - 0.5) * 0.1);
                let (z, w) = (rng.f32(), 1.0 + 3.0 * rng.f32());
                let attr = [rng.f32(), rng.f32(), rng.f32(), 1.0];
                Vertex::new(Vec4::new(x * w, y * w, z * w, w), attr)
            })
        })
        .collect()
}

fn triangles(c: &mut Criterion) {
    let tris = small_triangles(1000);
    let mut target = Rasterizer::new(256, 256, DepthFormat::Float32).expect("256x256 target");
    let mut g = c.benchmark_group("raster/reference");
    g.throughput(Throughput::Elements(tris.len() as u64));
    g.bench_function(
        "1000 small triangles into 256x256 (z-buffer, 4 attributes)",
        |b| {
            b.iter(|| {
                target.clear(Vec4::ZERO);
                black_box(target.draw(black_box(&tris), |f| Vec4::from_array(f.attr)))
            })
        },
    );
    g.finish();
}

/// A perfect maze (randomized depth-first carving) on a `size × size` canvas: cells at even
/// coordinates, walls (1) elsewhere, passages (0) opened between carved neighbours.
fn maze(size: u32) -> (Canvas<u8>, usize) {
    let cells = (size / 2) as i32;
    let mut c = Canvas::new(size, size, 1u8);
    let mut rng = Rng(3);
    let mut seen = vec![false; (cells * cells) as usize];
    let mut stack = vec![(0i32, 0i32)];
    seen[0] = true;
    c.set(0, 0, 0);
    let mut open = 1;
    while let Some(&(x, y)) = stack.last() {
        let mut next = Vec::with_capacity(4);
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if nx >= 0 && ny >= 0 && nx < cells && ny < cells && !seen[(ny * cells + nx) as usize] {
                next.push((nx, ny));
            }
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (nx, ny) = next[rng.below(next.len() as u32) as usize];
        seen[(ny * cells + nx) as usize] = true;
        c.set(x + nx, y + ny, 0); // the wall between the two cells: (2x + 2nx)/2 = x + nx
        c.set(2 * nx, 2 * ny, 0);
        open += 2;
        stack.push((nx, ny));
    }
    (c, open)
}

fn flood(c: &mut Criterion) {
    let (mut canvas, open) = maze(1024);
    let mut g = c.benchmark_group("raster/fill");
    g.throughput(Throughput::Elements(open as u64));
    // Alternating fill colours re-fill the same region every iteration without a copy.
    let mut colour = 2u8;
    g.bench_function("span flood fill, 1024x1024 maze (4-connected)", |b| {
        b.iter(|| {
            colour = if colour == 2 { 3 } else { 2 };
            let n = flood_fill(&mut canvas, black_box((0, 0)), Connectivity::Four, colour);
            assert_eq!(n, open);
            n
        })
    });
    g.finish();
}

fn zpyramid(c: &mut Criterion) {
    let mut rng = Rng(11);
    let (w, h) = (1024u32, 1024u32);
    // A smooth depth field in [0.19, 0.61] with a little noise; box depths span [0, 1], so
    // some boxes are rejected at the top and others need descending.
    let depth: Vec<f32> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            0.4 + 0.2 * (x / 37.0).sin() * (y / 53.0).cos() + 0.01 * rng.f32()
        })
        .collect();
    let mut g = c.benchmark_group("raster/zpyramid");
    g.throughput(Throughput::Elements((w * h) as u64));
    g.bench_function("build 1024x1024", |b| {
        b.iter(|| ZPyramid::build(black_box(&depth), w, h))
    });
    let pyramid = ZPyramid::build(&depth, w, h).expect("pyramid");
    let boxes: Vec<(PixelRect, f32)> = (0..1000)
        .map(|_| {
            let (x, y) = (rng.below(w), rng.below(h));
            let (bw, bh) = (1 + rng.below(64), 1 + rng.below(64));
            (PixelRect::new(x, y, x + bw, y + bh), rng.f32())
        })
        .collect();
    g.throughput(Throughput::Elements(boxes.len() as u64));
    g.bench_function("1000 box tests (boxes up to 64x64)", |b| {
        b.iter(|| {
            boxes
                .iter()
                .filter(|(r, z)| pyramid.is_hidden(*r, *z))
                .count()
        })
    });
    g.finish();
}

fn raycast(c: &mut Criterion) {
    use renderer::raster::raycast::{raycast, Index, Scene};
    use renderer::techniques::kit;
    let (mesh, camera) = (kit::book_knot(), kit::knot_camera());
    let n = 128u32;
    let mut g = c.benchmark_group("raster/raycast");
    g.throughput(Throughput::Elements(u64::from(n * n)));
    for index in Index::ALL {
        let scene = Scene::new(&mesh, kit::model_at(0.3), index).expect("scene");
        g.bench_function(format!("{} (knot, 128x128 rays)", index.name()), |b| {
            b.iter(|| black_box(raycast(&scene, &camera, n, n).expect("ray cast").covered()))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500));
    targets = lines, triangles, flood, zpyramid, raycast
}
criterion_main!(benches);
