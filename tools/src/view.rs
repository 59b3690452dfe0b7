//! `ashlar view` and `ashlar bench --present`: a winit window, a [`Context`] made for its
//! handles, and a [`Presenter`] rendering the technique into its swapchain. Chapter 7's
//! callbacks live here: reshape (the window's `Resized`, which recreates the swapchain),
//! display (`RedrawRequested`, one acquired-rendered-presented frame), keys, mouse and idle
//! (`about_to_wait` asks for the next frame); 9.8's drag rotation and 9.9's wheel zoom reach
//! the technique through the frame loop's interaction.
use crate::{Failure, ViewPlan};
use renderer::bench::{BenchOptions, BenchReport};
use renderer::present::Presenter;
use renderer::scene::MouseRotation;
use renderer::technique::{ParamKind, Params, TechniqueInfo};
use renderer::vk::{vk, Context, ContextOptions, PresentMode, WindowHandles};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key as WKey, NamedKey};
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

/// What `h` prints.
pub const HELP: &str = "\
keys:
  left-drag     turn the object (9.8: x by the vertical, z by the horizontal motion)
  wheel         move the eye toward / away from the scene (9.9: 0.5 along each axis a notch)
  r             reset the rotation and the zoom
  left / right  time -/+ 1/60 s (one frame)
  down / up     time -/+ 1 s
  p             pause / resume the clock
  [ / ]         first numeric parameter down / up (1/20 of its range; ints by 1)
  n / N         next / previous technique
  s             screenshot of the next frame, read back from the swapchain image
  h             this list
  q / Esc       quit";

/// Exit 1 with what is missing when there is no display to open a window on.
pub fn check_display() -> Result<(), Failure> {
    check_display_in(|v| std::env::var_os(v))
}

/// [`check_display`] with the environment given.
pub fn check_display_in(var: impl Fn(&str) -> Option<std::ffi::OsString>) -> Result<(), Failure> {
    let set = |v: &str| var(v).is_some_and(|s| !s.is_empty());
    if set("WAYLAND_DISPLAY") || set("WAYLAND_SOCKET") || set("DISPLAY") {
        return Ok(());
    }
    Err(Failure::Runtime(
        "no display: neither WAYLAND_DISPLAY nor DISPLAY is set; a window needs a Wayland or \
         X11 server (a desktop session, or headless Xvfb: xvfb-run -a ashlar view NAME), and \
         `ashlar capture` renders without one"
            .into(),
    ))
}

/// A key, whatever the window system.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Key {
    Char(String),
    Escape,
    Left,
    Right,
    Up,
    Down,
}

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Quit,
    Pause,
    /// Move the clock by this many seconds.
    Time(f32),
    /// Step the first numeric parameter down (-1) or up (+1).
    Param(i32),
    Screenshot,
    Help,
    /// Next (+1) or previous (-1) technique.
    Technique(i32),
    ResetView,
}

pub fn action(key: &Key) -> Option<Action> {
    Some(match key {
        Key::Escape => Action::Quit,
        Key::Left => Action::Time(-1.0 / 60.0),
        Key::Right => Action::Time(1.0 / 60.0),
        Key::Down => Action::Time(-1.0),
        Key::Up => Action::Time(1.0),
        Key::Char(c) => match c.as_str() {
            "q" | "Q" => Action::Quit,
            "p" | "P" => Action::Pause,
            "[" => Action::Param(-1),
            "]" => Action::Param(1),
            "s" | "S" => Action::Screenshot,
            "h" | "H" | "?" => Action::Help,
            "n" => Action::Technique(1),
            "N" => Action::Technique(-1),
            "r" | "R" => Action::ResetView,
            _ => return None,
        },
    })
}

/// `[` / `]`: the technique's first float or int parameter moved by `dir` steps (1/20 of a
/// float's range, 1 for an int) and clamped to its range; `None` when it has no such
/// parameter. Returns the parameter's name, its new value and the new parameters.
pub fn step_param(
    info: &TechniqueInfo,
    params: &Params,
    dir: i32,
) -> Result<Option<(&'static str, String, Params)>, Failure> {
    let Some(spec) = info
        .params
        .iter()
        .find(|p| matches!(p.kind, ParamKind::Float { .. } | ParamKind::Int { .. }))
    else {
        return Ok(None);
    };
    let value = match spec.kind {
        ParamKind::Float { min, max } => {
            let step = (max - min) / 20.0;
            let v = (params.f64(spec.name) + step * f64::from(dir)).clamp(min, max);
            // Rounded to the step's precision, so repeated steps do not accumulate noise.
            format!("{}", (v * 1e6).round() / 1e6)
        }
        ParamKind::Int { min, max } => (params.int(spec.name) + i64::from(dir))
            .clamp(min, max)
            .to_string(),
        _ => return Ok(None),
    };
    let mut pairs: Vec<(String, String)> = params
        .pairs()
        .into_iter()
        .filter(|(k, _)| k != spec.name)
        .collect();
    pairs.push((spec.name.to_string(), value.clone()));
    Ok(Some((spec.name, value, Params::new(info, &pairs)?)))
}

/// The first file `dir/NAME-view-NNNN.png` not there yet.
pub fn screenshot_path(dir: &Path, name: &str) -> PathBuf {
    (1u32..)
        .map(|i| dir.join(format!("{name}-view-{i:04}.png")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| dir.join(format!("{name}-view.png")))
}

/// The clock frames are rendered at: scripted (t = start + i/60), or real time with pause.
struct Clock {
    t: f32,
    paused: bool,
    last: Instant,
}

impl Clock {
    fn tick(&mut self) -> f32 {
        let now = Instant::now();
        if !self.paused {
            self.t += (now - self.last).as_secs_f32();
        }
        self.last = now;
        self.t
    }
}

/// Frames/s and GPU time over the last half second, for the title and the terminal.
#[derive(Default)]
struct Stats {
    since: Option<Instant>,
    presented: u32,
    gpu_ms: Vec<f64>,
    /// The last window's figures.
    fps: f64,
    gpu_median_ms: f64,
}

impl Stats {
    /// Counts a presented frame; true when the window's figures were just updated.
    fn presented(&mut self) -> bool {
        let now = Instant::now();
        let since = *self.since.get_or_insert(now);
        self.presented += 1;
        let dt = (now - since).as_secs_f64();
        if dt < 0.5 {
            return false;
        }
        self.fps = f64::from(self.presented) / dt;
        if !self.gpu_ms.is_empty() {
            self.gpu_median_ms = renderer::bench::Summary::of(&self.gpu_ms).median;
        }
        self.gpu_ms.clear();
        self.presented = 0;
        self.since = Some(now);
        true
    }
}

/// Everything that exists while the window is open. The presenter (and through it the
/// context, which holds the window's surface) goes before the window.
struct Live {
    presenter: Presenter,
    window: Window,
    index: usize,
    /// Frames presented of the current technique.
    frames: u32,
    rotation: MouseRotation,
    dragging: bool,
    cursor: (f32, f32),
    zoom: f32,
    clock: Clock,
    stats: Stats,
    /// Screenshot requested by `s` (or the scripted last frame): taken by the next frame.
    shot: Option<PathBuf>,
    /// Screenshots requested of frames in flight, oldest first (only their frames come back
    /// with pixels).
    shots: std::collections::VecDeque<PathBuf>,
    said_no_mouse: bool,
    /// Per technique of a scripted run: frames, wall seconds, median GPU ms.
    summary: Vec<(&'static str, u32, f64, Vec<f64>)>,
    started: Instant,
}

pub struct ViewApp {
    plan: ViewPlan,
    options: ContextOptions,
    live: Option<Live>,
    /// The first error; the loop exits on it.
    pub error: Option<Failure>,
}

fn title(live: &Live) -> String {
    let info = live.presenter.info();
    let e = live.presenter.swapchain().extent();
    format!(
        "ashlar view: {} (\u{a7}{}), {:.1} fps, GPU {:.2} ms, {}x{} {}",
        info.name,
        info.section,
        live.stats.fps,
        live.stats.gpu_median_ms,
        e.width,
        e.height,
        live.presenter.swapchain().present_mode().name()
    )
}

fn say(line: &str) {
    let mut out = std::io::stdout();
    let _ = writeln!(out, "{line}");
    let _ = out.flush();
}

impl ViewApp {
    pub fn new(plan: ViewPlan, options: ContextOptions) -> ViewApp {
        ViewApp {
            plan,
            options,
            live: None,
            error: None,
        }
    }

    fn fail(&mut self, el: &ActiveEventLoop, f: Failure) {
        if self.error.is_none() {
            self.error = Some(f);
        }
        el.exit();
    }

    fn open(&mut self, el: &ActiveEventLoop) -> Result<(), Failure> {
        let size = self.plan.size;
        let first = self.plan.techniques[0];
        let (window, handles) =
            open_window(el, &format!("ashlar view: {}", first.name), size, true)?;
        let mut options = self.options.clone();
        options.window = Some(handles);
        let ctx = Context::new(&options)?;
        let inner = window.inner_size();
        let extent = vk::Extent2D {
            width: inner.width,
            height: inner.height,
        };
        let presenter = Presenter::new(
            &ctx,
            first,
            self.plan.params[0].clone(),
            extent,
            self.plan.mode,
            self.plan.samples,
        )?;
        let sc = presenter.swapchain();
        say(&format!(
            "view: {} (\u{a7}{}) on {}; swapchain {}x{} {:?}, {} images, {}",
            first.name,
            first.section,
            ctx.device_name(),
            sc.extent().width,
            sc.extent().height,
            sc.format(),
            sc.images().len(),
            sc.present_mode().name()
        ));
        if self.plan.frames.is_none() {
            say("h lists the keys");
        }
        self.live = Some(Live {
            presenter,
            window,
            index: 0,
            frames: 0,
            rotation: MouseRotation::default(),
            dragging: false,
            cursor: (0.0, 0.0),
            zoom: 0.0,
            clock: Clock {
                t: self.plan.time,
                paused: false,
                last: Instant::now(),
            },
            stats: Stats::default(),
            shot: None,
            shots: Default::default(),
            said_no_mouse: false,
            summary: Vec::new(),
            started: Instant::now(),
        });
        Ok(())
    }

    /// Switches to technique `index` (frames in flight finish first).
    fn switch(&mut self, index: usize) -> Result<(), Failure> {
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let info = self.plan.techniques[index];
        live.presenter
            .set_technique(info, self.plan.params[index].clone())?;
        self.save_finished_now()?;
        let live = self.live.as_mut().ok_or(Failure::Quiet)?;
        live.index = index;
        live.frames = 0;
        live.said_no_mouse = false;
        live.clock.t = self.plan.time;
        live.started = Instant::now();
        say(&format!("view: {} (\u{a7}{})", info.name, info.section));
        Ok(())
    }

    fn save_finished_now(&mut self) -> Result<(), Failure> {
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let finished = live.presenter.finish()?;
        write_shots(live, finished)
    }

    /// One frame: acquire, render, present; then what its completion brought.
    fn redraw(&mut self, el: &ActiveEventLoop) -> Result<(), Failure> {
        let plan_frames = self.plan.frames;
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let scripted = plan_frames.is_some_and(|n| live.frames < n);
        let time = if scripted {
            self.plan.time + live.frames as f32 / 60.0
        } else {
            live.clock.tick()
        };
        if scripted && live.frames == 0 {
            live.summary
                .push((live.presenter.info().name, 0, 0.0, Vec::new()));
            live.started = Instant::now();
        }
        let last_scripted = plan_frames.is_some_and(|n| live.frames + 1 == n);
        if last_scripted {
            if let Some(p) = &self.plan.screenshot {
                let path = if self.plan.techniques.len() == 1 {
                    p.clone()
                } else {
                    std::fs::create_dir_all(p)
                        .map_err(|e| Failure::Runtime(format!("{}: {e}", p.display())))?;
                    p.join(format!("{}.png", live.presenter.info().name))
                };
                live.shot = Some(path);
            }
        }
        let shot = live.shot.take();
        let step = live.presenter.frame(time, shot.is_some())?;
        if let Some(why) = step.recreated {
            let e = live.presenter.swapchain().extent();
            say(&format!(
                "swapchain {}: {}x{} ({})",
                live.presenter.swapchain().generation(),
                e.width,
                e.height,
                why.name()
            ));
        }
        if step.presented {
            if let Some(path) = shot {
                live.shots.push_back(path);
            }
            live.frames += 1;
            if live.stats.presented() {
                live.window.set_title(&title(live));
            }
        } else if let Some(path) = shot {
            live.shot = Some(path);
        }
        write_shots(live, step.finished)?;
        live.presenter.context().check_validation_if_enabled()?;
        if !live.said_no_mouse && live.dragging && !live.presenter.interaction_used() {
            live.said_no_mouse = true;
            say(&format!(
                "{}: the mouse does nothing here (no 3D camera)",
                live.presenter.info().name
            ));
        }
        // The scripted resize.
        if let Some((at, size)) = self.plan.resize {
            if scripted && live.frames == at {
                let got = live
                    .window
                    .request_inner_size(PhysicalSize::new(size.width, size.height));
                if let Some(s) = got {
                    live.presenter.resized(vk::Extent2D {
                        width: s.width,
                        height: s.height,
                    });
                }
            }
        }
        if plan_frames.is_some_and(|n| scripted && live.frames == n) {
            let finished = live.presenter.finish()?;
            write_shots(live, finished)?;
            if let Some(s) = live.summary.last_mut() {
                s.1 = live.frames;
                s.2 = live.started.elapsed().as_secs_f64();
            }
            let (name, n, secs, gpu) = live.summary.last().cloned().unwrap_or_default();
            say(&format!(
                "{name}: {n} frames presented in {secs:.2} s ({:.1} fps), GPU median {:.3} ms",
                f64::from(n) / secs.max(1e-9),
                renderer::bench::Summary::of(&gpu).median
            ));
            live.clock.t = time;
            live.clock.paused = true;
            let next = live.index + 1;
            if self.plan.exit {
                if next < self.plan.techniques.len() {
                    self.switch(next)?;
                } else {
                    el.exit();
                }
            }
        }
        Ok(())
    }

    fn key(&mut self, el: &ActiveEventLoop, key: &Key) -> Result<(), Failure> {
        let Some(a) = action(key) else {
            return Ok(());
        };
        let n = self.plan.techniques.len();
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        match a {
            Action::Quit => el.exit(),
            Action::Pause => {
                live.clock.tick();
                live.clock.paused = !live.clock.paused;
                say(if live.clock.paused {
                    "paused"
                } else {
                    "running"
                });
            }
            Action::Time(dt) => {
                live.clock.tick();
                live.clock.t += dt;
                say(&format!("t = {:.3} s", live.clock.t));
            }
            Action::Help => say(HELP),
            Action::Screenshot => {
                let path = screenshot_path(&self.plan.out, live.presenter.info().name);
                live.shot = Some(path);
            }
            Action::ResetView => {
                live.rotation = MouseRotation::default();
                live.zoom = 0.0;
                live.presenter
                    .set_interaction(live.rotation.matrix(), live.zoom);
            }
            Action::Param(dir) => {
                let info = live.presenter.info();
                match step_param(info, live.presenter.params(), dir)? {
                    None => say(&format!("{}: no numeric parameter", info.name)),
                    Some((name, value, params)) => {
                        live.presenter.set_technique(info, params.clone())?;
                        self.plan.params[live.index] = params;
                        say(&format!("{}: {name} = {value}", info.name));
                        self.save_finished_now()?;
                    }
                }
            }
            Action::Technique(d) => {
                let next = (live.index as i64 + i64::from(d)).rem_euclid(n as i64) as usize;
                if next != live.index {
                    self.switch(next)?;
                }
            }
        }
        Ok(())
    }
}

/// Counts the GPU time of `finished` and writes the screenshots among them (the frames that
/// carry pixels).
fn write_shots(
    live: &mut Live,
    finished: Vec<renderer::frames::FrameResult>,
) -> Result<(), Failure> {
    for r in finished {
        let ms = r.passes.iter().map(|p| p.gpu_ns).sum::<f64>() / 1e6;
        live.stats.gpu_ms.push(ms);
        if let Some(s) = live.summary.last_mut() {
            s.3.push(ms);
        }
        let Some(image) = r.image else { continue };
        let Some(path) = live.shots.pop_front() else {
            continue;
        };
        renderer::vk::readback::save(&image.into_pixels()?, &path)?;
        say(&format!("screenshot: {}", path.display()));
    }
    Ok(())
}

impl ApplicationHandler for ViewApp {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.live.is_some() {
            return;
        }
        el.set_control_flow(ControlFlow::Poll);
        if let Err(f) = self.open(el) {
            self.fail(el, f);
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let r = match event {
            WindowEvent::CloseRequested => {
                el.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                if let Some(live) = &mut self.live {
                    live.presenter.resized(vk::Extent2D {
                        width: size.width,
                        height: size.height,
                    });
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.redraw(el),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                let key = match &event.logical_key {
                    WKey::Named(NamedKey::Escape) => Some(Key::Escape),
                    WKey::Named(NamedKey::ArrowLeft) => Some(Key::Left),
                    WKey::Named(NamedKey::ArrowRight) => Some(Key::Right),
                    WKey::Named(NamedKey::ArrowUp) => Some(Key::Up),
                    WKey::Named(NamedKey::ArrowDown) => Some(Key::Down),
                    WKey::Character(c) => Some(Key::Char(c.to_string())),
                    _ => None,
                };
                match key {
                    Some(k) => self.key(el, &k),
                    None => Ok(()),
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => {
                if let Some(live) = &mut self.live {
                    live.dragging = state == ElementState::Pressed;
                    if live.dragging {
                        live.rotation.press(live.cursor.0, live.cursor.1);
                    }
                }
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some(live) = &mut self.live {
                    live.cursor = (position.x as f32, position.y as f32);
                    if live.dragging {
                        live.rotation.drag(live.cursor.0, live.cursor.1);
                        live.presenter
                            .set_interaction(live.rotation.matrix(), live.zoom);
                    }
                }
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } => {
                if let Some(live) = &mut self.live {
                    // Wheel up (positive) moves the eye toward the scene.
                    let notches = match delta {
                        MouseScrollDelta::LineDelta(_, y) => y,
                        MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                    };
                    live.zoom -= notches;
                    live.presenter
                        .set_interaction(live.rotation.matrix(), live.zoom);
                }
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(f) = r {
            self.fail(el, f);
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        // Ctrl-C (SIGINT) or SIGTERM: close the window, exit 128 + signal.
        if let Some(e) = renderer::capture::stop_error("view") {
            self.fail(el, e.into());
            return;
        }
        // Idle: the next frame (chapter 7's idle callback).
        if let Some(live) = &self.live {
            live.window.request_redraw();
        }
    }
}

/// A window of `size` (physical pixels) and its raw handles for the Vulkan surface.
fn open_window(
    el: &ActiveEventLoop,
    title: &str,
    size: vk::Extent2D,
    resizable: bool,
) -> Result<(Window, WindowHandles), Failure> {
    let attrs = Window::default_attributes()
        .with_title(title)
        .with_inner_size(PhysicalSize::new(size.width, size.height))
        .with_resizable(resizable);
    let window = el
        .create_window(attrs)
        .map_err(|e| Failure::Runtime(format!("cannot open a window: {e}")))?;
    let handles = WindowHandles {
        display: window
            .display_handle()
            .map_err(|e| Failure::Runtime(format!("the window has no display handle: {e}")))?
            .as_raw(),
        window: window
            .window_handle()
            .map_err(|e| Failure::Runtime(format!("the window has no window handle: {e}")))?
            .as_raw(),
    };
    Ok((window, handles))
}

fn event_loop() -> Result<EventLoop<()>, Failure> {
    check_display()?;
    EventLoop::new().map_err(|e| Failure::Runtime(format!("cannot open the display: {e}")))
}

/// `ashlar view`: runs until the window closes (or the scripted frames end with `--exit`).
pub fn view(plan: ViewPlan, options: ContextOptions) -> Result<(), Failure> {
    let el = event_loop()?;
    let mut app = ViewApp::new(plan, options);
    el.run_app(&mut app)
        .map_err(|e| Failure::Runtime(format!("window event loop: {e}")))?;
    if let Some(live) = &app.live {
        live.presenter.context().check_validation_if_enabled()?;
    }
    match app.error.take() {
        Some(f) => Err(f),
        None => Ok(()),
    }
}

/// One technique of `bench --present`: offscreen and presented, each the median over runs.
pub struct PresentedBench {
    pub offscreen: Vec<BenchReport>,
    pub presented: Vec<BenchReport>,
}

/// `bench --present`'s window: opens it, then runs `body` with a presenter for it and an
/// offscreen context, all inside the event loop's first `resumed`.
struct BenchApp<'a> {
    size: vk::Extent2D,
    mode: PresentMode,
    samples: u32,
    options: ContextOptions,
    first: &'static TechniqueInfo,
    first_params: Params,
    body: &'a mut dyn FnMut(&mut Presenter) -> Result<(), Failure>,
    result: Option<Result<(), Failure>>,
}

impl ApplicationHandler for BenchApp<'_> {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.result.is_some() {
            return;
        }
        let r = (|| {
            let (window, handles) = open_window(el, "ashlar bench --present", self.size, false)?;
            let mut options = self.options.clone();
            options.window = Some(handles);
            let ctx = Context::new(&options)?;
            let inner = window.inner_size();
            let mut presenter = Presenter::new(
                &ctx,
                self.first,
                self.first_params.clone(),
                vk::Extent2D {
                    width: inner.width,
                    height: inner.height,
                },
                self.mode,
                self.samples,
            )?;
            let r = (self.body)(&mut presenter);
            ctx.check_validation_if_enabled()?;
            drop(presenter);
            drop(ctx);
            drop(window);
            r
        })();
        self.result = Some(r);
        el.exit();
    }

    fn window_event(&mut self, _el: &ActiveEventLoop, _id: WindowId, _event: WindowEvent) {}
}

/// Runs `body` with a presenter on a fresh window of `size` (for `bench --present`).
#[allow(clippy::too_many_arguments)]
pub fn with_presenter(
    size: vk::Extent2D,
    mode: PresentMode,
    samples: u32,
    options: ContextOptions,
    first: &'static TechniqueInfo,
    first_params: Params,
    body: &mut dyn FnMut(&mut Presenter) -> Result<(), Failure>,
) -> Result<(), Failure> {
    let el = event_loop()?;
    let mut app = BenchApp {
        size,
        mode,
        samples,
        options,
        first,
        first_params,
        body,
        result: None,
    };
    el.run_app(&mut app)
        .map_err(|e| Failure::Runtime(format!("window event loop: {e}")))?;
    app.result
        .unwrap_or_else(|| Err(Failure::Runtime("the window never opened".into())))
}

/// `bench --present`: the same frames offscreen (its own context) and presented, runs
/// alternating, `repeat` times.
#[allow(clippy::too_many_arguments)]
pub fn bench_present(
    techniques: &[&'static TechniqueInfo],
    params: &[Params],
    opts: &BenchOptions,
    repeat: u32,
    mode: PresentMode,
    options: ContextOptions,
    offscreen: &Context,
) -> Result<PresentedBench, Failure> {
    let mut out = PresentedBench {
        offscreen: Vec::new(),
        presented: Vec::new(),
    };
    let first = *techniques
        .first()
        .ok_or_else(|| Failure::Usage("bench --present: no technique".into()))?;
    let mut body = |presenter: &mut Presenter| -> Result<(), Failure> {
        for _ in 0..repeat.max(1) {
            for (info, p) in techniques.iter().zip(params) {
                out.offscreen
                    .push(renderer::bench::bench(offscreen, info, p, opts)?);
                offscreen.check_validation_if_enabled()?;
                out.presented.push(renderer::bench::bench_presenting(
                    presenter,
                    info,
                    p,
                    opts,
                    &mut |_, _| {},
                )?);
            }
        }
        Ok(())
    };
    with_presenter(
        opts.extent,
        mode,
        opts.samples,
        options,
        first,
        params[0].clone(),
        &mut body,
    )?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_do_what_the_help_says() {
        let c = |s: &str| action(&Key::Char(s.into()));
        assert_eq!(c("q"), Some(Action::Quit));
        assert_eq!(action(&Key::Escape), Some(Action::Quit));
        assert_eq!(c("p"), Some(Action::Pause));
        assert_eq!(c("["), Some(Action::Param(-1)));
        assert_eq!(c("]"), Some(Action::Param(1)));
        assert_eq!(c("s"), Some(Action::Screenshot));
        assert_eq!(c("h"), Some(Action::Help));
        assert_eq!(c("n"), Some(Action::Technique(1)));
        assert_eq!(c("N"), Some(Action::Technique(-1)));
        assert_eq!(c("r"), Some(Action::ResetView));
        assert_eq!(action(&Key::Right), Some(Action::Time(1.0 / 60.0)));
        assert_eq!(action(&Key::Left), Some(Action::Time(-1.0 / 60.0)));
        assert_eq!(action(&Key::Up), Some(Action::Time(1.0)));
        assert_eq!(c("x"), None);
        // Every key the help names is one `action` knows.
        for k in ["r", "p", "[", "]", "n", "N", "s", "h", "q"] {
            assert!(
                HELP.contains(&format!(" {k} "))
                    || HELP.contains(&format!("{k} /"))
                    || HELP.contains(&format!("/ {k}")),
                "{k} missing from HELP"
            );
            assert!(c(k).is_some(), "{k}");
        }
    }

    #[test]
    fn brackets_step_the_first_numeric_parameter_within_its_range() {
        // A technique whose first numeric parameter is a float.
        let info = renderer::techniques::registry()
            .iter()
            .find(|t| {
                t.params
                    .iter()
                    .find(|p| matches!(p.kind, ParamKind::Float { .. } | ParamKind::Int { .. }))
                    .is_some_and(|p| matches!(p.kind, ParamKind::Float { .. }))
            })
            .expect("a technique with a float parameter");
        let spec = info
            .params
            .iter()
            .find(|p| matches!(p.kind, ParamKind::Float { .. } | ParamKind::Int { .. }))
            .unwrap();
        let ParamKind::Float { min, max } = spec.kind else {
            unreachable!()
        };
        let p0 = Params::new(info, &[]).unwrap();
        let (name, _, p1) = step_param(info, &p0, 1).ok().flatten().unwrap();
        assert_eq!(name, spec.name);
        let want = (p0.f64(name) + (max - min) / 20.0).min(max);
        assert!(
            (p1.f64(name) - want).abs() < 1e-5,
            "{} vs {want}",
            p1.f64(name)
        );
        // Clamped at the top of the range.
        let mut p = p0.clone();
        for _ in 0..40 {
            p = step_param(info, &p, 1).ok().flatten().unwrap().2;
        }
        assert!((p.f64(name) - max).abs() < 1e-9);
        for _ in 0..60 {
            p = step_param(info, &p, -1).ok().flatten().unwrap().2;
        }
        assert!((p.f64(name) - min).abs() < 1e-9);
    }

    #[test]
    fn screenshots_never_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        let a = screenshot_path(dir.path(), "torus");
        assert_eq!(a.file_name().unwrap(), "torus-view-0001.png");
        std::fs::write(&a, b"x").unwrap();
        let b = screenshot_path(dir.path(), "torus");
        assert_eq!(b.file_name().unwrap(), "torus-view-0002.png");
    }

    #[test]
    fn no_display_is_a_clear_runtime_error() {
        let none = |_: &str| None;
        match check_display_in(none) {
            Err(Failure::Runtime(m)) => {
                assert!(
                    m.contains("DISPLAY") && m.contains("WAYLAND_DISPLAY"),
                    "{m}"
                )
            }
            _ => panic!("expected a runtime error"),
        }
        // Empty counts as unset, as winit reads it.
        let empty = |_: &str| Some(std::ffi::OsString::new());
        assert!(check_display_in(empty).is_err());
        for v in ["DISPLAY", "WAYLAND_DISPLAY"] {
            let one = |k: &str| (k == v).then(|| std::ffi::OsString::from(":1"));
            assert!(check_display_in(one).is_ok(), "{v}");
        }
    }
}
