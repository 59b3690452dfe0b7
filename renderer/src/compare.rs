//! Run-against-run comparison of benchmarks (`ashlar bench --repeat N --compare base.json`).
//! A verdict needs repeated runs on both sides: each side is the list of its runs' median frame
//! times, and a technique is slower or faster only when the medians differ by more than the
//! threshold *and* by more than three times the noise (the larger median absolute deviation,
//! scaled to a standard deviation), so one noisy run never decides.
use crate::error::{Error, Result};
use std::path::Path;

/// The `schema` and `version` of ashlar's bench JSON (README, "Bench results").
pub const SCHEMA: &str = "ashlar-bench";
pub const SCHEMA_VERSION: u64 = 1;
/// Fewest runs a side needs for a verdict.
pub const MIN_RUNS: usize = 3;
/// Largest base file read.
pub const MAX_BASE_BYTES: u64 = 16 << 20;

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => (s[n / 2 - 1] + s[n / 2]) / 2.0,
    }
}

/// Median absolute deviation from the median.
pub fn mad(v: &[f64]) -> f64 {
    let m = median(v);
    median(&v.iter().map(|x| (x - m).abs()).collect::<Vec<_>>())
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Change {
    Faster,
    Slower,
    Unchanged,
    /// Fewer than [`MIN_RUNS`] runs on a side: no verdict.
    TooFewRuns,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub base_ms: f64,
    pub current_ms: f64,
    /// (current - base) / base, percent.
    pub delta_pct: f64,
    /// Three scaled MADs, ms: a difference below this is noise.
    pub noise_ms: f64,
    pub change: Change,
}

/// Compares two lists of per-run times (ms; lower is better).
pub fn compare(base: &[f64], current: &[f64], threshold_pct: f64) -> Verdict {
    let (b, c) = (median(base), median(current));
    // 1.4826 scales a MAD to a standard deviation for normal noise.
    let noise = 3.0 * 1.4826 * mad(base).max(mad(current));
    let delta = c - b;
    let delta_pct = if b > 0.0 { delta / b * 100.0 } else { 0.0 };
    let change = if base.len() < MIN_RUNS || current.len() < MIN_RUNS {
        Change::TooFewRuns
    } else if delta_pct.abs() <= threshold_pct || delta.abs() <= noise {
        Change::Unchanged
    } else if delta > 0.0 {
        Change::Slower
    } else {
        Change::Faster
    };
    Verdict {
        base_ms: b,
        current_ms: c,
        delta_pct,
        noise_ms: noise,
        change,
    }
}

/// One technique of a base file: its name and its runs' median GPU frame times (ms).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseEntry {
    pub name: String,
    pub runs_gpu_ms: Vec<f64>,
    pub width: u64,
    pub height: u64,
    /// The summaries the file gives (the contact sheet shows them); absent ones are `None`.
    pub gpu_median_ms: Option<f64>,
    pub gpu_p95_ms: Option<f64>,
    pub cpu_record_ms: Option<f64>,
    pub fps: Option<f64>,
    /// Each pass's median GPU time, ms.
    pub passes: Vec<(String, f64)>,
}

/// Reads a bench JSON written by `ashlar bench --json` (schema [`SCHEMA`] version
/// [`SCHEMA_VERSION`], at most [`MAX_BASE_BYTES`]).
pub fn read_base(path: &Path) -> Result<Vec<BaseEntry>> {
    read_bench_file(path, "--compare")
}

/// [`read_base`], naming `flag` in its errors.
pub fn read_bench_file(path: &Path, flag: &str) -> Result<Vec<BaseEntry>> {
    use std::io::Read;
    let bad = |m: String| Error::Parameter(format!("{flag} {}: {m}", path.display()));
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_BASE_BYTES + 1).read_to_string(&mut text))
        .map_err(|e| bad(e.to_string()))?;
    if text.len() as u64 > MAX_BASE_BYTES {
        return Err(bad(format!("larger than {MAX_BASE_BYTES} bytes")));
    }
    parse_base(&text).map_err(bad)
}

/// [`read_base`] of the text.
pub fn parse_base(text: &str) -> std::result::Result<Vec<BaseEntry>, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    if v["schema"] != SCHEMA {
        return Err(format!(
            "not an ashlar bench file (schema is not \"{SCHEMA}\")"
        ));
    }
    if v["version"].as_u64() != Some(SCHEMA_VERSION) {
        return Err(format!(
            "schema version {} (this ashlar reads {SCHEMA_VERSION})",
            v["version"]
        ));
    }
    let results = v["results"]
        .as_array()
        .ok_or_else(|| "no \"results\" list".to_string())?;
    results
        .iter()
        .map(|r| {
            let name = r["name"]
                .as_str()
                .ok_or_else(|| "a result without a name".to_string())?
                .to_string();
            let runs_gpu_ms = r["runs"]
                .as_array()
                .ok_or_else(|| format!("{name}: no \"runs\""))?
                .iter()
                .map(|run| {
                    run["gpu_ms"]
                        .as_f64()
                        .filter(|x| x.is_finite() && *x >= 0.0)
                        .ok_or_else(|| format!("{name}: a run without a gpu_ms number"))
                })
                .collect::<std::result::Result<Vec<f64>, String>>()?;
            let num = |v: &serde_json::Value| v.as_f64().filter(|x| x.is_finite() && *x >= 0.0);
            let passes = r["passes"]
                .as_array()
                .map(|ps| {
                    ps.iter()
                        .filter_map(|p| {
                            Some((
                                p["name"].as_str()?.to_string(),
                                num(&p["gpu_ms"]["median"])?,
                            ))
                        })
                        .collect()
                })
                .unwrap_or_default();
            Ok(BaseEntry {
                name,
                runs_gpu_ms,
                width: r["width"].as_u64().unwrap_or(0),
                height: r["height"].as_u64().unwrap_or(0),
                gpu_median_ms: num(&r["gpu_ms"]["median"]),
                gpu_p95_ms: num(&r["gpu_ms"]["p95"]),
                cpu_record_ms: num(&r["cpu_record_ms"]["median"]),
                fps: num(&r["fps"]),
                passes,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_runs_are_unchanged_and_a_slower_one_is_flagged() {
        let base = [10.0, 10.2, 9.9, 10.1, 10.0];
        let v = compare(&base, &base, 5.0);
        assert_eq!(v.change, Change::Unchanged);
        assert_eq!(v.delta_pct, 0.0);
        let slower: Vec<f64> = base.iter().map(|x| x * 1.2).collect();
        assert_eq!(compare(&base, &slower, 5.0).change, Change::Slower);
        let faster: Vec<f64> = base.iter().map(|x| x * 0.8).collect();
        assert_eq!(compare(&base, &faster, 5.0).change, Change::Faster);
        // Beyond the threshold but within the noise: unchanged.
        let noisy = [10.0, 14.0, 6.0, 12.0, 8.0];
        let shifted: Vec<f64> = noisy.iter().map(|x| x + 1.0).collect();
        assert_eq!(compare(&noisy, &shifted, 5.0).change, Change::Unchanged);
        // One run is no verdict, however large the difference.
        assert_eq!(compare(&[10.0], &[30.0], 5.0).change, Change::TooFewRuns);
    }

    #[test]
    fn mad_of_known_values() {
        assert_eq!(mad(&[1.0, 2.0, 3.0, 4.0, 100.0]), 1.0);
        assert_eq!(mad(&[5.0, 5.0, 5.0]), 0.0);
    }

    #[test]
    fn base_files_are_checked() {
        let ok = r#"{"schema":"ashlar-bench","version":1,"results":[{"name":"torus","width":64,"height":64,"runs":[{"gpu_ms":1.5},{"gpu_ms":1.6}]}]}"#;
        let b = parse_base(ok).unwrap();
        assert_eq!(b[0].name, "torus");
        assert_eq!(b[0].runs_gpu_ms, [1.5, 1.6]);
        assert_eq!((b[0].gpu_median_ms, b[0].fps), (None, None));
        let full = ok.replace(
            r#""runs":"#,
            r#""gpu_ms":{"median":1.55,"p95":1.7},"cpu_record_ms":{"median":0.02},"fps":600.5,"passes":[{"name":"shade","gpu_ms":{"median":1.5}}],"runs":"#,
        );
        let f = &parse_base(&full).unwrap()[0];
        assert_eq!(
            (f.gpu_median_ms, f.gpu_p95_ms, f.cpu_record_ms, f.fps),
            (Some(1.55), Some(1.7), Some(0.02), Some(600.5))
        );
        assert_eq!(f.passes, [("shade".to_string(), 1.5)]);
        assert!(parse_base("[]").unwrap_err().contains("schema"));
        assert!(parse_base(&ok.replace("\"version\":1", "\"version\":2"))
            .unwrap_err()
            .contains("version"));
        assert!(parse_base(&ok.replace("1.5", "-1"))
            .unwrap_err()
            .contains("gpu_ms"));
        assert!(parse_base("{").unwrap_err().contains("not JSON"));
    }
}
