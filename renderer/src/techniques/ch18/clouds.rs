//! `clouds` (18.5): the book's clouds — fBm (18.3) of the noise volume with two thresholds
//! v1 < v2 (`v1`, `v2`; the book gives no values): below v1 full cloud, above v2 sky,
//! linear in between — and a second fBm component darkening the clouds (`dark`), drifting
//! with the `wind`, over a sky gradient. `source=texture|analytic` as `marble`: the
//! compute-generated volume or the same noise in the shader.
//!
//! The Vulkan code: a compute pass fills the 3D noise volume at set-up; each frame is one
//! full-screen pass sampling it (and the tables' storage buffer for the analytic source),
//! the time as a push constant.
use super::solid::{noise_volume, SOURCE, VOLUME, VOLUME_PERIOD};
use super::{procedural_buffers, time_push, ProceduralBuffers};
use crate::error::{Error, Result};
use crate::procedural::noise::Perlin;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, OutputPass};
use crate::vk::{Buffer, Image, Sampler, SamplerDesc};

struct Clouds {
    pass: OutputPass,
    _volume: Image,
    _sampler: Sampler,
    _buffers: ProceduralBuffers,
    _settings: Buffer,
}

impl Technique for Clouds {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let push = time_push(frame);
        // The volume and the tables were filled at set-up: nothing to order.
        self.pass.record(frame, "clouds", &[], Some(&push))
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "clouds";
    let p = setup.params;
    let (v1, v2) = (p.f32("v1"), p.f32("v2"));
    if v1 >= v2 {
        return Err(Error::Parameter(format!(
            "clouds: v1 ({v1}) must be below v2 ({v2})"
        )));
    }
    let size = u32::try_from(p.int("volume"))
        .ok()
        .filter(|s| (8..=256).contains(s))
        .ok_or_else(|| Error::Parameter(format!("{name}: volume must be 8..=256")))?;
    let buffers = procedural_buffers(setup, name, &Perlin::book(), 1)?;
    let volume = noise_volume(setup, name, &buffers, size)?;
    let sampler = Sampler::new(setup.ctx, SamplerDesc::default(), &format!("{name}.volume"))?;
    let settings = uniform_buffer(
        setup.ctx,
        &[
            v1,
            v2,
            p.f32("scale"),
            VOLUME_PERIOD as f32,
            p.f32("wind") * 0.01,
            p.f32("wind") * 0.004,
            p.f32("dark"),
            p.int("octaves").clamp(1, 8) as f32,
        ],
        &format!("{name}.settings"),
    )?;
    let analytic = u32::from(p.text("source") == "analytic");
    let pass = OutputPass::new_specialized(setup, name, "ch18/clouds.frag", &[], &[(0, analytic)])?;
    pass.bind_sampled(0, &volume, &sampler)?;
    pass.bind_buffer(1, &settings)?;
    pass.bind_buffer(2, &buffers.tables)?;
    Ok(Box::new(Clouds {
        pass,
        _volume: volume,
        _sampler: sampler,
        _buffers: buffers,
        _settings: settings,
    }))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "clouds",
    section: "18.5",
    description: "the book's clouds: fBm of the noise volume, full cloud below v1, sky above v2, a second component darkening them, drifting with the wind",
    params: &[
        SOURCE,
        VOLUME,
        super::float("v1", -2.0, 2.0, "-0.25", "below this fBm value: full cloud"),
        super::float("v2", -2.0, 2.0, "0.15", "above this fBm value: clear sky"),
        super::float("dark", 0.0, 1.0, "0.45", "how far the second component darkens the clouds"),
        super::float("scale", 0.1, 64.0, "2", "volume repeats across the window height"),
        super::float("wind", 0.0, 100.0, "1", "drift speed"),
        ParamSpec {
            name: "octaves",
            kind: ParamKind::Int { min: 1, max: 8 },
            default: "5",
            help: "terms of the fBm",
        },
    ],
    msaa: Msaa::No("one value per pixel centre"),
    features: &[],
    create,
};
