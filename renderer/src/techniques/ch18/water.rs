//! `procedural-water` (18.5): the book's water — turbulence displaces the height of a flat
//! `grid`² mesh in the vertex shader and its gradient gives the normal (central differences)
//! — the turbulence of the noise volume drifting with time, shaded as deep water reflecting
//! the sky by a Schlick Fresnel term with the sun's highlight. `source=texture|analytic` as
//! `marble` (the vertex shader samples the volume with textureLod, or computes the noise).
//!
//! The Vulkan code: the kit's mesh pass with a vertex stage that reads a sampled 3D image, a
//! storage buffer and a per-slot uniform buffer (the time, rewritten each frame by the host
//! after the slot's fence); the volume filled by a compute pass at set-up.
use super::solid::{noise_volume, SOURCE, VOLUME, VOLUME_PERIOD};
use super::{procedural_buffers, ProceduralBuffers};
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::procedural::noise::Perlin;
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{Geometry, MeshScene, SceneOptions};
use crate::texture::Texture;
use crate::vk::{Image, SamplerDesc};
use ash::vk;
use glam::{Mat4, Vec3};

struct Water {
    scene: MeshScene,
    _buffers: ProceduralBuffers,
}

impl Technique for Water {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.scene
            .slot_uniform(frame.slot)?
            .write(0, bytemuck::cast_slice(&[frame.time, 0.0, 0.0, 0.0]))?;
        self.scene.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        Technique::depth(&self.scene)
    }
}

/// A flat n×n-quad grid over [−2, 2]² in z = 0.
fn grid(n: u32) -> Mesh {
    let mut vertices = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            vertices.push(Vertex {
                pos: [4.0 * u - 2.0, 4.0 * v - 2.0, 0.0],
                tex: [u, v],
                normal: [0.0, 0.0, 1.0],
                tangent: [1.0, 0.0, 0.0],
                binormal: [0.0, 1.0, 0.0],
            });
        }
    }
    let mut indices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            indices.extend([a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
        }
    }
    Mesh {
        name: "water grid".into(),
        vertices,
        indices,
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "procedural-water";
    let p = setup.params;
    let n = u32::try_from(p.int("grid"))
        .ok()
        .filter(|g| (2..=1024).contains(g))
        .ok_or_else(|| Error::Parameter(format!("{name}: grid must be 2..=1024")))?;
    let size = u32::try_from(p.int("volume"))
        .ok()
        .filter(|s| (8..=256).contains(s))
        .ok_or_else(|| Error::Parameter(format!("{name}: volume must be 8..=256")))?;
    let buffers = procedural_buffers(setup, name, &Perlin::book(), 1)?;
    let volume = noise_volume(setup, name, &buffers, size)?;
    let camera = Camera {
        eye: Vec3::new(0.0, -3.6, 1.6),
        center: Vec3::new(0.0, 0.0, -0.1),
        up: Vec3::Z,
        fovy_degrees: 50.0,
        near: 0.1,
        far: 20.0,
    };
    let light = camera.view() * Vec3::new(0.0, 12.0, 4.0).extend(1.0);
    let block: [f32; 12] = [
        light.x,
        light.y,
        light.z,
        1.0,
        p.f32("amplitude"),
        p.f32("frequency"),
        2.0 / n as f32,
        VOLUME_PERIOD as f32,
        0.03,
        0.02,
        0.0,
        0.0,
    ];
    let mesh = grid(n);
    let mut geometry: Geometry = (&mesh).into();
    geometry.vert = "ch18/water.vert";
    let opts = SceneOptions {
        specialization: vec![(0, u32::from(p.text("source") == "analytic"))],
        cull: vk::CullModeFlags::NONE,
        model: |_| Mat4::IDENTITY,
        slot_uniform: 16,
        clear: [0.60, 0.75, 0.90, 1.0],
        sampler: SamplerDesc::default(),
        ..SceneOptions::default()
    };
    let scene = MeshScene::with_options(
        name,
        setup,
        geometry,
        camera,
        "ch18/water.frag",
        bytemuck::cast_slice(&block),
        Some(Texture { image: volume }),
        opts,
    )?;
    scene.bind_buffer(3, &buffers.tables)?;
    Ok(Box::new(Water {
        scene,
        _buffers: buffers,
    }))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "procedural-water",
    section: "18.5",
    description: "the book's water: turbulence displaces a grid's height in the vertex shader, the normal from its gradient, drifting with time; Fresnel sky reflection and the sun's highlight",
    params: &[
        SOURCE,
        VOLUME,
        ParamSpec {
            name: "grid",
            kind: ParamKind::Int { min: 2, max: 1024 },
            default: "128",
            help: "quads per side of the water grid",
        },
        super::float("amplitude", 0.0, 2.0, "0.12", "height of the turbulence displacement"),
        super::float("frequency", 0.01, 10.0, "0.35", "volume units per grid unit"),
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
