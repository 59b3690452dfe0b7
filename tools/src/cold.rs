//! `ashlar bench --cold`: first-frame time of a cold start (every cache empty) against a warm
//! one (every cache kept from an earlier run), each start in a fresh process so nothing of an
//! earlier start (the driver's in-memory caches, LLVM's state) is reused.
//!
//! The caches, and what each start does with them:
//! - ashlar's `VkPipelineCache` file (`$XDG_CACHE_HOME/ashlar/`): cold starts read and write
//!   none (`first-frame --no-cache-file`); warm starts read the one a priming start wrote.
//! - the driver's own disk cache of compiled shaders, which is where lavapipe's warm start comes
//!   from (its `VkPipelineCache` holds 32 bytes): Mesa drivers (lavapipe, RADV, ANV) read
//!   `MESA_SHADER_CACHE_DISABLE`/`MESA_SHADER_CACHE_DIR`, NVIDIA's `__GL_SHADER_DISK_CACHE`/
//!   `__GL_SHADER_DISK_CACHE_PATH`. Cold starts turn them off; warm starts point them at a
//!   private folder the priming start filled.
//!
//! Both kinds of start run with `XDG_CACHE_HOME` in a private folder, removed at the end, so the
//! user's own caches are neither read nor changed. The shaders' SPIR-V is built into the binary
//! (or compiled from `--shader-dir` by every start alike), so it is not a cache here.
use crate::Failure;
use renderer::bench::FirstFrame;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// A cold or a warm start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    Cold,
    Warm,
}

/// The environment a start of `kind` runs with, its caches under `dir`.
pub fn start_env(kind: Start, dir: &Path) -> Vec<(&'static str, OsString)> {
    let sub = |s: &str| dir.join(s).into_os_string();
    match kind {
        Start::Cold => vec![
            ("XDG_CACHE_HOME", sub("cold")),
            ("MESA_SHADER_CACHE_DISABLE", "true".into()),
            ("MESA_SHADER_CACHE_DIR", sub("cold/mesa")),
            ("__GL_SHADER_DISK_CACHE", "0".into()),
            ("__GL_SHADER_DISK_CACHE_PATH", sub("cold/nv")),
        ],
        Start::Warm => vec![
            ("XDG_CACHE_HOME", sub("warm")),
            ("MESA_SHADER_CACHE_DISABLE", "false".into()),
            ("MESA_SHADER_CACHE_DIR", sub("warm/mesa")),
            ("__GL_SHADER_DISK_CACHE", "1".into()),
            ("__GL_SHADER_DISK_CACHE_PATH", sub("warm/nv")),
            ("__GL_SHADER_DISK_CACHE_SKIP_CLEANUP", "1".into()),
        ],
    }
}

/// What `--cold` prints about the caches (also in its JSON).
pub const CACHES_NOTE: &str = "cold: no VkPipelineCache file, driver disk cache off \
(MESA_SHADER_CACHE_DISABLE=true, __GL_SHADER_DISK_CACHE=0); warm: both kept from a priming \
start; every start a fresh process with a private XDG_CACHE_HOME";

/// A private folder, removed when dropped (also when a start fails or a signal stops the run).
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// One technique's starts.
#[derive(Clone, Debug)]
pub struct ColdResult {
    pub name: &'static str,
    pub cold: Vec<FirstFrame>,
    pub warm: Vec<FirstFrame>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

impl ColdResult {
    /// Median of each part over the starts of one kind.
    pub fn median(&self, kind: Start) -> FirstFrame {
        let s = match kind {
            Start::Cold => &self.cold,
            Start::Warm => &self.warm,
        };
        FirstFrame {
            context_ms: median(s.iter().map(|f| f.context_ms).collect()),
            build_ms: median(s.iter().map(|f| f.build_ms).collect()),
            frame_ms: median(s.iter().map(|f| f.frame_ms).collect()),
        }
    }

    /// Median warm first-frame time over median cold.
    pub fn ratio(&self) -> f64 {
        self.ratio_of(FirstFrame::total_ms)
    }

    /// The same without the device's creation, which no cache shortens (on lavapipe it is the
    /// Vulkan loader and the driver's shared libraries being loaded): pipelines, set-up and
    /// the first frame, the part the caches are for.
    pub fn ratio_after_device(&self) -> f64 {
        self.ratio_of(|f| f.build_ms + f.frame_ms)
    }

    fn ratio_of(&self, part: impl Fn(&FirstFrame) -> f64) -> f64 {
        let cold = median(self.cold.iter().map(&part).collect());
        let warm = median(self.warm.iter().map(&part).collect());
        warm / cold.max(1e-9)
    }
}

/// Parses the one line `first-frame` prints.
pub fn parse_first_frame(line: &str) -> Option<FirstFrame> {
    let v: serde_json::Value = serde_json::from_str(line.trim()).ok()?;
    let f = |k: &str| v.get(k)?.as_f64().filter(|x| x.is_finite() && *x >= 0.0);
    Some(FirstFrame {
        context_ms: f("context_ms")?,
        build_ms: f("build_ms")?,
        frame_ms: f("frame_ms")?,
    })
}

/// The line `first-frame` prints.
pub fn first_frame_line(f: &FirstFrame) -> String {
    serde_json::json!({"context_ms": f.context_ms, "build_ms": f.build_ms, "frame_ms": f.frame_ms})
        .to_string()
}

fn start(exe: &Path, args: &[OsString], kind: Start, dir: &Path) -> Result<FirstFrame, Failure> {
    let mut cmd = Command::new(exe);
    cmd.arg("first-frame").args(args);
    if kind == Start::Cold {
        cmd.arg("--no-cache-file");
    }
    for (k, v) in start_env(kind, dir) {
        cmd.env(k, v);
    }
    let out = cmd
        .stdin(Stdio::null())
        .output()
        .map_err(|e| Failure::Runtime(format!("cannot start {}: {e}", exe.display())))?;
    if let Some(e) = renderer::capture::stop_error("bench --cold") {
        return Err(e.into());
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    match (
        out.status.success(),
        stdout.lines().last().and_then(parse_first_frame),
    ) {
        (true, Some(f)) => Ok(f),
        _ => {
            let stderr = String::from_utf8_lossy(&out.stderr);
            let why = stderr
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("no output");
            Err(Failure::Runtime(format!(
                "a {} start failed ({}): {why}",
                if kind == Start::Cold { "cold" } else { "warm" },
                out.status
            )))
        }
    }
}

/// Measures one technique: a priming warm start (not counted), then `pairs` cold and warm
/// starts, alternating, each in a fresh process of `exe` running `first-frame ARGS`.
pub fn measure(
    exe: &Path,
    name: &'static str,
    args: &[OsString],
    pairs: u32,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<ColdResult, Failure> {
    let dir =
        Scratch(std::env::temp_dir().join(format!("ashlar-cold-{}-{}", std::process::id(), name)));
    let _ = std::fs::remove_dir_all(&dir.0);
    std::fs::create_dir_all(&dir.0)
        .map_err(|e| Failure::Runtime(format!("cannot create {}: {e}", dir.0.display())))?;
    let total = 1 + 2 * u64::from(pairs);
    start(exe, args, Start::Warm, &dir.0)?;
    progress(1, total);
    let mut r = ColdResult {
        name,
        cold: Vec::new(),
        warm: Vec::new(),
    };
    for i in 0..u64::from(pairs) {
        r.cold.push(start(exe, args, Start::Cold, &dir.0)?);
        progress(2 + 2 * i, total);
        r.warm.push(start(exe, args, Start::Warm, &dir.0)?);
        progress(3 + 2 * i, total);
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_round_trips_and_bad_lines_are_refused() {
        let f = FirstFrame {
            context_ms: 1.5,
            build_ms: 20.0,
            frame_ms: 3.25,
        };
        assert_eq!(parse_first_frame(&first_frame_line(&f)), Some(f));
        for bad in [
            "",
            "{}",
            "not json",
            r#"{"context_ms":1,"build_ms":-2,"frame_ms":3}"#,
            r#"{"context_ms":"1","build_ms":2,"frame_ms":3}"#,
        ] {
            assert_eq!(parse_first_frame(bad), None, "{bad}");
        }
    }

    #[test]
    fn cold_starts_turn_every_disk_cache_off_and_warm_ones_keep_theirs_private() {
        let dir = Path::new("/tmp/x");
        let cold = start_env(Start::Cold, dir);
        let warm = start_env(Start::Warm, dir);
        let get = |e: &[(&str, OsString)], k: &str| {
            e.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string_lossy().into_owned())
        };
        assert_eq!(
            get(&cold, "MESA_SHADER_CACHE_DISABLE").as_deref(),
            Some("true")
        );
        assert_eq!(get(&cold, "__GL_SHADER_DISK_CACHE").as_deref(), Some("0"));
        assert_eq!(
            get(&warm, "MESA_SHADER_CACHE_DISABLE").as_deref(),
            Some("false")
        );
        for e in [&cold, &warm] {
            for k in ["XDG_CACHE_HOME", "MESA_SHADER_CACHE_DIR"] {
                assert!(get(e, k).is_some_and(|v| v.starts_with("/tmp/x/")), "{k}");
            }
        }
        assert_ne!(get(&cold, "XDG_CACHE_HOME"), get(&warm, "XDG_CACHE_HOME"));
    }

    #[test]
    fn the_ratio_is_of_medians() {
        let ff = |t: f64| FirstFrame {
            context_ms: 0.0,
            build_ms: t,
            frame_ms: 0.0,
        };
        let r = ColdResult {
            name: "x",
            cold: vec![ff(100.0), ff(1000.0), ff(90.0)],
            warm: vec![ff(10.0), ff(30.0), ff(20.0)],
        };
        assert!((r.ratio() - 0.2).abs() < 1e-12);
        assert!((r.ratio_after_device() - 0.2).abs() < 1e-12);
        assert_eq!(r.median(Start::Cold).build_ms, 100.0);
    }
}
