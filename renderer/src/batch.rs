//! Batch capture and benchmark sweeps (`ashlar batch`): a TOML manifest expanded into a
//! deterministic job list, split into shards that run anywhere (a Kubernetes Indexed Job, a
//! Slurm array, n processes on one machine), each shard writing only its own outputs, and a
//! merge that checks every job of the plan is there exactly once.
//!
//! **Manifest.** A list of `[[job]]` tables:
//!
//! ```toml
//! [[job]]
//! kind = "capture"              # capture (default) or bench
//! techniques = ["torus-lit"]    # or technique = "torus-lit"
//! sizes = ["64x64", "96x64"]    # default ["256x256"]
//! time = 0.0                    # capture: the first frame's time, s
//! frames = 3                    # capture: frames (a sequence, 1/fps apart); bench: timed frames
//! fps = 60.0                    # capture
//! warmup = 2                    # bench: untimed frames first
//! repeat = 3                    # bench: runs (their medians summarised, as `bench --repeat`)
//! format = "png"                # capture: png or exr
//! [job.params]                  # each a value or a list of values: the cartesian product
//! ka = [0.1, 0.3]
//! ```
//!
//! **Expansion** (documented because shards rely on it): the tables in file order; in a table
//! its techniques in the order listed, then its sizes in the order listed, then every
//! combination of its parameters — keys in byte order of their names, the last key varying
//! fastest, each key's values in the order listed. A job's id is
//! `<technique>-<W>x<H>-<8 hex>`, the hex the start of the SHA-256 of its canonical description
//! (kind, technique, size, times, frames, format and the sorted parameters), so it does not
//! change when other jobs are added or moved; the same job twice is an error. A job's cost is
//! its pixels times its frames (bench: timed plus warm-up, times its runs); shards are balanced by it: jobs by
//! cost, largest first (ties by id), each to the shard with the least cost so far (ties: the
//! lowest shard).
//!
//! **Outputs** under the run's directory: `plan.json` (the expanded plan, identical from every
//! shard), `<id>/` per job (its frames as `capture` names them, or `bench.json`),
//! `jobs/<id>.json` per finished job (its files with SHA-256 and size; written last, atomically,
//! so a job without one did not finish) and `shard-<i>.json` per shard (what it ran or skipped,
//! timings, the device). A rerun skips every job whose record exists and whose files still
//! match their checksums, so a preempted shard resumes. `merge` writes `batch.json` (every
//! job and its files with their checksums — a bench's measurements by path only — without
//! shard numbers: the same bytes however the work was sharded) and `bench.json` (the bench
//! jobs' results in plan order) and `index.html`, a contact sheet of every job.
use crate::bench::{bench, BenchOptions, BenchReport};
use crate::capture::{self, CaptureOptions, Output};
use crate::error::{Error, Result};
use crate::files::write_bytes_atomic;
use crate::technique::Params;
use crate::techniques::find;
use crate::vk::{vk, Context, FileFormat};
use serde_json::{json, Value};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Bounds on a manifest: every input has one.
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;
pub const MAX_JOBS: usize = 100_000;
pub const MAX_SHARDS: u32 = 10_000;
pub const MAX_FRAMES_PER_JOB: u32 = 100_000;
pub const MAX_SIDE: u32 = 16_384;
pub const MAX_REPEAT: u32 = 100;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Capture,
    Bench,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Capture => "capture",
            Kind::Bench => "bench",
        }
    }
}

/// One expanded job.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub id: String,
    pub kind: Kind,
    pub technique: &'static str,
    pub width: u32,
    pub height: u32,
    pub time: f32,
    pub frames: u32,
    pub fps: f32,
    pub warmup: u32,
    /// Bench runs (1 for a capture).
    pub repeat: u32,
    pub format: FileFormat,
    /// Sorted by key.
    pub params: Vec<(String, String)>,
    /// Pixels × frames.
    pub cost: u64,
    /// The shard it runs on.
    pub shard: u32,
}

impl Job {
    fn canonical(&self) -> String {
        let params: Vec<String> = self
            .params
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!(
            "kind={};technique={};size={}x{};time={};frames={};fps={};warmup={};repeat={};format={};params={}",
            self.kind.name(),
            self.technique,
            self.width,
            self.height,
            self.time,
            self.frames,
            self.fps,
            self.warmup,
            self.repeat,
            self.format.extension(),
            params.join(",")
        )
    }

    fn json(&self) -> Value {
        json!({
            "id": self.id, "kind": self.kind.name(), "technique": self.technique,
            "width": self.width, "height": self.height, "time": self.time, "frames": self.frames,
            "fps": self.fps, "warmup": self.warmup, "repeat": self.repeat, "format": self.format.extension(),
            "params": self.params.iter().map(|(k, v)| json!([k, v])).collect::<Vec<_>>(),
            "cost": self.cost, "shard": self.shard,
        })
    }
}

/// The expanded manifest, split into `shards`.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub jobs: Vec<Job>,
    pub shards: u32,
    /// SHA-256 of the manifest's bytes.
    pub manifest_sha256: String,
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn sha256(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn bad(what: &str) -> Error {
    Error::Parameter(format!("manifest: {what}"))
}

/// A TOML value as the text `--set` would take.
fn value_text(v: &toml::Value) -> Result<String> {
    Ok(match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        other => {
            return Err(bad(&format!(
                "a parameter value must be a string, number or boolean, not {other}"
            )))
        }
    })
}

fn list<'a>(t: &'a toml::Table, key: &str) -> Option<Vec<&'a toml::Value>> {
    match t.get(key)? {
        toml::Value::Array(a) => Some(a.iter().collect()),
        v => Some(vec![v]),
    }
}

fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| bad(&format!("size '{s}': expected WIDTHxHEIGHT")))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|n| (1..=MAX_SIDE).contains(n))
    };
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(bad(&format!(
            "size '{s}': width and height must be 1..={MAX_SIDE}"
        ))),
    }
}

fn number(t: &toml::Table, key: &str, default: f64, i: usize) -> Result<f64> {
    match t.get(key) {
        None => Ok(default),
        Some(toml::Value::Integer(n)) => Ok(*n as f64),
        Some(toml::Value::Float(f)) if f.is_finite() => Ok(*f),
        Some(v) => Err(bad(&format!(
            "job {}: {key} = {v}: expected a number",
            i + 1
        ))),
    }
}

fn count(t: &toml::Table, key: &str, default: u32, max: u32, i: usize) -> Result<u32> {
    match t.get(key) {
        None => Ok(default),
        Some(toml::Value::Integer(n)) if (0..=i64::from(max)).contains(n) => Ok(*n as u32),
        Some(v) => Err(bad(&format!(
            "job {}: {key} = {v}: expected 0..={max}",
            i + 1
        ))),
    }
}

/// Parses and expands a manifest (no device work), balanced over `shards`.
pub fn plan(text: &str, shards: u32) -> Result<Plan> {
    if !(1..=MAX_SHARDS).contains(&shards) {
        return Err(Error::Parameter(format!(
            "shards {shards}: expected 1..={MAX_SHARDS}"
        )));
    }
    let doc: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| bad(e.message()))?;
    for key in doc.keys() {
        if key != "job" {
            return Err(bad(&format!(
                "unknown top-level key '{key}' (only [[job]] tables)"
            )));
        }
    }
    let tables = match doc.get("job") {
        Some(toml::Value::Array(a)) => a,
        _ => return Err(bad("no [[job]] tables")),
    };
    let known = [
        "kind",
        "technique",
        "techniques",
        "sizes",
        "time",
        "frames",
        "fps",
        "warmup",
        "repeat",
        "format",
        "params",
    ];
    let mut jobs: Vec<Job> = Vec::new();
    let mut seen = BTreeMap::new();
    for (i, t) in tables.iter().enumerate() {
        let t = t
            .as_table()
            .ok_or_else(|| bad(&format!("job {} is not a table", i + 1)))?;
        if let Some(k) = t.keys().find(|k| !known.contains(&k.as_str())) {
            return Err(bad(&format!("job {}: unknown key '{k}'", i + 1)));
        }
        let kind = match t.get("kind").and_then(|v| v.as_str()).unwrap_or("capture") {
            "capture" => Kind::Capture,
            "bench" => Kind::Bench,
            k => {
                return Err(bad(&format!(
                    "job {}: kind '{k}': expected capture or bench",
                    i + 1
                )))
            }
        };
        let names = list(t, "techniques")
            .or_else(|| list(t, "technique"))
            .ok_or_else(|| bad(&format!("job {}: no technique", i + 1)))?;
        let sizes: Vec<(u32, u32)> = match list(t, "sizes") {
            None => vec![(256, 256)],
            Some(v) => v
                .iter()
                .map(|s| {
                    s.as_str()
                        .ok_or_else(|| {
                            bad(&format!("job {}: sizes are strings like \"64x64\"", i + 1))
                        })
                        .and_then(parse_size)
                })
                .collect::<Result<_>>()?,
        };
        let time = number(t, "time", 0.0, i)? as f32;
        let fps = number(t, "fps", 60.0, i)? as f32;
        if !(fps > 0.0 && fps <= 1000.0) {
            return Err(bad(&format!(
                "job {}: fps {fps}: expected more than 0, at most 1000",
                i + 1
            )));
        }
        let frames = count(t, "frames", 1, MAX_FRAMES_PER_JOB, i)?.max(1);
        let warmup = count(
            t,
            "warmup",
            if kind == Kind::Bench { 2 } else { 0 },
            MAX_FRAMES_PER_JOB,
            i,
        )?;
        let repeat = count(t, "repeat", 1, MAX_REPEAT, i)?;
        if repeat == 0 || (kind == Kind::Capture && t.contains_key("repeat")) {
            return Err(bad(&format!(
                "job {}: repeat is a bench's number of runs, 1..={MAX_REPEAT}",
                i + 1
            )));
        }
        let format = match t.get("format").and_then(|v| v.as_str()).unwrap_or("png") {
            "png" => FileFormat::Png,
            "exr" => FileFormat::Exr,
            f => {
                return Err(bad(&format!(
                    "job {}: format '{f}': expected png or exr",
                    i + 1
                )))
            }
        };
        // Keys in byte order (toml's table is a BTreeMap), last key fastest.
        let grid: Vec<(String, Vec<String>)> = match t.get("params") {
            None => Vec::new(),
            Some(toml::Value::Table(p)) => p
                .iter()
                .map(|(k, v)| {
                    let vals = match v {
                        toml::Value::Array(a) if a.is_empty() => Err(bad(&format!(
                            "job {}: parameter '{k}' has no values",
                            i + 1
                        ))),
                        toml::Value::Array(a) => a.iter().map(value_text).collect(),
                        v => value_text(v).map(|s| vec![s]),
                    }?;
                    Ok((k.clone(), vals))
                })
                .collect::<Result<_>>()?,
            Some(_) => return Err(bad(&format!("job {}: params must be a table", i + 1))),
        };
        let combos = grid
            .iter()
            .try_fold(1usize, |n, (_, v)| n.checked_mul(v.len()));
        let per = combos
            .and_then(|c| c.checked_mul(sizes.len()))
            .and_then(|c| c.checked_mul(names.len()));
        if per.map_or(true, |n| jobs.len() + n > MAX_JOBS) {
            return Err(bad(&format!("more than {MAX_JOBS} jobs")));
        }
        for name in &names {
            let name = name
                .as_str()
                .ok_or_else(|| bad(&format!("job {}: technique names are strings", i + 1)))?;
            let info = find(name)?;
            for &(width, height) in &sizes {
                for c in 0..combos.unwrap_or(1) {
                    // Mixed radix, the last key fastest.
                    let mut rest = c;
                    let mut params = vec![(String::new(), String::new()); grid.len()];
                    for (slot, (k, vals)) in params.iter_mut().zip(&grid).rev() {
                        *slot = (k.clone(), vals[rest % vals.len()].clone());
                        rest /= vals.len();
                    }
                    Params::new(info, &params)?;
                    let frames_total = match kind {
                        Kind::Bench => (frames + warmup) * repeat,
                        Kind::Capture => frames,
                    };
                    let mut job = Job {
                        id: String::new(),
                        kind,
                        technique: info.name,
                        width,
                        height,
                        time,
                        frames,
                        fps,
                        warmup: if kind == Kind::Bench { warmup } else { 0 },
                        repeat,
                        format,
                        params,
                        cost: u64::from(width) * u64::from(height) * u64::from(frames_total),
                        shard: 0,
                    };
                    let h = sha256(job.canonical().as_bytes());
                    job.id = format!("{}-{width}x{height}-{}", info.name, &h[..8]);
                    if let Some(first) = seen.insert(h.clone(), i + 1) {
                        return Err(bad(&format!(
                            "job {} repeats a job of table {first} ({})",
                            i + 1,
                            job.id
                        )));
                    }
                    jobs.push(job);
                }
            }
        }
    }
    // Largest first (ties by id), each to the least-loaded shard (ties: the lowest).
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| {
        jobs[b]
            .cost
            .cmp(&jobs[a].cost)
            .then(jobs[a].id.cmp(&jobs[b].id))
    });
    let mut load = vec![0u64; shards as usize];
    for j in order {
        let (s, _) = load
            .iter()
            .enumerate()
            .min_by_key(|(s, l)| (**l, *s))
            .unwrap_or((0, &0));
        load[s] += jobs[j].cost;
        jobs[j].shard = s as u32;
    }
    Ok(Plan {
        jobs,
        shards,
        manifest_sha256: sha256(text.as_bytes()),
    })
}

/// Reads and plans a manifest file (bounded in size).
pub fn plan_file(path: &Path, shards: u32) -> Result<Plan> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if meta.len() > MAX_MANIFEST_BYTES {
        return Err(bad(&format!(
            "{}: {} bytes, more than {MAX_MANIFEST_BYTES}",
            path.display(),
            meta.len()
        )));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    plan(&text, shards)
}

impl Plan {
    pub fn json(&self) -> Value {
        json!({
            "schema": "ashlar-batch-plan", "version": 1,
            "manifest_sha256": self.manifest_sha256, "shards": self.shards,
            "jobs": self.jobs.iter().map(Job::json).collect::<Vec<_>>(),
        })
    }

    /// The plan as a table: id, kind, size, frames, cost, shard, parameters.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} job(s), {} shard(s) (manifest sha256 {})\n",
            self.jobs.len(),
            self.shards,
            &self.manifest_sha256[..16]
        );
        for j in &self.jobs {
            let p: Vec<String> = j.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
            out += &format!(
                "{:<40} {:<7} {:>9} frames {:>4} cost {:>10} shard {:>3}  {}\n",
                j.id,
                j.kind.name(),
                format!("{}x{}", j.width, j.height),
                j.frames,
                j.cost,
                j.shard,
                p.join(" ")
            );
        }
        let mut load = vec![0u64; self.shards as usize];
        for j in &self.jobs {
            load[j.shard as usize] += j.cost;
        }
        out += &format!("cost per shard: {load:?}\n");
        out
    }
}

/// `--shard i/n`, or the index and count the scheduler sets: `JOB_COMPLETION_INDEX` with
/// `--shards n` (a Kubernetes Indexed Job), `SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN`
/// of `SLURM_ARRAY_TASK_COUNT` (a Slurm array). None of them: the whole plan (0 of 1).
pub fn shard_from(
    shard: Option<&str>,
    shards: Option<u32>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<(u32, u32)> {
    let num = |what: &str, v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| Error::Parameter(format!("{what} '{v}': not a shard number")))
    };
    let (i, n) = if let Some(s) = shard {
        let (i, n) = s.split_once('/').ok_or_else(|| {
            Error::Parameter(format!("--shard {s}: expected INDEX/COUNT, e.g. 0/4"))
        })?;
        (num("--shard", i)?, num("--shard", n)?)
    } else if let Some(i) = env("JOB_COMPLETION_INDEX") {
        let n = shards.ok_or_else(|| {
            Error::Parameter(
                "JOB_COMPLETION_INDEX is set: give the job's completions as --shards N".into(),
            )
        })?;
        (num("JOB_COMPLETION_INDEX", &i)?, n)
    } else if let Some(id) = env("SLURM_ARRAY_TASK_ID") {
        let n = match env("SLURM_ARRAY_TASK_COUNT") {
            Some(c) => num("SLURM_ARRAY_TASK_COUNT", &c)?,
            None => shards.ok_or_else(|| {
                Error::Parameter(
                    "SLURM_ARRAY_TASK_ID without SLURM_ARRAY_TASK_COUNT: give --shards N".into(),
                )
            })?,
        };
        let min = env("SLURM_ARRAY_TASK_MIN")
            .map(|m| num("SLURM_ARRAY_TASK_MIN", &m))
            .transpose()?
            .unwrap_or(0);
        let id = num("SLURM_ARRAY_TASK_ID", &id)?;
        (
            id.checked_sub(min).ok_or_else(|| {
                Error::Parameter(format!(
                    "SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}"
                ))
            })?,
            n,
        )
    } else {
        (0, shards.unwrap_or(1))
    };
    if n == 0 || n > MAX_SHARDS || i >= n {
        return Err(Error::Parameter(format!(
            "shard {i} of {n}: expected an index below a count of 1..={MAX_SHARDS}"
        )));
    }
    Ok((i, n))
}

/// A finished job's file: its path under the run's directory, SHA-256 and size.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileSum {
    pub path: String,
    pub sha256: String,
    pub bytes: u64,
}

fn sum_file(root: &Path, path: &Path) -> Result<FileSum> {
    let data = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let rel = path
        .strip_prefix(root)
        .unwrap_or(path)
        .to_string_lossy()
        .replace('\\', "/");
    Ok(FileSum {
        path: rel,
        sha256: sha256(&data),
        bytes: data.len() as u64,
    })
}

fn record_path(out: &Path, id: &str) -> PathBuf {
    out.join("jobs").join(format!("{id}.json"))
}

/// A job's record, if it exists and names its id.
fn read_record(out: &Path, id: &str) -> Option<(Value, Vec<FileSum>)> {
    let text = std::fs::read(record_path(out, id)).ok()?;
    let v: Value = serde_json::from_slice(&text).ok()?;
    if v["id"] != id {
        return None;
    }
    let files = v["files"]
        .as_array()?
        .iter()
        .map(|f| {
            Some(FileSum {
                path: f["path"].as_str()?.to_string(),
                sha256: f["sha256"].as_str()?.to_string(),
                bytes: f["bytes"].as_u64()?,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some((v, files))
}

/// Whether every file of a record is there with its checksum.
fn files_match(out: &Path, files: &[FileSum]) -> bool {
    !files.is_empty()
        && files.iter().all(|f| {
            sum_file(out, &out.join(&f.path))
                .is_ok_and(|g| g.sha256 == f.sha256 && g.bytes == f.bytes)
        })
}

/// A bench job's `bench.json`: the `ashlar bench --json` schema (`ashlar-bench` version 1)
/// with its one result, which also names the job, its parameters and the device.
fn bench_json(ctx: &Context, job: &Job, runs: &[BenchReport]) -> Value {
    let (driver, driver_info) = ctx.driver();
    let mut result = crate::bench::result_json(runs).unwrap_or(Value::Null);
    if let Some(o) = result.as_object_mut() {
        o.insert("job".into(), job.id.clone().into());
        o.insert("params".into(), params_json(&job.params));
        o.insert("device".into(), ctx.device_name().into());
        o.insert("driver".into(), driver.clone().into());
    }
    json!({
        "schema": crate::compare::SCHEMA, "version": crate::compare::SCHEMA_VERSION,
        "ashlar": env!("CARGO_PKG_VERSION"), "device": ctx.device_name(), "driver": driver,
        "driver_info": driver_info, "allocator": format!("{:?}", ctx.allocator_kind()),
        "width": job.width, "height": job.height, "frames": job.frames, "warmup": job.warmup,
        "repeat": job.repeat, "msaa": 1, "results": [result],
    })
}

fn params_json(params: &[(String, String)]) -> Value {
    Value::Object(
        params
            .iter()
            .map(|(k, v)| (k.clone(), Value::from(v.clone())))
            .collect(),
    )
}

/// What one shard did.
#[derive(Clone, Debug, Default)]
pub struct ShardReport {
    pub ran: Vec<String>,
    pub skipped: Vec<String>,
}

/// Runs shard `index` of `plan` into `out`: its jobs in plan order, skipping finished ones.
pub fn run(
    ctx: &Context,
    plan: &Plan,
    index: u32,
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> Result<ShardReport> {
    std::fs::create_dir_all(out.join("jobs")).map_err(|e| Error::io(out, e))?;
    let plan_json = serde_json::to_string_pretty(&plan.json()).unwrap_or_default() + "\n";
    let plan_path = out.join("plan.json");
    match std::fs::read(&plan_path) {
        // Another plan's outputs must not be mixed in.
        Ok(old) if old != plan_json.as_bytes() => {
            return Err(Error::Parameter(format!(
                "{}: the directory holds another plan's run (another manifest or shard count)",
                out.display()
            )))
        }
        Ok(_) => {}
        Err(_) => write_bytes_atomic(&plan_path, plan_json.as_bytes())?,
    }
    let t0 = Instant::now();
    let mut report = ShardReport::default();
    let mut timings = Vec::new();
    for job in plan.jobs.iter().filter(|j| j.shard == index) {
        if let Some(e) = capture::stop_error("batch") {
            return Err(e);
        }
        if let Some((_, files)) = read_record(out, &job.id) {
            if files_match(out, &files) {
                progress(&format!("{}: done before, skipped", job.id));
                report.skipped.push(job.id.clone());
                timings.push(json!({"id": job.id, "status": "skipped"}));
                continue;
            }
        }
        let dir = out.join(&job.id);
        // Whatever a killed run left of this job goes first.
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let started = Instant::now();
        let info = find(job.technique)?;
        let extent = vk::Extent2D {
            width: job.width,
            height: job.height,
        };
        let files: Vec<PathBuf> = match job.kind {
            Kind::Capture => {
                let opts = CaptureOptions {
                    extent,
                    time: job.time,
                    frames: job.frames,
                    fps: job.fps,
                    sets: job.params.clone(),
                    format: job.format,
                    output: Output::Dir(dir.clone()),
                    ..CaptureOptions::default()
                };
                let records = capture::capture(ctx, &[info], &opts, &mut |_, _, _| {})?;
                let mut files: Vec<PathBuf> = records.into_iter().flat_map(|r| r.files).collect();
                files.sort();
                files
            }
            Kind::Bench => {
                let params = Params::new(info, &job.params)?;
                let opts = BenchOptions {
                    extent,
                    frames: job.frames,
                    warmup: job.warmup,
                    ..BenchOptions::default()
                };
                let runs = (0..job.repeat)
                    .map(|_| bench(ctx, info, &params, &opts))
                    .collect::<Result<Vec<_>>>()?;
                let path = dir.join("bench.json");
                let text = serde_json::to_string_pretty(&bench_json(ctx, job, &runs))
                    .unwrap_or_default()
                    + "\n";
                write_bytes_atomic(&path, text.as_bytes())?;
                vec![path]
            }
        };
        ctx.check_validation_if_enabled()?;
        let sums = files
            .iter()
            .map(|f| sum_file(out, f))
            .collect::<Result<Vec<_>>>()?;
        let seconds = started.elapsed().as_secs_f64();
        let record = json!({
            "id": job.id, "shard": index, "seconds": seconds,
            "files": sums.iter().map(|f| json!({"path": f.path, "sha256": f.sha256, "bytes": f.bytes})).collect::<Vec<_>>(),
        });
        write_bytes_atomic(
            &record_path(out, &job.id),
            (serde_json::to_string_pretty(&record).unwrap_or_default() + "\n").as_bytes(),
        )?;
        progress(&format!(
            "{}: {} file(s) in {seconds:.2} s",
            job.id,
            sums.len()
        ));
        report.ran.push(job.id.clone());
        timings.push(json!({"id": job.id, "status": "ran", "seconds": seconds}));
    }
    let (driver, driver_info) = ctx.driver();
    let shard = json!({
        "schema": "ashlar-batch-shard", "version": 1, "shard": index, "shards": plan.shards,
        "manifest_sha256": plan.manifest_sha256, "device": ctx.device_name(),
        "driver": driver, "driver_info": driver_info, "seconds": t0.elapsed().as_secs_f64(),
        "jobs": timings,
    });
    write_bytes_atomic(
        &out.join(format!("shard-{index}.json")),
        (serde_json::to_string_pretty(&shard).unwrap_or_default() + "\n").as_bytes(),
    )?;
    Ok(report)
}

/// Checks that every job of the run's plan finished exactly once with its files intact, and
/// writes `batch.json` and `bench.json`: the number of jobs, or (`Ok(Err)`) what is missing or
/// damaged, every job named.
pub fn merge(out: &Path) -> Result<std::result::Result<usize, String>> {
    let plan_path = out.join("plan.json");
    let plan: Value =
        serde_json::from_slice(&std::fs::read(&plan_path).map_err(|e| Error::io(&plan_path, e))?)
            .map_err(|e| Error::Parameter(format!("{}: {e}", plan_path.display())))?;
    let jobs = plan["jobs"]
        .as_array()
        .ok_or_else(|| Error::Parameter(format!("{}: no jobs", plan_path.display())))?;
    let ids: Vec<&str> = jobs.iter().filter_map(|j| j["id"].as_str()).collect();
    let mut problems = Vec::new();
    // Records of jobs not in the plan: another run's leftovers.
    if let Ok(rd) = std::fs::read_dir(out.join("jobs")) {
        let mut extra: Vec<String> = rd
            .filter_map(|e| e.ok())
            .filter_map(|e| e.file_name().to_str().map(str::to_string))
            .filter_map(|n| n.strip_suffix(".json").map(str::to_string))
            .filter(|n| !ids.contains(&n.as_str()))
            .collect();
        extra.sort();
        for e in extra {
            problems.push(format!("{e}: a record of a job not in the plan"));
        }
    }
    let mut entries = Vec::new();
    let mut benches = Vec::new();
    let mut claimed: BTreeMap<String, String> = BTreeMap::new();
    for j in jobs {
        let id = j["id"].as_str().unwrap_or_default();
        let shard = &j["shard"];
        match read_record(out, id) {
            None => problems.push(format!("{id} (shard {shard}): missing")),
            Some((_, files)) if !files_match(out, &files) => problems.push(format!(
                "{id} (shard {shard}): its files do not match their checksums"
            )),
            Some((_, files)) => {
                for f in &files {
                    if let Some(other) = claimed.insert(f.path.clone(), id.to_string()) {
                        problems.push(format!("{}: claimed by {other} and {id}", f.path));
                    }
                    if j["kind"] == "bench" {
                        let p = out.join(&f.path);
                        if let Ok(v) =
                            std::fs::read(&p)
                                .map_err(|e| Error::io(&p, e))
                                .and_then(|b| {
                                    serde_json::from_slice::<Value>(&b)
                                        .map_err(|e| Error::Parameter(e.to_string()))
                                })
                        {
                            benches.extend(v["results"].as_array().cloned().unwrap_or_default());
                        }
                    }
                }
                // The same bytes however the work was sharded: no shard, and a bench's
                // measurements (which differ run to run) by path only.
                let mut job = j.clone();
                if let Some(o) = job.as_object_mut() {
                    o.remove("shard");
                }
                let listed: Vec<Value> = files
                    .iter()
                    .map(|f| {
                        if j["kind"] == "bench" {
                            json!({"path": f.path})
                        } else {
                            json!({"path": f.path, "sha256": f.sha256, "bytes": f.bytes})
                        }
                    })
                    .collect();
                entries.push(json!({"job": job, "files": listed}));
            }
        }
    }
    if !problems.is_empty() {
        return Ok(Err(format!(
            "merge {}: {} of {} jobs incomplete or damaged: {}",
            out.display(),
            problems.len(),
            ids.len(),
            problems.join("; ")
        )));
    }
    let batch = json!({
        "schema": "ashlar-batch", "version": 1,
        "manifest_sha256": plan["manifest_sha256"], "jobs": entries,
    });
    write_bytes_atomic(
        &out.join("batch.json"),
        (serde_json::to_string_pretty(&batch).unwrap_or_default() + "\n").as_bytes(),
    )?;
    write_bytes_atomic(&out.join("index.html"), contact_sheet(&entries).as_bytes())?;
    // One `ashlar-bench` file of every bench job (plan order), so `bench --compare` and
    // `capture --bench` read a sweep as they read `bench --json`; the device where all agree.
    let common = |key: &str| {
        let first = benches.first().map(|b| b[key].clone());
        first.filter(|f| benches.iter().all(|b| b[key] == *f))
    };
    let bench = json!({
        "schema": crate::compare::SCHEMA, "version": crate::compare::SCHEMA_VERSION,
        "ashlar": env!("CARGO_PKG_VERSION"), "batch": plan["manifest_sha256"],
        "device": common("device"), "driver": common("driver"), "results": benches,
    });
    write_bytes_atomic(
        &out.join("bench.json"),
        (serde_json::to_string_pretty(&bench).unwrap_or_default() + "\n").as_bytes(),
    )?;
    Ok(Ok(ids.len()))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `index.html`: every capture job's first frame with its id, technique, section, size and
/// parameters, in plan order (no timings: the same bytes however the work was sharded).
fn contact_sheet(entries: &[Value]) -> String {
    let mut html = String::from(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>ashlar batch</title>\n<style>\
body{font-family:sans-serif;background:#222;color:#eee}figure{display:inline-block;margin:8px;vertical-align:top;width:272px}\
img{width:256px;height:auto;border:1px solid #555;background:#000}figcaption{font-size:13px}.s{color:#9cf}.d{color:#aaa}\
</style></head><body>\n",
    );
    html += &format!("<h1>ashlar batch</h1>\n<p>{} job(s)</p>\n", entries.len());
    for e in entries {
        let j = &e["job"];
        let first = e["files"][0]["path"].as_str().unwrap_or_default();
        let name = j["technique"].as_str().unwrap_or_default();
        let section = find(name).map(|t| t.section).unwrap_or_default();
        let params: Vec<String> = j["params"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|p| {
                        format!(
                            "{}={}",
                            p[0].as_str().unwrap_or(""),
                            p[1].as_str().unwrap_or("")
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let shown = if first.ends_with(".png") {
            format!(
                "<img src=\"{}\" alt=\"{}\">",
                html_escape(first),
                html_escape(name)
            )
        } else {
            format!(
                "<a href=\"{}\">{}</a>",
                html_escape(first),
                html_escape(first)
            )
        };
        html += &format!(
            "<figure>{shown}<figcaption><b>{}</b> <span class=\"s\">\u{a7}{}</span><br>{} {}x{}, {} frame(s)<br><span class=\"d\">{} {}</span></figcaption></figure>\n",
            html_escape(name),
            html_escape(section),
            j["kind"].as_str().unwrap_or_default(),
            j["width"],
            j["height"],
            j["frames"],
            html_escape(j["id"].as_str().unwrap_or_default()),
            html_escape(&params.join(" ")),
        );
    }
    html + "</body></html>\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRID: &str = r#"
[[job]]
techniques = ["torus-lit", "torus-lit"]
sizes = ["32x32", "48x32"]
frames = 2
[job.params]
ka = [0.1, 0.3]
kd = [0.5, 0.7]
"#;

    #[test]
    fn expansion_is_the_documented_order() {
        let err = plan(GRID, 1).unwrap_err().to_string();
        // The technique listed twice makes the same jobs twice.
        assert!(err.contains("repeats a job"), "{err}");
        let p = plan(
            &GRID.replace(r#"["torus-lit", "torus-lit"]"#, r#"["torus-lit"]"#),
            1,
        )
        .unwrap();
        let got: Vec<(u32, u32, String, String)> = p
            .jobs
            .iter()
            .map(|j| {
                (
                    j.width,
                    j.height,
                    j.params[0].1.clone(),
                    j.params[1].1.clone(),
                )
            })
            .collect();
        let want: Vec<(u32, u32, String, String)> = [(32, 32), (48, 32)]
            .iter()
            .flat_map(|&(w, h)| {
                [
                    ("0.1", "0.5"),
                    ("0.1", "0.7"),
                    ("0.3", "0.5"),
                    ("0.3", "0.7"),
                ]
                .map(|(a, d)| (w, h, a.to_string(), d.to_string()))
            })
            .collect();
        assert_eq!(got, want);
        assert!(p
            .jobs
            .iter()
            .all(|j| j.params[0].0 == "ka" && j.params[1].0 == "kd"));
        assert_eq!(p.jobs[0].cost, 32 * 32 * 2);
    }

    #[test]
    fn ids_do_not_move_when_other_jobs_are_added() {
        let one = plan("[[job]]\ntechnique = \"torus\"\nsizes = [\"32x32\"]\n", 1).unwrap();
        let two = plan(
            "[[job]]\ntechnique = \"toon\"\n[[job]]\ntechnique = \"torus\"\nsizes = [\"32x32\"]\n",
            1,
        )
        .unwrap();
        assert_eq!(one.jobs[0].id, two.jobs[1].id);
        assert!(one.jobs[0].id.starts_with("torus-32x32-"));
        assert_ne!(two.jobs[0].id, two.jobs[1].id);
        // Another frame count is another job.
        let three = plan(
            "[[job]]\ntechnique = \"torus\"\nsizes = [\"32x32\"]\nframes = 2\n",
            1,
        )
        .unwrap();
        assert_ne!(one.jobs[0].id, three.jobs[0].id);
    }

    #[test]
    fn shards_are_balanced_by_cost_and_cover_every_job_once() {
        let text = r#"
[[job]]
technique = "torus"
sizes = ["16x16", "32x32", "64x64", "128x64", "96x96", "40x40", "256x16"]
frames = 3
[job.params]
r = [0.1, 0.2, 0.3]
"#;
        for n in [1u32, 2, 3, 7] {
            let p = plan(text, n).unwrap();
            assert_eq!(p.jobs.len(), 21);
            let mut load = vec![0u64; n as usize];
            for j in &p.jobs {
                assert!(j.shard < n);
                load[j.shard as usize] += j.cost;
            }
            let max_job = p.jobs.iter().map(|j| j.cost).max().unwrap();
            let (lo, hi) = (*load.iter().min().unwrap(), *load.iter().max().unwrap());
            // Greedy largest-first: no shard exceeds another by more than one job.
            assert!(hi - lo <= max_job, "{n}: {load:?}");
            // The same plan every time.
            assert_eq!(plan(text, n).unwrap(), p);
        }
    }

    #[test]
    fn a_bench_costs_its_warm_up_and_runs_and_only_a_bench_repeats() {
        let p = plan(
            "[[job]]\nkind = \"bench\"\ntechnique = \"torus\"\nsizes = [\"32x16\"]\nframes = 5\nwarmup = 1\nrepeat = 3\n",
            1,
        )
        .unwrap();
        assert_eq!(p.jobs[0].cost, 32 * 16 * (5 + 1) * 3);
        assert_eq!(p.jobs[0].repeat, 3);
        let once = plan(
            "[[job]]\nkind = \"bench\"\ntechnique = \"torus\"\nsizes = [\"32x16\"]\nframes = 5\nwarmup = 1\n",
            1,
        )
        .unwrap();
        assert_eq!(once.jobs[0].repeat, 1);
        assert_ne!(once.jobs[0].id, p.jobs[0].id, "runs are part of the job");
        for bad in [
            "[[job]]\ntechnique = \"torus\"\nrepeat = 2\n",
            "[[job]]\nkind = \"bench\"\ntechnique = \"torus\"\nrepeat = 0\n",
            "[[job]]\nkind = \"bench\"\ntechnique = \"torus\"\nrepeat = 101\n",
        ] {
            let e = plan(bad, 1).unwrap_err().to_string();
            assert!(e.contains("repeat"), "{bad}: {e}");
        }
    }

    #[test]
    fn bad_manifests_name_the_problem() {
        let cases = [
            ("", "no [[job]]"),
            ("[[job]]\n", "no technique"),
            ("[[job]]\ntechnique = \"nope\"\n", "nope"),
            ("[[job]]\ntechnique = \"torus\"\nsizes = [\"0x4\"]\n", "0x4"),
            (
                "[[job]]\ntechnique = \"torus\"\ncolour = 1\n",
                "unknown key 'colour'",
            ),
            (
                "[[job]]\ntechnique = \"torus\"\nkind = \"render\"\n",
                "kind 'render'",
            ),
            (
                "[[job]]\ntechnique = \"torus\"\n[job.params]\nr = [2.0]\n",
                "r",
            ),
            (
                "[[job]]\ntechnique = \"torus\"\n[job.params]\nr = []\n",
                "no values",
            ),
            ("title = 1\n", "unknown top-level key"),
            ("[[job]\n", "manifest"),
        ];
        for (text, want) in cases {
            let e = plan(text, 1).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        assert!(plan("[[job]]\ntechnique = \"torus\"\n", 0).is_err());
    }

    #[test]
    fn schedulers_name_the_shard() {
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(shard_from(Some("2/5"), None, env(&[])).unwrap(), (2, 5));
        assert_eq!(shard_from(None, None, env(&[])).unwrap(), (0, 1));
        assert_eq!(
            shard_from(None, Some(4), env(&[("JOB_COMPLETION_INDEX", "3")])).unwrap(),
            (3, 4)
        );
        assert!(shard_from(None, None, env(&[("JOB_COMPLETION_INDEX", "3")])).is_err());
        // sbatch --array=1-4: ids 1..4, min 1.
        let slurm: &[(&str, &str)] = &[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(shard_from(None, None, env(slurm)).unwrap(), (3, 4));
        for bad in ["5/5", "1/0", "x/2", "3"] {
            assert!(shard_from(Some(bad), None, env(&[])).is_err(), "{bad}");
        }
    }
}
