// GLSL → SPIR-V with shaderc (glslang). Shared by `build.rs` (which `include!`s this file) and
// by the run-time path behind `--shader-dir`, so both compile a shader the same way.
// Self-contained on purpose: it may only use `std` and `shaderc`.
use std::path::{Path, PathBuf};

/// Shader stage from the file extension: .vert .tesc .tese .geom .frag .comp.
pub fn stage_of(path: &Path) -> Option<shaderc::ShaderKind> {
    Some(match path.extension()?.to_str()? {
        "vert" => shaderc::ShaderKind::Vertex,
        "tesc" => shaderc::ShaderKind::TessControl,
        "tese" => shaderc::ShaderKind::TessEvaluation,
        "geom" => shaderc::ShaderKind::Geometry,
        "frag" => shaderc::ShaderKind::Fragment,
        "comp" => shaderc::ShaderKind::Compute,
        _ => return None,
    })
}

/// Compiles one GLSL 450 file. `name` is the path shown in messages ("dir/file.frag");
/// `#include "x.glsl"` is looked up next to the including file, then in `include_dirs`.
/// Errors are glslang's messages, one per line, as `name:line: error: message`.
pub fn compile_glsl(
    compiler: &shaderc::Compiler,
    source: &str,
    name: &str,
    kind: shaderc::ShaderKind,
    base_dir: &Path,
    include_dirs: &[PathBuf],
) -> Result<Vec<u32>, String> {
    ascii_only(source, name)?;
    let mut options = shaderc::CompileOptions::new()
        .map_err(|e| format!("shaderc: cannot create compile options: {e}"))?;
    options.set_target_env(
        shaderc::TargetEnv::Vulkan,
        shaderc::EnvVersion::Vulkan1_2 as u32,
    );
    options.set_source_language(shaderc::SourceLanguage::GLSL);
    options.set_generate_debug_info();
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    let base = base_dir.to_path_buf();
    let dirs = include_dirs.to_vec();
    options.set_include_callback(move |requested, kind, requester, _depth| {
        let mut tries = Vec::new();
        if kind == shaderc::IncludeType::Relative {
            let req_dir = Path::new(requester)
                .parent()
                .map(|p| base.join(p))
                .unwrap_or_else(|| base.clone());
            tries.push(req_dir.join(requested));
        }
        tries.extend(dirs.iter().map(|d| d.join(requested)));
        for p in &tries {
            if let Ok(content) = std::fs::read_to_string(p) {
                ascii_only(&content, &p.to_string_lossy())?;
                return Ok(shaderc::ResolvedInclude {
                    resolved_name: p.to_string_lossy().into_owned(),
                    content,
                });
            }
        }
        Err(format!(
            "cannot find include \"{requested}\" (looked in {tries:?})"
        ))
    });
    match compiler.compile_into_spirv(source, kind, name, "main", Some(&options)) {
        Ok(artifact) => Ok(artifact.as_binary().to_vec()),
        Err(shaderc::Error::CompilationError(_, log)) => Err(log.trim_end().to_string()),
        Err(e) => Err(format!("{name}: {e}")),
    }
}

/// Shader sources must be ASCII: glslang embeds the source as debug info and may split a
/// multi-byte character across two SPIR-V instructions, which the reflection parser rejects.
fn ascii_only(source: &str, name: &str) -> Result<(), String> {
    match source.lines().position(|l| !l.is_ascii()) {
        Some(i) => Err(format!(
            "{name}:{}: error: non-ASCII character (shader sources must be ASCII: SPIR-V debug info would be unreadable)",
            i + 1
        )),
        None => Ok(()),
    }
}
