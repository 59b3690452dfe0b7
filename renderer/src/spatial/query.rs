//! The query vocabulary every spatial index shares, and the brute-force oracle.
use glam::Vec3;

use super::aabb::{Aabb, Ray};

/// An index over objects given as `(id, box)`.
///
/// Semantics every implementation must match exactly (the property tests compare each index
/// with [`BruteForce`]):
/// - [`query_box`](SpatialIndex::query_box): ids whose box overlaps `b` (closed intervals),
///   each once, in any order;
/// - [`query_radius`](SpatialIndex::query_radius): ids whose box has a point within distance
///   `r` of `p` (`Aabb::distance_sq ≤ r²`);
/// - [`first_hit`](SpatialIndex::first_hit): the smallest `t ≤ t_max` that `exact(id)`
///   reports among objects whose box the ray enters, with its id (on equal `t`, the smaller
///   id). `exact` is the object's own ray test; it is only called for objects whose box the
///   ray enters at some `t ≤` the best hit so far, so `exact` must return `t` values inside
///   the object's box interval (true of any exact test of an object inside its box).
pub trait SpatialIndex {
    fn name(&self) -> &'static str;
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn query_box(&self, b: &Aabb, out: &mut Vec<u32>);
    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>);
    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)>;
}

/// Indices that take objects one at a time.
pub trait DynamicIndex: SpatialIndex {
    fn insert(&mut self, id: u32, b: Aabb);
    /// Removes the object `id` (whose box was `b`); false if it was not there.
    fn remove(&mut self, id: u32, b: &Aabb) -> bool;
}

/// Keeps the better of two hits: smaller `t`, then smaller id.
pub fn better(best: Option<(u32, f32)>, cand: (u32, f32)) -> Option<(u32, f32)> {
    match best {
        Some((id, t)) if t < cand.1 || (t == cand.1 && id < cand.0) => Some((id, t)),
        _ => Some(cand),
    }
}

/// Remembers recently tested object slots of one ray query, so an object stored in several
/// cells or leaves is usually tested once (a miss only costs a repeated test).
pub(crate) struct Mailbox([u32; 32]);

impl Mailbox {
    pub(crate) fn new() -> Mailbox {
        // Slot k only ever holds values ≡ k (mod 32); k ^ 1 is not one of them.
        Mailbox(std::array::from_fn(|k| k as u32 ^ 1))
    }

    /// True if `slot` was seen before; records it otherwise.
    pub(crate) fn seen(&mut self, slot: u32) -> bool {
        let e = &mut self.0[(slot & 31) as usize];
        let was = *e == slot;
        *e = slot;
        was
    }
}

/// The running state of a first-hit query, with brute force's exact rules.
pub(crate) struct Hits<'a> {
    pub(crate) best: Option<(u32, f32)>,
    pub(crate) t_max: f32,
    pub(crate) mailbox: Mailbox,
    pub(crate) exact: &'a mut dyn FnMut(u32) -> Option<f32>,
}

impl<'a> Hits<'a> {
    pub(crate) fn new(t_max: f32, exact: &'a mut dyn FnMut(u32) -> Option<f32>) -> Hits<'a> {
        Hits {
            best: None,
            t_max,
            mailbox: Mailbox::new(),
            exact,
        }
    }

    /// Objects entered beyond this cannot improve the result.
    pub(crate) fn limit(&self) -> f32 {
        self.best.map_or(self.t_max, |(_, t)| t)
    }

    /// Tests the object in storage slot `slot` unless it was tested already.
    pub(crate) fn test(&mut self, slot: u32, ray: &Ray, (id, b): (u32, Aabb)) {
        if self.mailbox.seen(slot) || b.ray_interval(ray, self.limit()).is_none() {
            return;
        }
        if let Some(t) = (self.exact)(id).filter(|&t| t <= self.t_max) {
            self.best = better(self.best, (id, t));
        }
    }
}

/// `exact` for objects that are their boxes: the ray's entry parameter.
pub fn box_hit(ray: &Ray, b: &Aabb, t_max: f32) -> Option<f32> {
    b.ray_interval(ray, t_max).map(|(t0, _)| t0)
}

/// Tests every object: O(N) per query. The oracle for the others, and the baseline of the
/// benchmarks.
#[derive(Clone, Debug, Default)]
pub struct BruteForce {
    pub items: Vec<(u32, Aabb)>,
}

impl BruteForce {
    pub fn new(items: &[(u32, Aabb)]) -> BruteForce {
        BruteForce {
            items: items.to_vec(),
        }
    }
}

impl SpatialIndex for BruteForce {
    fn name(&self) -> &'static str {
        "brute-force"
    }
    fn len(&self) -> usize {
        self.items.len()
    }
    fn query_box(&self, b: &Aabb, out: &mut Vec<u32>) {
        out.extend(
            self.items
                .iter()
                .filter(|(_, o)| o.overlaps(b))
                .map(|&(id, _)| id),
        );
    }
    fn query_radius(&self, p: Vec3, r: f32, out: &mut Vec<u32>) {
        let r2 = r * r;
        out.extend(
            self.items
                .iter()
                .filter(|(_, o)| o.distance_sq(p) <= r2)
                .map(|&(id, _)| id),
        );
    }
    fn first_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        exact: &mut dyn FnMut(u32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut best = None;
        for (id, b) in &self.items {
            let limit = best.map_or(t_max, |(_, t)| t);
            if b.ray_interval(ray, limit).is_some() {
                if let Some(t) = exact(*id).filter(|&t| t <= t_max) {
                    best = better(best, (*id, t));
                }
            }
        }
        best
    }
}

impl DynamicIndex for BruteForce {
    fn insert(&mut self, id: u32, b: Aabb) {
        self.items.push((id, b));
    }
    fn remove(&mut self, id: u32, _b: &Aabb) -> bool {
        match self.items.iter().position(|&(i, _)| i == id) {
            Some(k) => {
                self.items.swap_remove(k);
                true
            }
            None => false,
        }
    }
}
