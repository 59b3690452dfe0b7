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

criterion_group!(benches, meshes, textures);
criterion_main!(benches);
