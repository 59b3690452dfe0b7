//! Spatial indices (ch. 10): build time and query throughput on 10⁴–10⁶ random boxes, for every
//! index, against brute force and the `rstar` crate's R*-tree (a bench-only dependency).
//!
//! `ASHLAR_BENCH_SIZES=10000,100000` picks the scene sizes (default 10⁴ and 10⁵; 10⁶ builds
//! take seconds per index on small machines). Brute force is measured up to 10⁵ only.
use benches::Rng;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::Vec3;
use renderer::spatial::bvh::{self, Bvh};
use renderer::spatial::grid::{Grid, NestedGrid};
use renderer::spatial::kdtree::{KdParams, KdSplit, KdTree};
use renderer::spatial::mixed::Mixed;
use renderer::spatial::query::box_hit;
use renderer::spatial::rtree::RTree;
use renderer::spatial::tree::{Octree, QuadTree};
use renderer::spatial::{Aabb, BruteForce, Ray, SpatialIndex};
use rstar::{PointDistance, RTreeObject, AABB};
use std::hint::black_box;
use std::time::Duration;

/// A deterministic scene: `n` boxes in a 1000³ world, sized so that a box overlaps a handful
/// of others whatever `n` is (constant density).
fn scene(n: usize) -> Vec<(u32, Aabb)> {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ n as u64);
    let size = 1000.0 / (n as f32).cbrt();
    (0..n)
        .map(|i| {
            let p = rng.point(1000.0);
            let e = Vec3::new(rng.f32(), rng.f32(), rng.f32()) * size;
            (i as u32, Aabb::new(p, p + e))
        })
        .collect()
}

struct Queries {
    boxes: Vec<Aabb>,
    points: Vec<(Vec3, f32)>,
    rays: Vec<Ray>,
}

fn queries(n: usize) -> Queries {
    let mut rng = Rng(42);
    let size = 1000.0 / (n as f32).cbrt();
    let k = 256;
    Queries {
        boxes: (0..k)
            .map(|_| {
                let p = rng.point(1000.0);
                Aabb::new(p, p + Vec3::splat(2.0 * size))
            })
            .collect(),
        points: (0..k).map(|_| (rng.point(1000.0), size)).collect(),
        rays: (0..k)
            .filter_map(|_| {
                let o = rng.point(1000.0);
                let d = rng.point(2.0) - Vec3::ONE;
                Ray::new(o, d)
            })
            .collect(),
    }
}

#[derive(Clone, Copy)]
struct Item {
    b: Aabb,
}
impl RTreeObject for Item {
    type Envelope = AABB<[f32; 3]>;
    fn envelope(&self) -> Self::Envelope {
        AABB::from_corners(self.b.min.to_array(), self.b.max.to_array())
    }
}
impl PointDistance for Item {
    fn distance_2(&self, p: &[f32; 3]) -> f32 {
        self.b.distance_sq(Vec3::from_array(*p))
    }
}

type Builder = fn(&[(u32, Aabb)]) -> Option<Box<dyn SpatialIndex>>;

/// Every index of ch. 10 (names as their `SpatialIndex::name`).
fn indices() -> Vec<(&'static str, Builder)> {
    fn boxed<T: SpatialIndex + 'static>(t: Option<T>) -> Option<Box<dyn SpatialIndex>> {
        t.map(|t| Box::new(t) as Box<dyn SpatialIndex>)
    }
    const LEAF: usize = bvh::DEFAULT_LEAF_SIZE;
    vec![
        ("brute-force", |i| boxed(Some(BruteForce::new(i)))),
        ("grid", |i| boxed(Grid::new(i))),
        ("nested-grid", |i| boxed(NestedGrid::new(i))),
        ("quadtree", |i| boxed(QuadTree::new(i))),
        ("octree", |i| boxed(Octree::new(i))),
        ("kd-middle", |i| boxed(KdTree::new(i))),
        ("kd-best-of-k", |i| {
            boxed(KdTree::build(
                i,
                KdParams {
                    split: KdSplit::BestOfCandidates(5),
                    ..Default::default()
                },
            ))
        }),
        ("kd-sah", |i| {
            boxed(KdTree::build(
                i,
                KdParams {
                    split: KdSplit::Sah(8),
                    ..Default::default()
                },
            ))
        }),
        ("bvh-book", |i| boxed(Bvh::top_down(i, LEAF))),
        ("bvh-sah", |i| boxed(Bvh::top_down_sah(i, LEAF))),
        ("bvh-bottom-up", |i| boxed(Bvh::bottom_up(i, LEAF))),
        ("rtree", |i| boxed(RTree::from_items(i))),
        ("rtree-str", |i| boxed(RTree::bulk_load(i))),
        ("mixed-grid-bvh", |i| boxed(Mixed::new(i))),
    ]
}

fn sizes() -> Vec<usize> {
    std::env::var("ASHLAR_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 100_000])
}

fn spatial(c: &mut Criterion) {
    for n in sizes() {
        let items = scene(n);
        let q = queries(n);
        let objects: Vec<Item> = items.iter().map(|&(_, b)| Item { b }).collect();

        let mut build = c.benchmark_group(format!("spatial/build/{n}"));
        build
            .sample_size(10)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_millis(500));
        build.bench_function("rstar", |b| {
            b.iter(|| rstar::RTree::bulk_load(black_box(objects.clone())))
        });
        for (name, make) in indices() {
            if name == "brute-force" {
                continue;
            }
            build.bench_function(name, |b| b.iter(|| make(black_box(&items))));
        }
        build.finish();

        let rtree = rstar::RTree::bulk_load(objects.clone());
        let built: Vec<(&str, Box<dyn SpatialIndex>)> = indices()
            .into_iter()
            .filter(|(name, _)| *name != "brute-force" || n <= 100_000)
            .filter_map(|(name, make)| make(&items).map(|i| (name, i)))
            .collect();
        let mut out = Vec::with_capacity(1024);

        let mut g = c.benchmark_group(format!("spatial/box/{n}"));
        g.throughput(Throughput::Elements(q.boxes.len() as u64));
        g.sample_size(10)
            .measurement_time(Duration::from_secs(2))
            .warm_up_time(Duration::from_millis(500));
        g.bench_function("rstar", |b| {
            b.iter(|| {
                let mut k = 0usize;
                for qb in &q.boxes {
                    let env = AABB::from_corners(qb.min.to_array(), qb.max.to_array());
                    k += rtree.locate_in_envelope_intersecting(&env).count();
                }
                k
            })
        });
        for (name, index) in &built {
            g.bench_with_input(BenchmarkId::from_parameter(name), index, |b, index| {
                b.iter(|| {
                    let mut k = 0usize;
                    for qb in &q.boxes {
                        out.clear();
                        index.query_box(qb, &mut out);
                        k += out.len();
                    }
                    k
                })
            });
        }
        g.finish();

        let mut g = c.benchmark_group(format!("spatial/radius/{n}"));
        g.throughput(Throughput::Elements(q.points.len() as u64));
        g.sample_size(10)
            .measurement_time(Duration::from_secs(2))
            .warm_up_time(Duration::from_millis(500));
        g.bench_function("rstar", |b| {
            b.iter(|| {
                let mut k = 0usize;
                for &(p, r) in &q.points {
                    k += rtree.locate_within_distance(p.to_array(), r * r).count();
                }
                k
            })
        });
        for (name, index) in &built {
            g.bench_with_input(BenchmarkId::from_parameter(name), index, |b, index| {
                b.iter(|| {
                    let mut k = 0usize;
                    for &(p, r) in &q.points {
                        out.clear();
                        index.query_radius(p, r, &mut out);
                        k += out.len();
                    }
                    k
                })
            });
        }
        g.finish();

        // rstar has no ray query; the indices race brute force here.
        let mut g = c.benchmark_group(format!("spatial/ray/{n}"));
        g.throughput(Throughput::Elements(q.rays.len() as u64));
        g.sample_size(10)
            .measurement_time(Duration::from_secs(2))
            .warm_up_time(Duration::from_millis(500));
        for (name, index) in &built {
            g.bench_with_input(BenchmarkId::from_parameter(name), index, |b, index| {
                b.iter(|| {
                    let mut hits = 0usize;
                    for ray in &q.rays {
                        let mut exact =
                            |id: u32| box_hit(ray, &items[id as usize].1, f32::INFINITY);
                        hits += index.first_hit(ray, f32::INFINITY, &mut exact).is_some() as usize;
                    }
                    hits
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, spatial);
criterion_main!(benches);
