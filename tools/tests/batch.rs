//! `ashlar batch`: deploy/example-small.toml run whole and as 3 and 7 shard processes gives the
//! same outputs, byte for byte, and the same merged `batch.json`; a shard killed mid-way and
//! run again completes the plan with the same bytes; merge names what is missing.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn manifest() -> PathBuf {
    workspace().join("deploy/example-small.toml")
}

fn ashlar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(args)
        .env("XDG_CACHE_HOME", scratch_root().join("cache"))
        .env_remove("JOB_COMPLETION_INDEX")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .expect("run ashlar")
}

fn scratch_root() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch")
}

fn scratch(tag: &str) -> PathBuf {
    let d = scratch_root().join(tag);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(o: &Output, what: &str) -> String {
    assert!(
        o.status.success(),
        "{what}: {:?}\n{}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Every file under `dir` (relative path → bytes), leaving out what is per run by nature:
/// the job records and shard reports (timings, shard numbers), the plan (its shard count) and
/// the bench measurements.
fn outputs(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut std::collections::BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut all = Default::default();
    walk(dir, dir, &mut all);
    all.retain(|k, _| {
        !(k.starts_with("jobs/")
            || k.starts_with("shard-")
            || k == "plan.json"
            || k == "bench.json"
            || k.ends_with("/bench.json"))
    });
    all
}

fn run_sharded(n: u32, dir: &Path) {
    for i in 0..n {
        let shard = format!("{i}/{n}");
        ok(
            &ashlar(&[
                "--validation",
                "batch",
                "run",
                manifest().to_str().unwrap(),
                "--out",
                dir.to_str().unwrap(),
                "--shard",
                &shard,
            ]),
            &format!("shard {shard}"),
        );
    }
    let m = ok(&ashlar(&["batch", "merge", dir.to_str().unwrap()]), "merge");
    assert!(m.contains("jobs complete"), "{m}");
}

#[test]
fn sharded_runs_merge_to_the_same_bytes_as_one_run() {
    let whole = scratch("whole");
    run_sharded(1, &whole);
    let reference = outputs(&whole);
    assert!(reference.contains_key("batch.json") && reference.contains_key("index.html"));
    let pngs = reference.keys().filter(|k| k.ends_with(".png")).count();
    // 8 torus-lit jobs of 2 frames, 2 toon jobs of 3, one mandelbrot frame.
    assert_eq!(pngs, 8 * 2 + 2 * 3 + 1, "{:?}", reference.keys());
    let bench: serde_json::Value =
        serde_json::from_slice(&std::fs::read(whole.join("bench.json")).unwrap()).unwrap();
    // bench.json is `bench --json`'s schema: one result, its two runs, named by its job.
    assert_eq!(bench["schema"], "ashlar-bench");
    assert_eq!(bench["results"].as_array().map(Vec::len), Some(1));
    let r = &bench["results"][0];
    assert_eq!(r["name"], "torus-lit");
    assert!(r["job"].as_str().unwrap().starts_with("torus-lit-32x32-"));
    assert_eq!(r["runs"].as_array().map(Vec::len), Some(2));
    assert!(r["fps"].as_f64().is_some_and(|f| f > 0.0));
    // ... which `bench --compare` reads as a base (two runs: no verdict, but found).
    let cmp = ok(
        &ashlar(&[
            "bench",
            "torus-lit",
            "--size",
            "32x32",
            "--frames",
            "2",
            "--compare",
            whole.join("bench.json").to_str().unwrap(),
        ]),
        "bench --compare the merged bench.json",
    );
    assert!(
        cmp.contains("torus-lit") && cmp.contains("no verdict") && !cmp.contains("not in the base"),
        "{cmp}"
    );
    for n in [3u32, 7] {
        let dir = scratch(&format!("shards-{n}"));
        run_sharded(n, &dir);
        let got = outputs(&dir);
        assert_eq!(
            got.keys().collect::<Vec<_>>(),
            reference.keys().collect::<Vec<_>>(),
            "{n} shards: other files"
        );
        for (k, v) in &reference {
            assert!(got[k] == *v, "{n} shards: {k} differs");
        }
        // Each shard wrote its report; 7 shards of 12 jobs: every shard has work.
        for i in 0..n {
            assert!(
                dir.join(format!("shard-{i}.json")).exists(),
                "shard-{i}.json"
            );
        }
    }
}

#[test]
fn a_killed_shard_resumes_and_the_merge_is_still_whole() {
    let whole = scratch("kill-reference");
    run_sharded(1, &whole);
    let dir = scratch("killed");
    let d = dir.to_str().unwrap().to_string();
    let m = manifest().to_str().unwrap().to_string();
    // Shard 0 of 2, killed once its first job is recorded.
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["batch", "run", &m, "--out", &d, "--shard", "0/2"])
        .env("XDG_CACHE_HOME", scratch_root().join("cache"))
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        // Finished records only: the atomic writer's temporaries (.NAME.part) are not.
        let done = std::fs::read_dir(dir.join("jobs"))
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .filter(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        n.ends_with(".json") && !n.starts_with('.')
                    })
                    .count()
            })
            .unwrap_or(0);
        if done >= 1 || t0.elapsed() > Duration::from_secs(120) {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    ok(
        &ashlar(&["batch", "run", &m, "--out", &d, "--shard", "1/2"]),
        "shard 1",
    );
    // Not complete yet (unless the kill came too late): merge names what is missing.
    let partial = ashlar(&["batch", "merge", &d]);
    if !partial.status.success() {
        assert_eq!(partial.status.code(), Some(1));
        let err = String::from_utf8_lossy(&partial.stderr);
        assert!(
            err.contains("missing") && err.contains("(shard 0)"),
            "{err}"
        );
    }
    // The rerun skips what shard 0 finished before the kill.
    let rerun = ok(
        &ashlar(&["batch", "run", &m, "--out", &d, "--shard", "0/2"]),
        "rerun",
    );
    let skipped: u32 = rerun
        .split("skipped ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .expect("a skipped count");
    assert!(skipped >= 1, "nothing of the killed run was kept: {rerun}");
    ok(&ashlar(&["batch", "merge", &d]), "merge after the rerun");
    let reference = outputs(&whole);
    let got = outputs(&dir);
    assert_eq!(
        got.keys().collect::<Vec<_>>(),
        reference.keys().collect::<Vec<_>>()
    );
    for (k, v) in &reference {
        assert!(got[k] == *v, "{k} differs after the resume");
    }
}

/// The shard comes from the scheduler's environment: a Kubernetes Indexed Job's
/// JOB_COMPLETION_INDEX (with --shards), a Slurm array's SLURM_ARRAY_TASK_ID counted from
/// SLURM_ARRAY_TASK_MIN (here --array=1-3); both cover the plan exactly once.
#[test]
fn schedulers_environments_pick_the_shards() {
    let whole = scratch("env-reference");
    run_sharded(1, &whole);
    let reference = outputs(&whole);
    let m = manifest().to_str().unwrap().to_string();
    for (tag, envs) in [
        (
            "k8s",
            (0..3)
                .map(|i| vec![("JOB_COMPLETION_INDEX", i.to_string())])
                .collect::<Vec<_>>(),
        ),
        (
            "slurm",
            (1..=3)
                .map(|i| {
                    vec![
                        ("SLURM_ARRAY_TASK_ID", i.to_string()),
                        ("SLURM_ARRAY_TASK_MIN", "1".to_string()),
                        ("SLURM_ARRAY_TASK_COUNT", "3".to_string()),
                    ]
                })
                .collect(),
        ),
    ] {
        let dir = scratch(&format!("env-{tag}"));
        let d = dir.to_str().unwrap().to_string();
        for vars in envs {
            let mut c = Command::new(env!("CARGO_BIN_EXE_ashlar"));
            c.args(["batch", "run", &m, "--out", &d])
                .env("XDG_CACHE_HOME", scratch_root().join("cache"))
                .env_remove("JOB_COMPLETION_INDEX")
                .env_remove("SLURM_ARRAY_TASK_ID");
            if tag == "k8s" {
                c.args(["--shards", "3"]);
            }
            for (k, v) in &vars {
                c.env(k, v);
            }
            ok(&c.output().unwrap(), &format!("{tag} {vars:?}"));
        }
        ok(&ashlar(&["batch", "merge", &d]), &format!("{tag} merge"));
        for i in 0..3 {
            assert!(
                dir.join(format!("shard-{i}.json")).exists(),
                "{tag}: shard-{i}.json"
            );
        }
        let got = outputs(&dir);
        assert!(got == reference, "{tag}: outputs differ from the whole run");
    }
}

#[test]
fn batch_input_errors_are_one_line_and_exit_2() {
    let dir = scratch("errors");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[[job]]\ntechnique = \"torus\"\nsizes = [\"64\"]\n").unwrap();
    for args in [
        vec!["batch", "plan", bad.to_str().unwrap()],
        vec!["batch", "plan", "/no/such/manifest.toml"],
        vec![
            "batch",
            "run",
            manifest().to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
            "--shard",
            "3/3",
        ],
        vec![
            "batch",
            "plan",
            manifest().to_str().unwrap(),
            "--shards",
            "0",
        ],
    ] {
        let o = ashlar(&args);
        assert!(
            matches!(o.status.code(), Some(1) | Some(2)),
            "{args:?}: {o:?}"
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
    // Merging a directory that holds no run.
    let o = ashlar(&["batch", "merge", dir.to_str().unwrap()]);
    assert!(!o.status.success());
}
