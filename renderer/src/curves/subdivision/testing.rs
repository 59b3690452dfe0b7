//! Tolerances and mesh checks shared by the subdivision tests.
use std::collections::HashMap;

use glam::DVec3;

use super::PolyMesh;

pub(super) const EPS: f64 = 1e-12;

pub(super) fn close(a: DVec3, b: DVec3, eps: f64) -> bool {
    (a - b).length() <= eps
}

/// Independent manifold check: every directed edge once, its reverse once.
pub(super) fn check_closed_manifold(m: &PolyMesh) {
    let mut directed = HashMap::new();
    for f in m.faces() {
        for k in 0..f.len() {
            *directed.entry((f[k], f[(k + 1) % f.len()])).or_insert(0) += 1;
        }
    }
    for (&(a, b), &c) in &directed {
        assert_eq!(c, 1, "directed edge {a}->{b} used {c} times");
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "edge {a}-{b} not in 2 faces"
        );
    }
}

pub(super) fn counts(m: &PolyMesh) -> (usize, usize, usize, usize) {
    let valences = m.faces().iter().map(Vec::len).sum();
    (
        m.positions().len(),
        m.adjacency().edges.len(),
        m.faces().len(),
        valences,
    )
}
