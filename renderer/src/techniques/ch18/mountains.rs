//! `mountains` (18.2, Figs. 18.7–18.8): fractal terrain by midpoint displacement on
//! triangles or by diamond–square (`algorithm`), `levels` subdivision steps with roughness
//! H (`roughness`; step n displaces by aⁿ·rand, a = 2^−H), from a seed — the CPU generators
//! of [`crate::procedural::terrain`] — drawn as one indexed mesh coloured by height (water
//! below `sea`, grass, rock, snow) and lit by Blinn–Phong. `results()` reports the Hurst
//! exponent measured from the diamond–square heights' structure function, against H.
//!
//! The Vulkan code: the kit's mesh pass with the object-space vertex stage of ch18/solid.vert;
//! the terrain is generated once at set-up and uploaded as a device-local vertex and index
//! buffer (staging copy); area-weighted vertex normals (9.9).
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::procedural::terrain::{diamond_square, estimate_hurst, midpoint_displacement};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{Geometry, MeshScene, SceneOptions};
use crate::vk::Image;
use ash::vk;
use glam::{Mat4, Vec3};

/// The terrain's extent (x, y in −SIDE/2..SIDE/2) and its height scale.
const SIDE: f32 = 4.0;

/// The terrain mesh: z up, heights scaled by `height`.
pub fn terrain_mesh(algorithm: &str, levels: u32, h: f32, seed: u64, height: f32) -> Mesh {
    let vertex = |x: f32, y: f32, z: f32| Vertex {
        pos: [(x - 0.5) * SIDE, (y - 0.5) * SIDE, z * height],
        tex: [x, y],
        normal: [0.0, 0.0, 1.0],
        tangent: [1.0, 0.0, 0.0],
        binormal: [0.0, 1.0, 0.0],
    };
    let mut mesh = if algorithm == "midpoint" {
        let t = midpoint_displacement(levels, h, seed);
        Mesh {
            name: "terrain (midpoint displacement)".into(),
            vertices: t.positions.iter().map(|p| vertex(p.x, p.z, p.y)).collect(),
            indices: t.triangles.iter().flatten().copied().collect(),
        }
    } else {
        let (side, g) = diamond_square(levels, h, seed);
        let n = (side - 1) as f32;
        let mut vertices = Vec::with_capacity(g.len());
        for j in 0..side {
            for i in 0..side {
                vertices.push(vertex(i as f32 / n, j as f32 / n, g[j * side + i]));
            }
        }
        let mut indices = Vec::new();
        for j in 0..side as u32 - 1 {
            for i in 0..side as u32 - 1 {
                let a = j * side as u32 + i;
                let (b, c, d) = (a + 1, a + side as u32, a + side as u32 + 1);
                indices.extend([a, b, d, a, d, c]);
            }
        }
        Mesh {
            name: "terrain (diamond-square)".into(),
            vertices,
            indices,
        }
    };
    mesh.compute_normals();
    mesh
}

struct Mountains {
    scene: MeshScene,
    hurst: f64,
    h: f32,
}

impl Technique for Mountains {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.scene.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        Technique::depth(&self.scene)
    }
    fn results(&self) -> Option<serde_json::Value> {
        Some(serde_json::json!({ "roughness": self.h, "hurst_estimate": self.hurst }))
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let levels = u32::try_from(p.int("levels"))
        .ok()
        .filter(|l| (1..=crate::procedural::terrain::MAX_LEVELS).contains(l))
        .ok_or_else(|| Error::Parameter("mountains: levels must be 1..=10".into()))?;
    let h = p.f32("roughness");
    let seed = p.int("seed") as u64;
    let algorithm = p.text("algorithm");
    let mesh = terrain_mesh(algorithm, levels, h, seed, p.f32("height"));
    // The structure-function estimate of H from the diamond-square grid of this seed (at
    // least 7 levels, so the fit has 4 scales).
    let (side, g) = diamond_square(levels.max(7), h, seed);
    let hurst = estimate_hurst(side, &g);
    let (lo, hi) = mesh
        .vertices
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.pos[2]), hi.max(v.pos[2]))
        });
    let camera = Camera {
        eye: Vec3::new(4.4, -5.4, 4.1),
        center: Vec3::new(0.0, 0.0, 0.1),
        up: Vec3::Z,
        fovy_degrees: 45.0,
        near: 0.5,
        far: 30.0,
    };
    let light = camera.view() * Vec3::new(-6.0, -2.0, 8.0).extend(1.0);
    let block: [f32; 8] = [light.x, light.y, light.z, 1.0, lo, hi, p.f32("sea"), 0.0];
    let mut geometry: Geometry = (&mesh).into();
    geometry.vert = "ch18/solid.vert";
    let opts = SceneOptions {
        cull: vk::CullModeFlags::NONE,
        // The terrain turns slowly about its vertical axis.
        model: |t| Mat4::from_rotation_z(0.2 * t),
        clear: [0.62, 0.74, 0.88, 1.0],
        ..SceneOptions::default()
    };
    let scene = MeshScene::with_options(
        "mountains",
        setup,
        geometry,
        camera,
        "ch18/mountains.frag",
        bytemuck::cast_slice(&block),
        None,
        opts,
    )?;
    Ok(Box::new(Mountains { scene, hurst, h }))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "mountains",
    section: "18.2 (Figs. 18.7-18.8)",
    description: "fractal terrain by midpoint displacement on triangles or diamond-square (seeded, roughness H), coloured by height; the measured Hurst exponent in results()",
    params: &[
        ParamSpec {
            name: "algorithm",
            kind: ParamKind::Choice(&["diamond-square", "midpoint"]),
            default: "diamond-square",
            help: "diamond-square on a (2^levels + 1)^2 grid, or midpoint displacement on triangles (2 * 4^levels of them)",
        },
        ParamSpec {
            name: "levels",
            kind: ParamKind::Int { min: 1, max: 10 },
            default: "7",
            help: "subdivision steps",
        },
        super::float("roughness", 0.01, 1.0, "0.75", "H: step n displaces by (2^-H)^n rand"),
        super::float("height", 0.0, 10.0, "0.9", "height scale"),
        super::float("sea", 0.0, 1.0, "0.3", "the water level, as a fraction of the height range"),
        ParamSpec {
            name: "seed",
            kind: ParamKind::Int { min: 0, max: 1_000_000_000 },
            default: "7",
            help: "the generator's seed: the same seed rebuilds the same terrain at any level",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
