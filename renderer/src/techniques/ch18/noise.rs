//! `noise` (18.4, Figs. 18.13–18.15): the book's gradient-lattice Perlin noise — 256-entry
//! permutation and unit gradients from a seed, the hash p[(p[(p[i]+j)&255]+k)&255], the
//! falloff 1 − 3t² + 2|t|³ — as grey tones, and the fBm (18.3) and turbulence (18.4) sums of
//! its octaves (`show=noise|fbm|turbulence`, `octaves`), in 2D, 3D (a slice moving through z
//! with time) or 4D (time the fourth axis), `dims`. The same tables drive the Rust reference
//! ([`crate::procedural::noise`]) and the GLSL twin (common/noise.glsl), checked within 1e-5.
//!
//! The Vulkan code: one full-screen pass; the tables (4 KiB of permutation and 12 KiB of
//! gradients) in a storage buffer the fragment shader indexes, the settings in a uniform
//! block, the time and window size as push constants; the view and the octave sum chosen by
//! specialization constants.
use super::{procedural_buffers, time_push, ProceduralBuffers};
use crate::error::{Error, Result};
use crate::procedural::noise::Perlin;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, OutputPass};
use crate::vk::Buffer;

const SHOWS: [&str; 3] = ["noise", "fbm", "turbulence"];

struct Noise {
    pass: OutputPass,
    _buffers: ProceduralBuffers,
    _settings: Buffer,
}

impl Technique for Noise {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let push = time_push(frame);
        // The storage buffers were filled at creation (a completed upload): nothing to order.
        self.pass.record(frame, "noise", &[], Some(&push))
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let show = SHOWS.iter().position(|s| *s == p.text("show")).unwrap_or(0) as u32;
    let dims = match p.int("dims") {
        d @ 2..=4 => d as u32,
        d => {
            return Err(Error::Parameter(format!(
                "noise: dims must be 2, 3 or 4, not {d}"
            )))
        }
    };
    let octaves = p.int("octaves").clamp(1, 16) as f32;
    let buffers = procedural_buffers(setup, "noise", &Perlin::new(p.int("seed")), 1)?;
    let settings = uniform_buffer(
        setup.ctx,
        &[p.f32("frequency"), octaves, p.f32("speed"), 0.0],
        "noise.settings",
    )?;
    let pass = OutputPass::new_specialized(
        setup,
        "noise",
        "ch18/noise.frag",
        &[],
        &[(0, show), (1, dims)],
    )?;
    pass.bind_buffer(0, &buffers.tables)?;
    pass.bind_buffer(2, &settings)?;
    Ok(Box::new(Noise {
        pass,
        _buffers: buffers,
        _settings: settings,
    }))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "noise",
    section: "18.4 (Figs. 18.13-18.15)",
    description: "the book's gradient-lattice Perlin noise as grey tones, and its fBm (18.3) and turbulence (18.4) sums, in 2D, 3D or 4D (time), from seeded tables in a storage buffer",
    params: &[
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&SHOWS),
            default: "noise",
            help: "noise, fbm (18.3) or turbulence (18.4)",
        },
        ParamSpec {
            name: "dims",
            kind: ParamKind::Int { min: 2, max: 4 },
            default: "3",
            help: "2D noise, a 3D slice moving through z with time, or 4D with time the fourth axis",
        },
        ParamSpec {
            name: "octaves",
            kind: ParamKind::Int { min: 1, max: 16 },
            default: "6",
            help: "terms of the fBm and turbulence sums",
        },
        super::float("frequency", 0.1, 256.0, "8", "lattice cells across the window height"),
        super::float("speed", 0.0, 100.0, "0.5", "lattice units a second along the time axis"),
        ParamSpec {
            name: "seed",
            kind: ParamKind::Int { min: -1_000_000, max: 1_000_000 },
            default: "-1",
            help: "the tables' seed (the book's -1)",
        },
    ],
    msaa: Msaa::No("one value per pixel centre"),
    features: &[],
    create,
};
