//! The contract between a technique and the drivers: the `Technique` trait, what a technique gets
//! at creation ([`Setup`]) and per frame ([`Frame`]), and typed parameters (`--set key=value`,
//! like glmark2's scene options).
use crate::error::{Error, Result};
use crate::vk::{Access, Attachment, Context, Feature, GpuTimer, Image, Pass, PassTiming, Tracker};
use ash::vk;
use std::collections::BTreeMap;

/// The kind and valid range of a parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    Float {
        min: f64,
        max: f64,
    },
    Int {
        min: i64,
        max: i64,
    },
    Bool,
    Choice(&'static [&'static str]),
    /// A file path; empty means "the built-in default".
    Path,
}

/// One parameter a technique accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    pub name: &'static str,
    pub kind: ParamKind,
    pub default: &'static str,
    pub help: &'static str,
}

/// A number parameter in `min..=max`: the chapters' shorthand for a `ParamKind::Float` spec.
pub const fn float(
    name: &'static str,
    min: f64,
    max: f64,
    default: &'static str,
    help: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float { min, max },
        default,
        help,
    }
}

impl ParamSpec {
    /// The range or choices, for help texts and error messages.
    pub fn domain(&self) -> String {
        match self.kind {
            ParamKind::Float { min, max } => format!("a number in {min}..={max}"),
            ParamKind::Int { min, max } => format!("an integer in {min}..={max}"),
            ParamKind::Bool => "true or false".into(),
            ParamKind::Choice(c) => format!("one of {}", c.join(", ")),
            ParamKind::Path => "a file path".into(),
        }
    }

    fn parse(&self, what: &str, owner: &str, text: &str) -> Result<Value> {
        let bad = || {
            Error::Parameter(format!(
                "bad value '{text}' for parameter '{}' of {what} '{owner}': expected {}",
                self.name,
                self.domain()
            ))
        };
        Ok(match self.kind {
            ParamKind::Float { min, max } => {
                let v: f64 = text.trim().parse().map_err(|_| bad())?;
                if !v.is_finite() || v < min || v > max {
                    return Err(bad());
                }
                Value::Float(v)
            }
            ParamKind::Int { min, max } => {
                let v: i64 = text.trim().parse().map_err(|_| bad())?;
                if v < min || v > max {
                    return Err(bad());
                }
                Value::Int(v)
            }
            ParamKind::Bool => match text.trim() {
                "true" | "1" | "yes" | "on" => Value::Bool(true),
                "false" | "0" | "no" | "off" => Value::Bool(false),
                _ => return Err(bad()),
            },
            ParamKind::Choice(c) => {
                if !c.contains(&text) {
                    return Err(bad());
                }
                Value::Text(text.to_string())
            }
            ParamKind::Path => Value::Text(text.to_string()),
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float(f64),
    Int(i64),
    Bool(bool),
    Text(String),
}

/// Parameter values of one technique instance: defaults overridden by `--set`.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    values: BTreeMap<&'static str, Value>,
}

impl Params {
    /// Validates `sets` (key, value) against the technique's specs.
    pub fn new(info: &TechniqueInfo, sets: &[(String, String)]) -> Result<Params> {
        Params::for_specs(info.name, "technique", info.params, sets)
    }

    /// Validates `sets` against `specs`, the parameters of `what` (`"technique"` or
    /// `"kernel"`) `name`.
    pub fn for_specs(
        name: &str,
        what: &str,
        specs: &'static [ParamSpec],
        sets: &[(String, String)],
    ) -> Result<Params> {
        let mut values = BTreeMap::new();
        for s in specs {
            // An empty default on a number means "unset": the technique picks (e.g. the
            // lighting model's own default), see `Params::get`.
            let unset = s.default.is_empty()
                && matches!(s.kind, ParamKind::Float { .. } | ParamKind::Int { .. });
            if !unset {
                values.insert(s.name, s.parse(what, name, s.default)?);
            }
        }
        for (k, v) in sets {
            let spec = specs.iter().find(|s| s.name == k).ok_or_else(|| {
                let valid: Vec<&str> = specs.iter().map(|s| s.name).collect();
                Error::Parameter(format!(
                    "unknown parameter '{k}' for {what} '{name}'; valid: {}",
                    if valid.is_empty() {
                        "none".to_string()
                    } else {
                        valid.join(", ")
                    }
                ))
            })?;
            values.insert(spec.name, spec.parse(what, name, v)?);
        }
        Ok(Params { values })
    }

    /// Every value, `key=value` in name order (what a run used, defaults included).
    pub fn pairs(&self) -> Vec<(String, String)> {
        self.values
            .iter()
            .map(|(k, v)| {
                let text = match v {
                    Value::Float(f) => f.to_string(),
                    Value::Int(i) => i.to_string(),
                    Value::Bool(b) => b.to_string(),
                    Value::Text(t) => t.clone(),
                };
                (k.to_string(), text)
            })
            .collect()
    }

    /// The value of a number parameter with an empty default, when given by `--set`.
    pub fn get(&self, name: &str) -> Option<f32> {
        match self.values.get(name) {
            Some(Value::Float(v)) => Some(*v as f32),
            Some(Value::Int(v)) => Some(*v as f32),
            _ => None,
        }
    }

    pub fn f32(&self, name: &str) -> f32 {
        match self.values.get(name) {
            Some(Value::Float(v)) => *v as f32,
            Some(Value::Int(v)) => *v as f32,
            _ => 0.0,
        }
    }
    /// A number parameter at full precision (a deep zoom's centre needs all 53 bits).
    pub fn f64(&self, name: &str) -> f64 {
        match self.values.get(name) {
            Some(Value::Float(v)) => *v,
            Some(Value::Int(v)) => *v as f64,
            _ => 0.0,
        }
    }
    pub fn int(&self, name: &str) -> i64 {
        match self.values.get(name) {
            Some(Value::Int(v)) => *v,
            Some(Value::Float(v)) => *v as i64,
            _ => 0,
        }
    }
    pub fn bool(&self, name: &str) -> bool {
        matches!(self.values.get(name), Some(Value::Bool(true)))
    }
    pub fn text(&self, name: &str) -> &str {
        match self.values.get(name) {
            Some(Value::Text(t)) => t,
            _ => "",
        }
    }
}

/// Parses "key=value".
pub fn parse_set(s: &str) -> Result<(String, String)> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.to_string())),
        _ => Err(Error::Parameter(format!(
            "bad --set '{s}': expected key=value"
        ))),
    }
}

/// What a technique gets when it is created.
pub struct Setup<'a> {
    pub ctx: &'a Context,
    pub extent: vk::Extent2D,
    /// Format of the output images (R8G8B8A8_SRGB for PNG, R32G32B32A32_SFLOAT for EXR).
    pub color_format: vk::Format,
    /// One output image per frame slot; frame `slot` renders into `outputs[slot]`.
    pub outputs: &'a [&'a Image],
    /// The state the last pass must leave the output in: [`Access::TransferRead`] when the
    /// frame loop copies it out (or nobody reads it), [`Access::HostRead`] when the host reads
    /// the (linear, host-visible) output in place, [`Access::Present`] when the outputs are
    /// swapchain images (`ashlar view`).
    pub output_state: Access,
    /// The frame loop reads the depth buffer back too: a technique with one stores it and
    /// leaves it in [`Access::TransferRead`] (see [`Technique::depth`]).
    pub depth_output: bool,
    /// Samples per pixel of the output pass (`--msaa`): 1, or 2/4/8 for a technique whose
    /// `TechniqueInfo::msaa` is `Msaa::Yes` (see `techniques::kit::ColorTarget`).
    pub samples: u32,
    pub params: &'a Params,
}

impl Setup<'_> {
    pub fn aspect(&self) -> f32 {
        self.extent.width as f32 / self.extent.height as f32
    }

    /// The output color attachment, cleared to `rgba`, left in [`Setup::output_state`]. Its
    /// "before" state is the same: the previous frame of the slot, or the host, read it last.
    pub fn output_attachment(&self, rgba: [f32; 4]) -> Attachment {
        Attachment::color("output", self.color_format, rgba)
            .before(self.output_state)
            .after(self.output_state)
    }
}

/// What a technique records into for one frame.
pub struct Frame<'a> {
    pub ctx: &'a Context,
    pub cmd: vk::CommandBuffer,
    pub slot: usize,
    /// Seconds; drives animation deterministically.
    pub time: f32,
    pub extent: vk::Extent2D,
    /// This slot's output image (`Setup::outputs[slot]`), for declaring passes that write it.
    pub output: &'a Image,
    pub(crate) timer: &'a mut GpuTimer,
    pub(crate) tracker: &'a mut Tracker,
    /// The viewer's mouse (identity offscreen): apply it with [`Frame::model`] and
    /// [`Frame::camera`].
    pub(crate) interaction: &'a Interaction,
}

/// What the viewer's mouse did to the scene (`ashlar view`): 9.8's drag rotation and 9.9's
/// wheel steps. Offscreen (capture, bench, tests) it is the identity, and a technique that
/// applies it renders exactly what it rendered before.
#[derive(Clone, Debug, PartialEq)]
pub struct Interaction {
    /// 9.8's rotation, rotateZ(−rot.z) · rotateY(rot.y) · rotateX(rot.x) (see
    /// [`crate::scene::MouseRotation::matrix`]): it turns the scene about the world origin,
    /// between the camera and the model transforms (mv = view · rotation · model).
    pub rotation: glam::Mat4,
    /// Mouse-wheel notches, positive away from the scene.
    pub zoom_steps: f32,
    /// Set when a technique applied the interaction (the viewer says when dragging does
    /// nothing: 2D techniques, image processing, views fixed at set-up).
    pub(crate) used: std::cell::Cell<bool>,
}

impl Default for Interaction {
    fn default() -> Self {
        Interaction::new(glam::Mat4::IDENTITY, 0.0)
    }
}

impl Interaction {
    pub fn new(rotation: glam::Mat4, zoom_steps: f32) -> Self {
        Interaction {
            rotation,
            zoom_steps,
            used: std::cell::Cell::new(false),
        }
    }

    /// Whether it changes nothing (offscreen).
    pub fn is_identity(&self) -> bool {
        self.rotation == glam::Mat4::IDENTITY && self.zoom_steps == 0.0
    }

    /// The camera moved along its line of sight by the wheel: 9.9 moves the eye (5,5,5) by
    /// 0.5·(1,1,1) a notch, i.e. 0.5·√3 along the view direction; that step is kept for any
    /// camera, and the eye stops at twice the near plane from the centre.
    pub fn camera(&self, camera: &crate::scene::Camera) -> crate::scene::Camera {
        self.used.set(true);
        let offset = camera.eye - camera.center;
        let d = offset.length();
        if self.zoom_steps == 0.0 || d == 0.0 {
            return *camera;
        }
        let new_d = (d + 0.5 * 3f32.sqrt() * self.zoom_steps).max(2.0 * camera.near);
        crate::scene::Camera {
            eye: camera.center + offset * (new_d / d),
            ..*camera
        }
    }

    /// The view matrix of `camera` zoomed, then the scene turned by the rotation:
    /// `camera(c).view() · rotation`. Exactly `camera.view()` offscreen.
    pub fn view(&self, camera: &crate::scene::Camera) -> glam::Mat4 {
        self.used.set(true);
        if self.is_identity() {
            camera.view()
        } else {
            self.camera(camera).view() * self.rotation
        }
    }
}

impl Frame<'_> {
    /// Opens a declared pass: a debug label region, two timestamps, a statistics query and a
    /// crash marker, then the one batched barrier the tracker derives from what `pass` declares
    /// against the state each resource was left in (an error names the pass and the image when
    /// a render pass's attachment states disagree with the tracker).
    pub fn begin(&mut self, pass: Pass) -> Result<()> {
        self.timer.begin(self.cmd, pass.name)?;
        self.tracker.seam(self.ctx, self.cmd, &pass)
    }

    /// Opens a pass that declares nothing: its barriers are recorded by the technique itself
    /// (label, timestamps, statistics and crash marker as for [`Frame::begin`]).
    pub fn begin_pass(&mut self, name: &str) -> Result<()> {
        self.timer.begin(self.cmd, name)
    }
    pub fn end_pass(&mut self) {
        self.timer.end(self.cmd);
    }

    /// Inside a render pass: `vkCmdNextSubpass`, timing the next subpass as its own pass
    /// `name` (labels, timestamps and statistics per subpass, so a render pass with subpasses
    /// reports the same per-pass times as separate passes would).
    pub fn next_subpass(&mut self, name: &str) -> Result<()> {
        let (ctx, cmd) = (self.ctx, self.cmd);
        self.timer.split(cmd, name, || {
            // SAFETY: cmd is recording inside a render pass with a further subpass.
            unsafe {
                ctx.device()
                    .cmd_next_subpass(cmd, vk::SubpassContents::INLINE)
            }
        })
    }

    /// Records the one batched barrier `pass`'s declarations need, inside the pass that is open
    /// (between two dispatches of one timed pass); `pass`'s name only labels the seam.
    pub fn sync(&mut self, pass: Pass) -> Result<()> {
        self.tracker.seam(self.ctx, self.cmd, &pass)
    }

    /// The tracker, to declare the state of resources made outside the frame (uploads).
    pub fn tracker(&mut self) -> &mut Tracker {
        self.tracker
    }

    /// The view matrix of `camera` with the viewer's mouse applied ([`Interaction::view`]):
    /// techniques call this where they would call `camera.view()` while recording a frame.
    pub fn view(&self, camera: &crate::scene::Camera) -> glam::Mat4 {
        self.interaction.view(camera)
    }

    /// The viewer's mouse, for techniques that build their matrices elsewhere.
    pub fn interaction(&self) -> &Interaction {
        self.interaction
    }
}

/// A technique instance: GPU objects created once, commands recorded per frame.
pub trait Technique {
    /// Records one frame into `frame.cmd`, writing `outputs[frame.slot]` and leaving it in
    /// [`Setup::output_state`].
    fn record(&mut self, frame: &mut Frame) -> Result<()>;

    /// With [`Setup::depth_output`], the depth buffer each frame leaves in
    /// [`Access::TransferRead`]; `None` for techniques without one.
    fn depth(&self) -> Option<&Image> {
        None
    }

    /// Text the capture writes beside the images (`NAME.txt`) and shows in the contact sheet:
    /// computed results (spherical-harmonic coefficients) or a legend (what each row shows).
    /// Called after the frames have completed.
    fn report(&self) -> Option<String> {
        None
    }

    /// GPU work that must finish before the first frame (precomputed maps, kernels whose
    /// results the frames use). The frame loop records it into its own command buffer with
    /// the same pass machinery as a frame (labels, timestamps, statistics, crash markers, the
    /// tracker), submits it and waits, then calls [`Technique::prepared`] with its pass timings.
    /// Returns whether it recorded anything.
    fn prepare(&mut self, _frame: &mut Frame) -> Result<bool> {
        Ok(false)
    }

    /// Called once the work of [`Technique::prepare`] has completed: read its results back.
    fn prepared(&mut self, _passes: &[PassTiming]) -> Result<()> {
        Ok(())
    }

    /// Numbers the technique computed (a kernel's output), written as `NAME.json` beside the
    /// images and read by tests. Called after the frames have completed.
    fn results(&self) -> Option<serde_json::Value> {
        None
    }

    /// The objects a frame draws, where the technique measures draw-call cost: the bench then
    /// reports the CPU recording time per draw.
    fn draws_per_frame(&self) -> Option<u64> {
        None
    }
}

/// Whether a technique's output pass can be multisampled (`--msaa 2|4|8`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Msaa {
    /// Its color and depth attachments are multisampled and resolved into the output in the
    /// render pass.
    Yes,
    /// It renders single-sampled whatever `--msaa` says, for this reason.
    No(&'static str),
}

/// A registered technique.
#[derive(Clone, Copy)]
pub struct TechniqueInfo {
    /// Stable kebab-case name.
    pub name: &'static str,
    /// Book section, e.g. "9.6".
    pub section: &'static str,
    pub description: &'static str,
    pub params: &'static [ParamSpec],
    /// Whether `--msaa` applies to its output pass, or why not.
    pub msaa: Msaa,
    /// Optional device features it cannot run without: on a device that lacks one it is
    /// listed as unavailable, naming the feature, and the tests skip it saying so.
    pub features: &'static [Feature],
    pub create: fn(&Setup) -> Result<Box<dyn Technique>>,
}

impl TechniqueInfo {
    /// The declared features `ctx`'s device lacks.
    pub fn missing_features(&self, ctx: &Context) -> Vec<Feature> {
        self.missing_from(&ctx.features())
    }

    /// The declared features a device with `features` lacks.
    pub fn missing_from(&self, features: &crate::vk::Features) -> Vec<Feature> {
        self.features
            .iter()
            .copied()
            .filter(|f| !features.has(*f))
            .collect()
    }

    /// `Err` naming the missing features when the device cannot run this technique.
    pub fn check_device(&self, ctx: &Context) -> Result<()> {
        check_features("technique", self.name, &self.missing_features(ctx), ctx)
    }
}

/// `Err` naming `missing`, the features `what` (`"technique"` or `"kernel"`) `name` needs and
/// `ctx`'s device lacks; `Ok` when there are none.
pub fn check_features(what: &str, name: &str, missing: &[Feature], ctx: &Context) -> Result<()> {
    if missing.is_empty() {
        return Ok(());
    }
    let names: Vec<&str> = missing.iter().map(|f| f.name()).collect();
    Err(Error::Unsupported(format!(
        "{what} '{name}' needs {}, which this device ({}) lacks",
        names.join(", "),
        ctx.device_name()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vk::Features;

    fn never(_: &Setup) -> Result<Box<dyn Technique>> {
        Err(Error::Unsupported("not created in this test".into()))
    }

    #[test]
    fn declared_features_a_device_lacks_are_named() {
        let t = TechniqueInfo {
            name: "needs-gs",
            section: "14.2",
            description: "test",
            params: &[],
            msaa: Msaa::Yes,
            features: &[Feature::GeometryShader, Feature::TransformFeedback],
            create: never,
        };
        let none = Features::default();
        assert_eq!(
            t.missing_from(&none),
            vec![Feature::GeometryShader, Feature::TransformFeedback]
        );
        let some = Features {
            geometry_shader: true,
            ..Features::default()
        };
        assert_eq!(t.missing_from(&some), vec![Feature::TransformFeedback]);
        assert_eq!(
            Feature::TransformFeedback.name(),
            "VK_EXT_transform_feedback"
        );
    }

    #[test]
    fn the_wheel_moves_the_eye_as_9_9_does() {
        use crate::scene::Camera;
        let knot = Camera::book(5.0, 0.5, 20.0);
        // One notch away: eye (5,5,5) + 0.5 (1,1,1).
        let out = Interaction::new(glam::Mat4::IDENTITY, 1.0).camera(&knot);
        assert!(
            (out.eye - glam::Vec3::splat(5.5)).length() < 1e-5,
            "{}",
            out.eye
        );
        let back = Interaction::new(glam::Mat4::IDENTITY, -2.0).camera(&knot);
        assert!((back.eye - glam::Vec3::splat(4.0)).length() < 1e-5);
        // Never through the centre: it stops at twice the near plane.
        let close = Interaction::new(glam::Mat4::IDENTITY, -100.0).camera(&knot);
        assert!(((close.eye - close.center).length() - 1.0).abs() < 1e-5);
        assert_eq!(close.center, knot.center);
    }

    #[test]
    fn the_identity_changes_no_bit_and_a_drag_turns_the_scene_under_the_camera() {
        use crate::scene::{Camera, MouseRotation};
        let c = Camera::book(3.0, 0.5, 15.0);
        let none = Interaction::default();
        assert!(none.is_identity());
        assert_eq!(none.view(&c), c.view());
        assert!(none.used.get());
        let mut m = MouseRotation::default();
        m.press(0.0, 0.0);
        m.drag(20.0, -10.0);
        let i = Interaction::new(m.matrix(), 0.0);
        let v = i.view(&c);
        assert!(v.abs_diff_eq(c.view() * m.matrix(), 1e-6));
        // The world origin (what the camera looks at) stays where it was.
        let o = v.transform_point3(glam::Vec3::ZERO);
        assert!(o.abs_diff_eq(c.view().transform_point3(glam::Vec3::ZERO), 1e-5));
    }
}
