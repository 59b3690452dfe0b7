//! Ray casting as an image (8.2): for every pixel centre, the ray from the eye through it,
//! its first hit among a mesh's triangles found through a spatial index of chapter 10
//! ([`Index`]: BVH, kD-tree, uniform grid or brute force, all answering the same
//! `first_hit`), and the hit written as a depth and a normal image.
//!
//! The camera is the GPU's: the ray of pixel (x, y) joins the points of window depth 0 and 1
//! under `(projection_vulkan · view)⁻¹` at NDC ((2x + 1)/W − 1, (2y + 1)/H − 1), so a pixel
//! matches the one the rasterizer shades, and the depth is the hit's window z, `z_clip/w_clip`
//! (0 at near, 1 at far — what the z-buffer stores; 1 where nothing is hit). Since window z is
//! affine over a triangle in screen space, the depth of the ray's hit equals the z-buffer's
//! interpolated depth at that pixel centre up to float rounding, which the tests check.
//! Normals are the vertex normals interpolated at the hit (barycentric), in world space
//! (model's inverse transpose), normalised; zero where nothing is hit.
use glam::{DVec3, Mat3, Mat4, Vec3, Vec4};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::scene::Camera;
use crate::spatial::bvh::Bvh;
use crate::spatial::grid::Grid;
use crate::spatial::kdtree::KdTree;
use crate::spatial::{Aabb, BruteForce, Ray, SpatialIndex};

/// Largest image side.
pub const MAX_SIDE: u32 = 8192;

/// The spatial index the rays are cast through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Index {
    /// Bounding volume hierarchy, top-down with the surface-area heuristic (10.3).
    Bvh,
    /// kD-tree (10.4).
    KdTree,
    /// Uniform grid (10.5).
    Grid,
    /// Every triangle for every ray (the oracle).
    BruteForce,
}

impl Index {
    pub const ALL: [Index; 4] = [Index::Bvh, Index::KdTree, Index::Grid, Index::BruteForce];

    pub fn name(self) -> &'static str {
        match self {
            Index::Bvh => "bvh",
            Index::KdTree => "kdtree",
            Index::Grid => "grid",
            Index::BruteForce => "brute-force",
        }
    }
}

impl std::str::FromStr for Index {
    type Err = Error;
    fn from_str(s: &str) -> Result<Index> {
        Index::ALL
            .into_iter()
            .find(|i| i.name() == s)
            .ok_or_else(|| {
                Error::Parameter(format!(
                    "ray-cast index '{s}': expected bvh, kdtree, grid or brute-force"
                ))
            })
    }
}

/// The images of one ray cast, row-major from the top row (as the GPU's readback).
#[derive(Clone, Debug, PartialEq)]
pub struct RayCastImage {
    pub width: u32,
    pub height: u32,
    /// Window z of the first hit, 1 where the ray hits nothing.
    pub depth: Vec<f32>,
    /// World-space unit normal at the hit, zero where the ray hits nothing.
    pub normal: Vec<Vec3>,
    /// The triangle hit (index into the mesh's triangles), `u32::MAX` where none.
    pub triangle: Vec<u32>,
}

impl RayCastImage {
    /// Pixels whose ray hit something.
    pub fn covered(&self) -> usize {
        self.triangle.iter().filter(|&&t| t != u32::MAX).count()
    }
}

/// A mesh in world space with the index over its triangles, ready for rays.
pub struct Scene {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    index: Box<dyn SpatialIndex + Send + Sync>,
}

impl Scene {
    /// `mesh` placed by `model`, indexed by `index`.
    pub fn new(mesh: &Mesh, model: Mat4, index: Index) -> Result<Scene> {
        mesh.validate()
            .map_err(|e| Error::Model(format!("ray cast: {e}")))?;
        let normal_matrix = Mat3::from_mat4(model).inverse().transpose();
        let positions: Vec<Vec3> = mesh
            .vertices
            .iter()
            .map(|v| model.transform_point3(Vec3::from(v.pos)))
            .collect();
        let normals: Vec<Vec3> = mesh
            .vertices
            .iter()
            .map(|v| normal_matrix * Vec3::from(v.normal))
            .collect();
        let triangles: Vec<[u32; 3]> = mesh
            .indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let items: Vec<(u32, Aabb)> = triangles
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                let b = Aabb::from_points(&t.map(|k| positions[k as usize]))?;
                Some((u32::try_from(i).ok()?, b))
            })
            .collect();
        let none = || Error::Model("ray cast: the mesh has no triangles to index".into());
        let index: Box<dyn SpatialIndex + Send + Sync> = match index {
            Index::Bvh => Box::new(Bvh::top_down_sah(&items, 4).ok_or_else(none)?),
            Index::KdTree => Box::new(KdTree::new(&items).ok_or_else(none)?),
            Index::Grid => Box::new(Grid::new(&items).ok_or_else(none)?),
            Index::BruteForce => Box::new(BruteForce::new(&items)),
        };
        Ok(Scene {
            positions,
            normals,
            triangles,
            index,
        })
    }

    /// Möller–Trumbore in f64: (t, barycentric u, v) of the ray against triangle `id`.
    fn hit_triangle(&self, id: u32, o: DVec3, d: DVec3) -> Option<(f64, f64, f64)> {
        let t = self.triangles.get(id as usize)?;
        let [a, b, c] = t.map(|k| self.positions[k as usize].as_dvec3());
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-14 {
            return None;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 {
            return None;
        }
        let dist = e2.dot(q) / det;
        (dist > 0.0).then_some((dist, u, v))
    }

    /// The first hit along the ray `o + t d` (t > 0): (triangle, t, u, v).
    pub fn first_hit(&self, o: Vec3, d: Vec3) -> Option<(u32, f32, f64, f64)> {
        let ray = Ray::new(o, d)?;
        let (od, dd) = (o.as_dvec3(), d.as_dvec3());
        let mut exact = |id: u32| self.hit_triangle(id, od, dd).map(|(t, _, _)| t as f32);
        let (id, t) = self.index.first_hit(&ray, f32::INFINITY, &mut exact)?;
        let (_, u, v) = self.hit_triangle(id, od, dd)?;
        Some((id, t, u, v))
    }

    /// The interpolated world normal of triangle `id` at barycentric (u, v).
    pub fn normal_at(&self, id: u32, u: f64, v: f64) -> Vec3 {
        let Some(t) = self.triangles.get(id as usize) else {
            return Vec3::ZERO;
        };
        let [na, nb, nc] = t.map(|k| self.normals[k as usize].as_dvec3());
        (na * (1.0 - u - v) + nb * u + nc * v)
            .try_normalize()
            .map_or(Vec3::ZERO, |n| n.as_vec3())
    }
}

/// Casts one ray a pixel centre of a `width` × `height` image through `scene` from `camera`
/// (aspect = width/height, as the GPU's); rows in parallel.
pub fn raycast(scene: &Scene, camera: &Camera, width: u32, height: u32) -> Result<RayCastImage> {
    if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
        return Err(Error::Parameter(format!(
            "ray cast: size {width}x{height}: each side must be 1..={MAX_SIDE}"
        )));
    }
    let view_proj = camera.projection_vulkan(width as f32 / height as f32) * camera.view();
    let inv = view_proj.inverse();
    if !inv.is_finite() {
        return Err(Error::Parameter(
            "ray cast: the camera's matrix is singular".into(),
        ));
    }
    let unproject = |x: f32, y: f32, z: f32| {
        let p = inv * Vec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    let rows: Vec<(Vec<f32>, Vec<Vec3>, Vec<u32>)> = (0..height)
        .into_par_iter()
        .map(|y| {
            let mut row = (
                Vec::with_capacity(width as usize),
                Vec::with_capacity(width as usize),
                Vec::with_capacity(width as usize),
            );
            for x in 0..width {
                let nx = (2 * x + 1) as f32 / width as f32 - 1.0;
                let ny = (2 * y + 1) as f32 / height as f32 - 1.0;
                let (near, far) = (unproject(nx, ny, 0.0), unproject(nx, ny, 1.0));
                let hit = scene.first_hit(near, far - near).and_then(|(id, t, u, v)| {
                    // Window z of the hit point (t in units of the near-far segment).
                    let p = near + (far - near) * t;
                    let c = view_proj * p.extend(1.0);
                    let z = c.z / c.w;
                    (0.0..=1.0).contains(&z).then_some((id, z, u, v))
                });
                match hit {
                    Some((id, z, u, v)) => {
                        row.0.push(z);
                        row.1.push(scene.normal_at(id, u, v));
                        row.2.push(id);
                    }
                    None => {
                        row.0.push(1.0);
                        row.1.push(Vec3::ZERO);
                        row.2.push(u32::MAX);
                    }
                }
            }
            row
        })
        .collect();
    let mut out = RayCastImage {
        width,
        height,
        depth: Vec::with_capacity((width * height) as usize),
        normal: Vec::with_capacity((width * height) as usize),
        triangle: Vec::with_capacity((width * height) as usize),
    };
    for (d, n, t) in rows {
        out.depth.extend(d);
        out.normal.extend(n);
        out.triangle.extend(t);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            center: Vec3::ZERO,
            up: Vec3::Y,
            fovy_degrees: 60.0,
            near: 1.0,
            far: 10.0,
        }
    }

    /// A quad facing the eye at z = 0 (distance 5): every covered pixel's depth is the
    /// perspective window z of distance 5 with near 1, far 10: f (d − n) / (d (f − n)).
    #[test]
    fn a_quad_at_known_distance_has_the_projected_depth() {
        let mesh = Mesh::quad();
        let want = 10.0 * (5.0 - 1.0) / (5.0 * (10.0 - 1.0));
        let mut images = Vec::new();
        for index in Index::ALL {
            let scene = Scene::new(&mesh, Mat4::IDENTITY, index).unwrap();
            let img = raycast(&scene, &camera(), 32, 32).unwrap();
            assert!(img.covered() > 50, "{index:?}");
            for (i, &z) in img.depth.iter().enumerate() {
                if img.triangle[i] != u32::MAX {
                    assert!(
                        (f64::from(z) - want).abs() < 1e-5,
                        "{index:?} {z} vs {want}"
                    );
                    assert!(
                        (img.normal[i] - Vec3::Z).length() < 1e-5
                            || (img.normal[i] + Vec3::Z).length() < 1e-5
                    );
                } else {
                    assert_eq!(z, 1.0);
                }
            }
            images.push(img);
        }
        // Every index sees the same image as brute force.
        for img in &images[..3] {
            assert_eq!(img, &images[3]);
        }
    }

    #[test]
    fn bad_sizes_and_names_are_refused() {
        let scene = Scene::new(&Mesh::quad(), Mat4::IDENTITY, Index::Bvh).unwrap();
        assert!(raycast(&scene, &camera(), 0, 4).is_err());
        assert!(raycast(&scene, &camera(), 4, MAX_SIDE + 1).is_err());
        assert!("octree"
            .parse::<Index>()
            .unwrap_err()
            .to_string()
            .contains("octree"));
        assert_eq!("kdtree".parse::<Index>().unwrap(), Index::KdTree);
    }
}
