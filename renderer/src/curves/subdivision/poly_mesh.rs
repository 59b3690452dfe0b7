//! Polygon meshes for subdivision (11.7.2): faces of any valence, checked to be an oriented
//! 2-manifold along edges, with their edge and incidence tables.
use std::collections::HashMap;

use glam::DVec3;

use super::SubdivisionError;

/// Edge and incidence tables of a [`PolyMesh`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Adjacency {
    /// Undirected edges `[a, b]` with `a < b`, in order of first appearance.
    pub edges: Vec<[u32; 2]>,
    /// Per edge: the face traversing it as a→b and the face traversing it as b→a
    /// (`None` on a boundary).
    pub edge_faces: Vec<[Option<u32>; 2]>,
    /// Per face: edge index of its side from corner i to corner i+1.
    pub face_edges: Vec<Vec<u32>>,
    /// Per vertex: incident edges.
    pub vertex_edges: Vec<Vec<u32>>,
    /// Per vertex: incident faces.
    pub vertex_faces: Vec<Vec<u32>>,
    lookup: HashMap<(u32, u32), u32>,
}

impl Adjacency {
    /// Index of the undirected edge between `a` and `b`, if there is one.
    pub fn edge(&self, a: u32, b: u32) -> Option<u32> {
        self.lookup.get(&(a.min(b), a.max(b))).copied()
    }

    /// Whether edge `e` has only one face.
    pub fn is_boundary(&self, e: u32) -> bool {
        self.edge_faces[e as usize].iter().any(Option::is_none)
    }

    /// The endpoint of edge `e` that is not `v`.
    pub fn other_end(&self, e: u32, v: u32) -> u32 {
        let [a, b] = self.edges[e as usize];
        if a == v {
            b
        } else {
            a
        }
    }
}

/// A polygon mesh: faces of any valence ≥ 3, CCW seen from outside, oriented 2-manifold
/// along edges (vertices may still be non-manifold "bow-ties"). Built only through the
/// checked [`PolyMesh::new`], so the invariants always hold.
#[derive(Clone, Debug, PartialEq)]
pub struct PolyMesh {
    pub(super) positions: Vec<DVec3>,
    pub(super) faces: Vec<Vec<u32>>,
    pub(super) adjacency: Adjacency,
}

impl PolyMesh {
    /// Checks the mesh (positions finite, at least one face, faces of ≥ 3 distinct in-range
    /// vertices, each edge used by at most two faces, once in each direction) and builds its
    /// adjacency. Vertices used by no face are allowed and carried along.
    pub fn new(positions: Vec<DVec3>, faces: Vec<Vec<u32>>) -> Result<Self, SubdivisionError> {
        if faces.is_empty() {
            return Err(SubdivisionError::NoFaces);
        }
        if u32::try_from(positions.len()).is_err() {
            return Err(SubdivisionError::TooLarge(format!(
                "{} vertices",
                positions.len()
            )));
        }
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(SubdivisionError::NonFinite { vertex });
        }
        let nv = positions.len();
        let mut adj = Adjacency {
            vertex_edges: vec![Vec::new(); nv],
            vertex_faces: vec![Vec::new(); nv],
            ..Default::default()
        };
        // Per edge: (face, traversed a→b with a < b) for every use.
        let mut uses: Vec<Vec<(u32, bool)>> = Vec::new();
        for (fi, face) in faces.iter().enumerate() {
            if face.len() < 3 {
                return Err(SubdivisionError::FaceTooSmall {
                    face: fi,
                    count: face.len(),
                });
            }
            if let Some(&index) = face.iter().find(|&&i| i as usize >= nv) {
                return Err(SubdivisionError::IndexOutOfRange {
                    face: fi,
                    index,
                    count: nv,
                });
            }
            let mut sorted = face.clone();
            sorted.sort_unstable();
            if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
                return Err(SubdivisionError::RepeatedVertex {
                    face: fi,
                    vertex: w[0],
                });
            }
            let f = u32::try_from(fi)
                .map_err(|_| SubdivisionError::TooLarge(format!("{} faces", faces.len())))?;
            let mut fe = Vec::with_capacity(face.len());
            for k in 0..face.len() {
                let (a, b) = (face[k], face[(k + 1) % face.len()]);
                let key = (a.min(b), a.max(b));
                let e = match adj.lookup.get(&key) {
                    Some(&e) => e,
                    None => {
                        let e = adj.edges.len() as u32;
                        adj.lookup.insert(key, e);
                        adj.edges.push([key.0, key.1]);
                        uses.push(Vec::new());
                        adj.vertex_edges[key.0 as usize].push(e);
                        adj.vertex_edges[key.1 as usize].push(e);
                        e
                    }
                };
                uses[e as usize].push((f, a < b));
                fe.push(e);
                adj.vertex_faces[a as usize].push(f);
            }
            adj.face_edges.push(fe);
        }
        // Non-manifold edges are reported before orientation problems.
        if let Some(e) = uses.iter().position(|u| u.len() > 2) {
            let [a, b] = adj.edges[e];
            return Err(SubdivisionError::NonManifoldEdge { a, b });
        }
        for (e, u) in uses.iter().enumerate() {
            let mut slots = [None, None];
            for &(f, forward) in u {
                let slot = &mut slots[usize::from(!forward)];
                if slot.is_some() {
                    let [a, b] = adj.edges[e];
                    return Err(SubdivisionError::InconsistentOrientation { a, b });
                }
                *slot = Some(f);
            }
            adj.edge_faces.push(slots);
        }
        Ok(PolyMesh {
            positions,
            faces,
            adjacency: adj,
        })
    }

    /// Unit cube centred at the origin (corners at ±0.5): 8 vertices (index bits x, y, z),
    /// 6 quads.
    pub fn cube() -> Self {
        let positions = (0..8)
            .map(|i| {
                let c = |bit: u32| if i & bit != 0 { 0.5 } else { -0.5 };
                DVec3::new(c(1), c(2), c(4))
            })
            .collect();
        let faces = vec![
            vec![0, 4, 6, 2],
            vec![1, 3, 7, 5],
            vec![0, 1, 5, 4],
            vec![2, 6, 7, 3],
            vec![0, 2, 3, 1],
            vec![4, 5, 7, 6],
        ];
        match PolyMesh::new(positions, faces) {
            Ok(m) => m,
            Err(e) => unreachable!("the built-in cube is valid: {e}"),
        }
    }

    /// Vertex positions.
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// Faces as CCW lists of vertex indices.
    pub fn faces(&self) -> &[Vec<u32>] {
        &self.faces
    }

    /// Edge and incidence tables.
    pub fn adjacency(&self) -> &Adjacency {
        &self.adjacency
    }

    /// Gives back positions and faces.
    pub fn into_parts(self) -> (Vec<DVec3>, Vec<Vec<u32>>) {
        (self.positions, self.faces)
    }

    /// Centroid of face `f` (the Catmull–Clark face point).
    pub(super) fn centroid(&self, f: usize) -> DVec3 {
        let face = &self.faces[f];
        face.iter()
            .map(|&i| self.positions[i as usize])
            .sum::<DVec3>()
            / face.len() as f64
    }

    /// Vector area of face `f` (Newell): direction = normal, length = area.
    pub(super) fn vector_area(&self, f: usize) -> DVec3 {
        let face = &self.faces[f];
        let p = |k: usize| self.positions[face[k % face.len()] as usize];
        (0..face.len()).map(|k| p(k).cross(p(k + 1))).sum::<DVec3>() * 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_closed_manifold, close, counts, EPS};
    use super::super::{catmull_clark, Creases};
    use super::*;

    #[test]
    fn cube_is_valid_and_outward() {
        let c = PolyMesh::cube();
        check_closed_manifold(&c);
        assert_eq!(counts(&c), (8, 12, 6, 24));
        for f in 0..6 {
            let n = c.vector_area(f);
            assert!((n.length() - 1.0).abs() < EPS);
            assert!(n.dot(c.centroid(f)) > 0.0, "face {f} points inward");
            assert!(close(c.centroid(f), n * 0.5, EPS));
        }
    }

    #[test]
    fn mesh_errors() {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
        let new = |faces: Vec<Vec<u32>>| PolyMesh::new(p.clone(), faces);
        assert_eq!(
            new(vec![vec![0, 1, 7]]).unwrap_err(),
            SubdivisionError::IndexOutOfRange {
                face: 0,
                index: 7,
                count: 5
            }
        );
        assert_eq!(
            new(vec![vec![0, 1, 2], vec![1, 0, 3], vec![0, 1, 4]]).unwrap_err(),
            SubdivisionError::NonManifoldEdge { a: 0, b: 1 }
        );
        assert_eq!(
            new(vec![vec![0, 1, 2], vec![0, 1, 3]]).unwrap_err(),
            SubdivisionError::InconsistentOrientation { a: 0, b: 1 }
        );
        assert!(matches!(
            new(vec![vec![0, 1]]),
            Err(SubdivisionError::FaceTooSmall { .. })
        ));
        assert!(matches!(
            new(vec![vec![0, 1, 0, 2]]),
            Err(SubdivisionError::RepeatedVertex { vertex: 0, .. })
        ));
        assert_eq!(new(vec![]).unwrap_err(), SubdivisionError::NoFaces);
        let mut bad = p.clone();
        bad[2].y = f64::NAN;
        assert_eq!(
            PolyMesh::new(bad, vec![vec![0, 1, 2]]).unwrap_err(),
            SubdivisionError::NonFinite { vertex: 2 }
        );
        let unknown = Creases::sharp([[0, 7]]);
        assert_eq!(
            catmull_clark(&PolyMesh::cube(), &unknown).unwrap_err(),
            SubdivisionError::UnknownCrease { a: 0, b: 7 }
        );
    }
}
