// GLSL → SPIR-V with shaderc (glslang). Shared by `build.rs` (which `include!`s this file) and
// by the run-time path behind `--shader-dir`, so both compile a shader the same way.
// Self-contained on purpose: it may only use `std` and `shaderc`.
use std::path::{Path, PathBuf};

/// Deepest `#include` nesting accepted (a cycle is reported as such before this).
pub const MAX_INCLUDE_DEPTH: usize = 32;
/// Largest included file accepted.
pub const MAX_INCLUDE_BYTES: u64 = 1 << 20;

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
/// `#include "x.glsl"` is looked up next to the including file, then in `include_dirs`; it must
/// resolve inside one of `include_dirs` (the shader roots), nest at most `MAX_INCLUDE_DEPTH`
/// deep and form no cycle (errors name the chain of files).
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
    // Includes resolve only inside the shader roots (no absolute paths, no `..` out of them).
    let roots: Vec<PathBuf> = include_dirs
        .iter()
        .filter_map(|d| d.canonicalize().ok())
        .collect();
    // Who included each resolved file, to name the chain of a cycle or of too deep a nesting.
    let parents = std::cell::RefCell::new(std::collections::HashMap::<String, String>::new());
    // glslang asks again as `#include <...>` when a `"..."` include fails; the first answer's
    // reason (a cycle, a file outside the roots) must not turn into "cannot find".
    let refused =
        std::cell::RefCell::new(std::collections::HashMap::<(String, String), String>::new());
    let resolve = move |requested: &str, kind, requester: &str, depth| {
        let chain = |last: &str| {
            let parents = parents.borrow();
            let mut names = vec![last.to_string(), requester.to_string()];
            let mut at = requester.to_string();
            while let Some(p) = parents.get(&at) {
                if names.contains(p) || names.len() > MAX_INCLUDE_DEPTH + 2 {
                    names.push(p.clone());
                    break;
                }
                names.push(p.clone());
                at = p.clone();
            }
            names.reverse();
            names.join(" -> ")
        };
        if depth > MAX_INCLUDE_DEPTH {
            return Err(format!(
                "includes nested deeper than {MAX_INCLUDE_DEPTH}: {}",
                chain(requested)
            ));
        }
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
            let Ok(real) = p.canonicalize() else {
                continue;
            };
            if !roots.iter().any(|r| real.starts_with(r)) {
                return Err(format!(
                    "include \"{requested}\" resolves to {} outside the shader roots {roots:?}",
                    real.display()
                ));
            }
            let resolved = real.to_string_lossy().into_owned();
            // A cycle: the file is already one of the includer's ancestors (or itself).
            {
                let parents = parents.borrow();
                let mut at = Some(requester.to_string());
                let mut steps = 0;
                while let Some(a) = at {
                    if a == resolved {
                        drop(parents);
                        return Err(format!("include cycle: {}", chain(&resolved)));
                    }
                    steps += 1;
                    if steps > MAX_INCLUDE_DEPTH + 1 {
                        break;
                    }
                    at = parents.get(&a).cloned();
                }
            }
            let size = std::fs::metadata(&real).map(|m| m.len()).unwrap_or(0);
            if size > MAX_INCLUDE_BYTES {
                return Err(format!(
                    "include \"{requested}\" ({}) is {size} bytes, more than {MAX_INCLUDE_BYTES}",
                    real.display()
                ));
            }
            if let Ok(content) = std::fs::read_to_string(&real) {
                ascii_only(&content, &resolved)?;
                parents
                    .borrow_mut()
                    .insert(resolved.clone(), requester.to_string());
                return Ok(shaderc::ResolvedInclude {
                    resolved_name: resolved,
                    content,
                });
            }
        }
        Err(format!(
            "cannot find include \"{requested}\" (looked in {tries:?})"
        ))
    };
    options.set_include_callback(move |requested, kind, requester, depth| {
        let key = (requester.to_string(), requested.to_string());
        if kind == shaderc::IncludeType::Standard {
            if let Some(reason) = refused.borrow_mut().remove(&key) {
                return Err(reason);
            }
        }
        let result = resolve(requested, kind, requester, depth);
        if let (Err(reason), shaderc::IncludeType::Relative) = (&result, kind) {
            if !reason.starts_with("cannot find include") {
                refused.borrow_mut().insert(key, reason.clone());
            }
        }
        result
    });
    match compiler.compile_into_spirv(source, kind, name, "main", Some(&options)) {
        Ok(artifact) => Ok(artifact.as_binary().to_vec()),
        Err(shaderc::Error::CompilationError(_, log)) => Err(log.trim_end().to_string()),
        Err(e) => Err(format!("{name}: {e}")),
    }
}

/// Shader sources must be ASCII: glslang embeds the source as debug info and may split a
/// multi-byte character across two SPIR-V instructions, which the reflection parser rejects.
/// Control characters other than tab, line breaks and form feed are refused too: a NUL cannot
/// reach glslang through a C string (shaderc panicked on one in an included file; found by the
/// fuzzer).
fn ascii_only(source: &str, name: &str) -> Result<(), String> {
    if let Some(i) = source.lines().position(|l| !l.is_ascii()) {
        return Err(format!(
            "{name}:{}: error: non-ASCII character (shader sources must be ASCII: SPIR-V debug info would be unreadable)",
            i + 1
        ));
    }
    let control =
        |c: char| c.is_ascii_control() && !matches!(c, '\t' | '\n' | '\r' | '\x0b' | '\x0c');
    match source.split('\n').position(|l| l.contains(control)) {
        Some(i) => Err(format!(
            "{name}:{}: error: control character (a NUL or similar byte) in a shader source",
            i + 1
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh shader root under the system temp dir with `files` (path, text).
    fn root(tag: &str, files: &[(&str, &str)]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ashlar-glsl-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for (p, text) in files {
            let path = dir.join(p);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        dir
    }

    fn compile(dir: &Path, name: &str) -> Result<Vec<u32>, String> {
        let compiler = shaderc::Compiler::new().unwrap();
        let source = std::fs::read_to_string(dir.join(name)).unwrap();
        let includes = [dir.join("common"), dir.to_path_buf()];
        compile_glsl(
            &compiler,
            &source,
            name,
            stage_of(Path::new(name)).unwrap(),
            dir,
            &includes,
        )
    }

    const MAIN: &str = "#version 450\n#extension GL_GOOGLE_include_directive : require\n";

    #[test]
    fn an_include_cycle_is_an_error_naming_the_chain() {
        let dir = root(
            "cycle",
            &[
                (
                    "t.frag",
                    &format!("{MAIN}#include \"a.glsl\"\nvoid main() {{}}\n"),
                ),
                ("common/a.glsl", "#include \"b.glsl\"\n"),
                ("common/b.glsl", "#include \"a.glsl\"\n"),
                (
                    "s.frag",
                    &format!("{MAIN}#include \"self.glsl\"\nvoid main() {{}}\n"),
                ),
                ("common/self.glsl", "#include \"self.glsl\"\n"),
                // Found only next to its includer: glslang's second try (as <...>, in the
                // roots) cannot find it, and must not hide the cycle (found by the fuzzer).
                (
                    "r.frag",
                    &format!("{MAIN}#include \"x.glsl\"\nvoid main() {{}}\n"),
                ),
                ("common/x.glsl", "#include \"sub/y.glsl\"\n"),
                ("common/sub/y.glsl", "#include \"../x.glsl\"\n"),
            ],
        );
        let e = compile(&dir, "t.frag").unwrap_err();
        assert!(
            e.contains("include cycle") && e.contains("a.glsl") && e.contains("b.glsl"),
            "{e}"
        );
        let e = compile(&dir, "s.frag").unwrap_err();
        assert!(
            e.contains("include cycle") && e.contains("self.glsl"),
            "{e}"
        );
        let e = compile(&dir, "r.frag").unwrap_err();
        assert!(
            e.contains("include cycle") && e.contains("sub/y.glsl") && !e.contains("cannot find"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_nul_byte_is_an_error_not_a_panic() {
        let dir = root(
            "nul",
            &[
                (
                    "t.frag",
                    &format!("{MAIN}#include \"n.glsl\"\nvoid main() {{}}\n"),
                ),
                ("common/n.glsl", "#define A 1.0\n\r\0\0\n"),
                ("z.frag", "#version 450\nvoid main() {}\0\n"),
            ],
        );
        let e = compile(&dir, "t.frag").unwrap_err();
        assert!(e.contains("n.glsl:2: error: control character"), "{e}");
        let e = compile(&dir, "z.frag").unwrap_err();
        assert!(e.contains("z.frag:2: error: control character"), "{e}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn includes_nest_at_most_the_limit() {
        let mut files: Vec<(String, String)> = (0..MAX_INCLUDE_DEPTH + 4)
            .map(|i| {
                (
                    format!("common/n{i}.glsl"),
                    format!("#include \"n{}.glsl\"\n", i + 1),
                )
            })
            .collect();
        files.push((
            format!("common/n{}.glsl", MAX_INCLUDE_DEPTH + 4),
            String::new(),
        ));
        files.push((
            "t.frag".into(),
            format!("{MAIN}#include \"n0.glsl\"\nvoid main() {{}}\n"),
        ));
        let refs: Vec<(&str, &str)> = files
            .iter()
            .map(|(a, b)| (a.as_str(), b.as_str()))
            .collect();
        let dir = root("deep", &refs);
        let e = compile(&dir, "t.frag").unwrap_err();
        assert!(e.contains("deeper than") && e.contains("n0.glsl"), "{e}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn includes_resolve_only_inside_the_roots() {
        let outside = root("outside", &[("secret.glsl", "const int SECRET = 1;\n")]);
        let abs = outside.join("secret.glsl");
        let dir = root(
            "roots",
            &[
                (
                    "abs.frag",
                    &format!("{MAIN}#include \"{}\"\nvoid main() {{}}\n", abs.display()),
                ),
                (
                    "up.frag",
                    &format!(
                        "{MAIN}#include \"../{}/secret.glsl\"\nvoid main() {{}}\n",
                        outside.file_name().unwrap().to_string_lossy()
                    ),
                ),
                (
                    "ok.frag",
                    &format!("{MAIN}#include \"fine.glsl\"\nvoid main() {{}}\n"),
                ),
                ("common/fine.glsl", "const int FINE = 1;\n"),
            ],
        );
        for f in ["abs.frag", "up.frag"] {
            let e = compile(&dir, f).unwrap_err();
            assert!(e.contains("outside the shader roots"), "{f}: {e}");
        }
        compile(&dir, "ok.frag").unwrap();
        let _ = std::fs::remove_dir_all(dir);
        let _ = std::fs::remove_dir_all(outside);
    }
}
