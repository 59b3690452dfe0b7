//! Whole-mesh key frames (book 12.3, morph targets): the mesh is stored whole — every vertex
//! position and normal — at each key, all keys of one topology, and a frame between keys is a
//! per-vertex blend `P(t) = Σ_k w_k(t) P_k` of the keys' positions (normals likewise, then
//! renormalised). The weights come from the 12.1 interpolation of the key times: `Linear`
//! (the book's common choice: two keys, 1 − u and u) or `Cubic`, the chapter's spline option
//! (non-uniform Catmull–Rom through the keys, four keys with Hermite weights that may be
//! negative). Because both are linear in the key values, a shape's weight is the interpolation
//! of the sequence that is 1 at that shape's keys and 0 at the others, which is how
//! [`KeyFrames::weights`] gets them from [`Track`] (a loop whose last key repeats the first
//! shape is periodic for every such sequence, as it is for every vertex's own track). The GPU technique `morph` takes the same weights as push constants and the
//! keys as separate vertex streams.
use glam::{DVec3, Vec3};

use super::interpolate::KeyError;
use super::track::{Interpolation, Track, Wrap};

/// Why key shapes or key frames were refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MorphError {
    #[error("no key shapes")]
    NoShapes,
    #[error("shape {shape} has {found} vertices, shape 0 has {expected}: key shapes must share one topology")]
    Topology {
        shape: usize,
        found: usize,
        expected: usize,
    },
    #[error("shape {shape} has {normals} normals for {positions} positions")]
    Normals {
        shape: usize,
        positions: usize,
        normals: usize,
    },
    #[error("shape {shape}, vertex {vertex}: not finite")]
    NonFinite { shape: usize, vertex: usize },
    #[error("key {key} names shape {shape}, but there are {shapes}")]
    NoSuchShape {
        key: usize,
        shape: usize,
        shapes: usize,
    },
    #[error("{weights} weights for {shapes} shapes")]
    Weights { weights: usize, shapes: usize },
    #[error(transparent)]
    Keys(#[from] KeyError),
}

/// Key shapes of one topology: per shape, every vertex's position and normal.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphTargets {
    positions: Vec<Vec<Vec3>>,
    normals: Vec<Vec<Vec3>>,
}

impl MorphTargets {
    pub fn new(positions: Vec<Vec<Vec3>>, normals: Vec<Vec<Vec3>>) -> Result<Self, MorphError> {
        let n = positions.first().ok_or(MorphError::NoShapes)?.len();
        for (shape, p) in positions.iter().enumerate() {
            if p.len() != n {
                return Err(MorphError::Topology {
                    shape,
                    found: p.len(),
                    expected: n,
                });
            }
            let normals_of = normals.get(shape).map_or(0, Vec::len);
            if normals_of != n {
                return Err(MorphError::Normals {
                    shape,
                    positions: n,
                    normals: normals_of,
                });
            }
            let bad = p.iter().chain(&normals[shape]).position(|v| !v.is_finite());
            if let Some(i) = bad {
                return Err(MorphError::NonFinite {
                    shape,
                    vertex: i % n,
                });
            }
        }
        if normals.len() != positions.len() {
            return Err(MorphError::Normals {
                shape: positions.len(),
                positions: 0,
                normals: normals.len(),
            });
        }
        Ok(MorphTargets { positions, normals })
    }

    pub fn shapes(&self) -> usize {
        self.positions.len()
    }
    pub fn vertices(&self) -> usize {
        self.positions[0].len()
    }
    pub fn positions(&self, shape: usize) -> &[Vec3] {
        &self.positions[shape]
    }
    pub fn normals(&self, shape: usize) -> &[Vec3] {
        &self.normals[shape]
    }

    /// `Σ w_k P_k` per vertex (accumulated in f64), and the normals blended the same way and
    /// renormalised (a zero blend keeps shape 0's normal).
    pub fn blend(&self, weights: &[f32]) -> Result<(Vec<Vec3>, Vec<Vec3>), MorphError> {
        if weights.len() != self.shapes() {
            return Err(MorphError::Weights {
                weights: weights.len(),
                shapes: self.shapes(),
            });
        }
        let mix = |set: &[Vec<Vec3>], v: usize| -> DVec3 {
            set.iter()
                .zip(weights)
                .map(|(s, &w)| s[v].as_dvec3() * f64::from(w))
                .sum()
        };
        let positions = (0..self.vertices())
            .map(|v| mix(&self.positions, v).as_vec3())
            .collect();
        let normals = (0..self.vertices())
            .map(|v| {
                mix(&self.normals, v)
                    .try_normalize()
                    .map_or(self.normals[0][v], |n| n.as_vec3())
            })
            .collect();
        Ok((positions, normals))
    }
}

/// Key frames over key shapes: key i shows shape `shapes[i]` at `times[i]` (a shape may recur,
/// e.g. the first again at the end of a loop).
#[derive(Clone, Debug, PartialEq)]
pub struct KeyFrames {
    times: Vec<f32>,
    shapes: Vec<usize>,
    /// One track per shape: 1 at its keys, 0 at the others (x of a Vec3).
    units: Vec<Track<Vec3>>,
}

impl KeyFrames {
    pub fn new(
        times: Vec<f32>,
        shapes: Vec<usize>,
        shape_count: usize,
        interpolation: Interpolation,
        wrap: Wrap,
    ) -> Result<Self, MorphError> {
        if let Some((key, &shape)) = shapes.iter().enumerate().find(|(_, &s)| s >= shape_count) {
            return Err(MorphError::NoSuchShape {
                key,
                shape,
                shapes: shape_count,
            });
        }
        if times.len() != shapes.len() {
            return Err(MorphError::Keys(KeyError::LengthMismatch {
                times: times.len(),
                values: shapes.len(),
            }));
        }
        let units = (0..shape_count)
            .map(|s| {
                let values = shapes
                    .iter()
                    .map(|&k| if k == s { Vec3::X } else { Vec3::ZERO })
                    .collect();
                Track::new(times.clone(), values, interpolation, wrap)
            })
            .collect::<Result<Vec<_>, KeyError>>()?;
        Ok(KeyFrames {
            times,
            shapes,
            units,
        })
    }

    pub fn times(&self) -> &[f32] {
        &self.times
    }

    /// The shape each key shows.
    pub fn shapes(&self) -> &[usize] {
        &self.shapes
    }

    /// The weight of every shape at `t` (one entry a shape). Linear weights are in [0, 1] and
    /// sum to 1; cubic ones sum to 1 and may be negative.
    pub fn weights(&self, t: f32) -> Vec<f32> {
        self.units.iter().map(|u| u.sample(t).x).collect()
    }
}

/// The `morph` demo's key shapes on one sphere grid (z up, `slices` × `stacks`): a sphere, a
/// rounded cube (superellipsoid, exponent 0.3), a squashed ellipsoid and a bumpy sphere, each
/// a radial function r(direction) times the sphere's direction, with normals from the surface's
/// own partial derivatives (central differences in f64, the sphere's at the poles).
pub fn demo_shapes(slices: u32, stacks: u32) -> Result<(MorphTargets, Vec<u32>), MorphError> {
    let grid = crate::mesh::Mesh::sphere(1.0, slices, stacks);
    let dirs: Vec<DVec3> = grid
        .vertices
        .iter()
        .map(|v| Vec3::from(v.normal).as_dvec3())
        .collect();
    type Radial = fn(DVec3) -> f64;
    let shapes: [Radial; 4] = [
        |_| 1.0,
        // |x|^q + |y|^q + |z|^q = 1 with q = 2/0.3: r = (Σ|d_i|^q)^(-1/q).
        |d| {
            let q = 2.0 / 0.3;
            (d.x.abs().powf(q) + d.y.abs().powf(q) + d.z.abs().powf(q)).powf(-1.0 / q)
        },
        // Ellipsoid semi-axes (1.35, 1.0, 0.6).
        |d| 1.0 / ((d.x / 1.35).powi(2) + d.y.powi(2) + (d.z / 0.6).powi(2)).sqrt(),
        |d| {
            let (theta, phi) = (d.z.clamp(-1.0, 1.0).acos(), d.y.atan2(d.x));
            1.0 + 0.18 * (5.0 * phi).sin() * (3.0 * theta).sin().powi(2)
        },
    ];
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    for r in shapes {
        let at = |theta: f64, phi: f64| {
            let d = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            d * r(d)
        };
        let (mut p, mut n) = (Vec::new(), Vec::new());
        for d in &dirs {
            let (theta, phi) = (d.z.clamp(-1.0, 1.0).acos(), d.y.atan2(d.x));
            let h = 1e-5;
            let du = at(theta + h, phi) - at(theta - h, phi);
            let dv = at(theta, phi + h) - at(theta, phi - h);
            // e_theta x e_phi = e_r: outward.
            let normal = du
                .cross(dv)
                .try_normalize()
                .filter(|_| d.truncate().length() > 1e-6)
                .unwrap_or(DVec3::new(0.0, 0.0, d.z.signum()));
            p.push((*d * r(*d)).as_vec3());
            n.push(normal.as_vec3());
        }
        positions.push(p);
        normals.push(n);
    }
    Ok((MorphTargets::new(positions, normals)?, grid.indices))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn targets() -> MorphTargets {
        let a = vec![Vec3::ZERO, Vec3::X];
        let b = vec![Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 4.0, 0.0)];
        let c = vec![Vec3::new(0.0, 6.0, 0.0), Vec3::new(1.0, 0.0, -2.0)];
        let n = vec![Vec3::Z; 2];
        MorphTargets::new(vec![a, b, c], vec![n.clone(), n.clone(), n]).unwrap()
    }

    #[test]
    fn linear_key_frames_blend_two_neighbours() {
        let t = targets();
        let keys = KeyFrames::new(
            vec![0.0, 1.0, 3.0],
            vec![0, 1, 2],
            3,
            Interpolation::Linear,
            Wrap::Clamp,
        )
        .unwrap();
        // t = 2: halfway between key 1 (t = 1) and key 2 (t = 3).
        let w = keys.weights(2.0);
        assert!((w[0]).abs() < 1e-6 && (w[1] - 0.5).abs() < 1e-6 && (w[2] - 0.5).abs() < 1e-6);
        let (p, _) = t.blend(&w).unwrap();
        // Vertex 1: (1,4,0)/2 + (1,0,-2)/2 = (1, 2, -1).
        assert!(
            (p[1] - Vec3::new(1.0, 2.0, -1.0)).length() < 1e-6,
            "{}",
            p[1]
        );
        // At a key, that key alone; clamped outside.
        assert_eq!(keys.weights(1.0), vec![0.0, 1.0, 0.0]);
        assert_eq!(keys.weights(-5.0), vec![1.0, 0.0, 0.0]);
        assert_eq!(keys.weights(9.0), vec![0.0, 0.0, 1.0]);
    }

    /// The cubic option is the 12.1 Catmull-Rom spline of each vertex: the blend equals a
    /// Track<Vec3> through that vertex's key positions, and its weights sum to 1.
    #[test]
    fn cubic_key_frames_are_the_catmull_rom_spline_of_each_vertex() {
        let t = targets();
        let times = vec![0.0, 1.0, 2.5, 4.0];
        let shapes = vec![0, 1, 2, 0];
        let keys = KeyFrames::new(
            times.clone(),
            shapes.clone(),
            3,
            Interpolation::Cubic,
            Wrap::Loop,
        )
        .unwrap();
        for v in 0..2 {
            let values: Vec<Vec3> = shapes.iter().map(|&s| t.positions(s)[v]).collect();
            let track =
                Track::new(times.clone(), values, Interpolation::Cubic, Wrap::Loop).unwrap();
            for time in [0.3f32, 1.7, 2.5, 3.9, 5.2] {
                let w = keys.weights(time);
                assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{w:?}");
                let (p, _) = t.blend(&w).unwrap();
                let want = track.sample(time);
                assert!(
                    (p[v] - want).length() < 1e-5,
                    "t {time} v {v}: {} vs {want}",
                    p[v]
                );
            }
        }
        // Some cubic weight is negative somewhere (overshoot), unlike linear ones.
        let neg = (0..40).any(|i| keys.weights(i as f32 * 0.1).iter().any(|&w| w < -1e-4));
        assert!(neg);
    }

    #[test]
    fn bad_targets_and_keys_are_refused() {
        let n = vec![Vec3::Z];
        assert_eq!(MorphTargets::new(vec![], vec![]), Err(MorphError::NoShapes));
        assert!(matches!(
            MorphTargets::new(vec![vec![Vec3::ZERO], vec![]], vec![n.clone(), vec![]]),
            Err(MorphError::Topology { shape: 1, .. })
        ));
        assert!(matches!(
            MorphTargets::new(vec![vec![Vec3::NAN]], vec![n.clone()]),
            Err(MorphError::NonFinite {
                shape: 0,
                vertex: 0
            })
        ));
        assert!(matches!(
            KeyFrames::new(
                vec![0.0, 1.0],
                vec![0, 3],
                2,
                Interpolation::Linear,
                Wrap::Clamp
            ),
            Err(MorphError::NoSuchShape { key: 1, .. })
        ));
        assert!(matches!(
            KeyFrames::new(
                vec![1.0, 0.0],
                vec![0, 1],
                2,
                Interpolation::Linear,
                Wrap::Clamp
            ),
            Err(MorphError::Keys(_))
        ));
        assert!(matches!(
            targets().blend(&[1.0]),
            Err(MorphError::Weights { .. })
        ));
    }

    #[test]
    fn demo_shapes_share_the_sphere_grid_and_have_outward_unit_normals() {
        let (t, indices) = demo_shapes(24, 12).unwrap();
        assert_eq!(t.shapes(), 4);
        assert_eq!(t.vertices(), 25 * 13);
        assert!(indices.iter().all(|&i| (i as usize) < t.vertices()));
        for s in 0..4 {
            for (p, n) in t.positions(s).iter().zip(t.normals(s)) {
                assert!((n.length() - 1.0).abs() < 1e-4);
                assert!(n.dot(*p) > 0.0, "shape {s}: {p} {n}");
            }
        }
        // The sphere's normal is its direction.
        for (p, n) in t.positions(0).iter().zip(t.normals(0)) {
            assert!((*p - *n).length() < 1e-4);
        }
    }
}
