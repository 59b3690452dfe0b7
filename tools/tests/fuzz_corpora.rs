//! Replays every fuzz corpus (`fuzz/corpus/<target>/`, the seeds and what libFuzzer kept) and
//! every input a fuzzer ever crashed on (`fuzz/regressions/<target>/`) through the harnesses of
//! `tools::fuzz`, on stable Rust: a harness that panics on one fails this test, naming the file.
use std::path::PathBuf;
use tools::fuzz::{corpus_files, TARGETS};

fn fuzz_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fuzz")
}

#[test]
fn every_corpus_input_is_handled() {
    for &(name, harness) in TARGETS {
        let corpus = corpus_files(&fuzz_dir().join("corpus").join(name));
        assert!(
            corpus.len() >= 4,
            "fuzz/corpus/{name} has {} seeds; keep the cases the target was written for",
            corpus.len()
        );
        let regressions = corpus_files(&fuzz_dir().join("regressions").join(name));
        for file in corpus.iter().chain(&regressions) {
            let data = std::fs::read(file).unwrap();
            let outcome = std::panic::catch_unwind(|| harness(&data));
            assert!(
                outcome.is_ok(),
                "fuzz target {name} panicked on {}",
                file.display()
            );
        }
    }
}

/// The fuzz crate builds one binary a harness, each named like its corpus folder.
#[test]
fn every_harness_has_a_fuzz_target() {
    let manifest = std::fs::read_to_string(fuzz_dir().join("Cargo.toml")).unwrap();
    for &(name, _) in TARGETS {
        assert!(
            manifest.contains(&format!("name = \"{name}\"")),
            "fuzz/Cargo.toml has no [[bin]] {name}"
        );
        let src = std::fs::read_to_string(fuzz_dir().join(format!("fuzz_targets/{name}.rs")))
            .unwrap_or_default();
        assert!(
            src.contains(&format!("tools::fuzz::{name}(data)")),
            "fuzz_targets/{name}.rs does not call tools::fuzz::{name}"
        );
    }
}
