//! Descriptor-set layouts and push-constant ranges derived from SPIR-V, merged over all stages of
//! a pipeline (tessellation and geometry included). No technique declares a layout by hand.
use super::shader::Spirv;
use crate::error::{Error, Result};
use ash::vk;
use std::collections::BTreeMap;

/// One binding as the shaders declare it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BindingInfo {
    pub binding: u32,
    pub ty: vk::DescriptorType,
    pub count: u32,
    pub stages: vk::ShaderStageFlags,
    pub name: String,
}

/// The merged interface of a pipeline's shaders.
#[derive(Clone, Debug, Default)]
pub struct Interface {
    /// set index → bindings sorted by binding number.
    pub sets: BTreeMap<u32, Vec<BindingInfo>>,
    pub push_constants: Option<vk::PushConstantRange>,
}

/// Reflects and merges the stages.
pub fn reflect(stages: &[Spirv]) -> Result<Interface> {
    let mut sets: BTreeMap<u32, BTreeMap<u32, BindingInfo>> = BTreeMap::new();
    let mut push: Option<vk::PushConstantRange> = None;
    for s in stages {
        let err = |message: String| Error::Reflection {
            shader: s.name.clone(),
            message,
        };
        let bytes: Vec<u8> = s.words.iter().flat_map(|w| w.to_le_bytes()).collect();
        let r =
            rspirv_reflect::Reflection::new_from_spirv(&bytes).map_err(|e| err(e.to_string()))?;
        let ds = r.get_descriptor_sets().map_err(|e| err(e.to_string()))?;
        for (set, bindings) in ds {
            for (binding, info) in bindings {
                let count = match info.binding_count {
                    rspirv_reflect::BindingCount::One => 1,
                    rspirv_reflect::BindingCount::StaticSized(n) => n as u32,
                    rspirv_reflect::BindingCount::Unbounded => {
                        return Err(err(format!(
                            "set {set} binding {binding}: unbounded arrays are not supported"
                        )))
                    }
                };
                let ty = vk::DescriptorType::from_raw(info.ty.0 as i32);
                let entry = sets
                    .entry(set)
                    .or_default()
                    .entry(binding)
                    .or_insert(BindingInfo {
                        binding,
                        ty,
                        count,
                        stages: vk::ShaderStageFlags::empty(),
                        name: info.name.clone(),
                    });
                if entry.ty != ty || entry.count != count {
                    return Err(err(format!(
                        "set {set} binding {binding} is {ty:?}[{count}] here but {:?}[{}] in another stage",
                        entry.ty, entry.count
                    )));
                }
                entry.stages |= s.stage;
            }
        }
        if let Some(pc) = r
            .get_push_constant_range()
            .map_err(|e| err(e.to_string()))?
        {
            push = Some(match push {
                None => vk::PushConstantRange {
                    stage_flags: s.stage,
                    offset: pc.offset,
                    size: pc.size,
                },
                Some(p) => {
                    let start = p.offset.min(pc.offset);
                    let end = (p.offset + p.size).max(pc.offset + pc.size);
                    vk::PushConstantRange {
                        stage_flags: p.stage_flags | s.stage,
                        offset: start,
                        size: end - start,
                    }
                }
            });
        }
    }
    Ok(Interface {
        sets: sets
            .into_iter()
            .map(|(k, v)| (k, v.into_values().collect()))
            .collect(),
        push_constants: push,
    })
}

/// Locations of the `in` variables of a stage (built-ins excluded), read straight from the
/// SPIR-V words. Used to enable only the vertex attributes the vertex shader consumes.
pub fn input_locations(spv: &Spirv) -> Vec<u32> {
    const OP_DECORATE: u32 = 71;
    const OP_VARIABLE: u32 = 59;
    const DECORATION_LOCATION: u32 = 30;
    const STORAGE_INPUT: u32 = 1;
    let w = &spv.words;
    let mut locations = std::collections::HashMap::new();
    let mut inputs = Vec::new();
    let mut i = 5; // after the header
    while i < w.len() {
        let (count, op) = ((w[i] >> 16) as usize, w[i] & 0xffff);
        if count == 0 || i + count > w.len() {
            break;
        }
        let ops = &w[i + 1..i + count];
        match op {
            OP_DECORATE if ops.len() >= 3 && ops[1] == DECORATION_LOCATION => {
                locations.insert(ops[0], ops[2]);
            }
            OP_VARIABLE if ops.len() >= 3 && ops[2] == STORAGE_INPUT => inputs.push(ops[1]),
            _ => {}
        }
        i += count;
    }
    let mut out: Vec<u32> = inputs
        .iter()
        .filter_map(|id| locations.get(id).copied())
        .collect();
    out.sort_unstable();
    out
}
