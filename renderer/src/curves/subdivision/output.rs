//! Output of subdivided meshes (11.7.2): triangulation into a GPU [`Mesh`] with smooth or flat
//! normals and box-projected texcoords, and the control-cage wireframe.
use std::collections::HashMap;

use glam::{DVec2, DVec3, Vec3};

use super::poly_mesh::PolyMesh;
use super::SubdivisionError;
use crate::mesh::{Mesh, Vertex};

/// Triangulates the mesh for the GPU: a fan (c_0, c_i, c_{i+1}) per face.
///
/// `smooth`: area-weighted vertex normals, vertices shared across faces of the same texture
/// chart; otherwise flat per-face normals, vertices per face. Texcoords are a cube-map-like box
/// projection: each face picks the axis its normal is closest to and projects the mesh's
/// bounding box onto [0,1]² with the (tangent, binormal) axes of [`Mesh::cube`]'s face for
/// that axis (so the subdivided unit cube maps like the box). Tangents come from
/// [`Mesh::compute_tangents`].
pub fn to_mesh(mesh: &PolyMesh, name: &str, smooth: bool) -> Result<Mesh, SubdivisionError> {
    let nf = mesh.faces.len();
    let areas: Vec<DVec3> = (0..nf).map(|f| mesh.vector_area(f)).collect();
    let face_normals: Vec<DVec3> = areas.iter().map(|a| a.normalize_or(DVec3::Z)).collect();
    let vertex_normals: Vec<DVec3> = if smooth {
        mesh.adjacency
            .vertex_faces
            .iter()
            .map(|fs| {
                fs.iter()
                    .map(|&f| areas[f as usize])
                    .sum::<DVec3>()
                    .normalize_or(DVec3::Z)
            })
            .collect()
    } else {
        Vec::new()
    };
    let (lo, hi) = mesh.positions.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let extent = (hi - lo).max(DVec3::splat(f64::MIN_POSITIVE));

    let mut ids: HashMap<(u32, usize), usize> = HashMap::new();
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for (f, face) in mesh.faces.iter().enumerate() {
        let chart = box_chart(face_normals[f]);
        let (t, b) = CHART_AXES[chart];
        let group = if smooth { chart } else { f };
        let mut corner = Vec::with_capacity(face.len());
        for &v in face {
            let next = vertices.len();
            let id = *ids.entry((v, group)).or_insert_with(|| {
                let p = mesh.positions[v as usize];
                let tex = DVec2::new(
                    box_coord(p, t, lo, hi, extent),
                    box_coord(p, b, lo, hi, extent),
                );
                let n = if smooth {
                    vertex_normals[v as usize]
                } else {
                    face_normals[f]
                };
                vertices.push(Vertex {
                    pos: p.as_vec3().to_array(),
                    tex: tex.as_vec2().to_array(),
                    normal: n.as_vec3().to_array(),
                    ..Default::default()
                });
                next
            });
            corner.push(id);
        }
        for i in 1..corner.len() - 1 {
            indices.extend_from_slice(&[corner[0], corner[i], corner[i + 1]]);
        }
    }
    if u32::try_from(vertices.len()).is_err() {
        return Err(SubdivisionError::TooLarge(format!(
            "{} mesh vertices",
            vertices.len()
        )));
    }
    let indices = indices.into_iter().map(|i| i as u32).collect::<Vec<u32>>();
    let mut out = Mesh {
        name: name.to_string(),
        vertices,
        indices,
    };
    out.compute_tangents();
    out.validate()
        .map_err(|e| SubdivisionError::Mesh(e.to_string()))?;
    Ok(out)
}

/// (tangent, binormal) per chart +X, −X, +Y, −Y, +Z, −Z, as in [`Mesh::cube`].
const CHART_AXES: [(Vec3, Vec3); 6] = [
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::Z),
    (Vec3::NEG_X, Vec3::Z),
    (Vec3::X, Vec3::Z),
    (Vec3::X, Vec3::Y),
    (Vec3::NEG_X, Vec3::Y),
];

/// Chart index of the axis direction closest to `n`.
fn box_chart(n: DVec3) -> usize {
    let a = n.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    2 * axis + usize::from(n[axis] < 0.0)
}

/// Coordinate of `p` along the signed axis `dir`, mapped so the bounding box spans [0, 1].
fn box_coord(p: DVec3, dir: Vec3, lo: DVec3, hi: DVec3, extent: DVec3) -> f64 {
    let axis = if dir.x != 0.0 {
        0
    } else if dir.y != 0.0 {
        1
    } else {
        2
    };
    if dir[axis] > 0.0 {
        (p[axis] - lo[axis]) / extent[axis]
    } else {
        (hi[axis] - p[axis]) / extent[axis]
    }
}

/// Every undirected edge once (`[a, b]`, a < b): the control cage as GPU lines.
pub fn wireframe_edges(mesh: &PolyMesh) -> Vec<[u32; 2]> {
    mesh.adjacency.edges.clone()
}

#[cfg(test)]
mod tests {
    use super::super::subdivide;
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn to_mesh_smooth_and_flat() {
        let m = subdivide(&PolyMesh::cube(), 2).unwrap();
        let quads = m.faces().len();
        for smooth in [true, false] {
            let g = to_mesh(&m, "cc", smooth).unwrap();
            g.validate().unwrap();
            assert_eq!(g.triangle_count(), 2 * quads);
            for tri in g.indices.chunks_exact(3) {
                let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(g.vertices[tri[k] as usize].pos));
                let geo = (b - a).cross(c - a);
                for &i in tri {
                    let v = &g.vertices[i as usize];
                    assert!(geo.dot(Vec3::from(v.normal)) > 0.0, "winding");
                    assert!(v.tex.iter().all(|t| (-1e-6..=1.0 + 1e-6).contains(t)));
                    let (n, t) = (Vec3::from(v.normal), Vec3::from(v.tangent));
                    assert!((n.length() - 1.0).abs() < 1e-5 && n.dot(t).abs() < 1e-5);
                }
            }
            if smooth {
                // Shared by position within a chart; far fewer than 4 per quad.
                assert!(g.vertices.len() < 4 * quads);
                // Smooth normals point away from the centre of the symmetric shape.
                for v in &g.vertices {
                    let p = Vec3::from(v.pos);
                    assert!(p.normalize().dot(Vec3::from(v.normal)) > 0.7);
                }
            } else {
                assert_eq!(g.vertices.len(), 4 * quads);
            }
        }
        // Level-0 cube: texcoords are the box's 0/1 corners.
        let g = to_mesh(&PolyMesh::cube(), "cube", false).unwrap();
        for v in &g.vertices {
            assert!(v.tex.iter().all(|&t| t == 0.0 || t == 1.0));
        }
    }

    #[test]
    fn wireframe_lists_each_edge_once() {
        let m = subdivide(&PolyMesh::cube(), 1).unwrap();
        let w = wireframe_edges(&m);
        assert_eq!(w.len(), 48);
        let set: HashSet<[u32; 2]> = w.iter().copied().collect();
        assert_eq!(set.len(), w.len());
        for f in m.faces() {
            for k in 0..f.len() {
                let (a, b) = (f[k], f[(k + 1) % f.len()]);
                assert!(set.contains(&[a.min(b), a.max(b)]));
            }
        }
    }
}
