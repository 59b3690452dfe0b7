//! Shader study (`ashlar shaders`): what a SPIR-V module declares, as the pipeline sees it
//! (descriptor sets and push constants from the same reflection that builds pipeline layouts;
//! stage inputs, outputs and specialization constants read from the SPIR-V itself), and the
//! module translated to WGSL, HLSL, MSL or GLSL by naga, which says what it cannot read.
use super::reflect;
use super::shader::Spirv;
use crate::error::{Error, Result};
use ash::vk;
use std::fmt::Write;

/// A shading language naga writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Language {
    Wgsl,
    Hlsl,
    Msl,
    Glsl,
}

impl std::str::FromStr for Language {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "wgsl" => Ok(Language::Wgsl),
            "hlsl" => Ok(Language::Hlsl),
            "msl" => Ok(Language::Msl),
            "glsl" => Ok(Language::Glsl),
            _ => Err(Error::Parameter(format!(
                "unknown shading language '{s}'; valid: wgsl, hlsl, msl, glsl"
            ))),
        }
    }
}

/// One stage input or output: `location` (None for a built-in), naga's name and type.
#[derive(Clone, Debug, PartialEq)]
pub struct Varying {
    pub location: Option<u32>,
    pub builtin: Option<String>,
    pub name: String,
    pub ty: String,
}

/// What one module declares.
#[derive(Clone, Debug)]
pub struct Reflection {
    pub name: String,
    pub stage: vk::ShaderStageFlags,
    pub interface: reflect::Interface,
    pub inputs: Vec<Varying>,
    pub outputs: Vec<Varying>,
    /// Specialization constants: (constant_id, name, type).
    pub spec_constants: Vec<(u32, String, String)>,
}

/// naga cannot read these stages' SPIR-V (its front end takes vertex, fragment and compute).
fn naga_stage(spv: &Spirv) -> Result<naga::ShaderStage> {
    let s = spv.stage;
    if s == vk::ShaderStageFlags::VERTEX {
        Ok(naga::ShaderStage::Vertex)
    } else if s == vk::ShaderStageFlags::FRAGMENT {
        Ok(naga::ShaderStage::Fragment)
    } else if s == vk::ShaderStageFlags::COMPUTE {
        Ok(naga::ShaderStage::Compute)
    } else {
        Err(Error::Unsupported(format!(
            "{}: naga cannot read {} shaders (its SPIR-V front end takes vertex, fragment and compute stages only)",
            spv.name,
            stage_name(s)
        )))
    }
}

/// The stage as GLSL names its files.
pub fn stage_name(s: vk::ShaderStageFlags) -> &'static str {
    match s {
        vk::ShaderStageFlags::VERTEX => "vertex",
        vk::ShaderStageFlags::TESSELLATION_CONTROL => "tessellation control",
        vk::ShaderStageFlags::TESSELLATION_EVALUATION => "tessellation evaluation",
        vk::ShaderStageFlags::GEOMETRY => "geometry",
        vk::ShaderStageFlags::FRAGMENT => "fragment",
        vk::ShaderStageFlags::COMPUTE => "compute",
        _ => "unknown",
    }
}

/// The module without its source-level debug instructions (OpSource*, OpString, OpLine,
/// OpNoLine, OpModuleProcessed), which naga's front end does not take where glslang puts
/// them; names (OpName, OpMemberName) stay.
fn strip_debug(words: &[u32]) -> Vec<u32> {
    let mut out = words[..words.len().min(5)].to_vec();
    let mut i = 5;
    while i < words.len() {
        let count = ((words[i] >> 16) as usize).max(1);
        let opcode = words[i] & 0xffff;
        if !matches!(opcode, 2 | 3 | 4 | 7 | 8 | 317 | 330) {
            out.extend_from_slice(&words[i..(i + count).min(words.len())]);
        }
        i += count;
    }
    out
}

fn parse(spv: &Spirv) -> Result<(naga::Module, naga::valid::ModuleInfo)> {
    naga_stage(spv)?;
    let bytes: Vec<u8> = strip_debug(&spv.words)
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .collect();
    let module = naga::front::spv::parse_u8_slice(&bytes, &naga::front::spv::Options::default())
        .map_err(|e| Error::Unsupported(format!("{}: naga cannot read it: {e}", spv.name)))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| {
        Error::Unsupported(format!(
            "{}: naga rejects the module: {}",
            spv.name,
            e.into_inner()
        ))
    })?;
    Ok((module, info))
}

/// A SPIR-V module's ids as far as reflection needs them: names, decorations, types.
#[derive(Default)]
struct Ids {
    names: std::collections::HashMap<u32, String>,
    /// target -> (decoration, first literal)
    decorations: std::collections::HashMap<u32, Vec<(u32, u32)>>,
    types: std::collections::HashMap<u32, String>,
    /// pointer type -> pointee
    pointers: std::collections::HashMap<u32, u32>,
    constants: std::collections::HashMap<u32, u32>,
    /// OpVariable: (pointer type, id, storage class), in declaration order.
    variables: Vec<(u32, u32, u32)>,
    /// OpSpecConstant*: (type, id).
    specs: Vec<(u32, u32)>,
}

fn spirv_string(words: &[u32]) -> String {
    let bytes: Vec<u8> = words
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .take_while(|&b| b != 0)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

fn builtin_name(b: u32) -> String {
    let n = match b {
        0 => "Position",
        1 => "PointSize",
        3 => "ClipDistance",
        4 => "CullDistance",
        5 => "VertexId",
        6 => "InstanceId",
        7 => "PrimitiveId",
        8 => "InvocationId",
        9 => "Layer",
        10 => "ViewportIndex",
        11 => "TessLevelOuter",
        12 => "TessLevelInner",
        13 => "TessCoord",
        14 => "PatchVertices",
        15 => "FragCoord",
        16 => "PointCoord",
        17 => "FrontFacing",
        18 => "SampleId",
        19 => "SamplePosition",
        20 => "SampleMask",
        22 => "FragDepth",
        23 => "HelperInvocation",
        24 => "NumWorkgroups",
        25 => "WorkgroupSize",
        26 => "WorkgroupId",
        27 => "LocalInvocationId",
        28 => "GlobalInvocationId",
        29 => "LocalInvocationIndex",
        42 => "VertexIndex",
        43 => "InstanceIndex",
        _ => return format!("BuiltIn({b})"),
    };
    n.to_string()
}

/// Walks the module once, collecting names, decorations, types, scalar constants, and the
/// Input/Output variables and specialization constants in declaration order.
fn walk(words: &[u32]) -> Ids {
    let mut ids = Ids::default();
    let mut i = 5;
    while i < words.len() {
        let count = ((words[i] >> 16) as usize).max(1);
        let op = words[i] & 0xffff;
        let args = &words[(i + 1).min(words.len())..(i + count).min(words.len())];
        let arg = |k: usize| args.get(k).copied().unwrap_or(0);
        match op {
            5 if !args.is_empty() => {
                ids.names.insert(arg(0), spirv_string(&args[1..]));
            }
            71 if args.len() >= 2 => {
                ids.decorations
                    .entry(arg(0))
                    .or_default()
                    .push((arg(1), arg(2)));
            }
            // OpMemberDecorate BuiltIn: the struct is a built-in block (gl_PerVertex).
            72 if args.len() >= 4 && arg(2) == 11 => {
                ids.decorations
                    .entry(arg(0))
                    .or_default()
                    .push((11, u32::MAX));
            }
            19 => {
                ids.types.insert(arg(0), "void".into());
            }
            20 => {
                ids.types.insert(arg(0), "bool".into());
            }
            21 => {
                let k = if arg(2) == 1 { "i" } else { "u" };
                ids.types.insert(arg(0), format!("{k}{}", arg(1)));
            }
            22 => {
                ids.types.insert(arg(0), format!("f{}", arg(1)));
            }
            23 => {
                let c = ids.types.get(&arg(1)).cloned().unwrap_or_default();
                ids.types.insert(arg(0), format!("vec{}<{c}>", arg(2)));
            }
            24 => {
                let col = ids.types.get(&arg(1)).cloned().unwrap_or_default();
                ids.types.insert(arg(0), format!("mat{}<{col}>", arg(2)));
            }
            28 => {
                let e = ids.types.get(&arg(1)).cloned().unwrap_or_default();
                let n = ids.constants.get(&arg(2)).copied().unwrap_or(0);
                ids.types.insert(arg(0), format!("array<{e}, {n}>"));
            }
            30 => {
                let name = ids
                    .names
                    .get(&arg(0))
                    .cloned()
                    .unwrap_or_else(|| "struct".into());
                ids.types.insert(arg(0), name);
            }
            32 => {
                ids.pointers.insert(arg(0), arg(2));
            }
            43 if args.len() >= 3 => {
                ids.constants.insert(arg(1), arg(2));
            }
            48..=50 => ids.specs.push((arg(0), arg(1))),
            59 => ids.variables.push((arg(0), arg(1), arg(2))),
            _ => {}
        }
        i += count;
    }
    ids
}

/// Reflects one module: the pipeline's own reflection for sets and push constants; the
/// module's Input/Output variables and specialization constants read from its SPIR-V.
pub fn reflect_module(spv: &Spirv) -> Result<Reflection> {
    let interface = reflect::reflect(std::slice::from_ref(spv))?;
    let ids = walk(&spv.words);
    let decoration = |id: u32, d: u32| {
        ids.decorations
            .get(&id)
            .and_then(|v| v.iter().find(|(k, _)| *k == d).map(|(_, x)| *x))
    };
    let mut r = Reflection {
        name: spv.name.clone(),
        stage: spv.stage,
        interface,
        inputs: Vec::new(),
        outputs: Vec::new(),
        spec_constants: Vec::new(),
    };
    for &(ptr, id, class) in &ids.variables {
        let list = match class {
            1 => &mut r.inputs,
            3 => &mut r.outputs,
            _ => continue,
        };
        let pointee = ids.pointers.get(&ptr).copied().unwrap_or(0);
        let ty = ids
            .types
            .get(&pointee)
            .cloned()
            .unwrap_or_else(|| "?".into());
        let builtin = decoration(id, 11).map(builtin_name).or_else(|| {
            // A block of built-ins (gl_PerVertex), directly or as an array of them.
            let block = decoration(pointee, 11).is_some();
            block.then(|| ty.clone())
        });
        list.push(Varying {
            location: decoration(id, 30),
            builtin,
            name: ids.names.get(&id).cloned().unwrap_or_default(),
            ty,
        });
    }
    for &(ty, id) in &ids.specs {
        if let Some(spec_id) = decoration(id, 1) {
            r.spec_constants.push((
                spec_id,
                ids.names.get(&id).cloned().unwrap_or_default(),
                ids.types.get(&ty).cloned().unwrap_or_else(|| "?".into()),
            ));
        }
    }
    r.spec_constants.sort();
    r.inputs.sort_by_key(|v| (v.location.is_none(), v.location));
    r.outputs
        .sort_by_key(|v| (v.location.is_none(), v.location));
    Ok(r)
}

/// The reflection as text, one declaration a line.
pub fn describe(r: &Reflection) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{} ({} shader)", r.name, stage_name(r.stage));
    for (set, bindings) in &r.interface.sets {
        for b in bindings {
            let _ = writeln!(
                s,
                "  set {set} binding {}: {:?} x{} '{}'",
                b.binding, b.ty, b.count, b.name
            );
        }
    }
    if let Some(p) = r.interface.push_constants {
        let _ = writeln!(
            s,
            "  push constants: bytes {}..{}",
            p.offset,
            p.offset + p.size
        );
    }
    for (id, name, ty) in &r.spec_constants {
        let _ = writeln!(s, "  specialization constant {id}: {ty} '{name}'");
    }
    for (dir, list) in [("in", &r.inputs), ("out", &r.outputs)] {
        for v in list.iter() {
            match (&v.location, &v.builtin) {
                (Some(l), _) => {
                    let _ = writeln!(s, "  {dir} location {l}: {} '{}'", v.ty, v.name);
                }
                (None, Some(b)) => {
                    let _ = writeln!(s, "  {dir} built-in {b}: {}", v.ty);
                }
                _ => {}
            }
        }
    }
    s
}

/// Translates one module with naga. Specialization constants take their defaults. A panic in
/// naga (on a hostile module) is an error too.
pub fn translate(spv: &Spirv, to: Language) -> Result<String> {
    crate::util::catch_quietly(|| translate_unguarded(spv, to)).unwrap_or_else(|p| {
        Err(Error::Unsupported(format!(
            "{}: naga failed on it: {p}",
            spv.name
        )))
    })
}

fn translate_unguarded(spv: &Spirv, to: Language) -> Result<String> {
    let stage = naga_stage(spv)?;
    let (module, info) = parse(spv)?;
    let fail = |what: &str, e: &dyn std::fmt::Display| {
        Error::Unsupported(format!("{}: naga cannot write {what}: {e}", spv.name))
    };
    let (module, info) = naga::back::pipeline_constants::process_overrides(
        &module,
        &info,
        &naga::back::PipelineConstants::default(),
    )
    .map_err(|e| fail("its specialization constants", &e))?;
    match to {
        Language::Wgsl => {
            naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
                .map_err(|e| fail("WGSL", &e))
        }
        Language::Msl => naga::back::msl::write_string(
            &module,
            &info,
            &naga::back::msl::Options::default(),
            &naga::back::msl::PipelineOptions::default(),
        )
        .map(|(text, _)| text)
        .map_err(|e| fail("MSL", &e)),
        Language::Hlsl => {
            let mut text = String::new();
            let options = naga::back::hlsl::Options::default();
            let mut w = naga::back::hlsl::Writer::new(&mut text, &options);
            w.write(&module, &info, None)
                .map_err(|e| fail("HLSL", &e))?;
            Ok(text)
        }
        Language::Glsl => {
            let entry = module
                .entry_points
                .first()
                .map(|e| e.name.clone())
                .unwrap_or_else(|| "main".into());
            let mut text = String::new();
            let options = naga::back::glsl::Options {
                version: naga::back::glsl::Version::Desktop(450),
                ..Default::default()
            };
            let pipeline = naga::back::glsl::PipelineOptions {
                shader_stage: stage,
                entry_point: entry,
                multiview: None,
            };
            let mut w = naga::back::glsl::Writer::new(
                &mut text,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .map_err(|e| fail("GLSL", &e))?;
            w.write().map_err(|e| fail("GLSL", &e))?;
            Ok(text)
        }
    }
}

/// Largest `.spv` file read.
pub const MAX_SPIRV_BYTES: u64 = 16 << 20;

/// The stage of a SPIR-V module's first `OpEntryPoint`.
fn entry_stage(words: &[u32]) -> Option<vk::ShaderStageFlags> {
    let mut i = 5; // after the header
    while i < words.len() {
        let (count, opcode) = ((words[i] >> 16) as usize, words[i] & 0xffff);
        if count == 0 {
            return None;
        }
        if opcode == 15 {
            return Some(match words.get(i + 1)? {
                0 => vk::ShaderStageFlags::VERTEX,
                1 => vk::ShaderStageFlags::TESSELLATION_CONTROL,
                2 => vk::ShaderStageFlags::TESSELLATION_EVALUATION,
                3 => vk::ShaderStageFlags::GEOMETRY,
                4 => vk::ShaderStageFlags::FRAGMENT,
                5 => vk::ShaderStageFlags::COMPUTE,
                _ => return None,
            });
        }
        i += count;
    }
    None
}

/// A module from the bytes of a `.spv` file: whole words, SPIR-V's magic number, and an entry
/// point whose stage it takes.
pub fn from_spv_bytes(name: &str, bytes: &[u8]) -> Result<Spirv> {
    let words = ash::util::read_spv(&mut std::io::Cursor::new(bytes))
        .map_err(|e| Error::Shader(format!("{name}: not SPIR-V: {e}")))?;
    if words.first() != Some(&0x0723_0203) || words.len() < 5 {
        return Err(Error::Shader(format!(
            "{name}: not SPIR-V (bad magic number or header)"
        )));
    }
    let stage =
        entry_stage(&words).ok_or_else(|| Error::Shader(format!("{name}: no entry point")))?;
    Ok(Spirv {
        name: name.to_string(),
        stage,
        words,
    })
}

/// The module `arg` names: a `.spv` file, a GLSL file (compiled here), a shader of the
/// `--shader-dir` tree, or one of the embedded `shaders-glsl/` ones ("ch13/lighting.frag").
pub fn open(arg: &str, shader_dir: Option<&std::path::Path>) -> Result<Spirv> {
    use std::io::Read;
    let path = std::path::Path::new(arg);
    if path.is_file() {
        if path.extension().is_some_and(|e| e == "spv") {
            let mut bytes = Vec::new();
            std::fs::File::open(path)
                .and_then(|f| f.take(MAX_SPIRV_BYTES + 1).read_to_end(&mut bytes))
                .map_err(|e| Error::io(path, e))?;
            if bytes.len() as u64 > MAX_SPIRV_BYTES {
                return Err(Error::Shader(format!(
                    "{arg}: larger than {MAX_SPIRV_BYTES} bytes"
                )));
            }
            return from_spv_bytes(arg, &bytes);
        }
        let dir = path.parent().unwrap_or(std::path::Path::new("."));
        let file = path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        return super::shader::compile_file(dir, &file);
    }
    if let Some(dir) = shader_dir {
        if dir.join(arg).is_file() {
            return super::shader::compile_file(dir, arg);
        }
    }
    super::shader::embedded(arg).map_err(|_| {
        Error::Parameter(format!(
            "no shader '{arg}': not a file, nor a shader under shaders-glsl/ (`ashlar shaders list` names them)"
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lighting_frag_reflects_as_its_pipeline_sees_it() {
        let spv = super::super::shader::embedded("ch13/lighting.frag").unwrap();
        let r = reflect_module(&spv).unwrap();
        assert_eq!(r.stage, vk::ShaderStageFlags::FRAGMENT);
        let set0 = &r.interface.sets[&0];
        assert_eq!(set0[0].ty, vk::DescriptorType::UNIFORM_BUFFER);
        // The model is specialization constant 0 (the lavapipe recompile fix).
        assert_eq!(r.spec_constants.len(), 1, "{:?}", r.spec_constants);
        assert_eq!(r.spec_constants[0].0, 0);
        assert_eq!(r.spec_constants[0].1, "MODEL");
        // Of the five varyings declared, the optimized module keeps the three the shader reads:
        // position, normal and tangent (vTex is unused; the binormal is recomputed as n x t).
        let locations: Vec<u32> = r.inputs.iter().filter_map(|v| v.location).collect();
        assert_eq!(locations, [0, 2, 3]);
        assert!(r
            .inputs
            .iter()
            .any(|v| v.builtin.as_deref() == Some("FrontFacing")));
        assert_eq!(r.outputs.len(), 1);
        assert_eq!(r.outputs[0].ty, "vec4<f32>");
        let text = describe(&r);
        assert!(
            text.contains("specialization constant 0: i32 'MODEL'"),
            "{text}"
        );
        assert!(
            text.contains("in location 0: vec3<f32> 'vPosEye'"),
            "{text}"
        );
        assert!(text.contains("in built-in FrontFacing: bool"), "{text}");
        // A vertex shader's gl_PerVertex block is a built-in output.
        let vert = super::super::shader::embedded("ch13/lighting.vert").unwrap();
        let v = reflect_module(&vert).unwrap();
        assert!(
            v.outputs.iter().any(|o| o.builtin.is_some()),
            "{:?}",
            v.outputs
        );
    }

    #[test]
    fn translation_to_every_language() {
        let spv = super::super::shader::embedded("ch09/triangle.vert").unwrap();
        let wgsl = translate(&spv, Language::Wgsl).unwrap();
        assert!(wgsl.contains("@vertex"), "{wgsl}");
        let hlsl = translate(&spv, Language::Hlsl).unwrap();
        assert!(hlsl.contains("SV_Position"), "{hlsl}");
        let msl = translate(&spv, Language::Msl).unwrap();
        assert!(msl.contains("[[position]]"), "{msl}");
        let glsl = translate(&spv, Language::Glsl).unwrap();
        assert!(glsl.starts_with("#version 450"), "{glsl}");
        // A specialization constant takes its default.
        let frag = super::super::shader::embedded("ch09/triangle.frag").unwrap();
        assert!(translate(&frag, Language::Wgsl)
            .unwrap()
            .contains("@fragment"));
        // glslang writes struct copies as OpCopyLogical (SPIR-V 1.4), which naga 24 cannot
        // read: the error names the construct.
        let lit = super::super::shader::embedded("ch13/lighting.frag").unwrap();
        let e = translate(&lit, Language::Hlsl).unwrap_err().to_string();
        assert!(
            e.contains("naga cannot read it") && e.contains("CopyLogical"),
            "{e}"
        );
    }

    #[test]
    fn stages_naga_cannot_read_are_named() {
        let spv = super::super::shader::embedded("test/layered.geom").unwrap();
        let e = translate(&spv, Language::Wgsl).unwrap_err().to_string();
        assert!(e.contains("naga cannot read geometry shaders"), "{e}");
        // Reflection still works: the pipeline's own reflection needs no naga.
        assert!(reflect_module(&spv).is_ok());
        assert!("cg".parse::<Language>().is_err());
    }

    #[test]
    fn entry_stage_of_spirv() {
        for (name, stage) in [
            ("ch09/triangle.vert", vk::ShaderStageFlags::VERTEX),
            ("ch09/triangle.frag", vk::ShaderStageFlags::FRAGMENT),
            ("ch13/irradiance.comp", vk::ShaderStageFlags::COMPUTE),
            ("test/layered.geom", vk::ShaderStageFlags::GEOMETRY),
        ] {
            let spv = super::super::shader::embedded(name).unwrap();
            assert_eq!(entry_stage(&spv.words), Some(stage), "{name}");
        }
        assert_eq!(entry_stage(&[0x0723_0203, 0, 0, 0, 0]), None);
        assert_eq!(entry_stage(&[0x0723_0203, 0, 0, 0, 0, 0]), None);
    }
}
