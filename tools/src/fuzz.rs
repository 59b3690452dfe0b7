//! Fuzz harnesses: one function a target, taking the fuzzer's bytes. Each must return (never
//! panic, hang or allocate without bound) whatever the bytes are; an error is a fine answer.
//! `fuzz/fuzz_targets/*.rs` hand them to libFuzzer; `tests/fuzz_corpora.rs` replays every
//! corpus file through them on stable Rust, so CI keeps what the fuzzer found.
use crate::{check, Cli};
use clap::Parser;
use renderer::mesh::Mesh;
use renderer::technique::{parse_set, Params};
use renderer::techniques::registry;
use std::path::{Path, PathBuf};

/// A harness: the fuzzer's bytes in, nothing out.
pub type Harness = fn(&[u8]);

/// The targets, by the name of their corpus folder under `fuzz/corpus/`.
pub const TARGETS: &[(&str, Harness)] = &[
    ("obj", obj),
    ("image", image),
    ("glsl_include", glsl_include),
    ("set", set),
    ("cli", cli),
    ("spirv", spirv),
    ("bench_base", bench_base),
    ("filter_chain", filter_chain),
    ("batch_manifest", batch_manifest),
];

/// `ashlar batch`'s manifest: the first byte picks the shard count (1..=16), the rest is the
/// TOML; a manifest that plans must give every job one shard below the count and unique ids.
pub fn batch_manifest(data: &[u8]) {
    let Some((&n, rest)) = data.split_first() else {
        return;
    };
    let shards = u32::from(n % 16) + 1;
    let text = String::from_utf8_lossy(rest);
    if let Ok(plan) = renderer::batch::plan(&text, shards) {
        let mut ids = std::collections::BTreeSet::new();
        for j in &plan.jobs {
            assert!(j.shard < shards);
            assert!(ids.insert(j.id.clone()), "job id {} twice", j.id);
        }
    }
}

/// `ashlar filter`'s chain and `--set`s: the bytes are split at newlines into the chain and
/// `key=value` lines; a chain that parses runs on the CPU over a 5×4 picture (any parameter
/// in range must filter without panicking).
pub fn filter_chain(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let mut lines = text.lines();
    let chain = lines.next().unwrap_or_default();
    let sets: Vec<(String, String)> = lines.take(16).filter_map(|l| parse_set(l).ok()).collect();
    if let Ok(filters) = renderer::imgproc::parse_chain(chain, &sets) {
        if let Ok(img) = renderer::imgproc::test_picture(5, 4) {
            let out = renderer::imgproc::cpu_chain(&filters, &img, 0.0);
            assert!(
                out.is_ok_and(|o| o.pixels.len() == 20),
                "a parsed chain failed to run"
            );
        }
    }
}

/// The OBJ loader (`--set mesh=FILE`): parse, triangulate, validate, compute tangents.
pub fn obj(data: &[u8]) {
    if let Ok(mesh) = Mesh::from_obj_bytes("fuzz", data) {
        // What loaded must be a mesh the renderer can draw.
        assert!(mesh.validate().is_ok(), "a loaded OBJ mesh is invalid");
    }
}

/// Largest texture side the image target accepts (a device's limit is 4096 to 32768; smaller
/// keeps one input's decode at most 256 MiB).
pub const FUZZ_MAX_TEXTURE: u32 = 4096;

/// The texture decoder (`--set texture=FILE`): PNG, EXR, whatever the contents say.
pub fn image(data: &[u8]) {
    if let Ok(img) = renderer::texture::decode(std::io::Cursor::new(data), FUZZ_MAX_TEXTURE) {
        assert!(img.width() <= FUZZ_MAX_TEXTURE && img.height() <= FUZZ_MAX_TEXTURE);
    }
}

/// Files of the shader tree the GLSL target writes: the input is split at 0xFF bytes into at
/// most this many sources, in this order. The names are fixed (the fuzzer chooses what the
/// files say, including `#include` lines naming anything, never where they are written).
pub const GLSL_FILES: &[&str] = &[
    "ch/main.frag",
    "common/a.glsl",
    "common/b.glsl",
    "ch/c.glsl",
    "common/sub/d.glsl",
];

/// `#include` resolution of `--shader-dir` (roots, cycles, depth, sizes) and glslang's
/// preprocessor and compiler, on a small tree of the fuzzer's files in a temporary directory.
pub fn glsl_include(data: &[u8]) {
    let Ok(dir) = tempfile::tempdir() else {
        return;
    };
    let root = dir.path().join("shaders");
    for (name, text) in GLSL_FILES.iter().zip(data.split(|&b| b == 0xFF)) {
        let path = root.join(name);
        if let Some(parent) = path.parent() {
            let _ = std::fs::create_dir_all(parent);
        }
        let _ = std::fs::write(&path, text);
    }
    // Also one file beside the root, which no include may reach.
    let _ = std::fs::write(dir.path().join("outside.glsl"), "#error outside the root\n");
    let source =
        String::from_utf8_lossy(data.split(|&b| b == 0xFF).next().unwrap_or(&[])).into_owned();
    COMPILER.with(|c| {
        if let Some(compiler) = c {
            let _ = renderer::vk::glsl::compile_glsl(
                compiler,
                &source,
                GLSL_FILES[0],
                shaderc::ShaderKind::Fragment,
                &root,
                &[root.clone(), root.join("common")],
            );
        }
    });
}

thread_local! {
    static COMPILER: Option<shaderc::Compiler> = shaderc::Compiler::new().ok();
}

/// The `--set` parser and each technique's parameter checks: the first byte picks the
/// technique, each following line is one `--set` argument.
pub fn set(data: &[u8]) {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let techniques = registry();
    let info = &techniques[pick as usize % techniques.len()];
    let text = String::from_utf8_lossy(rest);
    let sets: Result<Vec<(String, String)>, _> = text.lines().map(parse_set).collect();
    if let Ok(sets) = sets {
        let _ = Params::new(info, &sets);
    }
}

/// The whole command line short of the device: clap's parser, then every check a run makes
/// before it creates a Vulkan context. Arguments are the input split at NUL bytes.
pub fn cli(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let args = std::iter::once("ashlar").chain(text.split('\0'));
    if let Ok(cli) = Cli::try_parse_from(args) {
        let _ = check(&cli);
    }
}

/// `ashlar shaders reflect|translate` on a `.spv` file: the header and entry-point scan, the
/// reflection the pipelines use, and naga's reading and writing of it.
pub fn spirv(data: &[u8]) {
    use renderer::vk::study;
    if let Ok(spv) = study::from_spv_bytes("fuzz.spv", data) {
        if let Ok(r) = study::reflect_module(&spv) {
            let _ = study::describe(&r);
        }
        let _ = study::translate(&spv, study::Language::Wgsl);
        for set in 0..2 {
            for binding in 0..4 {
                let _ = renderer::vk::block_layout::block_layout(&spv, set, binding);
            }
        }
    }
}

/// `bench --compare BASE.json`: the base file's schema and numbers.
pub fn bench_base(data: &[u8]) {
    if let Ok(entries) = renderer::compare::parse_base(&String::from_utf8_lossy(data)) {
        for e in entries {
            let v = renderer::compare::compare(&e.runs_gpu_ms, &e.runs_gpu_ms, 5.0);
            assert!(e.runs_gpu_ms.len() < 3 || v.change == renderer::compare::Change::Unchanged);
        }
    }
}

/// Every file of a corpus folder, sorted (for replay).
pub fn corpus_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}
