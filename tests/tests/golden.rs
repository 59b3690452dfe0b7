//! Every registered technique at 256×256, validation on, against its reviewed golden image
//! (per-pixel tolerance 8/255, at most 0.5% outliers: see tests/src/lib.rs).
use renderer::techniques::registry;
use renderer::vk::{AllocatorKind, FileFormat};
use tests::{assert_golden, context, render, rgba8};

#[test]
fn every_technique_matches_its_golden() {
    let ctx = context(AllocatorKind::Gpu);
    for t in registry() {
        // A device without a declared feature skips the technique, saying why.
        if let Err(e) = t.check_device(&ctx) {
            eprintln!("skipped: {e}");
            continue;
        }
        let img = rgba8(render(&ctx, t.name, &[], 256, FileFormat::Png, 0.5));
        assert_golden(t.name, &img);
    }
}

/// Every `.rs` file under `dir`, recursively.
fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("source folder") {
        let p = e.expect("dir entry").path();
        if p.is_dir() {
            walk(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every `TechniqueInfo { name: "...", ... }` written anywhere under renderer/src/techniques.
fn defined_techniques() -> Vec<(String, std::path::PathBuf)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../renderer/src/techniques");
    let mut files = Vec::new();
    walk(&root, &mut files);
    let mut found = Vec::new();
    for f in files {
        let src = std::fs::read_to_string(&f).expect("read source");
        for (i, _) in src.match_indices("TechniqueInfo {") {
            let rest = &src[i..];
            let name = rest
                .split_once("name: \"")
                .and_then(|(_, r)| r.split_once('"'))
                .map(|(n, _)| n.to_string())
                .unwrap_or_else(|| panic!("{}: a TechniqueInfo without a name", f.display()));
            found.push((name, f.clone()));
        }
    }
    found
}

#[test]
fn every_defined_technique_is_registered_and_has_a_golden() {
    let defined = defined_techniques();
    // The scan must see the registry's techniques, or it proves nothing.
    assert!(defined.len() >= registry().len(), "{defined:?}");
    for (name, file) in &defined {
        assert!(
            registry().iter().any(|t| t.name == name),
            "{name} ({}) is defined but not in the registry",
            file.display()
        );
        let golden = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("golden")
            .join(format!("{name}.png"));
        assert!(
            golden.is_file(),
            "{name} has no golden image {}",
            golden.display()
        );
    }
    for t in registry() {
        assert!(
            defined.iter().any(|(n, _)| n == t.name),
            "{} is registered but its definition was not found",
            t.name
        );
    }
}

/// No chapter imports another chapter, and nothing under `vk/` imports the techniques.
#[test]
fn layers_point_down() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../renderer/src");
    let mut files = Vec::new();
    walk(&src, &mut files);
    assert!(files.len() > 50);
    for f in files {
        let text = std::fs::read_to_string(&f).expect("read source");
        let rel = f
            .strip_prefix(&src)
            .expect("under src")
            .to_string_lossy()
            .replace('\\', "/");
        let chapter = rel
            .strip_prefix("techniques/")
            .and_then(|r| r.split_once('/'))
            .map(|(c, _)| c)
            .filter(|c| c.starts_with("ch"));
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if rel.starts_with("vk/") || rel == "technique.rs" {
                assert!(
                    !code.contains("techniques"),
                    "{rel}:{}: the Vulkan layer and the contract must not use the techniques",
                    n + 1
                );
            }
            if rel.starts_with("techniques/kit/") {
                assert!(
                    !code.contains("techniques::ch"),
                    "{rel}:{}: the kit must not use a chapter",
                    n + 1
                );
            }
            if let Some(own) = chapter {
                for other in ["ch0", "ch1", "ch2"] {
                    for (i, _) in code.match_indices(&format!("techniques::{other}")) {
                        let named = &code[i + "techniques::".len()..];
                        assert!(
                            named.starts_with(own),
                            "{rel}:{}: chapter {own} imports another chapter",
                            n + 1
                        );
                    }
                    assert!(
                        !code.contains(&format!("super::super::{other}")),
                        "{rel}:{}: chapter {own} imports another chapter",
                        n + 1
                    );
                }
            }
        }
    }
}
