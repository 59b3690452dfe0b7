//! `knot-textured` (9.9-9.10): a mesh with the book's vertex layout and index buffer, a depth
//! attachment, push-constant transforms, a uniform block and a combined image sampler whose
//! texture was uploaded and mip-mapped on the GPU (the kit's mesh pass); camera of 9.7-9.8.
use crate::error::Result;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_knot, knot_camera, MESH_PARAMS, TEXTURE_PARAM};
use crate::techniques::kit::{mesh_or_obj, texture_or_file, MeshScene};
use crate::vk::Image;

struct KnotTextured(MeshScene);

impl Technique for KnotTextured {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.0.record(frame)
    }
    fn depth(&self) -> Option<&Image> {
        self.0.depth()
    }
}

fn create_knot_textured(setup: &Setup) -> Result<Box<dyn Technique>> {
    let mesh = mesh_or_obj(setup, book_knot)?;
    let texture = texture_or_file(setup)?;
    let material: [f32; 4] = [
        setup.params.f32("repeat-u"),
        setup.params.f32("repeat-v"),
        0.0,
        0.0,
    ];
    Ok(Box::new(KnotTextured(MeshScene::new(
        "knot-textured",
        setup,
        &mesh,
        knot_camera(),
        "ch09/textured.frag",
        bytemuck::cast_slice(&material),
        Some(texture),
    )?)))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "knot-textured",
    section: "9.9-9.10",
    description:
        "the book's knot (1, 4, 120, 30) with its texture repeated x(1,4); time rotates it",
    params: &[
        MESH_PARAMS[0],
        MESH_PARAMS[1],
        MESH_PARAMS[2],
        TEXTURE_PARAM,
        ParamSpec {
            name: "repeat-u",
            kind: ParamKind::Float {
                min: 0.0,
                max: 64.0,
            },
            default: "1",
            help: "texture repeat along the knot",
        },
        ParamSpec {
            name: "repeat-v",
            kind: ParamKind::Float {
                min: 0.0,
                max: 64.0,
            },
            default: "4",
            help: "texture repeat around the tube",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_knot_textured,
};
