//! Compiles every shader under ../shaders-glsl to SPIR-V and embeds it (see src/vk/shader.rs).
//! A GLSL error fails the build and prints glslang's `file:line: message`.
use std::path::{Path, PathBuf};

extern crate glslang_link;

#[allow(dead_code)]
mod glsl {
    include!("src/vk/glsl.rs");
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else if glsl::stage_of(&p).is_some() {
            out.push(p);
        }
    }
}

fn main() {
    let manifest =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let root = manifest.join("../shaders-glsl");
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-changed={}", root.display());
    println!("cargo:rerun-if-changed=src/vk/glsl.rs");
    let mut files = Vec::new();
    walk(&root, &mut files);
    let compiler = shaderc::Compiler::new().expect("shaderc compiler");
    let includes = vec![root.join("common"), root.clone()];
    let mut table = String::from("/// (path under shaders-glsl/, SPIR-V) of every shader, compiled by build.rs.\npub static EMBEDDED: &[(&str, &[u8])] = &[\n");
    let mut failed = Vec::new();
    for f in &files {
        let rel = f
            .strip_prefix(&root)
            .unwrap_or(f)
            .to_string_lossy()
            .replace('\\', "/");
        let Some(kind) = glsl::stage_of(f) else {
            continue;
        };
        let src = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        match glsl::compile_glsl(
            &compiler,
            &src,
            &format!("shaders-glsl/{rel}"),
            kind,
            &manifest.join(".."),
            &includes,
        ) {
            Ok(words) => {
                let spv = out_dir.join("spv").join(format!("{rel}.spv"));
                std::fs::create_dir_all(spv.parent().unwrap_or(&out_dir)).expect("create spv dir");
                let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
                std::fs::write(&spv, bytes).expect("write spv");
                table.push_str(&format!(
                    "    ({rel:?}, include_bytes!({:?})),\n",
                    spv.display().to_string()
                ));
            }
            Err(log) => failed.push(log),
        }
    }
    table.push_str("];\n");
    if !failed.is_empty() {
        for log in &failed {
            for line in log.lines() {
                println!("cargo:warning={line}");
            }
            eprintln!("{log}");
        }
        panic!(
            "{} shader(s) failed to compile:\n{}",
            failed.len(),
            failed.join("\n")
        );
    }
    std::fs::write(out_dir.join("shaders.rs"), table).expect("write shaders.rs");
}
