//! Debian 12's `libshaderc_combined.a` does not contain glslang and SPIRV-Tools, so linking
//! shaderc against it leaves glslang symbols unresolved. When the static libraries of
//! `glslang-dev` and `spirv-tools` are present, link them here; every crate that uses shaderc
//! depends on this one (normal and build dependency). With the `build-from-source` shaderc
//! feature, or where the combined library is complete, nothing is found and nothing is emitted.
use std::path::{Path, PathBuf};

/// Static libraries of glslang and SPIRV-Tools, users before providers.
const LIBS: &[&str] = &[
    "glslang",
    "MachineIndependent",
    "GenericCodeGen",
    "OSDependent",
    "OGLCompiler",
    "SPIRV",
    "glslang-default-resource-limits",
    "SPIRV-Tools-opt",
    "SPIRV-Tools",
];

fn candidate_dirs() -> Vec<PathBuf> {
    let mut dirs = Vec::new();
    if let Ok(d) = std::env::var("SHADERC_LIB_DIR") {
        dirs.push(PathBuf::from(d));
    }
    if let Ok(d) = std::env::var("GLSLANG_LIB_DIR") {
        dirs.push(PathBuf::from(d));
    }
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "linux" {
        let triple = match arch.as_str() {
            "x86_64" => "x86_64-linux-gnu",
            "aarch64" => "aarch64-linux-gnu",
            "x86" => "i386-linux-gnu",
            "arm" => "arm-linux-gnueabihf",
            "riscv64" => "riscv64-linux-gnu",
            other => other,
        };
        dirs.push(PathBuf::from(format!("/usr/lib/{triple}")));
    }
    dirs.push(PathBuf::from("/usr/lib"));
    dirs.push(PathBuf::from("/usr/local/lib"));
    dirs
}

fn has_static(dir: &Path, lib: &str) -> bool {
    dir.join(format!("lib{lib}.a")).is_file()
}

fn main() {
    println!("cargo:rerun-if-env-changed=SHADERC_LIB_DIR");
    println!("cargo:rerun-if-env-changed=GLSLANG_LIB_DIR");
    println!("cargo:rerun-if-env-changed=ASHLAR_NO_GLSLANG_LINK");
    if std::env::var_os("ASHLAR_NO_GLSLANG_LINK").is_some() {
        return;
    }
    let Some(dir) = candidate_dirs()
        .into_iter()
        .find(|d| LIBS.iter().all(|l| has_static(d, l)))
    else {
        println!("cargo:warning=glslang-link: static glslang/SPIRV-Tools libraries not found; relying on shaderc's own linking");
        return;
    };
    println!("cargo:rustc-link-search=native={}", dir.display());
    // Rust places this crate's libraries before shaderc-sys's on the link line (sibling crates
    // have no guaranteed order), so a plain static link would drop the glslang objects before
    // shaderc asks for them. Whole-archive keeps them all, whatever the order.
    for lib in LIBS {
        println!("cargo:rustc-link-lib=static:+whole-archive,-bundle={lib}");
    }
    // glslang and SPIRV-Tools are C++.
    println!("cargo:rustc-link-lib=dylib=stdc++");
}
