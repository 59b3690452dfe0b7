//! criterion benches of ashlar's CPU code (GPU work is measured by `ashlar bench`).
use criterion::{criterion_group, criterion_main, Criterion};
use renderer::mesh::Mesh;
use std::hint::black_box;

fn meshes(c: &mut Criterion) {
    c.bench_function("mesh/knot(1,4,120,30)", |b| {
        b.iter(|| Mesh::knot(black_box(1.0), 4.0, 120, 30))
    });
    c.bench_function("mesh/torus(64x32)", |b| {
        b.iter(|| Mesh::torus(black_box(0.5), 1.5, 64, 32))
    });
    let mut knot = Mesh::knot(1.0, 4.0, 120, 30);
    c.bench_function("mesh/compute_normals+tangents(knot)", |b| {
        b.iter(|| {
            knot.compute_normals();
            knot.compute_tangents();
        })
    });
}

fn textures(c: &mut Criterion) {
    c.bench_function("texture/fieldstone(256x256)", |b| {
        b.iter(|| renderer::texture::procedural::fieldstone(black_box(256), 256, 7))
    });
}

/// What capture pays per 1080p frame on the host: the fast PNG encoder on a stone-like image.
fn png(c: &mut Criterion) {
    let (w, h) = (1920u32, 1080u32);
    let tile = renderer::texture::procedural::fieldstone(256, 256, 7);
    let frame = image::RgbaImage::from_fn(w, h, |x, y| *tile.get_pixel(x % 256, y % 256));
    let mut out = Vec::with_capacity(16 << 20);
    c.bench_function("png/encode_fast(1920x1080)", |b| {
        b.iter(|| {
            out.clear();
            renderer::vk::readback::encode_png(&mut out, w, h, black_box(frame.as_raw()))
        })
    });
}

criterion_group!(benches, meshes, textures, png);
criterion_main!(benches);
