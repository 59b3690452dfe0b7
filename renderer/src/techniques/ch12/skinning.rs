//! - `skinning` (12.4): a tube of `bones` bones bending back and forth over `time`
//!   (`renderer::animation::demo`): the CPU samples the clip's key-frame tracks (squad for the
//!   rotations) into a pose and its joint matrices; the vertex shader blends them per vertex
//!   (linear-blend skinning, four joints and weights per vertex). The joint matrices are a
//!   uniform buffer *per frame slot*: the host rewrites a slot's buffer only after the frame
//!   loop has waited for that slot's previous frame, so no frame in flight sees it change.
//!   [`gpu_skinned_positions`] runs the same shader code with rasterizer discard and writes
//!   the skinned vertices to a storage buffer, which the tests compare with the CPU skinning.
use super::model_err;
use crate::animation::demo::{bending_tube, wave_clip, SkinnedMesh};
use crate::animation::{skin, Clip, GpuSkinVertex};
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{lit_material, Geometry, MeshScene, SceneOptions};
use crate::vk::{Buffer, Context, Image, VertexLayout};
use ash::vk;
use glam::{Mat4, Vec3};

/// Joint matrices in the uniform block of common/skinning.glsl (MAX_JOINTS).
pub const MAX_JOINTS: usize = 32;
/// Seconds per back-and-forth of the bending tube.
pub const WAVE_PERIOD: f32 = 4.0;

/// The skinned tube and its looping clip, as `skinning` draws them.
pub fn skinning_model(bones: usize) -> Result<(SkinnedMesh, Clip)> {
    if !(1..=MAX_JOINTS).contains(&bones) {
        return Err(Error::Parameter(format!(
            "skinning: bones must be 1..={MAX_JOINTS}, got {bones}"
        )));
    }
    let tube = bending_tube(bones, 6, 24).map_err(|e| model_err("skinning", e))?;
    let clip = wave_clip(bones, WAVE_PERIOD).map_err(|e| model_err("skinning", e))?;
    Ok((tube, clip))
}

/// The joint matrices (world · inverse bind) of the tube's pose at `time`.
pub fn joint_matrices(tube: &SkinnedMesh, clip: &Clip, time: f32) -> Result<Vec<Mat4>> {
    let pose = tube
        .skeleton
        .sample_pose(clip, time)
        .map_err(|e| model_err("skinning", e))?;
    tube.skeleton
        .joint_matrices(&pose)
        .map_err(|e| model_err("skinning", e))
}

fn joint_block(joints: &[Mat4]) -> Vec<Mat4> {
    let mut block = vec![Mat4::IDENTITY; MAX_JOINTS];
    block[..joints.len()].copy_from_slice(joints);
    block
}

fn skin_layout() -> VertexLayout {
    let fmt = |loc: u32| match loc {
        2 => vk::Format::R32G32B32A32_UINT,
        3 => vk::Format::R32G32B32A32_SFLOAT,
        _ => vk::Format::R32G32B32_SFLOAT,
    };
    VertexLayout {
        stride: GpuSkinVertex::STRIDE,
        attributes: GpuSkinVertex::ATTRIBUTES
            .iter()
            .map(|&(loc, off, _)| (loc, fmt(loc), off))
            .collect(),
    }
}

struct Skinning {
    scene: MeshScene,
    tube: SkinnedMesh,
    clip: Clip,
}

fn create_skinning(setup: &Setup) -> Result<Box<dyn Technique>> {
    let bones = usize::try_from(setup.params.int("bones")).unwrap_or(0);
    let (tube, clip) = skinning_model(bones)?;
    let len = bones as f32;
    let camera = Camera {
        eye: Vec3::new(0.0, 0.5 * len, 1.3 * len + 1.0),
        center: Vec3::new(0.0, 0.5 * len, 0.0),
        up: Vec3::Y,
        fovy_degrees: 50.0,
        near: 0.1,
        far: 10.0 * len + 10.0,
    };
    let material = lit_material(
        &camera,
        Vec3::new(2.0 * len, 2.0 * len, 3.0 * len),
        [0.12, 0.8, 0.4, 32.0],
        [0.9, 0.5, 0.3],
        [0.3; 3],
    );
    let vertex_bytes = tube.vertex_bytes().to_vec();
    let scene = MeshScene::with_options(
        "skinning",
        setup,
        Geometry {
            label: "bending tube",
            vertices: &vertex_bytes,
            indices: &tube.indices,
            layout: skin_layout(),
            vert: "ch12/skin.vert",
        },
        camera,
        "common/lit.frag",
        bytemuck::cast_slice(&material),
        None,
        SceneOptions {
            // The tube is open at both ends.
            cull: vk::CullModeFlags::NONE,
            model: |_| Mat4::IDENTITY,
            slot_uniform: (MAX_JOINTS * std::mem::size_of::<Mat4>()) as u64,
            ..SceneOptions::default()
        },
    )?;
    Ok(Box::new(Skinning { scene, tube, clip }))
}

impl Technique for Skinning {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let joints = joint_matrices(&self.tube, &self.clip, frame.time)?;
        self.scene
            .slot_uniform(frame.slot)?
            .write(0, bytemuck::cast_slice(&joint_block(&joints)))?;
        self.scene.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        self.scene.depth()
    }
}

/// Skins the `skinning` tube at `time` on the GPU (ch12/skin-capture.vert: the vertex
/// shader's skinning, results stored to a buffer, rasterizer discard) and on the CPU
/// ([`crate::animation::skin`]); returns (GPU, CPU) object-space positions.
pub fn gpu_skinned_positions(
    ctx: &Context,
    bones: usize,
    time: f32,
) -> Result<(Vec<Vec3>, Vec<Vec3>)> {
    if !ctx.features().vertex_pipeline_stores {
        return Err(Error::Unsupported(
            "the device cannot write storage buffers from vertex shaders".into(),
        ));
    }
    let name = "skin-capture";
    let (tube, clip) = skinning_model(bones)?;
    let joints = joint_matrices(&tube, &clip, time)?;
    let cpu: Vec<Vec3> = skin(&tube.skin_vertices(), &joints)
        .map_err(|e| model_err("skinning", e))?
        .into_iter()
        .map(|(p, _)| p)
        .collect();
    let count = u32::try_from(tube.vertices.len())
        .map_err(|_| Error::Parameter("skinning: too many vertices".into()))?;
    let vertices = Buffer::with_data(
        ctx,
        tube.vertex_bytes(),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.vertices"),
    )?;
    let uniform = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&joint_block(&joints)),
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.joints"),
    )?;
    let gpu = super::capture_vertices(
        ctx,
        name,
        "ch12/skin-capture.vert",
        count,
        3,
        |d| d.vertex(skin_layout()),
        |pipeline, ds| pipeline.layout.write_buffer(ds, 0, 2, &uniform),
        |cmd, _| {
            // SAFETY: inside the capture's render pass; the buffer outlives the submission.
            unsafe {
                ctx.device()
                    .cmd_bind_vertex_buffers(cmd, 0, &[vertices.raw()], &[0])
            };
            Ok(())
        },
    )?;
    Ok((gpu, cpu))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "skinning",
    section: "12.4",
    description: "a tube on a chain of bones bending over time: key-frame tracks, squad, joint matrices, linear-blend skinning in the vertex shader",
    params: &[ParamSpec {
        name: "bones",
        kind: ParamKind::Int {
            min: 1,
            max: MAX_JOINTS as i64,
        },
        default: "6",
        help: "bones in the chain",
    }],
    msaa: Msaa::Yes,
    features: &[],
    create: create_skinning,
};
