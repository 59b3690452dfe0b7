//! The `ashlar` command line: bad input gets one clear line and a non-zero exit; capture writes
//! complete files (and nothing half-written); `list`/`info` work.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn ashlar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(args)
        .env("XDG_CACHE_HOME", cache_dir())
        .output()
        .expect("run ashlar")
}

/// The cache folder every run shares: created, never emptied (scratch() would delete it under
/// the runs of tests going on in parallel).
fn cache_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join("cache");
    std::fs::create_dir_all(&d).expect("cache dir");
    d
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code and a one-line "error: ..." naming `needle`.
fn assert_error(o: &Output, code: i32, needle: &str) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {e}");
    let lines: Vec<&str> = e.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(lines.len(), 1, "expected one error line, got: {e}");
    assert!(lines[0].contains(needle), "'{needle}' not in: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

fn no_files_left(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .map(|r| r.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default()
}

#[test]
fn unknown_technique_suggests_the_nearest() {
    let o = ashlar(&["capture", "knot-texured", "--size", "8x8"]);
    assert_error(&o, 2, "did you mean knot-textured");
}

#[test]
fn bad_set_names_the_valid_parameters() {
    let d = scratch("badset");
    let out = d.to_str().unwrap();
    assert_error(
        &ashlar(&["capture", "torus", "--set", "colour=1", "--out", out]),
        2,
        "valid: mesh, frame, up, r, g, b",
    );
    assert_error(
        &ashlar(&["capture", "torus", "--set", "r=7", "--out", out]),
        2,
        "expected a number in 0..=1",
    );
    assert_error(
        &ashlar(&["capture", "torus", "--set", "r", "--out", out]),
        2,
        "expected key=value",
    );
    assert!(no_files_left(&d).is_empty());
}

#[test]
fn zero_and_huge_sizes_are_refused() {
    let d = scratch("size");
    let out = d.to_str().unwrap();
    assert_error(
        &ashlar(&["capture", "triangle", "--size", "0x64", "--out", out]),
        2,
        "at least 1",
    );
    assert_error(
        &ashlar(&["capture", "triangle", "--size", "64", "--out", out]),
        2,
        "WIDTHxHEIGHT",
    );
    assert_error(
        &ashlar(&["capture", "triangle", "--size", "100000x64", "--out", out]),
        2,
        "100000x64",
    );
    assert!(no_files_left(&d).is_empty(), "{:?}", no_files_left(&d));
}

#[test]
fn malformed_obj_and_missing_texture_are_clear_errors() {
    let d = scratch("inputs");
    let obj = d.join("broken.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nf 1 2 99\n").unwrap();
    let out = d.join("out");
    let o = ashlar(&[
        "capture",
        "torus",
        "--size",
        "32x32",
        "--set",
        &format!("mesh={}", obj.display()),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 1, "broken.obj");
    let o = ashlar(&[
        "capture",
        "knot-textured",
        "--size",
        "32x32",
        "--set",
        "texture=/nonexistent/stone.png",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 1, "/nonexistent/stone.png");
    assert!(no_files_left(&out).is_empty(), "{:?}", no_files_left(&out));
}

#[test]
fn capture_writes_png_exr_and_sequences_deterministically() {
    let d = scratch("capture");
    let a = d.join("a.png");
    let b = d.join("b.png");
    for p in [&a, &b] {
        let o = ashlar(&[
            "--validation",
            "capture",
            "torus-lit",
            "--size",
            "64x48",
            "--time",
            "0.3",
            "-o",
            p.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (ra, rb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(ra == rb, "two captures differ");
    let img = image::open(&a).unwrap();
    assert_eq!((img.width(), img.height()), (64, 48));
    let o = ashlar(&[
        "capture",
        "interpolation",
        "--size",
        "32x32",
        "--format",
        "exr",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let exr = image::open(d.join("interpolation.exr"))
        .unwrap()
        .to_rgba32f();
    assert!(
        exr.get_pixel(16, 16)[0] > 0.05,
        "EXR holds linear float color"
    );
    let seq = d.join("seq");
    let o = ashlar(&[
        "capture",
        "triangle",
        "--size",
        "16x16",
        "--frames",
        "3",
        "--fps",
        "30",
        "--out",
        seq.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut files: Vec<String> = no_files_left(&seq)
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "triangle-0001.png",
            "triangle-0002.png",
            "triangle-0003.png"
        ]
    );
    assert!(!no_files_left(&d)
        .iter()
        .any(|p| p.to_string_lossy().ends_with(".part")));
}

#[test]
fn capture_all_writes_the_contact_sheet() {
    let d = scratch("all");
    // Bench figures to show (a bench JSON as `bench --json` writes it, numbers made up).
    let bench = d.join("bench.json");
    std::fs::write(
        &bench,
        r#"{"schema":"ashlar-bench","version":1,"results":[{"name":"triangle","width":640,"height":480,
        "gpu_ms":{"median":1.234,"p95":2.5,"min":1.0},"cpu_record_ms":{"median":0.0625},"fps":321.5,
        "passes":[{"name":"draw","gpu_ms":{"median":1.125}}],"runs":[{"gpu_ms":1.234}]}]}"#,
    )
    .unwrap();
    let o = ashlar(&[
        "capture",
        "--all",
        "--size",
        "32x32",
        "--out",
        d.to_str().unwrap(),
        "--bench",
        bench.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(d.join("index.html")).unwrap();
    assert!(
        html.contains(
            "bench 640×480: GPU 1.234 ms (p95 2.500 ms) · CPU record 0.062 ms · 321.5 frames/s"
        ) && html.contains("passes: draw 1.125 ms"),
        "{html}"
    );
    assert_eq!(html.matches("bench 640×480").count(), 1, "{html}");
    // --bench needs the contact sheet, and a bad file is a usage error naming it.
    assert_error(
        &ashlar(&["capture", "triangle", "--bench", bench.to_str().unwrap()]),
        2,
        "--bench",
    );
    let not_bench = d.join("triangle.png");
    assert_error(
        &ashlar(&["capture", "--all", "--bench", not_bench.to_str().unwrap()]),
        2,
        "--bench",
    );
    for t in [
        "triangle",
        "interpolation",
        "torus",
        "torus-lit",
        "knot-textured",
        "curves",
        "teapot",
        "subdivision",
        "skinning",
        "path-camera",
        "lighting",
        "brdf-grid",
        "ambient-cube",
        "ibl",
        "sh-lighting",
        "deferred",
    ] {
        assert!(d.join(format!("{t}.png")).is_file(), "{t}.png missing");
        assert!(
            html.contains(&format!("<b>{t}</b>")),
            "{t} not in the contact sheet"
        );
    }
    assert!(html.contains("§9.6") && html.contains("32×32") && html.contains("ms/frame"));
    // Reports beside the images and in the sheet: the grid's legend, the SH coefficients.
    let legend = std::fs::read_to_string(d.join("brdf-grid.txt")).unwrap();
    assert!(
        legend.contains("oren-nayar") && legend.contains("roughness"),
        "{legend}"
    );
    assert!(
        html.contains("ashikhmin-shirley"),
        "legend not in the contact sheet"
    );
    let sh = std::fs::read_to_string(d.join("sh-lighting.txt")).unwrap();
    assert_eq!(
        sh.lines()
            .filter(|l| l.trim_start().starts_with("l="))
            .count(),
        9,
        "{sh}"
    );
    // A kernel's results as data beside the image: the same 9 coefficients, the GPU time of
    // each set-up pass.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("sh-lighting.json")).unwrap())
            .unwrap();
    assert_eq!(json["technique"], "sh-lighting");
    let rgb = json["results"]["sh_rgb"].as_array().unwrap();
    assert_eq!(rgb.len(), 9);
    assert!(rgb[0][2].as_f64().unwrap() > 0.0, "{json}");
    let passes = json["results"]["passes"].as_array().unwrap();
    assert!(
        passes
            .iter()
            .any(|p| p["name"] == "env.sh-project"
                && p["gpu_ms"].as_f64().is_some_and(|ms| ms > 0.0)),
        "{json}"
    );
}

#[test]
fn lighting_model_parameters_are_checked() {
    let d = scratch("lighting");
    let out = d.join("l.png");
    let o = ashlar(&[
        "capture",
        "lighting",
        "--set",
        "model=minnaert",
        "--set",
        "roughness=50",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "roughness");
    let o = ashlar(&[
        "capture",
        "lighting",
        "--set",
        "model=glossy",
        "--size",
        "8x8",
    ]);
    assert_error(&o, 2, "cook-torrance");
    assert!(no_files_left(&d).is_empty());
    let o = ashlar(&[
        "capture",
        "lighting",
        "--set",
        "model=ward-anisotropic",
        "--set",
        "kt=5",
        "--size",
        "32x32",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.is_file());
}

#[test]
fn list_and_info_report() {
    let o = ashlar(&["list", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"knot-textured") && names.contains(&"triangle"));
    let o = ashlar(&["info", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let devs = v["devices"].as_array().unwrap();
    assert_eq!(devs.iter().filter(|d| d["selected"] == true).count(), 1);
    assert_error(
        &ashlar(&["info", "--device", "no-such-gpu"]),
        2,
        "no-such-gpu",
    );
}

/// `bench --soak` samples the resident set six times through the timed frames, prints each
/// technique's row and writes the samples to the JSON; a limit no run can meet (growth below
/// -100 % is impossible, so -100 fails every technique that has figures) is an error naming it.
#[test]
fn bench_soak_reports_resident_set_growth() {
    let d = scratch("soak");
    let j = d.join("s.json");
    let args = [
        "bench", "triangle", "torus", "--size", "16x16", "--frames", "60", "--warmup", "2",
        "--soak", "--json",
    ];
    let mut with_json: Vec<&str> = args.to_vec();
    with_json.push(j.to_str().unwrap());
    let o = ashlar(&with_json);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("soak: resident set (MiB) at timed frame 0, 30, 60"),
        "{out}"
    );
    for t in ["triangle", "torus"] {
        assert!(
            out.lines().any(|l| l.starts_with(t) && l.contains("KiB")),
            "no soak row for {t}: {out}"
        );
    }
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    let rss = v["results"][0]["rss"].as_array().unwrap();
    let frames: Vec<u64> = rss.iter().map(|s| s["frame"].as_u64().unwrap()).collect();
    assert_eq!(frames, [0, 10, 20, 30, 40, 50, 60]);
    assert!(rss.iter().all(|s| s["bytes"].as_u64().unwrap() > 1 << 20));

    let o = ashlar(&[
        "bench",
        "triangle",
        "--size",
        "16x16",
        "--frames",
        "12",
        "--soak",
        "--soak-limit",
        "-1",
    ]);
    assert_error(&o, 2, "--soak-limit -1");
    // Without --soak there are no samples.
    let o = ashlar(&[
        "bench",
        "triangle",
        "--size",
        "16x16",
        "--frames",
        "3",
        "--json",
        j.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    assert_eq!(v["results"][0]["rss"].as_array().map(Vec::len), Some(0));
}

#[test]
fn bench_reports_passes() {
    let d = scratch("bench");
    let j = d.join("b.json");
    let o = ashlar(&[
        "bench",
        "torus",
        "--size",
        "64x64",
        "--frames",
        "4",
        "--warmup",
        "1",
        "--json",
        j.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    let r = &v["results"][0];
    assert_eq!(r["name"], "torus");
    assert_eq!(r["passes"][0]["name"], "shade");
    assert!(r["fps"].as_f64().unwrap() > 0.0);
    // The torus mesh: 64·32 quads → 4096 triangles submitted.
    assert_eq!(r["passes"][0]["stats"]["input_assembly_primitives"], 4096);
}

#[test]
fn shader_dir_compiles_edited_glsl_at_run_time() {
    let d = scratch("shaders");
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shaders-glsl");
    let dst = d.join("glsl");
    for sub in ["ch09", "common"] {
        std::fs::create_dir_all(dst.join(sub)).unwrap();
        for e in std::fs::read_dir(src.join(sub)).unwrap() {
            let p = e.unwrap().path();
            std::fs::copy(&p, dst.join(sub).join(p.file_name().unwrap())).unwrap();
        }
    }
    let frag = dst.join("ch09/triangle.frag");
    let text = std::fs::read_to_string(&frag)
        .unwrap()
        .replace("vec4(1.0, 0.0, 0.0, 1.0)", "vec4(0.0, 1.0, 0.0, 1.0)");
    std::fs::write(&frag, text).unwrap();
    let out = d.join("t.png");
    let capture = |validation: bool| {
        let mut args = vec!["--shader-dir", dst.to_str().unwrap(), "capture", "triangle"];
        args.extend(["--size", "16x16", "-o", out.to_str().unwrap()]);
        if validation {
            args.insert(0, "--validation");
        }
        ashlar(&args)
    };
    let o = capture(true);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(
        img.get_pixel(8, 12).0,
        [0, 255, 0, 255],
        "the edited shader was not used"
    );
    // A GLSL error is reported with file:line.
    std::fs::write(&frag, "#version 450\nvoid main() {\n  nope = 1;\n}\n").unwrap();
    assert_error(&capture(false), 1, "ch09/triangle.frag:3");
    // Non-ASCII source is refused with file:line (it would break SPIR-V reflection).
    std::fs::write(
        &frag,
        "#version 450\nlayout(location = 0) out vec4 c;\n// caf\u{e9}\nvoid main() { c = vec4(1.0); }\n",
    )
    .unwrap();
    assert_error(&capture(false), 1, "ch09/triangle.frag:3: error: non-ASCII");
}

/// A capture the validation layer objected to is not left on disk: here the triangle's shader
/// uses 64-bit integers without the device feature (shaderInt64, never enabled;
/// VUID-VkShaderModuleCreateInfo-pCode-01091). The technique before it, validated clean,
/// keeps its file; the run exits 1.
#[test]
fn failed_validation_removes_that_techniques_files() {
    let d = scratch("validation-fails");
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shaders-glsl");
    let dst = d.join("glsl");
    for sub in ["ch01", "ch09", "common"] {
        std::fs::create_dir_all(dst.join(sub)).unwrap();
        for e in std::fs::read_dir(src.join(sub)).unwrap() {
            let p = e.unwrap().path();
            std::fs::copy(&p, dst.join(sub).join(p.file_name().unwrap())).unwrap();
        }
    }
    std::fs::write(
        dst.join("ch09/triangle.frag"),
        "#version 450\n#extension GL_ARB_gpu_shader_int64 : require\nlayout(location = 0) out vec4 c;\nvoid main() {\n  int64_t d = int64_t(gl_FragCoord.x);\n  c = vec4(float(d) * 0.0 + 1.0);\n}\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = ashlar(&[
        "--validation",
        "--shader-dir",
        dst.to_str().unwrap(),
        "capture",
        "torus",
        "triangle",
        "--size",
        "16x16",
        "--frames",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_error(
        &o,
        1,
        "1 validation message(s) in 'triangle'; its 2 file(s) were removed",
    );
    assert!(stderr(&o).contains("VUID-VkShaderModuleCreateInfo-pCode-01091"));
    let mut left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["torus-0001.png", "torus-0002.png"]);
}

#[test]
fn missing_loader_or_driver_names_the_debian_packages() {
    let d = scratch("noloader");
    let out = d.join("t.png");
    let run = |envs: &[(&str, &str)]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_ashlar"));
        c.args(["capture", "triangle", "--size", "8x8", "-o"])
            .arg(&out)
            .env("XDG_CACHE_HOME", cache_dir());
        for (k, v) in envs {
            c.env(k, v);
        }
        c.output().expect("run ashlar")
    };
    let o = run(&[("ASHLAR_VULKAN_LOADER", "/nonexistent/libvulkan.so.1")]);
    assert_error(&o, 1, "apt-get install libvulkan1 mesa-vulkan-drivers");
    // A loader without any driver (ICD) manifest: old and new loader variables.
    let o = run(&[
        ("VK_ICD_FILENAMES", "/nonexistent/icd.json"),
        ("VK_DRIVER_FILES", "/nonexistent/icd.json"),
    ]);
    assert_error(&o, 1, "apt-get install mesa-vulkan-drivers");
    assert!(
        no_files_left(&d).is_empty(),
        "files left: {:?}",
        no_files_left(&d)
    );
}

#[test]
fn readouts_agree_and_depth_is_written() {
    let d = scratch("readout");
    for r in ["copy", "in-place", "auto"] {
        let o = ashlar(&[
            "--validation",
            "capture",
            "knot-textured",
            "--size",
            "61x40",
            "--readout",
            r,
            "--depth",
            "-o",
            d.join(format!("{r}.png")).to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{r}: {}", stderr(&o));
    }
    let png = |n: &str| image::open(d.join(n)).unwrap().to_rgba8().into_raw();
    assert!(
        png("copy.png") == png("in-place.png"),
        "copy and in-place differ"
    );
    assert!(png("copy.png") == png("auto.png"), "copy and auto differ");
    let depth = image::open(d.join("copy-depth.exr")).unwrap().to_rgb32f();
    assert_eq!(depth.dimensions(), (61, 40));
    let (mut near, mut far) = (0, 0);
    for p in depth.pixels() {
        assert!(p.0[0] > 0.0 && p.0[0] <= 1.0, "depth {:?}", p.0);
        if p.0[0] < 1.0 {
            near += 1
        } else {
            far += 1
        }
    }
    assert!(
        near > 200 && far > 200,
        "knot {near} px, background {far} px"
    );
    assert_error(
        &ashlar(&[
            "capture",
            "triangle",
            "--readout",
            "mapped",
            "--size",
            "8x8",
        ]),
        2,
        "valid: auto, copy, in-place",
    );
    assert_error(
        &ashlar(&[
            "capture",
            "triangle",
            "--depth",
            "--size",
            "8x8",
            "--out",
            d.to_str().unwrap(),
        ]),
        2,
        "no depth buffer",
    );
}

#[test]
fn msaa_is_checked_and_applied() {
    let d = scratch("msaa");
    let out = d.join("t.png");
    let o = ashlar(&[
        "--msaa",
        "3",
        "capture",
        "triangle",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "--msaa 3");
    let o = ashlar(&[
        "--msaa",
        "4",
        "capture",
        "torus",
        "--depth",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 1, "--depth with --msaa");
    assert!(!out.exists(), "nothing is written for a refused run");
    let o = ashlar(&[
        "--msaa",
        "4",
        "capture",
        "triangle",
        "--size",
        "32x32",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).unwrap().to_rgba8();
    // Antialiased edges: some pixels are neither background nor the triangle's red.
    let partial = img.pixels().filter(|p| p[0] != 0 && p[0] != 255).count();
    assert!(partial > 10, "{partial} partly covered pixels");
    let o = ashlar(&["list"]);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("--msaa does not apply"),
        "list names the techniques --msaa does not apply to"
    );
}

#[test]
fn shader_dir_must_exist_and_includes_stay_inside_it() {
    let d = scratch("shader-dir");
    let out = d.join("t.png");
    let missing = d.join("no-such-dir");
    let o = ashlar(&[
        "--shader-dir",
        missing.to_str().unwrap(),
        "capture",
        "triangle",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "not a directory");
    // A copy of the shaders whose triangle.frag includes a file including itself: a clear
    // error naming the cycle, not a hang.
    let dir = d.join("shaders");
    std::fs::create_dir_all(dir.join("ch09")).unwrap();
    std::fs::create_dir_all(dir.join("common")).unwrap();
    std::fs::write(dir.join("common/self.glsl"), "#include \"self.glsl\"\n").unwrap();
    std::fs::write(
        dir.join("ch09/triangle.frag"),
        "#version 450\n#extension GL_GOOGLE_include_directive : require\n#include \"self.glsl\"\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(1.0); }\n",
    )
    .unwrap();
    let o = ashlar(&[
        "--shader-dir",
        dir.to_str().unwrap(),
        "capture",
        "triangle",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 1, "include cycle");
    assert!(!out.exists());
}

#[test]
fn a_failed_write_leaves_no_temporary() {
    let d = scratch("failed-write");
    // -o naming an existing directory: an error, and no temporary beside it.
    let target = d.join("taken");
    std::fs::create_dir(&target).unwrap();
    let o = ashlar(&[
        "capture",
        "triangle",
        "--size",
        "16x16",
        "-o",
        target.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    // bench --json into a directory: the same.
    let o = ashlar(&[
        "bench",
        "triangle",
        "--size",
        "16x16",
        "--frames",
        "1",
        "--warmup",
        "0",
        "--json",
        target.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let left: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "taken")
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn a_closed_or_full_stdout_is_not_a_panic() {
    use std::process::Stdio;
    // The reader goes away before ashlar writes (`ashlar list | true`): its writes fail with
    // EPIPE (Rust ignores SIGPIPE), and it exits quietly with 0.
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .arg("list")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run ashlar");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(o.status.code(), Some(0), "{err}");
    // A full stdout is an error with a message, exit 1.
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
            .arg("list")
            .stdout(full)
            .output()
            .expect("run ashlar");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("standard output"), "{err}");
    }
}

#[test]
fn format_and_extension_must_agree() {
    let d = scratch("format-ext");
    let exr = d.join("x.exr");
    let o = ashlar(&[
        "capture",
        "triangle",
        "--size",
        "8x8",
        "--format",
        "png",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "names a .exr file, but --format is png");
    let jpg = d.join("x.jpg");
    let o = ashlar(&[
        "capture",
        "triangle",
        "--size",
        "8x8",
        "-o",
        jpg.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "the extension must be .png or .exr");
    // Without --format, the extension says what to write.
    let o = ashlar(&[
        "capture",
        "triangle",
        "--size",
        "8x8",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&exr).unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01], "an OpenEXR file");
    assert!(!jpg.exists());
}

#[test]
fn small_input_bounds() {
    let d = scratch("small-bounds");
    let out = d.join("t.png");
    let o = ashlar(&[
        "capture",
        "torus",
        "torus",
        "--size",
        "8x8",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "named twice");
    let o = ashlar(&[
        "capture",
        "triangle",
        "--size",
        "8x8",
        "--frames",
        "2",
        "--fps",
        "1e-45",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "too far");
    let o = ashlar(&[
        "bench",
        "triangle",
        "--size",
        "8x8",
        "--warmup",
        "4000000000",
    ]);
    assert_error(&o, 2, "at most");
    let missing = d.join("no-dir").join("b.json");
    let o = ashlar(&[
        "bench",
        "triangle",
        "--size",
        "8x8",
        "--frames",
        "1",
        "--json",
        missing.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "is not a directory");
    // Empty means unset.
    let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["--device", "", "capture", "triangle", "--size", "8x8", "-o"])
        .arg(&out)
        .env("ASHLAR_VULKAN_LOADER", "")
        .env("XDG_CACHE_HOME", cache_dir())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_full_disk_stops_the_sequence_without_holes() {
    let d = scratch("disk-full");
    // A small tmpfs, where the machine allows mounting one (root); else skip, saying so.
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=96k", "tmpfs"])
        .arg(&d)
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("skipped: cannot mount a tmpfs here");
        return;
    }
    let o = ashlar(&[
        "capture",
        "knot-textured",
        "--size",
        "64x64",
        "--frames",
        "60",
        "--out",
        d.to_str().unwrap(),
    ]);
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let _ = Command::new("umount").arg(&d).status();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("No space left") && err.contains("were written"),
        "{err}"
    );
    // Frames 1..k exactly, nothing after the first failure, no temporaries.
    assert!(!names.is_empty() && names.len() < 60, "{names:?}");
    for (i, n) in names.iter().enumerate() {
        assert_eq!(n, &format!("knot-textured-{:04}.png", i + 1), "{names:?}");
    }
    assert!(
        err.contains(&format!("frames 1-{} of 60", names.len())),
        "{err} vs {} files",
        names.len()
    );
}

#[test]
fn sigint_and_sigterm_stop_a_capture_cleanly() {
    use std::process::Stdio;
    for (sig, code) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        let d = scratch(&format!("signal-{sig}"));
        let child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
            .args([
                "capture", "torus", "--size", "48x48", "--frames", "5000", "--out",
            ])
            .arg(&d)
            .env("XDG_CACHE_HOME", cache_dir())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run ashlar");
        // Wait until it is writing frames, then signal it.
        let start = std::time::Instant::now();
        let written = |d: &std::path::Path| {
            std::fs::read_dir(d)
                .map(|r| {
                    r.filter(|e| {
                        e.as_ref()
                            .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".png"))
                    })
                    .count()
                })
                .unwrap_or(0)
        };
        while written(&d) < 5 {
            assert!(start.elapsed().as_secs() < 120, "no frames appeared");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        // SAFETY: signalling our own child.
        unsafe { libc::kill(child.id() as libc::pid_t, sig) };
        let o = child.wait_with_output().expect("wait");
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(code), "{err}");
        let n: usize = err
            .split("wrote frames 1-")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no count in: {err}"));
        let mut names: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert!((5..5000).contains(&n), "{err}");
        assert_eq!(names.len(), n, "{names:?} vs {err}");
        for (i, name) in names.iter().enumerate() {
            assert_eq!(name, &format!("torus-{:04}.png", i + 1));
        }
    }
}

#[test]
fn a_texture_too_large_for_the_device_is_a_file_error() {
    let d = scratch("wide-texture");
    let wide = d.join("wide.png");
    // Wider than any device's 2D limit that ashlar runs on here (lavapipe: 16384).
    image::RgbaImage::new(32769, 1).save(&wide).unwrap();
    let out = d.join("k.png");
    let o = ashlar(&[
        "capture",
        "knot-textured",
        "--size",
        "16x16",
        "--set",
        &format!("texture={}", wide.display()),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 1, "larger than this device's largest texture");
    assert!(!out.exists());
    // An OBJ whose face has two vertices names the line (it rendered an empty frame).
    let obj = d.join("two.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n").unwrap();
    let o = ashlar(&[
        "capture",
        "torus",
        "--size",
        "16x16",
        "--set",
        &format!("mesh={}", obj.display()),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_error(&o, 1, "line 4: a face needs at least 3 vertices");
}

/// A negative number is a bad value of its option, not "unexpected argument '-1'".
#[test]
fn negative_numbers_are_bad_values_of_their_option() {
    for (args, needle) in [
        (
            &["capture", "torus", "--frames", "-1"][..],
            "invalid value '-1' for '--frames",
        ),
        (
            &["bench", "torus", "--warmup", "-3"][..],
            "invalid value '-3' for '--warmup",
        ),
        (
            &["--msaa", "-2", "capture", "torus"][..],
            "invalid value '-2' for '--msaa",
        ),
        (
            &["capture", "torus", "--fps", "-5"][..],
            "--fps must be positive, got -5",
        ),
        (&["capture", "torus", "--time", "-1e40"][..], "--time"),
    ] {
        let o = ashlar(args);
        assert_error(&o, 2, needle);
        assert!(!stderr(&o).contains("unexpected argument"), "{args:?}");
    }
}

/// Runs ashlar with `XDG_CACHE_HOME=cache`, killing it after 120 s (a cache read that blocks,
/// as on a FIFO, must fail the test, not hang it).
fn ashlar_with_cache(cache: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(args)
        .env("XDG_CACHE_HOME", cache)
        .env("RUST_LOG", "warn")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run ashlar");
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > std::time::Duration::from_secs(120) {
            let _ = child.kill();
            panic!("ashlar {args:?} hung with the cache at {}", cache.display());
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// The pipeline cache made unreadable in each way a disk can hold it: garbage, a directory, a
/// FIFO (opening one for reading would block), a link to /dev/zero (endless), and a cache
/// folder that is a file. Each run renders its image, exits 0 and warns; what is left in the
/// cache folder is either a valid cache (the next run's) or the obstacle itself, never a
/// temporary.
#[test]
fn an_unreadable_pipeline_cache_is_a_logged_miss() {
    let d = scratch("cache-faults");
    let cache = d.join("xdg");
    let out = d.join("t.png");
    let capture = |cache: &Path| {
        ashlar_with_cache(
            cache,
            &[
                "capture",
                "triangle",
                "--size",
                "8x8",
                "-o",
                out.to_str().unwrap(),
            ],
        )
    };
    // A first run writes the cache: find its name.
    let o = capture(&cache);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = cache.join("ashlar");
    let files = no_files_left(&dir);
    assert_eq!(files.len(), 1, "{files:?}");
    let file = files[0].clone();
    let good = std::fs::read(&file).unwrap();
    assert!(
        good.len() >= 32 && good[4..8] == 1u32.to_le_bytes(),
        "not a Vulkan cache header"
    );
    let temporaries = |dir: &Path| -> Vec<PathBuf> {
        no_files_left(dir)
            .into_iter()
            .filter(|p| p != &file)
            .collect()
    };

    type Make = fn(&Path);
    let cases: [(&str, Make, &str); 4] = [
        (
            "garbage",
            |p| std::fs::write(p, b"not a pipeline cache at all, just bytes").unwrap(),
            "its header is not this device's",
        ),
        (
            "directory",
            |p| std::fs::create_dir(p).unwrap(),
            "not a regular file",
        ),
        (
            "fifo",
            |p| {
                let c = std::ffi::CString::new(p.to_str().unwrap()).unwrap();
                // SAFETY: a valid NUL-terminated path.
                assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
            },
            "not a regular file",
        ),
        (
            "dev-zero",
            |p| std::os::unix::fs::symlink("/dev/zero", p).unwrap(),
            "not a regular file",
        ),
    ];
    for (what, make, warning) in cases {
        if file.is_dir() {
            std::fs::remove_dir_all(&file).unwrap();
        } else {
            let _ = std::fs::remove_file(&file);
        }
        make(&file);
        let _ = std::fs::remove_file(&out);
        let o = capture(&cache);
        let e = stderr(&o);
        assert!(o.status.success(), "{what}: {e}");
        assert!(out.is_file(), "{what}: no image");
        assert!(
            e.contains("pipeline cache") && e.contains(warning),
            "{what}: {e}"
        );
        assert!(
            temporaries(&dir).is_empty(),
            "{what}: left {:?}",
            temporaries(&dir)
        );
        if what == "directory" {
            // Nothing can be renamed onto a directory: it stays, and the save is a warning.
            assert!(file.is_dir(), "{what}");
            assert!(e.contains("pipeline cache not saved"), "{what}: {e}");
        } else {
            // The obstacle was replaced by this run's valid cache.
            let meta = std::fs::symlink_metadata(&file).unwrap();
            assert!(meta.is_file(), "{what}: {meta:?}");
            assert_eq!(std::fs::read(&file).unwrap()[..32], good[..32], "{what}");
        }
    }

    // A cache folder that is a file: nothing is read or saved, the run still succeeds.
    let blocked = d.join("blocked");
    std::fs::create_dir_all(&blocked).unwrap();
    std::fs::write(blocked.join("ashlar"), b"a file where the folder goes").unwrap();
    let o = capture(&blocked);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("pipeline cache not saved"),
        "{}",
        stderr(&o)
    );
    // (Mesa keeps its own shader cache beside it.)
    assert_eq!(
        std::fs::read(blocked.join("ashlar")).unwrap(),
        b"a file where the folder goes"
    );
}

/// Two runs writing one `-o` at once (the issue's 6-in-25 splice): each run exits 0, the file
/// is always one run's whole image (either technique's, byte for byte as written alone), and
/// no temporary is left.
#[test]
fn concurrent_captures_to_one_file_never_splice() {
    let d = scratch("concurrent-cli");
    let shared = d.join("shared.png");
    let alone = |name: &str| {
        let p = d.join(format!("{name}-alone.png"));
        let o = ashlar(&[
            "capture",
            name,
            "--size",
            "48x48",
            "-o",
            p.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(p).unwrap()
    };
    let expected = [alone("torus"), alone("triangle")];
    for round in 0..6 {
        let spawn = |name: &str| {
            Command::new(env!("CARGO_BIN_EXE_ashlar"))
                .args([
                    "capture",
                    name,
                    "--size",
                    "48x48",
                    "-o",
                    shared.to_str().unwrap(),
                ])
                .env("XDG_CACHE_HOME", cache_dir())
                .stderr(std::process::Stdio::piped())
                .stdout(std::process::Stdio::null())
                .spawn()
                .unwrap()
        };
        let runs = [spawn("torus"), spawn("triangle")];
        for r in runs {
            let o = r.wait_with_output().unwrap();
            assert!(o.status.success(), "round {round}: {}", stderr(&o));
        }
        let got = std::fs::read(&shared).unwrap();
        assert!(
            expected.contains(&got),
            "round {round}: a {}-byte file that is neither run's image",
            got.len()
        );
        let left: Vec<PathBuf> = no_files_left(&d)
            .into_iter()
            .filter(|p| p.extension().map_or(true, |e| e != "png"))
            .collect();
        assert!(left.is_empty(), "round {round}: left {left:?}");
    }
}

/// Pixel bounding box (x0, y0, x1, y1) of everything that differs from the corner pixel.
fn silhouette(png: &Path) -> Option<(u32, u32, u32, u32)> {
    let img = image::open(png).unwrap().to_rgba8();
    let bg = *img.get_pixel(0, 0);
    let mut b: Option<(u32, u32, u32, u32)> = None;
    for (x, y, p) in img.enumerate_pixels() {
        if p.0.iter().zip(bg.0).any(|(a, c)| a.abs_diff(c) > 8) {
            b = Some(match b {
                None => (x, y, x, y),
                Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
            });
        }
    }
    b
}

/// `--set mesh=` frames the OBJ like the built-in mesh. A sphere of radius 0.01 far off the
/// origin becomes the torus's bounding sphere (centre 0, radius 2): from the torus camera (eye
/// (3,3,3), 60 degrees) it projects to a centred disc of NDC radius tan(asin(2/sqrt(27))) /
/// tan(30 degrees) = 0.7225, which its silhouette must match within 10 % of the view; with
/// `frame=false` it stays out of sight.
#[test]
fn an_off_centre_obj_is_framed_like_the_builtin_mesh() {
    let d = scratch("framing");
    let obj = d.join("far-sphere.obj");
    let (c, r) = ([100.0f32, -40.0, 7.0], 0.01f32);
    let (slices, stacks) = (64, 32);
    let mut text = String::new();
    for i in 0..=stacks {
        let th = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..slices {
            let ph = 2.0 * std::f32::consts::PI * j as f32 / slices as f32;
            let p = [th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()];
            text += &format!(
                "v {} {} {}\n",
                c[0] + r * p[0],
                c[1] + r * p[1],
                c[2] + r * p[2]
            );
        }
    }
    for i in 0..stacks {
        for j in 0..slices {
            let a = i * slices + j + 1;
            let b = i * slices + (j + 1) % slices + 1;
            text += &format!("f {a} {b} {} {}\n", b + slices, a + slices);
        }
    }
    std::fs::write(&obj, text).unwrap();
    let n = 128u32;
    let capture = |extra: &[&str]| {
        let out = d.join("f.png");
        let mut args = vec![
            "capture",
            "torus",
            "--size",
            "128x128",
            "-o",
            out.to_str().unwrap(),
        ];
        let mesh = format!("mesh={}", obj.display());
        args.extend(["--set", &mesh]);
        args.extend(extra);
        let o = ashlar(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        silhouette(&out)
    };
    let expected = 0.7225 * n as f32; // the disc's diameter in pixels
    for up in ["up=y", "up=z"] {
        let (x0, y0, x1, y1) = capture(&["--set", up]).expect("the framed OBJ is not in view");
        let (w, h) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
        let (cx, cy) = ((x0 + x1 + 1) as f32 / 2.0, (y0 + y1 + 1) as f32 / 2.0);
        let tol = 0.1 * n as f32;
        assert!(
            (w - expected).abs() <= tol && (h - expected).abs() <= tol,
            "{up}: {w}x{h} px, expected {expected} px across"
        );
        assert!(
            (cx - n as f32 / 2.0).abs() <= tol && (cy - n as f32 / 2.0).abs() <= tol,
            "{up}: centred at ({cx}, {cy})"
        );
    }
    assert_eq!(
        capture(&["--set", "frame=false"]),
        None,
        "raw coordinates are out of view"
    );
}

/// `ashlar shaders`: every technique lists the files its pipelines load, a shader reflects as
/// its pipeline sees it (the lighting model is a specialization constant), naga translates
/// what it can read and names what it cannot.
#[test]
fn shaders_list_reflect_and_translate() {
    let o = ashlar(&["shaders", "list", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v.as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    let listed = ashlar(&["list", "--json"]);
    let all: serde_json::Value = serde_json::from_slice(&listed.stdout).unwrap();
    assert_eq!(names.len(), all.as_array().unwrap().len(), "{names:?}");
    let lighting = rows.iter().find(|r| r["name"] == "lighting").unwrap();
    let files: Vec<&str> = lighting["shaders"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["file"].as_str().unwrap())
        .collect();
    assert_eq!(files, ["ch13/lighting.vert", "ch13/lighting.frag"]);
    assert_eq!(lighting["shaders"][1]["stage"], "fragment");
    // Every listed file reflects.
    for r in rows {
        for s in r["shaders"].as_array().unwrap() {
            let o = ashlar(&["shaders", "reflect", s["file"].as_str().unwrap()]);
            assert!(o.status.success(), "{s}: {}", stderr(&o));
        }
    }

    let o = ashlar(&["shaders", "reflect", "ch13/lighting.frag"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("set 0 binding 0: UNIFORM_BUFFER x1 'shading'"),
        "{text}"
    );
    assert!(
        text.contains("specialization constant 0: i32 'MODEL'"),
        "{text}"
    );
    assert!(text.contains("out location 0: vec4<f32> 'color'"), "{text}");

    let o = ashlar(&["shaders", "translate", "ch09/triangle.frag", "--to", "wgsl"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let wgsl = String::from_utf8_lossy(&o.stdout);
    assert!(
        wgsl.contains("@fragment") && wgsl.contains("@location(0)"),
        "{wgsl}"
    );
    for to in ["hlsl", "msl", "glsl"] {
        let o = ashlar(&["shaders", "translate", "ch09/triangle.vert", "--to", to]);
        assert!(o.status.success(), "{to}: {}", stderr(&o));
        assert!(!o.stdout.is_empty());
    }
    // A .spv file: the SPIR-V of an embedded shader written out by a GLSL compile.
    let d = scratch("shaders-study");
    let glsl = d.join("green.frag");
    std::fs::write(
        &glsl,
        "#version 450\nlayout(location = 0) out vec4 c;\nvoid main() { c = vec4(0.0, 1.0, 0.0, 1.0); }\n",
    )
    .unwrap();
    let o = ashlar(&["shaders", "reflect", glsl.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("(fragment shader)"));
    let not_spv = d.join("x.spv");
    std::fs::write(&not_spv, b"\x01\x02\x03\x04\x05\x06\x07\x08").unwrap();
    assert_error(
        &ashlar(&["shaders", "reflect", not_spv.to_str().unwrap()]),
        1,
        "not SPIR-V",
    );
    assert_error(
        &ashlar(&["shaders", "translate", "test/layered.geom", "--to", "wgsl"]),
        1,
        "naga cannot read geometry shaders",
    );
    assert_error(
        &ashlar(&["shaders", "translate", "ch13/lighting.frag", "--to", "wgsl"]),
        1,
        "CopyLogical",
    );
    assert_error(
        &ashlar(&["shaders", "translate", "ch09/triangle.vert", "--to", "cg"]),
        2,
        "unknown shading language 'cg'",
    );
    assert_error(
        &ashlar(&["shaders", "reflect", "nope.frag"]),
        2,
        "no shader 'nope.frag'",
    );
}

/// On a terminal, bench and capture draw a progress bar with ETA on stderr; piped, nothing.
#[test]
fn progress_with_eta_only_on_a_terminal() {
    let d = scratch("progress");
    let out = d.join("seq");
    let bin = env!("CARGO_BIN_EXE_ashlar");
    let runs = [
        format!("{bin} bench triangle --size 16x16 --frames 400 --warmup 0"),
        format!(
            "{bin} capture triangle --size 16x16 --frames 30 --out {}",
            out.display()
        ),
    ];
    for cmd in &runs {
        // `script` runs the command under a pseudo-terminal (util-linux).
        let Ok(o) = Command::new("script")
            .args(["-qec", cmd, "/dev/null"])
            .env("XDG_CACHE_HOME", cache_dir())
            .output()
        else {
            eprintln!("skipped: no `script` here");
            return;
        };
        assert!(
            o.status.success(),
            "{cmd}: {}",
            String::from_utf8_lossy(&o.stdout)
        );
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("ETA") && text.contains("triangle"),
            "{cmd}: {text}"
        );
        // Piped: no bar.
        let args: Vec<&str> = cmd.split(' ').skip(1).collect();
        let piped = ashlar(&args);
        assert!(piped.status.success());
        assert!(!stderr(&piped).contains("ETA"), "{cmd}: {}", stderr(&piped));
    }
}

/// `bench --repeat 3 --json` writes schema ashlar-bench v1 with every run; `--compare` against
/// a synthetic base flags a 100x slower run (exit 1) and a 100x faster one as faster (exit 0)
/// (5 runs a try; a try that the neighbouring tests disturb may withhold the verdict, never
/// reverse it),
/// gives no verdict on single runs, and refuses a file that is not a bench result.
#[test]
fn bench_compare_flags_a_slower_run() {
    let d = scratch("compare");
    let j = d.join("base.json");
    let csv = d.join("base.csv");
    let common = ["--size", "16x16", "--frames", "20", "--warmup", "2"];
    let mut args = vec![
        "bench",
        "triangle",
        "--repeat",
        "3",
        "--json",
        j.to_str().unwrap(),
    ];
    args.extend(common);
    args.extend(["--csv", csv.to_str().unwrap()]);
    let o = ashlar(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&j).unwrap()).unwrap();
    assert_eq!(v["schema"], "ashlar-bench");
    assert_eq!(v["version"], 1);
    for k in [
        "device",
        "driver",
        "driver_info",
        "allocator",
        "git",
        "width",
        "frames",
    ] {
        assert!(!v[k].is_null(), "no {k}");
    }
    let r = &v["results"][0];
    assert_eq!(r["runs"].as_array().unwrap().len(), 3);
    assert!(r["gpu_ms"]["min"].as_f64().unwrap() <= r["gpu_ms"]["median"].as_f64().unwrap());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("technique,pass,gpu_median_ms"), "{text}");
    assert!(
        text.lines().any(|l| l.starts_with("triangle,(frame),")),
        "{text}"
    );

    // A base whose runs took `k` times the measured median GPU time, with a 1% spread: scaling
    // each measured run instead would scale a disturbed run's noise by `k` too, and the noise
    // gate would then (rightly) give no verdict.
    let scaled = |k: f64, name: &str| {
        let mut b = v.clone();
        let g = r["gpu_ms"]["median"].as_f64().unwrap();
        for (i, run) in b["results"][0]["runs"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .enumerate()
        {
            run["gpu_ms"] = serde_json::json!(g * k * (1.0 + 0.01 * i as f64));
        }
        let p = d.join(name);
        std::fs::write(&p, serde_json::to_string(&b).unwrap()).unwrap();
        p
    };
    let compare = |base: &Path, repeat: &str, threshold: &str| {
        let mut a = vec![
            "bench",
            "--repeat",
            repeat,
            "--compare",
            base.to_str().unwrap(),
        ];
        a.extend(common);
        a.extend(["--threshold", threshold]);
        ashlar(&a)
    };
    // The noise gate also covers the current runs' own spread: when the tests running beside
    // this one disturb two of the five runs, the verdict is withheld ("unchanged"), never
    // turned round. So: never the wrong verdict, and the right one in one of three tries.
    let fast = scaled(0.01, "fast-base.json");
    let slow = scaled(100.0, "slow-base.json");
    let (mut flagged_slower, mut flagged_faster) = (false, false);
    for _ in 0..3 {
        let o = compare(&fast, "5", "5%");
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(!out.contains("faster"), "{out}");
        if o.status.code() == Some(1) {
            assert_error(&o, 1, "slower than the base: triangle");
            assert!(out.contains("SLOWER"), "{out}");
            flagged_slower = true;
            break;
        }
        assert!(out.contains("unchanged"), "{out}");
    }
    for _ in 0..3 {
        let o = compare(&slow, "5", "5%");
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(!out.contains("SLOWER"), "{out}");
        if out.contains("faster") {
            flagged_faster = true;
            break;
        }
    }
    assert!(
        flagged_slower,
        "a 100x slower run was never flagged in 3 tries"
    );
    assert!(
        flagged_faster,
        "a 100x faster run was never called faster in 3 tries"
    );
    // A difference inside the base's own noise is not flagged, however large: runs of 0, 100
    // and 1000 times the measured time have a MAD of 100 times it, so the noise gate (three
    // scaled MADs, about 445 times) covers any current time (the unit tests check identical
    // numbers).
    let noisy = {
        let mut b = v.clone();
        let g = b["results"][0]["runs"][0]["gpu_ms"].as_f64().unwrap();
        b["results"][0]["runs"] = serde_json::json!([
            {"gpu_ms": 0.0}, {"gpu_ms": g * 100.0}, {"gpu_ms": g * 1000.0}
        ]);
        let p = d.join("noisy-base.json");
        std::fs::write(&p, serde_json::to_string(&b).unwrap()).unwrap();
        p
    };
    let o = compare(&noisy, "3", "5%");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    assert!(String::from_utf8_lossy(&o.stdout).contains("unchanged"));
    let o = compare(&scaled(0.01, "fast-base.json"), "1", "5%");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("no verdict"));

    std::fs::write(d.join("junk.json"), "{\"results\": []}").unwrap();
    assert_error(
        &compare(&d.join("junk.json"), "3", "5%"),
        2,
        "not an ashlar bench file",
    );
    assert_error(&compare(&j, "3", "five"), 2, "--threshold five");
    assert_error(&compare(&j, "0", "5%"), 2, "--repeat 0");
}

/// `bench --cold`: cold and warm starts in fresh processes, their parts and the ratio; the JSON;
/// the caches it fills live in a private folder that is removed, so the user's cache folder is
/// neither read nor written.
#[test]
fn bench_cold_times_cold_and_warm_starts_in_private_caches() {
    let dir = scratch("bench-cold");
    let user_cache = dir.join("user-cache");
    std::fs::create_dir_all(&user_cache).expect("user cache");
    let json = dir.join("cold.json");
    let child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["bench", "--cold", "triangle", "curves", "--size", "32x32"])
        .args(["--repeat", "1", "--json"])
        .arg(&json)
        .env("XDG_CACHE_HOME", &user_cache)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run ashlar");
    let private = format!("ashlar-cold-{}-", child.id());
    let o = child.wait_with_output().expect("wait");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}\n{out}", stderr(&o));
    for name in ["triangle", "curves"] {
        for start in ["cold", "warm"] {
            assert!(
                out.lines()
                    .any(|l| l.starts_with(name) && l.contains(start)),
                "{name} {start}: {out}"
            );
        }
    }
    assert!(out.contains("MESA_SHADER_CACHE_DISABLE=true"), "{out}");
    assert!(out.contains("median over 2 techniques"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&json).expect("json")).expect("valid json");
    assert_eq!(doc["schema"], "ashlar-first-frame");
    assert_eq!(doc["version"], 1);
    let results = doc["results"].as_array().expect("results");
    assert_eq!(results.len(), 2);
    for r in results {
        for part in ["cold", "warm"] {
            let p = &r[part];
            let sum = ["context_ms", "build_ms", "frame_ms"]
                .iter()
                .map(|k| p[k].as_f64().expect("part"))
                .sum::<f64>();
            let total = p["total_ms"].as_f64().expect("total");
            assert!(total > 0.0 && (sum - total).abs() < 1e-6 * total, "{r}");
        }
        let ratio = r["ratio"].as_f64().expect("ratio");
        let (c, w) = (
            r["cold"]["total_ms"].as_f64().unwrap_or(0.0),
            r["warm"]["total_ms"].as_f64().unwrap_or(0.0),
        );
        // One pair: the ratio is of the two starts.
        assert!((ratio - w / c).abs() < 1e-9, "{r}");
    }
    assert!(
        no_files_left(&user_cache).is_empty(),
        "the user's cache was written: {:?}",
        no_files_left(&user_cache)
    );
    let leftover: Vec<_> = no_files_left(&std::env::temp_dir())
        .into_iter()
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(&private))
        })
        .collect();
    assert!(leftover.is_empty(), "{leftover:?}");
    // --cold with --compare, --soak or --csv is a usage error.
    let o = ashlar(&["bench", "--cold", "triangle", "--soak"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// `bench --plot`: a well-formed SVG with a bar (and a label) per technique and a rectangle a
/// pass in the pass's legend colour.
#[test]
fn bench_plot_writes_a_valid_svg() {
    let d = scratch("bench-plot");
    let svg_path = d.join("bench.svg");
    let o = ashlar(&[
        "bench",
        "triangle",
        "deferred",
        "--size",
        "32x32",
        "--frames",
        "3",
        "--warmup",
        "0",
        "--plot",
        svg_path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg_path).expect("svg written");
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    // Names, passes (deferred's gbuffer and lighting), the axis.
    for want in ["triangle", "deferred", "gbuffer", "lighting"] {
        assert!(
            texts.iter().any(|t| t.trim() == want),
            "{want} not in {texts:?}"
        );
    }
    assert!(
        texts.iter().any(|t| t.contains("GPU frame time")),
        "{texts:?}"
    );
    let rects = doc.descendants().filter(|n| n.has_tag_name("rect")).count();
    // Background, plot area, 3 pass segments, 3 legend swatches, the legend box at least.
    assert!(rects >= 7, "{rects} rects");
    // A --plot path in a missing folder is refused before the bench runs.
    let o = ashlar(&["bench", "triangle", "--plot", "/nonexistent-dir/x.svg"]);
    assert_error(&o, 2, "--plot");
}

/// `bench --suite vkmark`: vkmark's 13 entries by vkmark's labels, each one's FPS and
/// FrameTime, vkmark's score (the integer mean of the integer FPS) and a glmark2-style line;
/// `--skip` leaves entries out; `--json` names the results by label, and `--compare` reads it.
#[test]
fn bench_suite_vkmark_prints_fps_and_the_score() {
    let d = scratch("suite");
    let json = d.join("suite.json");
    let o = ashlar(&[
        "bench",
        "--suite",
        "vkmark",
        "--size",
        "64x48",
        "--duration",
        "0.05",
        "--warmup",
        "0",
        "--skip",
        "anisotropy=16",
        "--json",
        json.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}\n{out}", stderr(&o));
    let mut fps = Vec::new();
    for label in [
        "[vertex] device-local=true",
        "[vertex] device-local=false",
        "[texture] anisotropy=0",
        "[shading] shading=gouraud",
        "[shading] shading=blinn-phong-inf",
        "[shading] shading=phong",
        "[shading] shading=cel",
        "[effect2d] kernel=edge",
        "[effect2d] kernel=blur",
        "[desktop] <default>",
        "[cube] <default>",
        "[clear] <default>",
    ] {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{label}: FPS: ")))
            .unwrap_or_else(|| panic!("{label} missing: {out}"));
        let n: u64 = line
            .split("FPS: ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        assert!(line.contains("FrameTime: "), "{line}");
        fps.push(n);
    }
    assert!(!out.contains("anisotropy=16"), "{out}");
    assert!(out.contains("does not present"), "{out}");
    // vkmark's score from the printed FPS.
    let score = fps.iter().sum::<u64>() / fps.len() as u64;
    assert!(
        out.contains(&format!("ashlar vkmark Score: {score}\n")),
        "score {score}: {out}"
    );
    assert!(
        out.contains(&format!("glmark2-style score: {score} ")),
        "{out}"
    );
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&json).expect("json")).expect("valid json");
    let names: Vec<&str> = doc["results"]
        .as_array()
        .expect("results")
        .iter()
        .filter_map(|r| r["name"].as_str())
        .collect();
    assert_eq!(names.len(), 12, "{names:?}");
    assert!(names.contains(&"[vertex] device-local=false"), "{names:?}");
    assert_eq!(doc["width"], 64);
    // --compare against it: one run a side is no verdict, but every entry is found.
    let o = ashlar(&[
        "bench",
        "--suite",
        "vkmark",
        "--size",
        "64x48",
        "--duration",
        "0.05",
        "--warmup",
        "0",
        "--skip",
        "anisotropy",
        "--skip",
        "effect2d",
        "--compare",
        json.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}\n{out}", stderr(&o));
    assert!(
        out.contains("[cube] <default>") && out.contains("no verdict"),
        "{out}"
    );
    assert!(!out.contains("not in the base"), "{out}");
    // Bad suites, names with a suite, a skip of everything: usage errors.
    assert_error(
        &ashlar(&["bench", "--suite", "glmark2"]),
        2,
        "unknown suite",
    );
    let o = ashlar(&["bench", "--suite", "vkmark", "torus"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_error(
        &ashlar(&["bench", "--suite", "vkmark", "--skip", "["]),
        2,
        "--skip left nothing",
    );
    assert_error(
        &ashlar(&["bench", "torus", "--duration", "0"]),
        2,
        "--duration",
    );
}

/// `ashlar compute`: a kernel runs with its defaults overridden, prints its figures and the
/// check, writes its JSON atomically; bad kernels, parameters and counts are one-line errors
/// before any device work; `list` shows the kernels apart from the techniques.
#[test]
fn compute_runs_kernels_reports_and_rejects_bad_input() {
    let o = ashlar(&[
        "--validation",
        "compute",
        "sgemm",
        "--set",
        "n=32",
        "--set",
        "variant=tiled",
        "--repeat",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("sgemm-tiled") && text.contains("GFLOP/s"),
        "{text}"
    );
    assert!(
        text.contains("matrixmultiply") && text.contains("passed"),
        "{text}"
    );
    let o = ashlar(&["compute", "scan", "--set", "n=1000", "--json", "--no-peer"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kernel"], "scan");
    assert_eq!(v["check"]["passed"], true);
    assert!(v["gbps"].as_f64().unwrap() > 0.0);
    let dir = scratch("compute");
    let file = dir.join("reduce.json");
    let o = ashlar(&[
        "compute",
        "reduce",
        "--set",
        "n=5000",
        "--json",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    assert_eq!(v["params"]["n"], "5000");
    assert_eq!(no_files_left(&dir), vec![file]);
    assert_error(&ashlar(&["compute", "sgem"]), 2, "did you mean sgemm");
    assert_error(
        &ashlar(&["compute", "sgemm", "--set", "n=17"]),
        2,
        "not a multiple of 16",
    );
    assert_error(
        &ashlar(&["compute", "sort", "--set", "n=0"]),
        2,
        "kernel 'sort'",
    );
    assert_error(&ashlar(&["compute", "sine", "--set", "m=3"]), 2, "m");
    assert_error(
        &ashlar(&["compute", "sine", "--repeat", "0"]),
        2,
        "--repeat",
    );
    assert_error(
        &ashlar(&["compute", "sine", "--json", "/no/such/dir/x.json"]),
        2,
        "not a directory",
    );
    let o = ashlar(&["list"]);
    let text = String::from_utf8_lossy(&o.stdout);
    let at = text
        .find("kernels (ashlar compute")
        .expect("a kernels section");
    for k in [
        "sine",
        "saxpy",
        "sgemm",
        "reduce",
        "scan",
        "histogram",
        "sort",
        "environment",
        "effects-check",
        "cone-map",
    ] {
        assert!(
            text[at..].lines().any(|l| l.starts_with(k)),
            "kernel {k} listed: {text}"
        );
    }
    let o = ashlar(&["list", "--kernels", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        v.as_array().unwrap().len(),
        renderer::techniques::kernels().len()
    );
}

/// CRC-32 (PNG's), for hand-made chunks.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A PNG whose header claims `w`×`h` RGBA8 followed by a tiny IDAT (a decompression bomb's
/// shape: the size is only in the header).
fn png_header_only(w: u32, h: u32) -> Vec<u8> {
    let mut v = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    v.extend(13u32.to_be_bytes());
    v.extend(&ihdr);
    v.extend(crc32(&ihdr).to_be_bytes());
    let idat = b"IDAT\x78\x9c\x03\x00\x00\x00\x00\x01";
    v.extend(((idat.len() - 4) as u32).to_be_bytes());
    v.extend(idat);
    v.extend(crc32(idat).to_be_bytes());
    v.extend(0u32.to_be_bytes());
    v.extend(b"IEND");
    v.extend(crc32(b"IEND").to_be_bytes());
    v
}

/// The CPU reference of `chain` on `input` as ashlar reads it.
fn cpu_filter(chain: &str, sets: &[(&str, &str)], input: &Path) -> renderer::imgproc::FloatImage {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let filters = renderer::imgproc::parse_chain(chain, &sets).unwrap();
    let img = renderer::imgproc::load(input).unwrap();
    renderer::imgproc::cpu_chain(&filters, &img, 0.0).unwrap()
}

#[test]
fn filter_reads_every_format_chains_and_matches_the_cpu() {
    let dir = scratch("filter");
    // RGB8 PNG, 16-bit grey PNG, RGB JPEG, float RGBA EXR.
    let rgb = image::RgbImage::from_fn(45, 31, |x, y| {
        image::Rgb([(x * 5) as u8, (y * 8) as u8, ((x * y) % 256) as u8])
    });
    rgb.save(dir.join("rgb.png")).unwrap();
    rgb.save(dir.join("photo.jpg")).unwrap();
    let grey = image::ImageBuffer::<image::Luma<u16>, _>::from_fn(33, 20, |x, y| {
        image::Luma([(x * 1900 + y * 700) as u16])
    });
    grey.save(dir.join("grey16.png")).unwrap();
    let exr = image::Rgba32FImage::from_fn(17, 19, |x, y| {
        image::Rgba([x as f32 * 0.1, y as f32 * 0.05, 2.0, 0.5])
    });
    exr.save(dir.join("float.exr")).unwrap();
    type Case<'a> = (&'a str, &'a str, &'a [(&'a str, &'a str)], &'a str);
    let cases: [Case; 4] = [
        ("rgb.png", "gaussian,sobel", &[("radius", "3")], "fragment"),
        ("photo.jpg", "bilateral", &[], "compute"),
        ("grey16.png", "sharpen,emboss", &[], "compute"),
        ("float.exr", "box", &[("radius", "2")], "fragment"),
    ];
    for (input, chain, sets, path) in cases {
        let src = dir.join(input);
        for ext in ["png", "exr"] {
            let out = dir.join(format!("{input}.out.{ext}"));
            let mut args = vec![
                "--validation".to_string(),
                "filter".into(),
                chain.into(),
                src.display().to_string(),
                "-o".into(),
                out.display().to_string(),
                "--path".into(),
                path.into(),
            ];
            for (k, v) in sets {
                args.push("--set".into());
                args.push(format!("{k}={v}"));
            }
            let argv: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = ashlar(&argv);
            assert!(o.status.success(), "{input} {chain}: {}", stderr(&o));
            let want = cpu_filter(chain, sets, &src);
            let got = renderer::imgproc::load(&out).unwrap();
            assert_eq!((got.width, got.height), (want.width, want.height));
            if ext == "png" {
                let worst = got
                    .to_rgba8()
                    .iter()
                    .zip(want.to_rgba8())
                    .map(|(a, b)| a.abs_diff(b))
                    .max()
                    .unwrap();
                assert!(worst <= 1, "{input} {chain} png: {worst}/255");
            } else {
                let worst = got
                    .pixels
                    .iter()
                    .zip(&want.pixels)
                    .flat_map(|(p, q)| {
                        (0..4).map(move |k| (p[k] - q[k]).abs() / q[k].abs().max(1.0))
                    })
                    .fold(0.0f32, f32::max);
                assert!(worst <= 1e-4, "{input} {chain} exr: {worst:e}");
            }
        }
    }
    // A directory: every picture in it (not the text file), into another directory.
    let (src, out) = (dir.join("many"), dir.join("many-out"));
    std::fs::create_dir_all(&src).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    std::fs::copy(dir.join("rgb.png"), src.join("a.png")).unwrap();
    std::fs::copy(dir.join("photo.jpg"), src.join("b.jpg")).unwrap();
    std::fs::write(src.join("notes.txt"), "not a picture").unwrap();
    let o = ashlar(&[
        "filter",
        "sepia",
        src.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<String> = no_files_left(&out)
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["a.png", "b.png"]);
    // Filtered into itself: refused before anything is written.
    std::fs::copy(out.join("a.png"), src.join("c.png")).unwrap();
    let o = ashlar(&[
        "filter",
        "sepia",
        src.to_str().unwrap(),
        "-o",
        src.to_str().unwrap(),
    ]);
    assert_error(&o, 2, "overwrite its input");
}

#[test]
fn filter_rejects_bad_input_and_leaves_nothing_behind() {
    let dir = scratch("filter-bad");
    let good = dir.join("good.png");
    image::RgbaImage::from_pixel(8, 8, image::Rgba([10, 20, 30, 255]))
        .save(&good)
        .unwrap();
    std::fs::write(dir.join("garbage.png"), b"not a png at all").unwrap();
    std::fs::write(dir.join("bomb.png"), png_header_only(70_000, 70_000)).unwrap();
    std::fs::write(dir.join("zero.png"), png_header_only(0, 16)).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let o_png = out.join("x.png");
    let o = o_png.to_str().unwrap();
    let g = good.to_str().unwrap();
    let path = |n: &str| dir.join(n).display().to_string();
    let cases: Vec<(Vec<String>, i32, &str)> = vec![
        (vec!["nope".into(), g.into()], 2, "unknown filter 'nope'"),
        (vec!["sobel,".into(), g.into()], 2, "bad filter chain"),
        (
            vec!["box".into(), g.into(), "--set".into(), "radius=99".into()],
            2,
            "parameter 'radius'",
        ),
        (
            vec!["box".into(), g.into(), "--set".into(), "sigma=2".into()],
            2,
            "takes parameter 'sigma'",
        ),
        (
            vec!["box".into(), g.into(), "--path".into(), "vertex".into()],
            2,
            "bad path 'vertex'",
        ),
        (
            vec!["box".into(), path("missing.png")],
            2,
            "no such picture",
        ),
        (vec!["box".into(), path("garbage.png")], 2, "garbage.png"),
        (vec!["box".into(), path("bomb.png")], 2, "70000x70000"),
        (vec!["box".into(), path("zero.png")], 2, "zero.png"),
    ];
    for (mut args, code, needle) in cases {
        args.insert(0, "filter".into());
        args.push("-o".into());
        args.push(o.into());
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = ashlar(&argv);
        assert_error(&r, code, needle);
    }
    let r = ashlar(&[
        "filter",
        "box",
        g,
        "-o",
        dir.join("out.jpg").to_str().unwrap(),
    ]);
    assert_error(&r, 2, ".png or .exr");
    let r = ashlar(&["filter", "box", g, "-o", "/nonexistent/dir/x.png"]);
    assert_error(&r, 2, "not a directory");
    assert!(no_files_left(&out).is_empty(), "{:?}", no_files_left(&out));
}

/// `--version`: the crate version and the git describe of the tree it was built from (as git
/// itself says it now, less a `-dirty` the build may have seen); `-v` adds the device and
/// driver; `-v` alone and no command at all are usage errors.
#[test]
fn version_names_the_build_and_with_v_the_driver() {
    let o = ashlar(&["--version"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout).into_owned();
    let want = format!("ashlar {} (git ", env!("CARGO_PKG_VERSION"));
    assert!(line.starts_with(&want), "{line}");
    let git = Command::new("git")
        .args(["describe", "--always", "--tags"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|g| g.status.success())
        .map(|g| String::from_utf8_lossy(&g.stdout).trim().to_string());
    if let Some(describe) = git {
        assert!(
            line.starts_with(&format!("{want}{describe}")),
            "{line} vs {describe}"
        );
    }
    assert_eq!(line.lines().count(), 1, "{line}");
    let o = ashlar(&["-V", "-v"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    for key in ["device: ", "driver: ", "vulkan: 1."] {
        assert!(text.contains(key), "{key} in {text}");
    }
    assert_eq!(ashlar(&["-v"]).status.code(), Some(2));
    assert_error(&ashlar(&["--allocator", "vma"]), 2, "no command");
}

/// `completions bash|zsh|fish`: a script for the shell naming every command; bash's parses.
#[test]
fn completions_cover_every_command() {
    use clap::CommandFactory;
    let commands: Vec<String> = tools::Cli::command()
        .get_subcommands()
        .filter(|c| !c.is_hide_set())
        .map(|c| c.get_name().to_string())
        .collect();
    assert!(commands.len() >= 10, "{commands:?}");
    for (shell, marker) in [
        ("bash", "complete -F _ashlar"),
        ("zsh", "#compdef ashlar"),
        ("fish", "complete -c ashlar"),
    ] {
        let o = ashlar(&["completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let script = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(script.contains(marker), "{shell}: no {marker}");
        for c in &commands {
            assert!(script.contains(c.as_str()), "{shell}: no {c}");
        }
        if shell == "bash" {
            let dir = scratch("completions");
            let f = dir.join("ashlar.bash");
            std::fs::write(&f, &script).unwrap();
            let n = Command::new("bash").arg("-n").arg(&f).output().unwrap();
            assert!(n.status.success(), "{}", stderr(&n));
        }
    }
    assert_error(&ashlar(&["completions", "tcsh"]), 2, "tcsh");
}
