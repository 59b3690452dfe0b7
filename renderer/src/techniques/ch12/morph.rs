//! - `morph` (12.3): whole-mesh key frames (morph targets). Four key shapes of one sphere
//!   grid (`renderer::animation::morph::demo_shapes`: sphere, rounded cube, ellipsoid, bumpy
//!   sphere) are keys at t = 0, 1, 2, 3 of a loop back to the sphere at 4 (`period` seconds
//!   for the whole loop). The CPU turns the time into one weight a shape — `Linear` (two
//!   neighbouring keys) or the chapter's spline option, `Cubic` (Catmull–Rom, four keys) — and
//!   pushes the four weights with the transforms (mvp, mv as three rows, weights: the 128
//!   bytes every device guarantees); the vertex shader reads the shapes as eight
//!   vertex streams (bindings 0–3 positions, 4–7 normals: one buffer bound at eight offsets,
//!   `GraphicsPipelineDesc::planar`) and blends them. [`gpu_morphed_positions`] runs the same
//!   blend with rasterizer discard into a storage buffer, which the tests compare with the CPU
//!   blend.
use super::model_err;
use crate::animation::morph::{demo_shapes, KeyFrames, MorphTargets};
use crate::animation::{Interpolation, Wrap};
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{lit_material, Geometry, MeshScene, SceneOptions};
use crate::vk::{Buffer, Context, Image, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec3};

/// Key shapes the shader blends (vec4 of weights).
pub const SHAPES: usize = 4;
/// The push-constant block of common/morph.glsl: mvp, mv's first three rows, the weights.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MorphPush {
    mvp: [f32; 16],
    mv_rows: [[f32; 4]; 3],
    weights: [f32; SHAPES],
}

impl MorphPush {
    fn new(mvp: Mat4, mv: Mat4, weights: &[f32]) -> MorphPush {
        let t = mv.transpose();
        MorphPush {
            mvp: mvp.to_cols_array(),
            mv_rows: [t.x_axis.into(), t.y_axis.into(), t.z_axis.into()],
            weights: weight_block(weights),
        }
    }
}
/// The sphere grid of the demo shapes.
const SLICES: u32 = 48;
const STACKS: u32 = 24;

/// The demo's shapes, index buffer and key frames (keys at 0..=4 of a loop, scaled to
/// `period` seconds), with `cubic` choosing the spline option.
pub fn morph_model(cubic: bool, period: f32) -> Result<(MorphTargets, Vec<u32>, KeyFrames)> {
    let (targets, indices) = demo_shapes(SLICES, STACKS).map_err(|e| model_err("morph", e))?;
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::Parameter(format!(
            "morph: period {period}: expected a positive number of seconds"
        )));
    }
    let step = period / SHAPES as f32;
    let keys = KeyFrames::new(
        (0..=SHAPES).map(|k| k as f32 * step).collect(),
        vec![0, 1, 2, 3, 0],
        SHAPES,
        if cubic {
            Interpolation::Cubic
        } else {
            Interpolation::Linear
        },
        Wrap::Loop,
    )
    .map_err(|e| model_err("morph", e))?;
    Ok((targets, indices, keys))
}

/// The eight streams one after another (positions of shapes 0..3, then their normals) and
/// each stream's byte offset.
fn streams(targets: &MorphTargets) -> (Vec<u8>, Vec<u64>) {
    let mut bytes = Vec::new();
    let mut offsets = Vec::new();
    for normals in [false, true] {
        for s in 0..SHAPES {
            offsets.push(bytes.len() as u64);
            let v = if normals {
                targets.normals(s)
            } else {
                targets.positions(s)
            };
            bytes.extend_from_slice(bytemuck::cast_slice(v));
        }
    }
    (bytes, offsets)
}

/// Locations 0-7, three floats each (planar: binding i = attribute i).
fn layout() -> VertexLayout {
    VertexLayout {
        stride: 12,
        attributes: (0..2 * SHAPES as u32)
            .map(|loc| (loc, vk::Format::R32G32B32_SFLOAT, 0))
            .collect(),
    }
}

struct Morph {
    scene: MeshScene,
    keys: KeyFrames,
}

fn create_morph(setup: &Setup) -> Result<Box<dyn Technique>> {
    let (targets, indices, keys) = morph_model(
        setup.params.text("interpolation") == "cubic",
        setup.params.f32("period"),
    )?;
    let camera = Camera {
        eye: Vec3::new(0.0, -3.6, 1.6),
        center: Vec3::ZERO,
        up: Vec3::Z,
        fovy_degrees: 45.0,
        near: 0.1,
        far: 20.0,
    };
    let material = lit_material(
        &camera,
        Vec3::new(3.0, -4.0, 5.0),
        [0.12, 0.75, 0.5, 40.0],
        [0.35, 0.6, 0.85],
        [0.3; 3],
    );
    let (bytes, offsets) = streams(&targets);
    let scene = MeshScene::with_options(
        "morph",
        setup,
        Geometry {
            label: "morph targets",
            vertices: &bytes,
            indices: &indices,
            layout: layout(),
            vert: "ch12/morph.vert",
        },
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        SceneOptions {
            model: |t| Mat4::from_rotation_z(0.3 * t),
            streams: offsets,
            ..SceneOptions::default()
        },
    )?;
    Ok(Box::new(Morph { scene, keys }))
}

fn weight_block(w: &[f32]) -> [f32; SHAPES] {
    let mut block = [0.0; SHAPES];
    for (b, x) in block.iter_mut().zip(w) {
        *b = *x;
    }
    block
}

impl Technique for Morph {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let w = self.keys.weights(frame.time);
        self.scene
            .record_pushing(frame, |t| MorphPush::new(t.mvp, t.mv, &w))
    }
    fn depth(&self) -> Option<&Image> {
        self.scene.depth()
    }
}

/// Blends the `morph` shapes at `time` on the GPU (ch12/morph-capture.vert: the vertex
/// shader's blend, results stored to a buffer, rasterizer discard) and on the CPU
/// ([`MorphTargets::blend`]); returns (GPU, CPU) object-space positions and the weights.
pub fn gpu_morphed_positions(
    ctx: &Context,
    cubic: bool,
    time: f32,
) -> Result<(Vec<Vec3>, Vec<Vec3>, Vec<f32>)> {
    if !ctx.features().vertex_pipeline_stores {
        return Err(Error::Unsupported(
            "the device cannot write storage buffers from vertex shaders".into(),
        ));
    }
    let name = "morph-capture";
    let (targets, _, keys) = morph_model(cubic, 4.0)?;
    let weights = keys.weights(time);
    let (cpu, _) = targets.blend(&weights).map_err(|e| model_err("morph", e))?;
    let count = u32::try_from(targets.vertices())
        .map_err(|_| Error::Parameter("morph: too many vertices".into()))?;
    let (bytes, offsets) = streams(&targets);
    let vertices = Buffer::with_data(
        ctx,
        &bytes,
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.streams"),
    )?;
    let push = MorphPush::new(Mat4::IDENTITY, Mat4::IDENTITY, &weights);
    let gpu = super::capture_vertices(
        ctx,
        name,
        "ch12/morph-capture.vert",
        count,
        0,
        |d| d.vertex(layout()).planar(),
        |_, _| Ok(()),
        |cmd, pipeline| {
            pipeline.push(cmd, &push)?;
            // Every stream the pipeline declares (the capture reads only the positions, 0-3).
            let raw = vec![vertices.raw(); offsets.len()];
            // SAFETY: inside the capture's render pass; the buffer outlives the submission.
            unsafe { ctx.device().cmd_bind_vertex_buffers(cmd, 0, &raw, &offsets) };
            Ok(())
        },
    )?;
    Ok((gpu, cpu, weights))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "morph",
    section: "12.3",
    description: "whole-mesh key frames: four shapes of one topology as separate vertex streams, blended in the vertex shader by weights in push constants (linear or Catmull-Rom key interpolation)",
    params: &[
        ParamSpec {
            name: "interpolation",
            kind: ParamKind::Choice(&["cubic", "linear"]),
            default: "cubic",
            help: "between keys: cubic (Catmull-Rom through four keys) or linear (two)",
        },
        ParamSpec {
            name: "period",
            kind: ParamKind::Float {
                min: 0.1,
                max: 600.0,
            },
            default: "4",
            help: "seconds for the loop sphere, cube, ellipsoid, bumps, sphere",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_morph,
};
