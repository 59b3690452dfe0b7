//! Shader modules. SPIR-V comes from the build (every file under `shaders-glsl/`, compiled by
//! `build.rs`) or, with `--shader-dir`, from GLSL compiled at run time by the same code.
use super::context::Context;
use crate::error::{Error, Result};
use ash::vk;
use std::path::Path;

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

/// One compiled shader stage.
#[derive(Clone, Debug)]
pub struct Spirv {
    /// Path under `shaders-glsl/`, e.g. "ch09/triangle.vert".
    pub name: String,
    pub stage: vk::ShaderStageFlags,
    pub words: Vec<u32>,
}

/// The Vulkan stage of a shaderc kind.
pub fn stage_flags(kind: shaderc::ShaderKind) -> vk::ShaderStageFlags {
    match kind {
        shaderc::ShaderKind::Vertex => vk::ShaderStageFlags::VERTEX,
        shaderc::ShaderKind::TessControl => vk::ShaderStageFlags::TESSELLATION_CONTROL,
        shaderc::ShaderKind::TessEvaluation => vk::ShaderStageFlags::TESSELLATION_EVALUATION,
        shaderc::ShaderKind::Geometry => vk::ShaderStageFlags::GEOMETRY,
        shaderc::ShaderKind::Compute => vk::ShaderStageFlags::COMPUTE,
        _ => vk::ShaderStageFlags::FRAGMENT,
    }
}

/// Names of all embedded shaders.
pub fn embedded_names() -> impl Iterator<Item = &'static str> {
    embedded::EMBEDDED.iter().map(|(n, _)| *n)
}

/// Compiles a GLSL file at run time (the `--shader-dir` path).
pub fn compile_file(dir: &Path, name: &str) -> Result<Spirv> {
    let path = dir.join(name);
    let kind = super::glsl::stage_of(&path).ok_or_else(|| {
        Error::Shader(format!(
            "{name}: unknown stage (extension must be .vert .tesc .tese .geom .frag .comp)"
        ))
    })?;
    let source = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let compiler = shaderc::Compiler::new()
        .map_err(|e| Error::Shader(format!("shaderc: cannot create a compiler: {e}")))?;
    let includes = [dir.join("common"), dir.to_path_buf()];
    let words = super::glsl::compile_glsl(&compiler, &source, name, kind, dir, &includes)
        .map_err(Error::Shader)?;
    Ok(Spirv {
        name: name.to_string(),
        stage: stage_flags(kind),
        words,
    })
}

/// The SPIR-V of `name`: from the context's shader directory when it has the file, else embedded.
pub fn load(ctx: &Context, name: &str) -> Result<Spirv> {
    crate::util::lock(&ctx.shared.shaders_loaded).push(name.to_string());
    if let Some(dir) = &ctx.shared.shader_dir {
        if dir.join(name).is_file() {
            log::info!("compiling {name} from {}", dir.display());
            return compile_file(dir, name);
        }
    }
    embedded(name)
}

/// The embedded SPIR-V of `name` (compiled by the build from `shaders-glsl/`), without a
/// device: for reflection and inspection.
pub fn embedded(name: &str) -> Result<Spirv> {
    let (_, bytes) = embedded::EMBEDDED
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| Error::Shader(format!("{name}: no such shader in shaders-glsl/")))?;
    let kind = super::glsl::stage_of(Path::new(name))
        .ok_or_else(|| Error::Shader(format!("{name}: unknown stage")))?;
    let words = ash::util::read_spv(&mut std::io::Cursor::new(bytes))
        .map_err(|e| Error::Shader(format!("{name}: bad SPIR-V: {e}")))?;
    Ok(Spirv {
        name: name.to_string(),
        stage: stage_flags(kind),
        words,
    })
}

/// A `VkShaderModule` that lives only while a pipeline is being created.
pub(crate) struct Module<'a> {
    ctx: &'a Context,
    pub(crate) raw: vk::ShaderModule,
}

impl<'a> Module<'a> {
    pub(crate) fn new(ctx: &'a Context, spv: &Spirv) -> Result<Self> {
        let info = vk::ShaderModuleCreateInfo::default().code(&spv.words);
        // SAFETY: words are SPIR-V produced by glslang.
        let raw = unsafe { ctx.device().create_shader_module(&info, None) }.map_err(|result| {
            Error::Vulkan {
                call: "vkCreateShaderModule",
                result,
            }
        })?;
        ctx.set_name(raw, &spv.name);
        Ok(Self { ctx, raw })
    }
}

impl Drop for Module<'_> {
    fn drop(&mut self) {
        // SAFETY: pipelines keep no reference to their modules after creation.
        unsafe { self.ctx.device().destroy_shader_module(self.raw, None) };
    }
}
