//! Clipping: a segment by a convex polygon (§3.12 Cyrus–Beck) and by a box (Liang–Barsky, its
//! AABB case); a polygon by a line (§3.13 Sutherland–Hodgman) and by a convex polygon (§3.14),
//! with the splitting of a non-convex result into separate polygons.
use std::cmp::Ordering;

use glam::Vec2;

use super::line::{clean_eps, Aabb2, Line2};
use super::polygon::polygon_signed_area;
use super::EPS;

/// The part `[p(t_enter), p(t_exit)]` of a segment `p(t) = a + t(b − a)` inside a region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClippedSegment {
    pub t_enter: f32,
    pub t_exit: f32,
    /// `p(t_enter)`; exactly `a` when `t_enter = 0`.
    pub a: Vec2,
    /// `p(t_exit)`; exactly `b` when `t_exit = 1`.
    pub b: Vec2,
}

/// Narrows `[t0, t1]` by one half-plane, given the signed distances `fa`, `fb` of the segment's
/// ends outside it (positive outside). An end within `eps` outside counts as inside; crossings
/// are computed against the true line and clamped to `[0, 1]`. Returns `false` when the whole
/// segment is outside.
fn clip_to_half_plane(fa: f32, fb: f32, eps: f32, t0: &mut f32, t1: &mut f32) -> bool {
    // ERRATUM (3.12): with outer normals a segment parallel to an edge (fa = fb) is outside iff
    // (n, a − p_i) > 0; the text states the reversed sign, (n, p_i − a) > 0.
    match (fa > eps, fb > eps) {
        (true, true) => false,
        (false, false) => true,
        // fa > eps ≥ fb (or the reverse), so fa − fb ≠ 0; t = (p_i − a, n)/(b − a, n).
        (true, false) => {
            // (b − a, n) = fb − fa < 0: entering.
            *t0 = t0.max((fa / (fa - fb)).clamp(0.0, 1.0));
            true
        }
        (false, true) => {
            // (b − a, n) > 0: exiting.
            *t1 = t1.min((fa / (fa - fb)).clamp(0.0, 1.0));
            true
        }
    }
}

fn finish(a: Vec2, b: Vec2, t0: f32, t1: f32) -> Option<ClippedSegment> {
    let at = |t: f32| {
        if t <= 0.0 {
            a
        } else if t >= 1.0 {
            b
        } else {
            a + (b - a) * t
        }
    };
    (t0 <= t1).then(|| ClippedSegment {
        t_enter: t0,
        t_exit: t1,
        a: at(t0),
        b: at(t1),
    })
}

/// Cyrus–Beck clipping of segment `ab` by a convex polygon, tolerance [`EPS`].
pub fn clip_segment_convex(a: Vec2, b: Vec2, poly: &[Vec2]) -> Option<ClippedSegment> {
    clip_segment_convex_eps(a, b, poly, EPS)
}

/// Cyrus–Beck clipping (§3.12) of segment `ab` by a convex polygon of either orientation.
/// Per edge with outer normal `n_i`, `t = (p_i − a, n_i)/(b − a, n_i)` is entering when
/// `(b − a, n_i) < 0` and exiting when `> 0`; the result is `[max entering, min exiting]` within
/// `[0, 1]`. A segment along an edge is kept (the neighbouring edges clip it to the edge). Ends
/// within `eps` outside count as inside. `None` when nothing is left, or for a polygon with
/// fewer than 3 vertices, zero area or a non-finite coordinate. A zero-length segment is kept
/// iff its point is inside. A non-convex polygon is clipped by the intersection of its edges'
/// half-planes.
pub fn clip_segment_convex_eps(
    a: Vec2,
    b: Vec2,
    poly: &[Vec2],
    eps: f32,
) -> Option<ClippedSegment> {
    let eps = clean_eps(eps);
    if poly.len() < 3 || !(a.is_finite() && b.is_finite()) || !poly.iter().all(|p| p.is_finite()) {
        return None;
    }
    // The book picks the outer one of ±n'_i by the sign of (p_{i−1} − p_i, n'_i); the
    // polygon's orientation gives the same answer and does not fail on collinear vertices.
    let area = polygon_signed_area(poly);
    if !(area != 0.0 && area.is_finite()) {
        return None;
    }
    // n'_i = (p_i.y − p_{i+1}.y, p_{i+1}.x − p_i.x) points inward for a counter-clockwise polygon.
    let outward = if area > 0.0 { -1.0 } else { 1.0 };
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    let nexts = poly.iter().cycle().skip(1);
    for (&p, &q) in poly.iter().zip(nexts) {
        let n_candidate = Vec2::new(p.y - q.y, q.x - p.x);
        let Some(n) = (n_candidate * outward).try_normalize() else {
            continue; // zero-length edge
        };
        if !clip_to_half_plane(n.dot(a - p), n.dot(b - p), eps, &mut t0, &mut t1) {
            return None;
        }
    }
    finish(a, b, t0, t1)
}

/// Liang–Barsky clipping of segment `ab` by a box, tolerance [`EPS`].
pub fn clip_segment_box(a: Vec2, b: Vec2, aabb: &Aabb2) -> Option<ClippedSegment> {
    clip_segment_box_eps(a, b, aabb, EPS)
}

/// Liang–Barsky: Cyrus–Beck specialised to a box, whose outer normals `(±1, 0)`, `(0, ±1)`
/// reduce every dot product to a coordinate difference. Unlike [`clip_segment_convex`] it
/// also accepts a flat box (a segment or a point). `None` when nothing is left or for
/// non-finite input.
pub fn clip_segment_box_eps(a: Vec2, b: Vec2, aabb: &Aabb2, eps: f32) -> Option<ClippedSegment> {
    let eps = clean_eps(eps);
    let (lo, hi) = aabb.corners();
    if !(a.is_finite() && b.is_finite() && lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    let sides = [
        (lo.x - a.x, lo.x - b.x), // n = (−1, 0)
        (a.x - hi.x, b.x - hi.x), // n = (1, 0)
        (lo.y - a.y, lo.y - b.y), // n = (0, −1)
        (a.y - hi.y, b.y - hi.y), // n = (0, 1)
    ];
    for (fa, fb) in sides {
        if !clip_to_half_plane(fa, fb, eps, &mut t0, &mut t1) {
            return None;
        }
    }
    finish(a, b, t0, t1)
}

/// Sutherland–Hodgman clipping of a polygon (convex or not) by one line (§3.13
/// `clipPolyByLine`), keeping the closed positive side `(p, n) + d ≥ 0`. For each edge s → p:
/// both in → p; in → out → the crossing; out → in → the crossing, then p. A non-convex polygon
/// may come out as one list joined by "bridge" edges along the line (see [`split_bridged`]);
/// duplicate vertices can appear where the polygon touches the line. Empty when fewer than 3
/// vertices would remain, for an input of fewer than 3 vertices, or a non-finite one.
pub fn clip_polygon_by_line(poly: &[Vec2], line: &Line2) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    clip_by_line_into(poly, line, &mut out);
    out
}

fn clip_by_line_into(poly: &[Vec2], line: &Line2, out: &mut Vec<Vec2>) {
    out.clear();
    let Some(&last) = poly.last() else {
        return;
    };
    if poly.len() < 3 || !poly.iter().all(|p| p.is_finite()) {
        return;
    }
    let crossing = |s: Vec2, p: Vec2, fs: f32, fp: f32| s + (p - s) * (fs / (fs - fp));
    let (mut prev, mut f_prev) = (last, line.signed_distance(last));
    for &cur in poly {
        let f_cur = line.signed_distance(cur);
        match (f_prev >= 0.0, f_cur >= 0.0) {
            (true, true) => out.push(cur),
            (false, true) => {
                out.push(crossing(prev, cur, f_prev, f_cur));
                out.push(cur);
            }
            (true, false) => out.push(crossing(prev, cur, f_prev, f_cur)),
            (false, false) => {}
        }
        // ERRATUM (3.13): the printed loop never computes fCur nor advances prev/fPrev.
        prev = cur;
        f_prev = f_cur;
    }
    if out.len() < 3 {
        out.clear();
    }
}

/// The inward half-plane lines of a convex polygon's edges, or `None` if it is degenerate.
fn inward_edge_lines(clip: &[Vec2]) -> Option<impl Iterator<Item = Line2> + '_> {
    if clip.len() < 3 || !clip.iter().all(|p| p.is_finite()) {
        return None;
    }
    let area = polygon_signed_area(clip);
    if !(area != 0.0 && area.is_finite()) {
        return None;
    }
    let ccw = area > 0.0;
    let nexts = clip.iter().cycle().skip(1);
    // `Line2::through` has its positive side on the left, inside a counter-clockwise polygon.
    Some(clip.iter().zip(nexts).filter_map(move |(&p, &q)| {
        let l = Line2::through(p, q)?;
        Some(if ccw { l } else { l.flipped() })
    }))
}

/// Sutherland–Hodgman clipping by a convex polygon (§3.14), as successive half-planes of its
/// edges, either orientation. The result is one list, possibly bridged for a non-convex input
/// ([`clip_polygon_by_convex_split`] separates it). Empty when nothing is left or the clip
/// polygon is degenerate (fewer than 3 vertices, zero area, non-finite).
pub fn clip_polygon_by_convex(poly: &[Vec2], clip: &[Vec2]) -> Vec<Vec2> {
    let Some(lines) = inward_edge_lines(clip) else {
        return Vec::new();
    };
    let mut cur = poly.to_vec();
    let mut next = Vec::with_capacity(poly.len() + clip.len());
    for line in lines {
        clip_by_line_into(&cur, &line, &mut next);
        std::mem::swap(&mut cur, &mut next);
        if cur.is_empty() {
            break;
        }
    }
    if cur.len() < 3 {
        cur.clear();
    }
    cur
}

/// [`split_bridged_eps`] with tolerance [`EPS`].
pub fn split_bridged(poly: &[Vec2], line: &Line2) -> Vec<Vec<Vec2>> {
    split_bridged_eps(poly, line, EPS)
}

/// Splits the output of [`clip_polygon_by_line`] into separate polygons (§3.13): all pieces
/// rest on the clip line, so the vertices within `eps` of it are sorted along it, the edges
/// running along the line are added up on those sorted intervals (a bridge and the piece of
/// boundary it doubles cancel), and the remaining edges are chained into closed polygons. Each
/// polygon keeps the input's orientation; where pieces touch at a point they are kept apart.
/// Consecutive duplicate vertices are dropped and pieces of fewer than 3 vertices or no area
/// are discarded. The first vertex of each piece is arbitrary. A list without bridges comes
/// back as one polygon.
pub fn split_bridged_eps(poly: &[Vec2], line: &Line2, eps: f32) -> Vec<Vec<Vec2>> {
    let eps = clean_eps(eps);
    if !poly.iter().all(|p| p.is_finite()) {
        return Vec::new();
    }
    // Drop consecutive duplicates (cyclically), so that every edge has a length.
    let mut verts: Vec<Vec2> = Vec::with_capacity(poly.len());
    for &p in poly {
        if verts.last().map_or(true, |q| q.distance(p) > eps) {
            verts.push(p);
        }
    }
    while verts.len() > 1
        && verts
            .first()
            .zip(verts.last())
            .is_some_and(|(a, b)| a.distance(*b) <= eps)
    {
        verts.pop();
    }
    if verts.len() < 3 {
        return Vec::new();
    }
    let ccw = polygon_signed_area(&verts) >= 0.0;
    let dir = line.direction();

    // Nodes: clusters of on-line vertices (sorted along the line) first, then each other vertex.
    let mut on_line: Vec<(f32, usize)> = verts
        .iter()
        .enumerate()
        .filter(|(_, p)| line.signed_distance(**p).abs() <= eps)
        .map(|(i, p)| (dir.dot(*p), i))
        .collect();
    on_line.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut node_of = vec![u32::MAX; verts.len()];
    let mut node_pos: Vec<Vec2> = Vec::with_capacity(verts.len());
    let mut cluster_start = f32::NEG_INFINITY;
    for &(s, i) in &on_line {
        if node_pos.is_empty() || s - cluster_start > eps {
            cluster_start = s;
            node_pos.push(verts[i]);
        }
        node_of[i] = (node_pos.len() - 1) as u32;
    }
    let clusters = node_pos.len();
    for (i, p) in verts.iter().enumerate() {
        if node_of[i] == u32::MAX {
            node_of[i] = node_pos.len() as u32;
            node_pos.push(*p);
        }
    }

    // Edges: those leaving the line as they are; those along it summed as a difference array
    // over the sorted clusters, so opposite runs (bridges) cancel.
    let mut edges: Vec<(u32, u32)> = Vec::with_capacity(verts.len());
    let mut coverage = vec![0i32; clusters + 1];
    let nexts = node_of.iter().cycle().skip(1);
    for (&from, &to) in node_of.iter().zip(nexts) {
        let (f, t) = (from as usize, to as usize);
        if f < clusters && t < clusters {
            match f.cmp(&t) {
                Ordering::Less => {
                    coverage[f] += 1;
                    coverage[t] -= 1;
                }
                Ordering::Greater => {
                    coverage[t] -= 1;
                    coverage[f] += 1;
                }
                Ordering::Equal => {}
            }
        } else if from != to {
            edges.push((from, to));
        }
    }
    let mut net = 0i32;
    for (k, &c) in coverage.iter().enumerate().take(clusters.saturating_sub(1)) {
        net += c;
        let (lo, hi) = (k as u32, k as u32 + 1);
        let edge = if net > 0 { (lo, hi) } else { (hi, lo) };
        edges.extend(std::iter::repeat(edge).take(net.unsigned_abs() as usize));
    }
    chain_cycles(&edges, &node_pos, ccw, eps)
}

/// Decomposes a balanced directed edge set into closed polygons. At a node with several
/// unused exits the sharpest turn toward the interior (leftmost for counter-clockwise) is
/// taken, which keeps pieces that touch at a point apart.
fn chain_cycles(edges: &[(u32, u32)], node_pos: &[Vec2], ccw: bool, eps: f32) -> Vec<Vec<Vec2>> {
    // Outgoing edges per node, as a flat CSR table.
    let mut start = vec![0u32; node_pos.len() + 1];
    for &(f, _) in edges {
        start[f as usize + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut fill = start.clone();
    let mut out_edges = vec![0u32; edges.len()];
    for (e, &(f, _)) in edges.iter().enumerate() {
        out_edges[fill[f as usize] as usize] = e as u32;
        fill[f as usize] += 1;
    }

    let mut used = vec![false; edges.len()];
    let mut polys = Vec::new();
    let turn = |u: Vec2, w: Vec2| {
        let a = u.perp_dot(w).atan2(u.dot(w));
        if ccw {
            a
        } else {
            -a
        }
    };
    for first in 0..edges.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let (origin, mut cur) = edges[first];
        let mut prev = origin;
        let mut poly = vec![node_pos[origin as usize]];
        while cur != origin {
            poly.push(node_pos[cur as usize]);
            let incoming = node_pos[cur as usize] - node_pos[prev as usize];
            let range = start[cur as usize] as usize..start[cur as usize + 1] as usize;
            let best = out_edges[range]
                .iter()
                .map(|&e| e as usize)
                .filter(|&e| !used[e])
                .max_by(|&x, &y| {
                    let tx = turn(
                        incoming,
                        node_pos[edges[x].1 as usize] - node_pos[cur as usize],
                    );
                    let ty = turn(
                        incoming,
                        node_pos[edges[y].1 as usize] - node_pos[cur as usize],
                    );
                    tx.total_cmp(&ty)
                });
            let Some(e) = best else {
                break; // unbalanced (numerically odd input): close the polygon here
            };
            used[e] = true;
            prev = cur;
            cur = edges[e].1;
        }
        if poly.len() >= 3 && polygon_signed_area(&poly).abs() > eps * eps {
            polys.push(poly);
        }
    }
    polys
}

/// [`clip_polygon_by_line_split_eps`] with tolerance [`EPS`].
pub fn clip_polygon_by_line_split(poly: &[Vec2], line: &Line2) -> Vec<Vec<Vec2>> {
    clip_polygon_by_line_split_eps(poly, line, EPS)
}

/// [`clip_polygon_by_line`] followed by [`split_bridged_eps`]: the separate polygons of the
/// part of `poly` on the positive side of `line`.
pub fn clip_polygon_by_line_split_eps(poly: &[Vec2], line: &Line2, eps: f32) -> Vec<Vec<Vec2>> {
    split_bridged_eps(&clip_polygon_by_line(poly, line), line, eps)
}

/// [`clip_polygon_by_convex_split_eps`] with tolerance [`EPS`].
pub fn clip_polygon_by_convex_split(poly: &[Vec2], clip: &[Vec2]) -> Vec<Vec<Vec2>> {
    clip_polygon_by_convex_split_eps(poly, clip, EPS)
}

/// The separate polygons of `poly ∩ clip` for a convex `clip` (§3.14). The book splits once
/// after all half-planes; here the pieces are split after each half-plane, where every bridge
/// lies on that one line, and each piece goes on to the next half-plane. Empty when nothing is
/// left or `clip` is degenerate.
pub fn clip_polygon_by_convex_split_eps(poly: &[Vec2], clip: &[Vec2], eps: f32) -> Vec<Vec<Vec2>> {
    let Some(lines) = inward_edge_lines(clip) else {
        return Vec::new();
    };
    let mut pieces = vec![poly.to_vec()];
    let mut clipped = Vec::with_capacity(poly.len() + clip.len());
    for line in lines {
        let mut next = Vec::with_capacity(pieces.len());
        for piece in &pieces {
            clip_by_line_into(piece, &line, &mut clipped);
            next.extend(split_bridged_eps(&clipped, &line, eps));
        }
        pieces = next;
        if pieces.is_empty() {
            break;
        }
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::super::polygon::polygon_area;
    use super::*;

    fn v(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    fn unit_square() -> [Vec2; 4] {
        [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)]
    }

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-6
    }

    #[test]
    fn fact13_cyrus_beck_horizontal_segment() {
        let r = clip_segment_convex(v(-1.0, 0.5), v(2.0, 0.5), &unit_square()).unwrap();
        assert!(
            close(r.t_enter, 1.0 / 3.0) && close(r.t_exit, 2.0 / 3.0),
            "{r:?}"
        );
        assert!(r.a.distance(v(0.0, 0.5)) < 1e-6 && r.b.distance(v(1.0, 0.5)) < 1e-6);
    }

    #[test]
    fn fact13_cyrus_beck_diagonal_inside_and_rejected() {
        let sq = unit_square();
        let r = clip_segment_convex(v(-0.5, -0.5), v(1.5, 1.5), &sq).unwrap();
        assert!(close(r.t_enter, 0.25) && close(r.t_exit, 0.75), "{r:?}");
        assert!(r.a.distance(v(0.0, 0.0)) < 1e-6 && r.b.distance(v(1.0, 1.0)) < 1e-6);
        let (a, b) = (v(0.2, 0.3), v(0.8, 0.6));
        let r = clip_segment_convex(a, b, &sq).unwrap();
        assert_eq!((r.t_enter, r.t_exit, r.a, r.b), (0.0, 1.0, a, b));
        assert_eq!(clip_segment_convex(v(2.0, 2.0), v(3.0, 0.0), &sq), None);
    }

    #[test]
    fn cyrus_beck_parallel_edges_use_the_corrected_sign() {
        let sq = unit_square();
        // Parallel to the bottom edge, below it: outside since (n, a − p_i) = 0.5 > 0.
        assert_eq!(clip_segment_convex(v(-1.0, -0.5), v(2.0, -0.5), &sq), None);
        // Parallel inside: kept, clipped by the side edges.
        let r = clip_segment_convex(v(-1.0, 0.25), v(2.0, 0.25), &sq).unwrap();
        assert!(r.a.distance(v(0.0, 0.25)) < 1e-6 && r.b.distance(v(1.0, 0.25)) < 1e-6);
        // Along an edge: clipped to the edge.
        let r = clip_segment_convex(v(-1.0, 0.0), v(3.0, 0.0), &sq).unwrap();
        assert!(r.a.distance(v(0.0, 0.0)) < 1e-6 && r.b.distance(v(1.0, 0.0)) < 1e-6);
        // Clockwise polygons work too.
        let mut cw = sq;
        cw.reverse();
        let r = clip_segment_convex(v(-1.0, 0.5), v(2.0, 0.5), &cw).unwrap();
        assert!(close(r.t_enter, 1.0 / 3.0) && close(r.t_exit, 2.0 / 3.0));
    }

    #[test]
    fn cyrus_beck_degenerate_input() {
        let sq = unit_square();
        assert_eq!(
            clip_segment_convex(v(0.0, 0.0), v(1.0, 1.0), &sq[..2]),
            None
        );
        let flat = [v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)];
        assert_eq!(clip_segment_convex(v(0.0, 0.0), v(1.0, 1.0), &flat), None);
        assert_eq!(
            clip_segment_convex(v(f32::NAN, 0.0), v(1.0, 1.0), &sq),
            None
        );
        // Zero-length segments: kept iff the point is inside.
        let p = v(0.5, 0.5);
        let r = clip_segment_convex(p, p, &sq).unwrap();
        assert_eq!((r.a, r.b), (p, p));
        assert_eq!(clip_segment_convex(v(2.0, 2.0), v(2.0, 2.0), &sq), None);
    }

    #[test]
    fn liang_barsky_matches_fact13() {
        let b = Aabb2::new(v(0.0, 0.0), v(1.0, 1.0));
        let r = clip_segment_box(v(-1.0, 0.5), v(2.0, 0.5), &b).unwrap();
        assert!(close(r.t_enter, 1.0 / 3.0) && close(r.t_exit, 2.0 / 3.0));
        let r = clip_segment_box(v(-0.5, -0.5), v(1.5, 1.5), &b).unwrap();
        assert!(close(r.t_enter, 0.25) && close(r.t_exit, 0.75));
        assert_eq!(clip_segment_box(v(2.0, 2.0), v(3.0, 0.0), &b), None);
        // A flat box (a segment) still clips.
        let flat = Aabb2::new(v(0.0, 0.5), v(1.0, 0.5));
        let r = clip_segment_box(v(-1.0, 0.5), v(2.0, 0.5), &flat).unwrap();
        assert!(close(r.t_enter, 1.0 / 3.0) && close(r.t_exit, 2.0 / 3.0));
    }

    #[test]
    fn fact14_sutherland_hodgman_by_line() {
        let sq = [v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)];
        let x_ge_1 = Line2::new(v(1.0, 0.0), -1.0).unwrap();
        assert_eq!(
            clip_polygon_by_line(&sq, &x_ge_1),
            vec![v(1.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(1.0, 2.0)]
        );
        let x_ge_3 = Line2::new(v(1.0, 0.0), -3.0).unwrap();
        assert!(clip_polygon_by_line(&sq, &x_ge_3).is_empty());
        let x_ge_m1 = Line2::new(v(1.0, 0.0), 1.0).unwrap();
        assert_eq!(clip_polygon_by_line(&sq, &x_ge_m1), sq.to_vec());
    }

    #[test]
    fn fact14_triangle_clipped_to_unit_square_has_area_half() {
        let tri = [v(0.5, -0.5), v(1.5, 0.5), v(0.5, 1.5)];
        let out = clip_polygon_by_convex(&tri, &unit_square());
        assert!((polygon_area(&out) - 0.5).abs() < 1e-6, "{out:?}");
        let pieces = clip_polygon_by_convex_split(&tri, &unit_square());
        assert_eq!(pieces.len(), 1);
        assert!((polygon_area(&pieces[0]) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn sutherland_hodgman_degenerate_input() {
        let l = Line2::new(v(1.0, 0.0), 0.0).unwrap();
        assert!(clip_polygon_by_line(&[], &l).is_empty());
        assert!(clip_polygon_by_line(&[v(1.0, 0.0), v(2.0, 0.0)], &l).is_empty());
        assert!(clip_polygon_by_line(&[v(1.0, 0.0), v(f32::NAN, 0.0), v(2.0, 1.0)], &l).is_empty());
        let sq = unit_square();
        assert!(clip_polygon_by_convex(&sq, &sq[..2]).is_empty());
        assert!(
            clip_polygon_by_convex_split(&sq, &[v(0.0, 0.0), v(1.0, 1.0), v(2.0, 2.0)]).is_empty()
        );
        // Touching along an edge from outside leaves only a zero-area sliver, which splits to nothing.
        let x_ge_1 = Line2::new(v(1.0, 0.0), -1.0).unwrap();
        assert!(split_bridged(&clip_polygon_by_line(&sq, &x_ge_1), &x_ge_1).is_empty());
    }

    /// U shape with two prongs pointing up, cut by y = 1: one bridged list, two polygons.
    #[test]
    fn split_bridged_separates_prongs() {
        let u = [
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 3.0),
            v(2.0, 3.0),
            v(2.0, 0.5),
            v(1.0, 0.5),
            v(1.0, 3.0),
            v(0.0, 3.0),
        ];
        let y_ge_1 = Line2::new(v(0.0, 1.0), -1.0).unwrap();
        let bridged = clip_polygon_by_line(&u, &y_ge_1);
        assert_eq!(bridged.len(), 8);
        assert!((polygon_area(&bridged) - 4.0).abs() < 1e-6);
        let mut pieces = split_bridged(&bridged, &y_ge_1);
        assert_eq!(pieces.len(), 2);
        pieces.sort_by(|a, b| a[0].x.total_cmp(&b[0].x));
        for (piece, x0) in pieces.iter().zip([0.0, 2.0]) {
            assert_eq!(piece.len(), 4);
            assert!((polygon_signed_area(piece) - 2.0).abs() < 1e-6);
            for p in piece {
                assert!(p.x >= x0 && p.x <= x0 + 1.0 && p.y >= 1.0 && p.y <= 3.0);
            }
        }
        // A clockwise input gives clockwise pieces.
        let mut cw = u;
        cw.reverse();
        let pieces = clip_polygon_by_line_split(&cw, &y_ge_1);
        assert_eq!(pieces.len(), 2);
        assert!(pieces
            .iter()
            .all(|p| (polygon_signed_area(p) + 2.0).abs() < 1e-6));
        // Without bridges the polygon comes back whole.
        let sq = [v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)];
        let x_ge_1 = Line2::new(v(1.0, 0.0), -1.0).unwrap();
        let pieces = clip_polygon_by_line_split(&sq, &x_ge_1);
        assert_eq!(pieces.len(), 1);
        assert_eq!(pieces[0].len(), 4);
        assert!((polygon_area(&pieces[0]) - 2.0).abs() < 1e-6);
    }

    /// A comb with three teeth whose middle tooth touches the line at its tip, and a vertex of
    /// the polygon exactly on the line.
    #[test]
    fn split_bridged_comb_with_vertices_on_the_line() {
        let comb = [
            v(0.0, 0.0),
            v(5.0, 0.0),
            v(5.0, 2.0),
            v(4.0, 2.0),
            v(4.0, 0.5),
            v(3.0, 0.5),
            v(2.5, 1.0), // tip exactly on y = 1: touches, adds no area
            v(2.0, 0.5),
            v(1.0, 0.5),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ];
        let y_ge_1 = Line2::new(v(0.0, 1.0), -1.0).unwrap();
        let pieces = clip_polygon_by_line_split(&comb, &y_ge_1);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        let total: f32 = pieces.iter().map(|p| polygon_area(p)).sum();
        assert!((total - 2.0).abs() < 1e-6);
        let below = clip_polygon_by_line_split(&comb, &y_ge_1.flipped());
        let total_below: f32 = below.iter().map(|p| polygon_area(p)).sum();
        assert!((total + total_below - polygon_area(&comb)).abs() < 1e-5);
    }

    /// Two triangles on the positive side meeting at one vertex on the line stay separate.
    #[test]
    fn split_bridged_pieces_touching_at_a_point() {
        // A "W"-like polygon: two upward teeth whose inner sides meet at (2, 1) on the line.
        let w = [
            v(0.0, 0.0),
            v(4.0, 0.0),
            v(4.0, 3.0),
            v(2.0, 1.0),
            v(0.0, 3.0),
        ];
        let y_ge_1 = Line2::new(v(0.0, 1.0), -1.0).unwrap();
        let pieces = clip_polygon_by_line_split(&w, &y_ge_1);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        for p in &pieces {
            assert_eq!(p.len(), 3);
            assert!((polygon_signed_area(p) - 2.0).abs() < 1e-5);
        }
    }

    #[test]
    fn convex_split_of_nonconvex_polygon() {
        // The U shape clipped to the box [0.5, 2.5] × [1, 4] leaves two rectangles.
        let u = [
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 3.0),
            v(2.0, 3.0),
            v(2.0, 0.5),
            v(1.0, 0.5),
            v(1.0, 3.0),
            v(0.0, 3.0),
        ];
        let clip = [v(0.5, 1.0), v(2.5, 1.0), v(2.5, 4.0), v(0.5, 4.0)];
        let joined = clip_polygon_by_convex(&u, &clip);
        assert!((polygon_area(&joined) - 2.0).abs() < 1e-5);
        let pieces = clip_polygon_by_convex_split(&u, &clip);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        for p in &pieces {
            assert!((polygon_area(p) - 1.0).abs() < 1e-5);
        }
    }
}
