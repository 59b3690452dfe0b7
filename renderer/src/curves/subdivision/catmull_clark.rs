//! Catmull–Clark surface subdivision (11.7.2): face, edge and vertex rules with boundaries,
//! sharp and semi-sharp creases, and limit positions.
use std::collections::HashMap;

use glam::DVec3;

use super::poly_mesh::PolyMesh;
use super::SubdivisionError;

/// Sharp edges for Catmull–Clark: sharpness ∞ is a crease, 0 < s < 1 blends smooth and sharp
/// rules, s ≥ 1 uses the sharp rules and hands s − 1 to the two child edges (DeRose et al. 1998).
/// Boundary edges are always infinitely sharp and need not be listed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Creases {
    map: HashMap<(u32, u32), f64>,
}

impl Creases {
    /// No creases.
    pub fn new() -> Self {
        Self::default()
    }

    /// Infinitely sharp creases along the given edges.
    pub fn sharp(edges: impl IntoIterator<Item = [u32; 2]>) -> Self {
        let map = edges
            .into_iter()
            .map(|[a, b]| ((a.min(b), a.max(b)), f64::INFINITY))
            .collect();
        Creases { map }
    }

    /// Sets the sharpness of edge (a, b) (∞ allowed; 0 removes it).
    pub fn insert(&mut self, a: u32, b: u32, sharpness: f64) -> Result<(), SubdivisionError> {
        if sharpness.is_nan() || sharpness < 0.0 {
            return Err(SubdivisionError::BadSharpness(sharpness));
        }
        let key = (a.min(b), a.max(b));
        if sharpness == 0.0 {
            self.map.remove(&key);
        } else {
            self.map.insert(key, sharpness);
        }
        Ok(())
    }

    /// Sharpness of edge (a, b); 0 when not a crease.
    pub fn sharpness(&self, a: u32, b: u32) -> f64 {
        self.map.get(&(a.min(b), a.max(b))).copied().unwrap_or(0.0)
    }

    /// Number of crease edges.
    pub fn len(&self) -> usize {
        self.map.len()
    }

    /// Whether there are no creases.
    pub fn is_empty(&self) -> bool {
        self.map.is_empty()
    }

    /// The crease edges `[a, b]` (a < b) with their sharpness, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = ([u32; 2], f64)> + '_ {
        self.map.iter().map(|(&(a, b), &s)| ([a, b], s))
    }
}

/// One Catmull–Clark step; see [`catmull_clark_step`] for the rules.
pub fn catmull_clark(mesh: &PolyMesh, creases: &Creases) -> Result<PolyMesh, SubdivisionError> {
    catmull_clark_step(mesh, creases).map(|(m, _)| m)
}

/// One Catmull–Clark step, also returning the creases of the refined mesh.
///
/// Output vertices: the V moved old vertices (same indices), then one edge point per edge
/// (index V + e, edge order of [`Adjacency::edges`]), then one face point per face
/// (index V + E + f). Face f with corners c_0..c_{n−1} becomes n quads
/// (c_i, edge(c_i c_{i+1}), face point, edge(c_{i−1} c_i)), keeping the orientation.
///
/// Rules: face point = centroid; smooth edge point = average of the two endpoints and two
/// face points; sharp/boundary edge point = midpoint. A vertex with fewer than two sharp
/// edges uses the smooth rule (F + 2R + (k − 3)P)/k, with two the crease/boundary curve rule
/// (P_a + 6P + P_b)/8, with three or more it is a fixed corner. Semi-sharp (s < 1) edges and
/// vertices (mean sharpness of their sharp edges) blend linearly between smooth and sharp.
///
/// [`Adjacency::edges`]: super::Adjacency::edges
pub fn catmull_clark_step(
    mesh: &PolyMesh,
    creases: &Creases,
) -> Result<(PolyMesh, Creases), SubdivisionError> {
    let adj = &mesh.adjacency;
    let pos = &mesh.positions;
    let (nv, ne, nf) = (pos.len(), adj.edges.len(), mesh.faces.len());
    let total = nv + ne + nf;
    if u32::try_from(total).is_err() {
        return Err(SubdivisionError::TooLarge(format!("{total} vertices")));
    }

    let mut sharp = vec![0.0f64; ne];
    for ([a, b], s) in creases.iter() {
        let e = adj
            .edge(a, b)
            .ok_or(SubdivisionError::UnknownCrease { a, b })?;
        sharp[e as usize] = s;
    }
    for (e, s) in sharp.iter_mut().enumerate() {
        if adj.is_boundary(e as u32) {
            *s = f64::INFINITY;
        }
    }

    let face_pts: Vec<DVec3> = (0..nf).map(|f| mesh.centroid(f)).collect();
    let mid = |e: usize| {
        let [a, b] = adj.edges[e];
        (pos[a as usize] + pos[b as usize]) * 0.5
    };

    let mut out = Vec::with_capacity(total);
    for v in 0..nv {
        let p = pos[v];
        let edges = &adj.vertex_edges[v];
        if edges.is_empty() {
            out.push(p);
            continue;
        }
        let sharp_edges: Vec<usize> = edges
            .iter()
            .map(|&e| e as usize)
            .filter(|&e| sharp[e] > 0.0)
            .collect();
        let sharp_rule = match sharp_edges.len() {
            0 | 1 => None,
            2 => {
                let a = pos[adj.other_end(sharp_edges[0] as u32, v as u32) as usize];
                let b = pos[adj.other_end(sharp_edges[1] as u32, v as u32) as usize];
                Some((a + p * 6.0 + b) * 0.125)
            }
            _ => Some(p),
        };
        let vertex_sharpness =
            sharp_edges.iter().map(|&e| sharp[e]).sum::<f64>() / sharp_edges.len().max(1) as f64;
        let smooth = || {
            let faces = &adj.vertex_faces[v];
            let k = edges.len() as f64;
            let f = faces.iter().map(|&f| face_pts[f as usize]).sum::<DVec3>()
                / faces.len().max(1) as f64;
            let r = edges.iter().map(|&e| mid(e as usize)).sum::<DVec3>() / k;
            // ERRATUM (11.7): printed (F + 3R + (k−3)P)/k (weights sum to (k+1)/k); correct is (F + 2R + (k−3)P)/k.
            (f + r * 2.0 + p * (k - 3.0)) / k
        };
        out.push(match sharp_rule {
            None => smooth(),
            Some(s) if vertex_sharpness >= 1.0 => s,
            Some(s) => smooth().lerp(s, vertex_sharpness),
        });
    }
    for (e, &s) in sharp.iter().enumerate() {
        let m = mid(e);
        let point = if s >= 1.0 {
            m
        } else {
            let [a, b] = adj.edges[e];
            match adj.edge_faces[e] {
                [Some(f0), Some(f1)] => {
                    let smooth = (pos[a as usize]
                        + pos[b as usize]
                        + face_pts[f0 as usize]
                        + face_pts[f1 as usize])
                        * 0.25;
                    smooth.lerp(m, s)
                }
                // Unreachable: edges missing a face are boundary edges with sharpness ∞.
                _ => m,
            }
        };
        out.push(point);
    }
    out.extend_from_slice(&face_pts);

    let (vb, fb) = (nv as u32, (nv + ne) as u32);
    let mut faces = Vec::with_capacity(mesh.faces.iter().map(Vec::len).sum());
    for (f, face) in mesh.faces.iter().enumerate() {
        let fe = &adj.face_edges[f];
        let n = face.len();
        for i in 0..n {
            faces.push(vec![
                face[i],
                vb + fe[i],
                fb + f as u32,
                vb + fe[(i + n - 1) % n],
            ]);
        }
    }

    let mut child = Creases::new();
    for ([a, b], s) in creases.iter() {
        let rest = s - 1.0;
        if rest > 0.0 {
            if let Some(e) = adj.edge(a, b) {
                child.map.insert((a, vb + e), rest);
                child.map.insert((b, vb + e), rest);
            }
        }
    }
    Ok((PolyMesh::new(out, faces)?, child))
}

/// `levels` Catmull–Clark steps without creases (0 levels returns a copy).
pub fn subdivide(mesh: &PolyMesh, levels: u32) -> Result<PolyMesh, SubdivisionError> {
    subdivide_creased(mesh, &Creases::new(), levels).map(|(m, _)| m)
}

/// `levels` Catmull–Clark steps with creases; also returns the creases of the result.
pub fn subdivide_creased(
    mesh: &PolyMesh,
    creases: &Creases,
    levels: u32,
) -> Result<(PolyMesh, Creases), SubdivisionError> {
    let mut cur = (mesh.clone(), creases.clone());
    for _ in 0..levels {
        cur = catmull_clark_step(&cur.0, &cur.1)?;
    }
    Ok(cur)
}

/// Position on the crease-free Catmull–Clark limit surface of vertex `v`.
///
/// Interior vertex of valence n whose faces are all quads (true for every vertex after one
/// step): (n²P + 4Σe_j + Σf_j)/(n(n + 5)), e_j its edge neighbours and f_j the opposite
/// corners of its quads (Halstead et al. 1993). Boundary vertex with two boundary edges:
/// the cubic B-spline limit (P_a + 4P + P_b)/6; other boundary vertices are fixed corners.
pub fn limit_position(mesh: &PolyMesh, v: u32) -> Result<DVec3, SubdivisionError> {
    let adj = &mesh.adjacency;
    let no = |reason| SubdivisionError::NoLimitStencil { vertex: v, reason };
    let p = *mesh.positions.get(v as usize).ok_or(no("no such vertex"))?;
    let edges = &adj.vertex_edges[v as usize];
    if edges.is_empty() {
        return Ok(p);
    }
    let boundary: Vec<u32> = edges
        .iter()
        .copied()
        .filter(|&e| adj.is_boundary(e))
        .collect();
    match boundary.len() {
        0 => {}
        2 => {
            let a = mesh.positions[adj.other_end(boundary[0], v) as usize];
            let b = mesh.positions[adj.other_end(boundary[1], v) as usize];
            return Ok((a + p * 4.0 + b) / 6.0);
        }
        _ => return Ok(p),
    }
    let faces = &adj.vertex_faces[v as usize];
    if faces.len() != edges.len() {
        return Err(no("non-manifold vertex"));
    }
    let mut diagonal = DVec3::ZERO;
    for &f in faces {
        let face = &mesh.faces[f as usize];
        if face.len() != 4 {
            return Err(no(
                "a neighbouring face is not a quad; subdivide once first",
            ));
        }
        let k = face.iter().position(|&c| c == v).unwrap_or(0);
        diagonal += mesh.positions[face[(k + 2) % 4] as usize];
    }
    let ring: DVec3 = edges
        .iter()
        .map(|&e| mesh.positions[adj.other_end(e, v) as usize])
        .sum();
    let n = edges.len() as f64;
    Ok((p * (n * n) + ring * 4.0 + diagonal) / (n * (n + 5.0)))
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_closed_manifold, close, counts, EPS};
    use super::super::{subdivide_curve, CurveScheme};
    use super::*;
    use glam::DVec2;

    #[test]
    fn cube_levels_counts_euler_manifold() {
        let mut m = PolyMesh::cube();
        for k in 0..=4u32 {
            let (v, e, f, sum) = counts(&m);
            assert_eq!(f, 6 * 4usize.pow(k));
            assert_eq!(v as i64 - e as i64 + f as i64, 2, "Euler at level {k}");
            check_closed_manifold(&m);
            assert!(m.faces().iter().all(|f| f.len() == 4));
            let next = catmull_clark(&m, &Creases::new()).unwrap();
            let (v2, e2, f2, _) = counts(&next);
            assert_eq!(v2, v + e + f);
            assert_eq!(e2, 2 * e + sum);
            assert_eq!(f2, sum);
            m = next;
        }
    }

    fn contains(set: &[DVec3], p: DVec3) -> bool {
        set.iter().any(|&q| close(p, q, EPS))
    }

    #[test]
    fn cube_symmetry() {
        let m = subdivide(&PolyMesh::cube(), 4).unwrap();
        let pts = m.positions();
        let maps: [fn(DVec3) -> DVec3; 5] = [
            |p| DVec3::new(p.y, p.x, p.z),
            |p| DVec3::new(p.x, p.z, p.y),
            |p| DVec3::new(-p.x, p.y, p.z),
            |p| DVec3::new(p.x, -p.y, p.z),
            |p| DVec3::new(p.x, p.y, -p.z),
        ];
        for (k, map) in maps.iter().enumerate() {
            for &p in pts {
                assert!(
                    contains(pts, map(p)),
                    "map {k} moves {p} off the vertex set"
                );
            }
        }
    }

    #[test]
    fn limit_stencil_is_invariant_under_subdivision() {
        // The limit point of a vertex must not change when the mesh is refined further.
        let l1 = subdivide(&PolyMesh::cube(), 1).unwrap();
        let l2 = subdivide(&l1, 1).unwrap();
        let l3 = subdivide(&l2, 1).unwrap();
        for v in 0..l1.positions().len() as u32 {
            let a = limit_position(&l1, v).unwrap();
            assert!(
                close(a, limit_position(&l2, v).unwrap(), 1e-12),
                "vertex {v}"
            );
            assert!(
                close(a, limit_position(&l3, v).unwrap(), 1e-12),
                "vertex {v}"
            );
        }
        // Not defined next to a non-quad (level 0 of a mesh with a triangle).
        let tri = PolyMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            vec![vec![0, 2, 1], vec![0, 1, 3], vec![1, 2, 3], vec![2, 0, 3]],
        )
        .unwrap();
        assert!(matches!(
            limit_position(&tri, 0),
            Err(SubdivisionError::NoLimitStencil { .. })
        ));
        assert!(limit_position(&tri, 9).is_err());
    }

    #[test]
    fn cube_converges_to_limit() {
        let l1 = subdivide(&PolyMesh::cube(), 1).unwrap();
        let limits: Vec<DVec3> = (0..8).map(|v| limit_position(&l1, v).unwrap()).collect();
        let mut m = PolyMesh::cube();
        let mut prev = f64::INFINITY;
        for k in 0..=4 {
            let d = (0..8)
                .map(|v| (m.positions()[v] - limits[v]).length())
                .fold(0.0, f64::max);
            assert!(d < prev, "level {k}: {d} not below {prev}");
            prev = d;
            if k < 4 {
                m = catmull_clark(&m, &Creases::new()).unwrap();
            }
        }
        // Corner edge length at level 4 is 1/16; the corner is within 1e-3 of its limit.
        assert!(prev < 1e-3, "level-4 corner distance {prev}");
        // By hand from the level-1 ring of corner (½,½,½): P' = (5/18)(1,1,1), edge points
        // (0,⅜,⅜) etc., quad diagonals (½,0,0) etc.: (9P' + 4Σe + Σf)/24 = (¼,¼,¼).
        for (v, l) in limits.iter().enumerate() {
            let c = PolyMesh::cube().positions()[v];
            assert!(close(*l, c * 0.5, EPS), "corner {v} limit {l}");
        }
        // The limit surface lies strictly inside the cube's inscribed sphere (r = ½; the face
        // centres converge to r ≈ 0.42), so the level-4 vertices lie inside the inscribed, hence
        // also the circumscribed (√3/2) sphere, and outside r = 0.4.
        let l4 = subdivide(&PolyMesh::cube(), 4).unwrap();
        for p in l4.positions() {
            let r = p.length();
            assert!(
                r < 0.5 && r < 3f64.sqrt() / 2.0,
                "{p} outside the inscribed sphere"
            );
            assert!(r > 0.4, "{p} too deep inside");
        }
    }

    fn grid(nx: u32, ny: u32, jitter: impl Fn(u32, u32) -> DVec2) -> PolyMesh {
        let mut pos = Vec::new();
        for j in 0..=ny {
            for i in 0..=nx {
                let p = DVec2::new(i as f64, j as f64) + jitter(i, j);
                pos.push(DVec3::new(p.x, p.y, 0.0));
            }
        }
        let id = |i: u32, j: u32| j * (nx + 1) + i;
        let mut faces = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                faces.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        PolyMesh::new(pos, faces).unwrap()
    }

    #[test]
    fn planar_grid_stays_planar() {
        let g = grid(4, 3, |i, j| {
            DVec2::new(0.1 * ((i * 7 + j * 3) % 5) as f64, 0.05 * j as f64)
        });
        let m = subdivide(&g, 3).unwrap();
        for p in m.positions() {
            assert_eq!(p.z, 0.0);
        }
        // A regular grid's vertices stay on the half-spaced lattice (linear functions are
        // reproduced), except the four valence-2 corners, which follow the boundary curve rule.
        let r = subdivide(&grid(4, 4, |_, _| DVec2::ZERO), 1).unwrap();
        for (v, p) in r.positions().iter().enumerate() {
            if [0, 4, 20, 24].contains(&v) {
                let expect = [DVec3::new(0.125, 0.125, 0.0), DVec3::new(3.875, 0.125, 0.0)];
                assert!(v != 0 || close(*p, expect[0], EPS));
                assert!(v != 4 || close(*p, expect[1], EPS));
                continue;
            }
            let q = *p * 2.0;
            assert!(close(q, q.round(), 1e-12), "{p}");
        }
        // Boundary vertex: curve rule along the boundary (not a fixed point).
        let v = 2u32; // (2, 0) on the bottom edge
        assert!(close(
            r.positions()[v as usize],
            DVec3::new(2.0, 0.0, 0.0),
            EPS
        ));
    }

    #[test]
    fn boundary_follows_curve_rule() {
        let g = grid(3, 2, |i, j| {
            DVec2::new(0.0, 0.3 * (i % 2) as f64 + 0.1 * j as f64)
        });
        let r = catmull_clark(&g, &Creases::new()).unwrap();
        let bottom: Vec<DVec3> = (0..4).map(|i| g.positions()[i]).collect();
        let curve = subdivide_curve(&bottom, false, CurveScheme::CubicBSpline).unwrap();
        // Interior bottom vertices 1, 2 use (P_a + 6P + P_b)/8; edge points are midpoints.
        for i in 1..3 {
            assert!(close(r.positions()[i], curve[2 * i], EPS));
        }
        let e = g.adjacency().edge(0, 1).unwrap() as usize;
        assert!(close(r.positions()[12 + e], curve[1], EPS));
        // Boundary limit stencil (fact 7).
        let l = limit_position(&g, 1).unwrap();
        assert!(close(
            l,
            (bottom[0] + bottom[1] * 4.0 + bottom[2]) / 6.0,
            EPS
        ));
    }

    #[test]
    fn vertex_rule_weights_sum_to_one() {
        // Translating the mesh translates the result: the weights are affine (the erratum).
        let t = DVec3::new(3.0, -7.0, 11.0);
        let c = PolyMesh::cube();
        let shifted = PolyMesh::new(
            c.positions().iter().map(|&p| p + t).collect(),
            c.faces().to_vec(),
        )
        .unwrap();
        let (a, b) = (subdivide(&c, 2).unwrap(), subdivide(&shifted, 2).unwrap());
        for (p, q) in a.positions().iter().zip(b.positions()) {
            assert!(close(*p + t, *q, 1e-12));
        }
        // Valence-3 cube corner after one step, by hand: F = centroid of 3 face centres,
        // R = centroid of 3 edge midpoints, P' = (F + 2R + 0·P)/3.
        let p = c.positions()[7];
        let f = DVec3::splat(0.5) / 3.0;
        let r = (p * 3.0 - DVec3::splat(0.5)) / 3.0;
        let l1 = subdivide(&c, 1).unwrap();
        assert!(close(l1.positions()[7], (f + r * 2.0) / 3.0, EPS));
    }

    fn cube_edges() -> Vec<[u32; 2]> {
        PolyMesh::cube().adjacency().edges.clone()
    }

    #[test]
    fn sharp_cube_stays_a_cube() {
        let creases = Creases::sharp(cube_edges());
        let (m, child) = subdivide_creased(&PolyMesh::cube(), &creases, 3).unwrap();
        let c = PolyMesh::cube();
        for v in 0..8 {
            assert_eq!(m.positions()[v], c.positions()[v], "corner {v} moved");
        }
        assert_eq!(child.len(), 12 * 8);
        let on_cube_edge = |p: DVec3| {
            p.abs()
                .to_array()
                .iter()
                .filter(|&&x| (x - 0.5).abs() < EPS)
                .count()
                >= 2
        };
        for ([a, b], s) in child.iter() {
            assert_eq!(s, f64::INFINITY);
            assert!(on_cube_edge(m.positions()[a as usize]));
            assert!(on_cube_edge(m.positions()[b as usize]));
        }
        // Faces, bounded by creases, stay flat: the whole surface is the cube's.
        for p in m.positions() {
            assert!((p.abs().max_element() - 0.5).abs() < EPS, "{p}");
        }
    }

    #[test]
    fn semi_sharp_crease_lies_between() {
        let c = PolyMesh::cube();
        let edges = cube_edges();
        let mut half = Creases::new();
        for &[a, b] in &edges {
            half.insert(a, b, 0.5).unwrap();
        }
        let smooth = catmull_clark(&c, &Creases::new()).unwrap();
        let sharp = catmull_clark(&c, &Creases::sharp(edges.clone())).unwrap();
        let (semi, child) = catmull_clark_step(&c, &half).unwrap();
        assert!(child.is_empty());
        for i in 0..semi.positions().len() {
            let mid = (smooth.positions()[i] + sharp.positions()[i]) * 0.5;
            assert!(close(semi.positions()[i], mid, EPS));
        }
        // Sharpness 2: sharp for two levels, children get 1.
        let mut two = Creases::new();
        two.insert(edges[0][0], edges[0][1], 2.0).unwrap();
        let (_, child) = catmull_clark_step(&c, &two).unwrap();
        assert_eq!(child.len(), 2);
        assert!(child.iter().all(|(_, s)| s == 1.0));
        assert!(half.insert(0, 1, -1.0).is_err());
        assert!(half.insert(0, 1, f64::NAN).is_err());
        half.insert(0, 1, 0.0).unwrap();
        assert_eq!(half.sharpness(1, 0), 0.0);
    }

    #[test]
    fn mixed_valence_mesh() {
        // Square pyramid: a quad base and four triangles; apex valence 4, base corners 3.
        let p = vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
            DVec3::new(0.0, 0.0, 1.5),
        ];
        let faces = vec![
            vec![0, 3, 2, 1],
            vec![0, 1, 4],
            vec![1, 2, 4],
            vec![2, 3, 4],
            vec![3, 0, 4],
        ];
        let m = PolyMesh::new(p, faces).unwrap();
        let r = subdivide(&m, 2).unwrap();
        check_closed_manifold(&r);
        let (v, e, f, _) = counts(&r);
        assert_eq!(v as i64 - e as i64 + f as i64, 2);
        assert_eq!(f, 4 * 16);
        // The apex moves down the axis only (fourfold symmetry).
        let apex = r.positions()[4];
        assert!(apex.x.abs() < EPS && apex.y.abs() < EPS && apex.z < 1.5 && apex.z > 0.0);
    }
}
