//! `ashlar view` and `bench --present` in a real window, on a display server of their own: an
//! X server (Xvfb) and a Wayland compositor (weston's headless backend), both installed by
//! tools/setup-debian.sh. Frames read back from the swapchain images match the offscreen
//! captures of the same frames, a resize recreates the swapchain (on Wayland the swapchain's
//! extent is the application's choice, on X11 the surface's), every run is validation-clean
//! (synchronization and WSI included), and without a display the viewer exits 1 saying what
//! is missing.
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// An Xvfb server on a display of its own, killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        let which = Command::new("Xvfb").arg("-help").output();
        assert!(
            which.is_ok(),
            "Xvfb is not installed: run tools/setup-debian.sh (the viewer's tests need an X server)"
        );
        // A display number no other server (or test) holds: its lock file is created by Xvfb.
        let base = 200 + (std::process::id() % 500) * 4;
        for n in base..base + 200 {
            if Path::new(&format!("/tmp/.X{n}-lock")).exists()
                || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
            {
                continue;
            }
            let mut child = Command::new("Xvfb")
                .arg(format!(":{n}"))
                .args(["-screen", "0", "1280x1024x24", "-nolisten", "tcp"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("start Xvfb");
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
            let t0 = Instant::now();
            while t0.elapsed() < Duration::from_secs(20) {
                if socket.exists() {
                    return Xvfb {
                        child,
                        display: format!(":{n}"),
                    };
                }
                if let Ok(Some(_)) = child.try_wait() {
                    break; // lost a race for the number: try the next
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = child.kill();
            let _ = child.wait();
        }
        panic!("could not start Xvfb on any display from :{base}");
    }

    fn ashlar(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_ashlar"))
            .args(args)
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_CACHE_HOME", cache_dir())
            .output()
            .expect("run ashlar")
    }
}

/// A headless weston (Wayland) with a runtime directory of its own, killed on drop.
struct Weston {
    child: Child,
    runtime: PathBuf,
    socket: String,
}

impl Weston {
    fn start() -> Weston {
        // Short: the socket's path must fit a sockaddr_un (108 bytes).
        let runtime = std::env::temp_dir().join(format!("ashlar-weston-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&runtime);
        std::fs::create_dir_all(&runtime).expect("weston runtime dir");
        // The compositor requires its runtime directory private.
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700)).unwrap();
        let socket = "wayland-ashlar-test".to_string();
        let child = Command::new("weston")
            .args([
                "--backend=headless-backend.so",
                "--no-config",
                "--idle-time=0",
                "--width=1024",
                "--height=768",
            ])
            .arg(format!("--socket={socket}"))
            .env("XDG_RUNTIME_DIR", &runtime)
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("DISPLAY")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!("weston: {e} (run tools/setup-debian.sh: the Wayland tests need it)")
            });
        let mut w = Weston {
            child,
            runtime,
            socket,
        };
        let path = w.runtime.join(&w.socket);
        let t0 = Instant::now();
        while !path.exists() {
            if let Ok(Some(s)) = w.child.try_wait() {
                panic!("weston exited: {s}");
            }
            assert!(
                t0.elapsed() < Duration::from_secs(20),
                "weston did not start"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        w
    }

    fn ashlar(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_ashlar"))
            .args(args)
            .env("XDG_RUNTIME_DIR", &self.runtime)
            .env("WAYLAND_DISPLAY", &self.socket)
            .env_remove("DISPLAY")
            .env("XDG_CACHE_HOME", cache_dir())
            .output()
            .expect("run ashlar")
    }
}

impl Drop for Weston {
    fn drop(&mut self) {
        stop(&mut self.child);
        let _ = std::fs::remove_dir_all(&self.runtime);
    }
}

/// SIGTERM, so the server removes its lock file and socket; SIGKILL if it lingers.
fn stop(child: &mut Child) {
    // SAFETY: plain syscall on our own child's pid.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) };
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(5) {
        if let Ok(Some(_)) = child.try_wait() {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        stop(&mut self.child);
    }
}

fn cache_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("view")
        .join("cache");
    std::fs::create_dir_all(&d).expect("cache dir");
    d
}

fn scratch(tag: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("view")
        .join(tag);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn ok(o: &Output, what: &str) -> String {
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{what}: {:?}\nstdout:\n{out}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

fn png(p: &Path) -> image::RgbaImage {
    image::open(p)
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .to_rgba8()
}

/// Every technique through the swapchain, five frames each (the fifth reuses the first
/// swapchain image: four images on lavapipe), validation on: the fifth frame read back from
/// its swapchain image matches the offscreen capture's fifth frame.
#[test]
fn every_technique_through_the_swapchain_matches_its_offscreen_capture() {
    let x = Xvfb::start();
    let shots = scratch("all-view");
    let caps = scratch("all-capture");
    let size = "64x64";
    let o = x.ashlar(&[
        "--validation",
        "view",
        "--all",
        "--size",
        size,
        "--frames",
        "5",
        "--exit",
        "--screenshot",
        shots.to_str().unwrap(),
    ]);
    let log = ok(&o, "view --all");
    let o = x.ashlar(&[
        "--validation",
        "capture",
        "--all",
        "--size",
        size,
        "--frames",
        "5",
        "--out",
        caps.to_str().unwrap(),
    ]);
    ok(&o, "capture --all");
    let names: Vec<String> = log
        .lines()
        .filter_map(|l| l.strip_suffix(".png"))
        .filter_map(|l| l.rsplit('/').next())
        .map(str::to_string)
        .collect();
    let registered = renderer::techniques::registry().len();
    assert_eq!(
        names.len(),
        registered,
        "one screenshot per technique\n{log}"
    );
    let mut bad = Vec::new();
    for name in &names {
        let presented = png(&shots.join(format!("{name}.png")));
        let offscreen = png(&caps.join(format!("{name}-0005.png")));
        if let Err(e) = tests::compare(&offscreen, &presented) {
            bad.push(format!("{name}: {}", e.message));
        }
    }
    assert!(
        bad.is_empty(),
        "presented differs from offscreen:\n{}",
        bad.join("\n")
    );
}

/// A resize between frames: the swapchain is recreated at the new size, the technique is
/// rebuilt on the new images, and the frames after it match offscreen frames of that size.
#[test]
fn resizing_the_window_recreates_the_swapchain() {
    let x = Xvfb::start();
    let dir = scratch("resize");
    let shot = dir.join("after.png");
    let o = x.ashlar(&[
        "--validation",
        "view",
        "torus-lit",
        "--size",
        "96x96",
        "--frames",
        "8",
        "--exit",
        "--resize",
        "3:120x72",
        "--screenshot",
        shot.to_str().unwrap(),
    ]);
    let log = ok(&o, "view with a resize");
    assert!(log.contains("swapchain 96x96"), "{log}");
    let recreated: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("swapchain "))
        .collect();
    assert!(
        recreated.iter().any(|l| l.contains("120x72")),
        "no recreation at 120x72:\n{log}"
    );
    let presented = png(&shot);
    assert_eq!(presented.dimensions(), (120, 72));
    let cap = dir.join("cap.png");
    let o = x.ashlar(&[
        "capture",
        "torus-lit",
        "--size",
        "120x72",
        "--time",
        &format!("{}", 7.0f32 / 60.0),
        "-o",
        cap.to_str().unwrap(),
    ]);
    ok(&o, "capture at the new size");
    if let Err(e) = tests::compare(&png(&cap), &presented) {
        panic!("after the resize: {}", e.message);
    }
}

/// On Wayland (weston headless): the surface leaves the extent to the swapchain, which follows
/// the window; frames through it match the offscreen ones, before and after a resize.
#[test]
fn on_wayland_the_swapchain_follows_the_window() {
    let w = Weston::start();
    let dir = scratch("wayland");
    let names = ["torus-lit", "deferred", "toon", "filter-sobel"];
    let mut args = vec!["--validation", "view"];
    args.extend(names);
    let shots = dir.join("shots");
    let shots_arg = shots.to_str().unwrap().to_string();
    args.extend([
        "--size",
        "64x64",
        "--frames",
        "6",
        "--exit",
        "--screenshot",
        &shots_arg,
    ]);
    let log = ok(&w.ashlar(&args), "view on wayland");
    let caps = dir.join("caps");
    let caps_arg = caps.to_str().unwrap().to_string();
    let mut cargs = vec!["capture"];
    cargs.extend(names);
    cargs.extend(["--size", "64x64", "--frames", "6", "--out", &caps_arg]);
    ok(&w.ashlar(&cargs), "capture");
    for name in names {
        let presented = png(&shots.join(format!("{name}.png")));
        let offscreen = png(&caps.join(format!("{name}-0006.png")));
        if let Err(e) = tests::compare(&offscreen, &presented) {
            panic!("{name} on wayland: {}\n{log}", e.message);
        }
    }
    let shot = dir.join("after.png");
    let log = ok(
        &w.ashlar(&[
            "--validation",
            "view",
            "knot-textured",
            "--size",
            "80x80",
            "--frames",
            "7",
            "--exit",
            "--resize",
            "2:100x60",
            "--screenshot",
            shot.to_str().unwrap(),
        ]),
        "view with a resize on wayland",
    );
    assert!(log.contains("swapchain 2: 100x60"), "{log}");
    let cap = dir.join("cap.png");
    ok(
        &w.ashlar(&[
            "capture",
            "knot-textured",
            "--size",
            "100x60",
            "--time",
            &format!("{}", 6.0f32 / 60.0),
            "-o",
            cap.to_str().unwrap(),
        ]),
        "capture at the new size",
    );
    if let Err(e) = tests::compare(&png(&cap), &png(&shot)) {
        panic!("after the resize on wayland: {}", e.message);
    }
}

/// Keys and the mouse, sent through the X server's XTEST extension (xdotool) to the focused
/// window: `s` writes a screenshot, a left-drag turns the scene (the next screenshot differs),
/// `]` steps the first numeric parameter, `h` lists the keys, `q` quits with exit 0.
#[test]
fn keys_and_the_mouse_drive_the_viewer() {
    use std::io::{BufRead, BufReader};
    let x = Xvfb::start();
    let dir = scratch("keys");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["--validation", "view", "torus-lit", "filter-sobel"])
        .args(["--size", "96x96", "--out", dir.to_str().unwrap()])
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_CACHE_HOME", cache_dir())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run ashlar");
    let (tx, rx) = std::sync::mpsc::channel::<String>();
    let stdout = child.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut seen = Vec::new();
    let mut wait_for = |want: &str| -> String {
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(60) {
            if let Ok(l) = rx.recv_timeout(Duration::from_millis(100)) {
                seen.push(l.clone());
                if l.contains(want) {
                    return l;
                }
            }
        }
        panic!("no line with '{want}' in:\n{}", seen.join("\n"));
    };
    let xdo = |args: &[&str]| {
        let o = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &x.display)
            .output()
            .expect("xdotool (tools/setup-debian.sh installs it)");
        assert!(o.status.success(), "xdotool {args:?}: {o:?}");
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    };
    wait_for("view: torus-lit");
    let wid = xdo(&["search", "--sync", "--name", "ashlar view"]);
    let wid = wid.lines().next().unwrap().to_string();
    xdo(&["windowfocus", "--sync", &wid]);
    // Frozen clock, so only the mouse changes the frame.
    xdo(&["key", "p"]);
    wait_for("paused");
    xdo(&["key", "s"]);
    let first = wait_for("screenshot: ");
    xdo(&["mousemove", "--window", &wid, "30", "30"]);
    xdo(&["mousedown", "1"]);
    xdo(&["mousemove", "--window", &wid, "70", "55"]);
    xdo(&["mouseup", "1"]);
    std::thread::sleep(Duration::from_millis(300));
    xdo(&["key", "s"]);
    let second = wait_for("screenshot: ");
    let path = |l: &str| PathBuf::from(l.trim_start_matches("screenshot: "));
    let (a, b) = (png(&path(&first)), png(&path(&second)));
    assert_eq!(a.dimensions(), (96, 96));
    assert!(
        tests::compare(&a, &b).is_err(),
        "the drag did not turn the torus"
    );
    xdo(&["key", "bracketright"]);
    wait_for("torus-lit: ka = ");
    xdo(&["key", "h"]);
    wait_for("left-drag");
    // The next technique ignores the mouse, and says so.
    xdo(&["key", "n"]);
    wait_for("view: filter-sobel");
    xdo(&["mousemove", "--window", &wid, "30", "30"]);
    xdo(&["mousedown", "1"]);
    xdo(&["mousemove", "--window", &wid, "60", "40"]);
    wait_for("filter-sobel: the mouse does nothing here");
    xdo(&["mouseup", "1"]);
    xdo(&["key", "q"]);
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{o:?}");
}

/// The interactive viewer (no --frames) runs until told to stop: Ctrl-C closes the window
/// and exits 130 with one line.
#[test]
fn ctrl_c_closes_the_interactive_viewer() {
    use std::io::BufRead;
    let x = Xvfb::start();
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["--validation", "view", "torus-lit", "--size", "64x64"])
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_CACHE_HOME", cache_dir())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run ashlar");
    let mut first = String::new();
    std::io::BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("view: torus-lit"), "{first}");
    // Let it render for a while.
    std::thread::sleep(Duration::from_millis(700));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the viewer stopped by itself"
    );
    // SAFETY: plain syscall on our own child's pid.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim(), "interrupted: view stopped", "{err}");
}

#[test]
fn without_a_display_view_exits_1_naming_what_is_missing() {
    let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["view", "torus-lit", "--frames", "1", "--exit"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("run ashlar");
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(
        err.contains("no display") && err.contains("DISPLAY") && err.contains("WAYLAND_DISPLAY"),
        "{err}"
    );
    // bench --present says the same.
    let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["bench", "torus-lit", "--present", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("run ashlar");
    assert_eq!(o.status.code(), Some(1), "{o:?}");
}

#[test]
fn bad_view_arguments_are_usage_errors_before_any_window() {
    for args in [
        &["view", "no-such-technique"][..],
        &["view", "torus-lit", "--present-mode", "vsync"],
        &["view", "torus-lit", "--frames", "0"],
        &["view", "torus-lit", "--size", "0x10"],
        &["view"],
        &["view", "torus-lit", "--frames", "2", "--resize", "2:wide"],
        &[
            "view",
            "torus-lit",
            "--frames",
            "2",
            "--screenshot",
            "/tmp/x.exr",
        ],
        &["bench", "torus-lit", "--present", "--present-mode", "vsync"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
            .args(args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .expect("run ashlar");
        assert_eq!(o.status.code(), Some(2), "{args:?}: {o:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// `bench --present` runs the techniques offscreen and through the swapchain, alternating, and
/// reports both (figures are the bench's business, not the test's: only that both exist).
#[test]
fn bench_present_reports_presented_and_offscreen_fps() {
    let x = Xvfb::start();
    let dir = scratch("bench");
    let json = dir.join("present.json");
    let o = x.ashlar(&[
        "--validation",
        "bench",
        "torus-lit",
        "vkmark-clear",
        "--present",
        "--present-mode",
        "immediate",
        "--size",
        "64x64",
        "--frames",
        "4",
        "--warmup",
        "1",
        "--repeat",
        "2",
        "--json",
        json.to_str().unwrap(),
    ]);
    let table = ok(&o, "bench --present");
    assert!(table.contains("presented/s"), "{table}");
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&json).expect("json")).expect("valid json");
    assert_eq!(doc["schema"], "ashlar-bench-present");
    let results = doc["results"].as_array().expect("results");
    assert_eq!(results.len(), 2);
    for r in results {
        for k in ["offscreen_fps", "presented_fps"] {
            assert!(r[k].as_f64().is_some_and(|f| f > 0.0), "{k}: {r}");
        }
        assert_eq!(r["presented_runs_fps"].as_array().map(Vec::len), Some(2));
        assert_eq!(r["presented_width"], 64);
    }
}
