//! The deployment files under `deploy/` are checked, not just shipped: every Kubernetes
//! document against the API types generated from Kubernetes' OpenAPI schema (k8s-openapi; an
//! unknown or misspelt field, a wrong type or a missing required field fails), the Indexed Job
//! against what `ashlar batch` needs of it, the Slurm script's array against the plan, and the
//! Containerfile's sources and paths against the tree.

use std::path::{Path, PathBuf};
use std::process::Command;

use k8s_openapi::api::batch::v1::Job;
use k8s_openapi::api::core::v1::PersistentVolumeClaim;
use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(repo().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Every document of a YAML stream, as JSON values (comments and `---` separators dropped).
fn documents(text: &str) -> Vec<Value> {
    serde_yaml::Deserializer::from_str(text)
        .map(|d| serde::Deserialize::deserialize(d).expect("YAML parses"))
        .filter(|v: &Value| !v.is_null())
        .collect()
}

/// The first place two JSON trees differ, as a path.
fn difference(a: &Value, b: &Value, path: &str) -> Option<String> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for k in x.keys().chain(y.keys()) {
                let p = format!("{path}.{k}");
                match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => {
                        if let Some(d) = difference(u, v, &p) {
                            return Some(d);
                        }
                    }
                    (Some(_), None) => return Some(format!("{p} is not in the schema")),
                    (None, Some(_)) => return Some(format!("{p} appears only after parsing")),
                    (None, None) => {}
                }
            }
            None
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (u, v))| difference(u, v, &format!("{path}[{i}]"))),
        _ if a == b => None,
        _ => Some(format!("{path}: {a} became {b}")),
    }
}

/// A document against its Kubernetes type: it must deserialize (types, required fields) and
/// serialize back to the same tree (k8s-openapi drops fields it does not know, so a typo
/// shows up as a difference).
fn validate(doc: &Value) -> Result<(), String> {
    fn round<T: serde::de::DeserializeOwned + serde::Serialize>(doc: &Value) -> Result<(), String> {
        let typed: T = serde_json::from_value(doc.clone()).map_err(|e| e.to_string())?;
        let back = serde_json::to_value(&typed).map_err(|e| e.to_string())?;
        difference(doc, &back, "").map_or(Ok(()), Err)
    }
    let api = doc["apiVersion"].as_str().unwrap_or("");
    match (api, doc["kind"].as_str().unwrap_or("")) {
        ("batch/v1", "Job") => round::<Job>(doc),
        ("v1", "PersistentVolumeClaim") => round::<PersistentVolumeClaim>(doc),
        (a, k) => Err(format!("no schema here for {a} {k}")),
    }
}

fn kind<'a>(docs: &'a [Value], kind: &str) -> &'a Value {
    docs.iter()
        .find(|d| d["kind"] == kind)
        .unwrap_or_else(|| panic!("no {kind} document"))
}

/// The value after `flag` in an argument list.
fn arg<'a>(args: &'a [Value], flag: &str) -> &'a str {
    let i = args
        .iter()
        .position(|a| a == flag)
        .unwrap_or_else(|| panic!("no {flag} in {args:?}"));
    args[i + 1].as_str().unwrap()
}

/// The directory the Containerfile copies the manifests into, and the pattern it copies.
fn image_manifests() -> (String, String) {
    let c = read("deploy/Containerfile");
    let line = c
        .lines()
        .find(|l| l.starts_with("COPY deploy/") && l.contains(".toml"))
        .expect("the Containerfile copies the manifests");
    let parts: Vec<&str> = line.split_whitespace().collect();
    (
        parts[2].trim_end_matches('/').to_string(),
        parts[1].to_string(),
    )
}

/// An image path of a manifest (`/manifests/x.toml`) as the file in the tree it comes from.
fn manifest_in_tree(image_path: &str) -> PathBuf {
    let (dir, pattern) = image_manifests();
    let name = image_path
        .strip_prefix(&format!("{dir}/"))
        .unwrap_or_else(|| panic!("{image_path} is not under the image's {dir}"));
    let src = Path::new(&pattern).parent().unwrap().join(name);
    assert!(
        pattern.ends_with("*.toml") && name.ends_with(".toml"),
        "{pattern} copies {name}"
    );
    let path = repo().join(&src);
    assert!(path.exists(), "{} is not in the tree", src.display());
    path
}

fn plans(manifest: &Path, shards: &str) {
    let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args([
            "batch",
            "plan",
            manifest.to_str().unwrap(),
            "--shards",
            shards,
        ])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "batch plan {} --shards {shards}: {}",
        manifest.display(),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn kubernetes_documents_match_the_api_schema() {
    for file in ["deploy/k8s/indexed-job.yaml", "deploy/k8s/merge-job.yaml"] {
        let docs = documents(&read(file));
        assert!(!docs.is_empty(), "{file} has no documents");
        for d in &docs {
            if let Err(e) = validate(d) {
                panic!("{file}: {} {}: {e}", d["kind"], d["metadata"]["name"]);
            }
        }
    }
}

/// The validation above can fail: a misspelt field, a quantity given as a number, a missing
/// required field and an unknown kind are each caught.
#[test]
fn the_schema_check_catches_broken_documents() {
    let docs = documents(&read("deploy/k8s/indexed-job.yaml"));
    let job = kind(&docs, "Job").clone();
    let mut typo = job.clone();
    typo["spec"]["completionsMode"] = "Indexed".into();
    let mut number = job.clone();
    number["spec"]["template"]["spec"]["containers"][0]["resources"]["limits"]["nvidia.com/gpu"] =
        1.into();
    let mut nameless = job.clone();
    nameless["spec"]["template"]["spec"]["containers"][0]
        .as_object_mut()
        .unwrap()
        .remove("name");
    let mut alien = job.clone();
    alien["kind"] = "Jobb".into();
    for (what, d) in [
        ("typo", typo),
        ("number", number),
        ("nameless", nameless),
        ("alien", alien),
    ] {
        assert!(validate(&d).is_err(), "{what} passed the schema check");
    }
    // The GPU variant the file's comment offers, written as it says, passes.
    let mut gpu = job;
    gpu["spec"]["template"]["spec"]["containers"][0]["resources"]["limits"]["nvidia.com/gpu"] =
        "1".into();
    validate(&gpu).unwrap();
}

/// What `ashlar batch` needs of the Indexed Job: indexed completions equal to `--shards`, a
/// retry per index, the claim it mounts defined and shared, `--out` on that mount, and a
/// manifest the image carries and that plans.
#[test]
fn the_indexed_job_runs_the_batch_it_names() {
    let docs = documents(&read("deploy/k8s/indexed-job.yaml"));
    let job = kind(&docs, "Job");
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"], "Indexed");
    assert!(spec["backoffLimitPerIndex"].as_i64().unwrap() >= 1);
    let pod = &spec["template"]["spec"];
    assert_eq!(
        pod["restartPolicy"], "Never",
        "backoffLimitPerIndex needs Never"
    );
    let c = &pod["containers"][0];
    let args = c["args"].as_array().unwrap();
    assert_eq!(&args[..2], &["batch", "run"]);
    let shards = arg(args, "--shards");
    assert_eq!(
        spec["completions"].to_string(),
        shards,
        "completions = --shards"
    );
    let out = arg(args, "--out");
    let mount = c["volumeMounts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["mountPath"] == out)
        .unwrap_or_else(|| panic!("--out {out} is not a mount"));
    let volume = pod["volumes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["name"] == mount["name"])
        .expect("the mount's volume");
    let claim = &volume["persistentVolumeClaim"]["claimName"];
    let pvc = kind(&docs, "PersistentVolumeClaim");
    assert_eq!(&pvc["metadata"]["name"], claim);
    assert!(
        pvc["spec"]["accessModes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|m| m == "ReadWriteMany"),
        "shards on several nodes share the claim"
    );
    plans(&manifest_in_tree(args[2].as_str().unwrap()), shards);

    let merge = documents(&read("deploy/k8s/merge-job.yaml"));
    let m = &kind(&merge, "Job")["spec"]["template"]["spec"];
    let margs = m["containers"][0]["args"].as_array().unwrap();
    assert_eq!(margs.as_slice(), &["batch", "merge", out]);
    assert_eq!(
        m["volumes"][0]["persistentVolumeClaim"]["claimName"],
        *claim
    );
    assert_eq!(m["containers"][0]["image"], c["image"]);
}

/// The Slurm script: valid bash, an array from 0 whose size plans, `--requeue` for
/// preemption, and a manifest that exists.
#[test]
fn the_slurm_array_runs_the_batch_it_names() {
    let path = repo().join("deploy/slurm/array.sbatch");
    let syntax = Command::new("bash").arg("-n").arg(&path).output().unwrap();
    assert!(
        syntax.status.success(),
        "{}",
        String::from_utf8_lossy(&syntax.stderr)
    );
    let text = read("deploy/slurm/array.sbatch");
    let directive = |name: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("#SBATCH --{name}")))
            .map(|v| v.trim_start_matches('=').to_string())
    };
    let array = directive("array").expect("--array");
    let (lo, hi) = array.split_once('-').expect("an array range");
    let count = hi.parse::<u32>().unwrap() - lo.parse::<u32>().unwrap() + 1;
    assert!(directive("requeue").is_some());
    let exec = text
        .lines()
        .find(|l| l.starts_with("exec ashlar batch run "))
        .expect("the exec line");
    let manifest = exec.split_whitespace().nth(4).unwrap();
    let manifest = repo().join(manifest);
    assert!(manifest.exists(), "{}", manifest.display());
    plans(&manifest, &count.to_string());
}

/// The Containerfile (not built here: no container daemon): every COPY source exists in the
/// tree, the entry point is the binary it builds, and the default command plans.
#[test]
fn the_containerfile_copies_what_exists() {
    let c = read("deploy/Containerfile");
    for line in c
        .lines()
        .filter(|l| l.starts_with("COPY ") && !l.contains("--from"))
    {
        let src = line.split_whitespace().nth(1).unwrap();
        if src == "." {
            continue;
        }
        let (dir, pattern) = src.rsplit_once('/').unwrap_or((".", src));
        let suffix = pattern.trim_start_matches('*');
        let any = std::fs::read_dir(repo().join(dir))
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| e.file_name().to_string_lossy().ends_with(suffix));
        assert!(any, "{line}: nothing to copy");
    }
    assert!(c.contains("cargo build --release -p tools"));
    assert!(c.contains("COPY --from=build /src/target/release/ashlar /usr/local/bin/ashlar"));
    assert!(c.contains("ENTRYPOINT [\"ashlar\"]"));
    let cmd = c
        .lines()
        .find_map(|l| l.strip_prefix("CMD "))
        .expect("a default command");
    let cmd: Vec<String> = serde_json::from_str(cmd).unwrap();
    assert_eq!(&cmd[..2], &["batch", "plan"]);
    plans(&manifest_in_tree(&cmd[2]), "1");
}
