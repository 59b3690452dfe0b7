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

/// The module's framing: a five-word header with SPIR-V's magic number, then instructions whose
/// word counts are at least one and end inside the module. rspirv's decoder indexes past the
/// end of a module that breaks this (a panic, found by the fuzzer on a hostile `.spv`).
pub fn check_structure(words: &[u32]) -> std::result::Result<(), String> {
    if words.len() < 5 || words[0] != 0x0723_0203 {
        return Err("not SPIR-V (bad magic number or header)".into());
    }
    let mut i = 5;
    while i < words.len() {
        let count = (words[i] >> 16) as usize;
        if count == 0 || i + count > words.len() {
            return Err(format!(
                "instruction at word {i} claims {count} words; the module has {} left",
                words.len() - i
            ));
        }
        i += count;
    }
    Ok(())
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
        check_structure(&s.words).map_err(err)?;
        let bytes: Vec<u8> = s.words.iter().flat_map(|w| w.to_le_bytes()).collect();
        // rspirv-reflect panics on some malformed modules (a struct without Block, found by the
        // fuzzer on a hostile .spv): that is an error naming the shader, not a crash.
        let read = crate::util::catch_quietly(|| {
            let r = rspirv_reflect::Reflection::new_from_spirv(&bytes)?;
            let ds = r.get_descriptor_sets()?;
            let pc = r.get_push_constant_range()?;
            Ok::<_, rspirv_reflect::ReflectError>((ds, pc))
        })
        .map_err(|p| err(format!("cannot reflect the module: {p}")))?;
        let (ds, pc) = read.map_err(|e| err(e.to_string()))?;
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
        if let Some(pc) = pc {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vk::shader::embedded;
    use vk::ShaderStageFlags as St;

    fn binding(i: &Interface, set: u32, b: u32) -> BindingInfo {
        i.sets
            .get(&set)
            .and_then(|bs| bs.iter().find(|x| x.binding == b))
            .cloned()
            .unwrap_or_else(|| panic!("no set {set} binding {b} in {:?}", i.sets))
    }

    /// Storage buffers and images in every graphics stage (shaders-glsl/test/storage.*): each
    /// binding gets its type and exactly the stages that declare it, merged over the pipeline.
    #[test]
    fn storage_in_every_graphics_stage() {
        let stages: Vec<Spirv> = ["vert", "tesc", "tese", "geom", "frag"]
            .iter()
            .map(|e| embedded(&format!("test/storage.{e}")).expect("embedded test shader"))
            .collect();
        let i = reflect(&stages).expect("reflects");
        assert_eq!(i.sets.len(), 1);
        assert_eq!(i.sets[&0].len(), 5);
        let cases = [
            (0, vk::DescriptorType::STORAGE_BUFFER, St::VERTEX),
            (
                1,
                vk::DescriptorType::STORAGE_BUFFER,
                St::TESSELLATION_CONTROL,
            ),
            (
                2,
                vk::DescriptorType::STORAGE_BUFFER,
                St::TESSELLATION_EVALUATION,
            ),
            (
                3,
                vk::DescriptorType::STORAGE_BUFFER,
                St::GEOMETRY | St::FRAGMENT,
            ),
            (4, vk::DescriptorType::STORAGE_IMAGE, St::FRAGMENT),
        ];
        for (b, ty, st) in cases {
            let info = binding(&i, 0, b);
            assert_eq!(info.ty, ty, "binding {b}");
            assert_eq!(info.stages, st, "binding {b}");
            assert_eq!(info.count, 1, "binding {b}");
        }
        assert!(i.push_constants.is_none());
    }

    #[test]
    fn storage_images_input_attachments_and_push_constants() {
        let v = embedded("test/volume.comp").expect("embedded");
        let i = reflect(std::slice::from_ref(&v)).expect("reflects");
        let b = binding(&i, 0, 0);
        assert_eq!(b.ty, vk::DescriptorType::STORAGE_IMAGE);
        assert_eq!(b.stages, St::COMPUTE);

        let stages = [
            embedded("test/pc.vert").expect("embedded"),
            embedded("test/depth-input.frag").expect("embedded"),
        ];
        let i = reflect(&stages).expect("reflects");
        let b = binding(&i, 0, 0);
        assert_eq!(b.ty, vk::DescriptorType::INPUT_ATTACHMENT);
        assert_eq!(b.stages, St::FRAGMENT);
        let pc = i.push_constants.expect("push constants");
        assert_eq!(pc.stage_flags, St::VERTEX);
        assert_eq!((pc.offset, pc.size), (0, 7 * 16));
    }

    #[test]
    fn vertex_inputs_of_an_instanced_shader() {
        let v = embedded("test/instanced.vert").expect("embedded");
        assert_eq!(input_locations(&v), vec![0, 1, 2]);
        let x = embedded("test/xfb.vert").expect("embedded");
        assert!(
            input_locations(&x).is_empty(),
            "built-ins are not attributes"
        );
    }
}
