//! `cellular` (18.6, Figs. 18.16–18.19) and `organic` (Figs. 18.20–18.21): Worley's cellular
//! texture — one feature point per cell of a `cells`² grid, distances on the torus so it
//! tiles — F1, F2, F2 − F1 and the book's combinations (18.10 broken tiles, (1 − F1²)^5,
//! scale·(F2 − F1), F1 + F2 − F1·F2, 2·F1·F2) under the Euclidean, Manhattan or (18.9) metric
//! with exponent `s`; distances in cell units. `organic` is the book's two organic shaders on
//! a tangent-space plane (n = (0, 0, 1), as the book's shaders assume): F1-bumped red cells
//! (`variant=1`) and animated noise-warped F1² ridges (`variant=2`). The GLSL search is
//! [`crate::procedural::cellular`]'s exact ring search, checked against brute force.
//!
//! The Vulkan code: one full-screen pass; the feature points (and for `organic` the noise
//! tables) in storage buffers, the combination and metric as specialization constants.
use super::{procedural_buffers, time_push, ProceduralBuffers};
use crate::error::Result;
use crate::procedural::noise::Perlin;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, OutputPass};
use crate::vk::Buffer;
use glam::Vec3;

const COMBOS: [&str; 8] = [
    "f1",
    "f2",
    "f2-f1",
    "broken-tiles",
    "blobs",
    "ridges",
    "screen",
    "product",
];
const METRICS: [&str; 3] = ["euclidean", "manhattan", "minkowski"];

struct Cellular {
    pass: OutputPass,
    _buffers: ProceduralBuffers,
    _settings: Buffer,
}

impl Technique for Cellular {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let push = time_push(frame);
        // The storage buffers were filled at creation (a completed upload): nothing to order.
        self.pass.record(frame, "cellular", &[], Some(&push))
    }
}

fn create(setup: &Setup, organic: bool) -> Result<Box<dyn Technique>> {
    let name = if organic { "organic" } else { "cellular" };
    let p = setup.params;
    let cells = p
        .int("cells")
        .clamp(1, crate::procedural::cellular::MAX_CELLS as i64) as u32;
    let buffers = procedural_buffers(setup, name, &Perlin::book(), cells)?;
    let (frag, spec, settings): (&str, Vec<(u32, u32)>, Vec<f32>) = if organic {
        let l = Vec3::new(0.4, 0.5, 1.0).normalize();
        (
            "ch18/organic.frag",
            vec![(0, if p.text("variant") == "2" { 2 } else { 1 })],
            vec![l.x, l.y, l.z, 0.0, p.f32("tiles"), 0.0, 0.0, 0.0],
        )
    } else {
        let combo = COMBOS
            .iter()
            .position(|c| *c == p.text("show"))
            .unwrap_or(0) as u32;
        let metric = METRICS
            .iter()
            .position(|m| *m == p.text("metric"))
            .unwrap_or(0) as u32;
        (
            "ch18/cellular.frag",
            vec![(0, combo), (1, metric)],
            vec![p.f32("tiles"), p.f32("s"), p.f32("scale"), p.f32("bias")],
        )
    };
    let settings = uniform_buffer(setup.ctx, &settings, &format!("{name}.settings"))?;
    let pass = OutputPass::new_specialized(setup, name, frag, &[], &spec)?;
    if organic {
        pass.bind_buffer(0, &buffers.tables)?;
    }
    pass.bind_buffer(1, &buffers.points)?;
    pass.bind_buffer(2, &settings)?;
    Ok(Box::new(Cellular {
        pass,
        _buffers: buffers,
        _settings: settings,
    }))
}

const CELLS: ParamSpec = ParamSpec {
    name: "cells",
    kind: ParamKind::Int { min: 1, max: 64 },
    default: "8",
    help: "feature points per side of the tileable texture (one per cell)",
};

pub(crate) const CELLULAR: TechniqueInfo = TechniqueInfo {
    name: "cellular",
    section: "18.6 (Figs. 18.16-18.19)",
    description: "Worley's tileable cellular texture: F1, F2, F2-F1 and the book's combinations under the Euclidean, Manhattan or (18.9) metric, by an exact ring search over storage-buffer feature points",
    params: &[
        ParamSpec {
            name: "show",
            kind: ParamKind::Choice(&COMBOS),
            default: "f1",
            help: "f1, f2, f2-f1, broken-tiles (18.10), blobs (1-F1^2)^5, ridges scale(F2-F1), screen F1+F2-F1F2, product 2F1F2",
        },
        ParamSpec {
            name: "metric",
            kind: ParamKind::Choice(&METRICS),
            default: "euclidean",
            help: "the distance: Euclidean, Manhattan, or (18.9) with exponent s",
        },
        CELLS,
        super::float("tiles", 0.25, 64.0, "2", "texture repeats across the window height"),
        super::float("s", 1.0, 64.0, "3", "the (18.9) exponent for metric=minkowski"),
        super::float("scale", 0.0, 100.0, "4", "the scale of broken-tiles and ridges"),
        super::float("bias", -1.0, 1.0, "0.05", "the bias of broken-tiles (18.10)"),
    ],
    msaa: Msaa::No("one value per pixel centre"),
    features: &[],
    create: |s| create(s, false),
};

pub(crate) const ORGANIC: TechniqueInfo = TechniqueInfo {
    name: "organic",
    section: "18.6 (Figs. 18.20-18.21)",
    description: "the book's two organic cellular shaders on a tangent-space plane: F1-bumped red cells, and animated noise-warped F1^2 ridges",
    params: &[
        ParamSpec {
            name: "variant",
            kind: ParamKind::Choice(&["1", "2"]),
            default: "1",
            help: "1: Fig. 18.20's bumped cells; 2: Fig. 18.21's animated ridges",
        },
        CELLS,
        super::float("tiles", 0.25, 64.0, "1", "texture repeats across the window height"),
    ],
    msaa: Msaa::No("one value per pixel centre"),
    features: &[],
    create: |s| create(s, true),
};
