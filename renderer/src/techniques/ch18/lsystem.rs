//! `lsystem` (18.3, Figs. 18.9–18.12; 18.1's curves of Figs. 18.1–18.2): every grammar of the section
//! ([`crate::procedural::lsystem::SYSTEMS`]: the Koch island, the dragon, the bracketed trees,
//! the 3D tree and bush), rewritten `iterations` times on the CPU and walked by the 2D turtle
//! of Table 18.1 or the 3D turtle of Table 18.2 (branch stack included), drawn as lines
//! (`draw=lines`: a LINE_LIST over a paper sheet) or as lit tubes tapering with the branch
//! depth (`draw=tubes`). The stochastic plant picks among its rules by probability from a
//! `seed`, and `jitter` varies 2D step lengths (18.3's random variation). The figure is framed
//! to fit; time turns 3D systems about their axis.
//!
//! The Vulkan code: the kit's mesh pass — the tubes as one indexed mesh (a 6-sided prism
//! per segment), or the sheet with the segments as its line overlay (a second pipeline in
//! the same render pass, depth-tested LESS_OR_EQUAL).
use crate::error::{Error, Result};
use crate::mesh::{Mesh, Vertex};
use crate::procedural::lsystem::{
    find, turtle2_jittered, turtle3, Segment3, STOCHASTIC_PLANT, SYSTEMS,
};
use crate::scene::Camera;
use crate::technique::{Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{LineVertex, MeshScene, SceneOptions};
use ash::vk;
use glam::{Mat4, Vec3};

const NAMES: [&str; 14] = [
    "koch-island",
    "dragon",
    "tree",
    "plant",
    "stochastic-plant",
    "tree-b",
    "tree-c",
    "tree-d",
    "tree-3d",
    "bush-3d",
    "peano",
    "hilbert",
    "square",
    "fibonacci",
];

/// The segments of `system` after `iterations` (None: the book's figure's count), in 3D
/// (2D systems in the z = 0 plane), framed into the unit sphere about the origin.
pub fn lsystem_segments(
    system: &str,
    iterations: Option<u32>,
    jitter: f32,
    seed: u64,
) -> Result<(Vec<Segment3>, bool)> {
    let err = |e: crate::procedural::lsystem::LError| Error::Parameter(format!("lsystem: {e}"));
    let (s, angle, three_d) = if system == STOCHASTIC_PLANT.name {
        let p = STOCHASTIC_PLANT;
        (
            p.expand(iterations.unwrap_or(p.iterations), seed)
                .map_err(err)?,
            p.angle,
            false,
        )
    } else {
        let sys = find(system).ok_or_else(|| {
            let names: Vec<&str> = SYSTEMS.iter().map(|s| s.name).collect();
            Error::Parameter(format!(
                "lsystem: unknown system '{system}'; systems: {}, {}",
                names.join(", "),
                STOCHASTIC_PLANT.name
            ))
        })?;
        (
            sys.expand(iterations.unwrap_or(sys.iterations))
                .map_err(err)?,
            sys.angle,
            sys.three_d,
        )
    };
    let mut segs = if three_d {
        turtle3(&s, angle).map_err(err)?.0
    } else {
        turtle2_jittered(&s, angle, jitter, seed)
            .map_err(err)?
            .segments
            .iter()
            .map(|[a, b]| Segment3 {
                a: a.extend(0.0),
                b: b.extend(0.0),
                depth: 0,
            })
            .collect()
    };
    // Depth from the bracket nesting of the 2D trees, for the colours.
    if !three_d {
        let mut depth = 0u32;
        let mut k = 0;
        for c in s.chars() {
            match c {
                '[' => depth += 1,
                ']' => depth = depth.saturating_sub(1),
                'F' => {
                    if let Some(seg) = segs.get_mut(k) {
                        seg.depth = depth;
                    }
                    k += 1;
                }
                _ => {}
            }
        }
    }
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for sg in &segs {
        lo = lo.min(sg.a.min(sg.b));
        hi = hi.max(sg.a.max(sg.b));
    }
    let centre = 0.5 * (lo + hi);
    let radius = (0.5 * (hi - lo).length()).max(1e-6);
    for sg in &mut segs {
        sg.a = (sg.a - centre) / radius;
        sg.b = (sg.b - centre) / radius;
    }
    Ok((segs, three_d))
}

/// A 6-sided prism per segment, radius `r0`·0.7^depth, u = depth / max depth.
fn tubes(segs: &[Segment3], r0: f32) -> Mesh {
    let max_depth = segs.iter().map(|s| s.depth).max().unwrap_or(0).max(1) as f32;
    let mut vertices = Vec::with_capacity(segs.len() * 12);
    let mut indices = Vec::with_capacity(segs.len() * 36);
    for s in segs {
        let d = (s.b - s.a).normalize_or_zero();
        let helper = if d.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
        let u = d.cross(helper).normalize_or_zero();
        let w = d.cross(u);
        let r = r0 * 0.7f32.powi(s.depth as i32);
        let base = vertices.len() as u32;
        for end in [s.a, s.b] {
            for k in 0..6 {
                let a = k as f32 * std::f32::consts::TAU / 6.0;
                let n = u * a.cos() + w * a.sin();
                vertices.push(Vertex {
                    pos: (end + r * n).to_array(),
                    tex: [s.depth as f32 / max_depth, 0.0],
                    normal: n.to_array(),
                    tangent: d.to_array(),
                    binormal: w.to_array(),
                });
            }
        }
        for k in 0..6u32 {
            let (a, b) = (base + k, base + (k + 1) % 6);
            indices.extend([a, b, b + 6, a, b + 6, a + 6]);
        }
    }
    Mesh {
        name: "l-system tubes".into(),
        vertices,
        indices,
    }
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let p = setup.params;
    let iterations = match p.int("iterations") {
        -1 => None,
        n if (0..=crate::procedural::lsystem::MAX_ITERATIONS as i64).contains(&n) => Some(n as u32),
        n => {
            return Err(Error::Parameter(format!(
                "lsystem: iterations must be -1 (the figure's) or 0..=12, not {n}"
            )))
        }
    };
    let (segs, three_d) = lsystem_segments(
        p.text("system"),
        iterations,
        p.f32("jitter"),
        p.int("seed") as u64,
    )?;
    if segs.is_empty() {
        return Err(Error::Parameter(format!(
            "lsystem: '{}' draws nothing",
            p.text("system")
        )));
    }
    let camera = Camera {
        eye: if three_d {
            Vec3::new(0.0, 0.3, 3.2)
        } else {
            Vec3::new(0.0, 0.0, 3.0)
        },
        center: Vec3::ZERO,
        up: Vec3::Y,
        fovy_degrees: 40.0,
        near: 0.5,
        far: 10.0,
    };
    let light = camera.view() * Vec3::new(2.0, 4.0, 5.0).extend(1.0);
    let block: [f32; 12] = [
        light.x, light.y, light.z, 1.0, 0.35, 0.22, 0.1, 1.0, 0.2, 0.6, 0.15, 1.0,
    ];
    let model: fn(f32) -> Mat4 = if three_d {
        |t| Mat4::from_rotation_y(0.4 * t)
    } else {
        |_| Mat4::IDENTITY
    };
    let tubes_wanted = p.text("draw") == "tubes";
    let (mesh, overlay) = if tubes_wanted {
        (tubes(&segs, p.f32("radius")), Vec::new())
    } else {
        // A sheet behind the figure, and the segments over it.
        let mut sheet = Mesh::quad();
        for v in &mut sheet.vertices {
            v.pos = [1.2 * v.pos[0], 1.2 * v.pos[1], -0.05];
            v.tex = [0.0, 0.0];
        }
        let max_depth = segs.iter().map(|s| s.depth).max().unwrap_or(0).max(1) as f32;
        let lines = segs
            .iter()
            .flat_map(|s| {
                let t = s.depth as f32 / max_depth;
                let c = Vec3::new(0.1, 0.08, 0.05)
                    .lerp(Vec3::new(0.1, 0.45, 0.1), t)
                    .to_array();
                [
                    LineVertex {
                        pos: s.a.to_array(),
                        color: c,
                    },
                    LineVertex {
                        pos: s.b.to_array(),
                        color: c,
                    },
                ]
            })
            .collect();
        (sheet, lines)
    };
    let opts = SceneOptions {
        cull: vk::CullModeFlags::NONE,
        model,
        overlay,
        clear: [0.93, 0.93, 0.9, 1.0],
        ..SceneOptions::default()
    };
    let mut bright = block;
    if !tubes_wanted {
        // The sheet: paper-coloured whatever its depth.
        bright[4..8].copy_from_slice(&[0.95, 0.94, 0.9, 1.0]);
        bright[8..12].copy_from_slice(&[0.95, 0.94, 0.9, 1.0]);
    }
    Ok(Box::new(MeshScene::with_options(
        "lsystem",
        setup,
        (&mesh).into(),
        camera,
        "ch18/lsystem.frag",
        bytemuck::cast_slice(&bright),
        None,
        opts,
    )?))
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "lsystem",
    section: "18.3 (Figs. 18.9-18.12)",
    description: "L-systems: every grammar of the section rewritten in parallel and walked by the 2D or 3D turtle (Tables 18.1-18.2, branch stack), drawn as lines or lit tubes",
    params: &[
        ParamSpec {
            name: "system",
            kind: ParamKind::Choice(&NAMES),
            default: "plant",
            help: "the grammar (the book's figures: koch-island, dragon, tree, plant; further rule sets tree-b..d; 3D: tree-3d, bush-3d; the self-similar curves of 18.1: peano, hilbert)",
        },
        ParamSpec {
            name: "iterations",
            kind: ParamKind::Int { min: -1, max: 12 },
            default: "-1",
            help: "rewrites (-1: the book's figure's count)",
        },
        ParamSpec {
            name: "draw",
            kind: ParamKind::Choice(&["lines", "tubes"]),
            default: "lines",
            help: "lines over a sheet, or lit tubes tapering with the branch depth",
        },
        super::float("radius", 0.001, 0.2, "0.02", "the tubes' radius at the root (framed units)"),
        super::float("jitter", 0.0, 0.5, "0", "2D systems: each step 1 + jitter * rand long (18.3's random variation)"),
        ParamSpec {
            name: "seed",
            kind: ParamKind::Int { min: 0, max: 1_000_000_000 },
            default: "1",
            help: "the seed of the stochastic plant's choices and of the jitter",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
