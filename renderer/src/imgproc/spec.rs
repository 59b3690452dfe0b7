//! The filters' names, parameters and their decomposition into stages: one stage is one
//! full-screen pass (or one dispatch of the compute twin) with the same push constants, so the
//! CPU reference, the fragment path and the compute path run the same sequence.
use crate::error::{Error, Result};
use crate::technique::{ParamKind, ParamSpec, Params};

/// The stage kinds, the `OP` specialization constant of common/filter.frag and filter.comp.
pub mod op {
    pub const SEPIA: u32 = 0;
    pub const SELECTIVE: u32 = 1;
    pub const EDGE: u32 = 2;
    pub const LAPLACIAN: u32 = 3;
    pub const EMBOSS: u32 = 4;
    pub const BOX: u32 = 5;
    pub const GAUSS_1D: u32 = 6;
    pub const GAUSS_2D: u32 = 7;
    pub const OLD_FILM: u32 = 8;
    pub const SHARPEN: u32 = 9;
    pub const BILATERAL: u32 = 10;
    pub const BILATERAL_BOOK: u32 = 11;
}

/// The push constants of one stage (std430 `FilterPush` in common/filter.glsl: 64 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FilterPush {
    /// The picture's size in pixels.
    pub size: [i32; 2],
    /// Separable passes: the tap direction, (1, 0) or (0, 1).
    pub dir: [i32; 2],
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub m: [i32; 4],
}

/// One pass of a filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stage {
    pub op: u32,
    pub push: FilterPush,
}

/// Which 3×3 derivative kernels an edge filter uses (15.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKernel {
    /// Dx = (−1 0 1), Dy = (1 0 −1)ᵀ (15.4, 15.5).
    Central = 0,
    /// (15.6, 15.7).
    Prewitt = 1,
    /// (15.8, 15.9).
    Sobel = 2,
}

/// The filters: `Filter::parse` builds one from its name and parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    Sepia,
    SelectiveSaturation {
        eps: f32,
        c1: f32,
        c2: f32,
    },
    /// `output`: 0 magnitude √(gx² + gy²), 1 gx, 2 gy, 3 |gx|, 4 |gy|.
    Edge {
        kernel: EdgeKernel,
        output: i32,
    },
    /// `eight`: L2 (15.11) instead of L1 (15.10); `output`: 0 signed (the book), 1 |v|, 2 v + ½.
    Laplacian {
        eight: bool,
        output: i32,
    },
    Emboss,
    Box {
        radius: i32,
    },
    Gaussian {
        radius: i32,
        sigma: f32,
        separable: bool,
    },
    OldFilm {
        time: f32,
    },
    Sharpen,
    Bilateral {
        radius: i32,
        k1: f32,
        k2: f32,
    },
    BilateralBook {
        k1: f32,
        k2: f32,
    },
}

/// A filter's registry entry.
#[derive(Clone, Copy, Debug)]
pub struct FilterInfo {
    pub name: &'static str,
    pub section: &'static str,
    pub description: &'static str,
    /// The filter's own parameters (`ashlar filter --set`).
    pub params: &'static [ParamSpec],
}

pub const EDGE_OUTPUT: ParamSpec = ParamSpec {
    name: "output",
    kind: ParamKind::Choice(&["magnitude", "x", "y", "abs-x", "abs-y"]),
    default: "magnitude",
    help: "√(gx² + gy²), the signed derivative gx or gy (row above minus row below), or its absolute value",
};
pub const LAPLACIAN_OUTPUT: ParamSpec = ParamSpec {
    name: "output",
    kind: ParamKind::Choice(&["signed", "abs", "bias"]),
    default: "abs",
    help: "the book's signed value (negative clamps to 0 in 8-bit files: use EXR), its absolute value, or value + 0.5",
};
pub const RADIUS_BOX: ParamSpec = ParamSpec {
    name: "radius",
    kind: ParamKind::Int { min: 1, max: 32 },
    default: "1",
    help: "half-width N: a (2N+1)² box; 1 is the book's 3×3 of 1/9 (15.13)",
};
pub const SEL_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "eps",
        kind: ParamKind::Float { min: 0.0, max: 0.5 },
        default: "0.05",
        help: "the book's EPS: the hue window around red (0, 1) and yellow (1/6), and its max-channel test",
    },
    ParamSpec {
        name: "c1",
        kind: ParamKind::Float { min: 0.0, max: 10.0 },
        default: "1.2",
        help: "saturation factor inside the window (boost)",
    },
    ParamSpec {
        name: "c2",
        kind: ParamKind::Float { min: 0.0, max: 10.0 },
        default: "0.2",
        help: "saturation factor outside the window (desaturate)",
    },
];
pub const GAUSS_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "radius",
        kind: ParamKind::Int { min: 1, max: 64 },
        default: "7",
        help: "k: taps −k..k a pass (the book's generator default 7)",
    },
    ParamSpec {
        name: "sigma",
        kind: ParamKind::Float {
            min: 0.05,
            max: 64.0,
        },
        default: "3",
        help: "s: weights exp(−x²/(2s²)) normalised to sum 1 (default 3); radius 1, sigma 0.8493218 is the book's 3×3 (15.14)",
    },
    ParamSpec {
        name: "passes",
        kind: ParamKind::Choice(&["separable", "2d"]),
        default: "separable",
        help: "a vertical then a horizontal pass (4k + 2 taps, 15.16–15.18), or one direct (2k+1)² pass (15.15)",
    },
];
pub const FILM_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "time",
    kind: ParamKind::Float {
        min: 0.0,
        max: 1.0e6,
    },
    default: "0",
    help: "seconds: shudder, brightness, scratch and blip offsets are functions of it (a technique adds the frame time)",
}];
pub const K1: ParamSpec = ParamSpec {
    name: "k1",
    kind: ParamKind::Float {
        min: 0.0,
        max: 100.0,
    },
    default: "0.125",
    help: "spatial falloff: weight exp(−k1·d²) (k1 = 1/(2σ_space²); 0.125 is σ = 2 pixels)",
};
pub const K2: ParamSpec = ParamSpec {
    name: "k2",
    kind: ParamKind::Float {
        min: 0.0,
        max: 1.0e5,
    },
    default: "50",
    help: "colour falloff: weight exp(−k2·|Δrgb|²) on values in [0, 1] (k2 = 1/(2σ_colour²); 50 is σ = 0.1)",
};
pub const BILATERAL_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "radius",
        kind: ParamKind::Int { min: 1, max: 16 },
        default: "3",
        help: "half-width of the (2r+1)² window",
    },
    K1,
    K2,
];

/// Every filter, in book order.
pub const FILTERS: &[FilterInfo] = &[
    FilterInfo {
        name: "sepia",
        section: "15.2",
        description: "grey l = (0.3, 0.59, 0.11)·rgb times the sepia colour (1, 0.89, 0.54)",
        params: &[],
    },
    FilterInfo {
        name: "selective-saturation",
        section: "15.3",
        description: "HSV: reds and yellows saturated by c1, every other hue desaturated by c2",
        params: SEL_PARAMS,
    },
    FilterInfo {
        name: "central-diff",
        section: "15.4",
        description: "edges from central differences Dx = (−1 0 1), Dy = (1 0 −1)ᵀ",
        params: &[EDGE_OUTPUT],
    },
    FilterInfo {
        name: "prewitt",
        section: "15.4",
        description: "edges from Prewitt's 3×3 kernels",
        params: &[EDGE_OUTPUT],
    },
    FilterInfo {
        name: "sobel",
        section: "15.4",
        description: "edges from Sobel's 3×3 kernels",
        params: &[EDGE_OUTPUT],
    },
    FilterInfo {
        name: "laplacian",
        section: "15.4",
        description: "the 4-neighbour Laplacian L1 (15.10) of the grey image",
        params: &[LAPLACIAN_OUTPUT],
    },
    FilterInfo {
        name: "laplacian8",
        section: "15.4",
        description: "the 8-neighbour Laplacian L2 (15.11) of the grey image",
        params: &[LAPLACIAN_OUTPUT],
    },
    FilterInfo {
        name: "emboss",
        section: "15.5",
        description: "2·l(x−1, y−1) − l(x, y) − l(x+1, y+1) + 0.5 (15.12)",
        params: &[],
    },
    FilterInfo {
        name: "box",
        section: "15.6",
        description: "box blur, (2N+1)² equal weights (3×3 of 1/9 by default)",
        params: &[RADIUS_BOX],
    },
    FilterInfo {
        name: "gaussian",
        section: "15.6",
        description: "Gaussian blur, separable (two passes) or direct 2D",
        params: GAUSS_PARAMS,
    },
    FilterInfo {
        name: "old-film",
        section: "15.7",
        description: "grey, shudder, flicker, scratches and blips from functions of time",
        params: FILM_PARAMS,
    },
    FilterInfo {
        name: "sharpen",
        section: "15.8",
        description: "the 3×3 kernel 9 at the centre, −1 around (15.19), on RGBA",
        params: &[],
    },
    FilterInfo {
        name: "bilateral",
        section: "15.9",
        description: "2D bilateral denoise: weights exp(−k1·d² − k2·|Δrgb|²) over a (2r+1)² window",
        params: BILATERAL_PARAMS,
    },
    FilterInfo {
        name: "bilateral-book",
        section: "15.9",
        description: "the book's one-pass bilateral: 4 taps (0, i), i = 0..3, one-sided",
        params: &[K1, K2],
    },
];

/// The registry entry of `name`.
pub fn find_filter(name: &str) -> Result<&'static FilterInfo> {
    FILTERS.iter().find(|f| f.name == name).ok_or_else(|| {
        let names: Vec<&str> = FILTERS.iter().map(|f| f.name).collect();
        Error::Parameter(format!(
            "unknown filter '{name}'; filters: {}",
            names.join(", ")
        ))
    })
}

/// σ of the 1D Gaussian whose radius-1 weights are the book's (1 2 1)/4: exp(−1/(2σ²)) = ½.
pub const BINOMIAL_SIGMA: f32 = 0.849_321_8;

impl Filter {
    /// The filter `info` with `sets` (key, value) applied to its defaults.
    pub fn parse(info: &FilterInfo, sets: &[(String, String)]) -> Result<Filter> {
        let p = Params::for_specs(info.name, "filter", info.params, sets)?;
        Filter::from_params(info.name, &p)
    }

    /// The filter `name` from validated parameters (a technique's, which may have more).
    pub fn from_params(name: &str, p: &Params) -> Result<Filter> {
        let edge = |kernel| {
            let output = match p.text("output") {
                "x" => 1,
                "y" => 2,
                "abs-x" => 3,
                "abs-y" => 4,
                _ => 0,
            };
            Filter::Edge { kernel, output }
        };
        let lap = |eight| {
            let output = match p.text("output") {
                "signed" => 0,
                "bias" => 2,
                _ => 1,
            };
            Filter::Laplacian { eight, output }
        };
        Ok(match name {
            "sepia" => Filter::Sepia,
            "selective-saturation" => Filter::SelectiveSaturation {
                eps: p.f32("eps"),
                c1: p.f32("c1"),
                c2: p.f32("c2"),
            },
            "central-diff" => edge(EdgeKernel::Central),
            "prewitt" => edge(EdgeKernel::Prewitt),
            "sobel" => edge(EdgeKernel::Sobel),
            "laplacian" => lap(false),
            "laplacian8" => lap(true),
            "emboss" => Filter::Emboss,
            "box" => Filter::Box {
                radius: p.int("radius") as i32,
            },
            "gaussian" => Filter::Gaussian {
                radius: p.int("radius") as i32,
                sigma: p.f32("sigma"),
                separable: p.text("passes") != "2d",
            },
            "old-film" => Filter::OldFilm {
                time: p.f32("time"),
            },
            "sharpen" => Filter::Sharpen,
            "bilateral" => Filter::Bilateral {
                radius: p.int("radius") as i32,
                k1: p.f32("k1"),
                k2: p.f32("k2"),
            },
            "bilateral-book" => Filter::BilateralBook {
                k1: p.f32("k1"),
                k2: p.f32("k2"),
            },
            _ => return Err(find_filter(name).err().unwrap_or_else(|| unknown(name))),
        })
    }

    /// The registry name (`sobel`, `gaussian`).
    pub fn name(&self) -> &'static str {
        match self {
            Filter::Sepia => "sepia",
            Filter::SelectiveSaturation { .. } => "selective-saturation",
            Filter::Edge { kernel, .. } => match kernel {
                EdgeKernel::Central => "central-diff",
                EdgeKernel::Prewitt => "prewitt",
                EdgeKernel::Sobel => "sobel",
            },
            Filter::Laplacian { eight: false, .. } => "laplacian",
            Filter::Laplacian { eight: true, .. } => "laplacian8",
            Filter::Emboss => "emboss",
            Filter::Box { .. } => "box",
            Filter::Gaussian { .. } => "gaussian",
            Filter::OldFilm { .. } => "old-film",
            Filter::Sharpen => "sharpen",
            Filter::Bilateral { .. } => "bilateral",
            Filter::BilateralBook { .. } => "bilateral-book",
        }
    }

    /// How far a pixel's result reaches: the border a tile needs around it (per axis); `None`
    /// when the result depends on the whole picture (old film: the shudder moves it all and its
    /// maps are indexed by position), so it cannot be tiled.
    pub fn reach(&self) -> Option<u32> {
        Some(match *self {
            Filter::Sepia | Filter::SelectiveSaturation { .. } => 0,
            Filter::Edge { .. } | Filter::Laplacian { .. } | Filter::Emboss | Filter::Sharpen => 1,
            Filter::Box { radius }
            | Filter::Gaussian { radius, .. }
            | Filter::Bilateral { radius, .. } => radius as u32,
            Filter::BilateralBook { .. } => 3,
            Filter::OldFilm { .. } => return None,
        })
    }

    /// The stages of this filter on a `width`×`height` picture, `time` seconds added to the
    /// filter's own time (the frame time of a technique).
    pub fn stages(&self, width: u32, height: u32, time: f32) -> Vec<Stage> {
        let base = FilterPush {
            size: [width as i32, height as i32],
            ..FilterPush::default()
        };
        let one = |op, push| vec![Stage { op, push }];
        match *self {
            Filter::Sepia => one(op::SEPIA, base),
            Filter::SelectiveSaturation { eps, c1, c2 } => one(
                op::SELECTIVE,
                FilterPush {
                    a: [eps, c1, c2, 0.0],
                    ..base
                },
            ),
            Filter::Edge { kernel, output } => one(
                op::EDGE,
                FilterPush {
                    m: [kernel as i32, output, 0, 0],
                    ..base
                },
            ),
            Filter::Laplacian { eight, output } => one(
                op::LAPLACIAN,
                FilterPush {
                    m: [if eight { 8 } else { 4 }, output, 0, 0],
                    ..base
                },
            ),
            Filter::Emboss => one(op::EMBOSS, base),
            Filter::Box { radius } => one(
                op::BOX,
                FilterPush {
                    m: [radius, 0, 0, 0],
                    ..base
                },
            ),
            Filter::Gaussian {
                radius,
                sigma,
                separable: true,
            } => {
                // The book's order (15.16–15.17): the vertical pass first, then the horizontal.
                let pass = |dir| Stage {
                    op: op::GAUSS_1D,
                    push: FilterPush {
                        dir,
                        a: [sigma, 0.0, 0.0, 0.0],
                        m: [radius, 0, 0, 0],
                        ..base
                    },
                };
                vec![pass([0, 1]), pass([1, 0])]
            }
            Filter::Gaussian {
                radius,
                sigma,
                separable: false,
            } => one(
                op::GAUSS_2D,
                FilterPush {
                    a: [sigma, 0.0, 0.0, 0.0],
                    m: [radius, 0, 0, 0],
                    ..base
                },
            ),
            Filter::OldFilm { time: t0 } => one(op::OLD_FILM, film_push(base, t0 + time)),
            Filter::Sharpen => one(op::SHARPEN, base),
            Filter::Bilateral { radius, k1, k2 } => one(
                op::BILATERAL,
                FilterPush {
                    a: [k1, k2, 0.0, 0.0],
                    m: [radius, 0, 0, 0],
                    ..base
                },
            ),
            Filter::BilateralBook { k1, k2 } => one(
                op::BILATERAL_BOOK,
                FilterPush {
                    a: [k1, k2, 0.0, 0.0],
                    ..base
                },
            ),
        }
    }
}

fn unknown(name: &str) -> Error {
    Error::Parameter(format!("unknown filter '{name}'"))
}

/// Side of the old film's scratch and blip maps (texels).
pub const FILM_MAP: i32 = 256;

/// 15.7's per-frame values, computed on the host (the book's vertex shader): the shudder in
/// whole pixels (so every path samples the same texel), the flicker, and the maps' offsets in
/// whole texels.
fn film_push(base: FilterPush, t: f32) -> FilterPush {
    // Sums of high-frequency sines of t as the book's pseudo-random per-frame values; in f64 so
    // large t keeps its phase.
    let t = f64::from(t);
    let (w, h) = (f64::from(base.size[0]), f64::from(base.size[1]));
    let shudder = [
        (0.0015 * (81.23 * t).sin() * w).round() as i32,
        (0.0015 * (73.123 * t).cos() * h).round() as i32,
    ];
    let brightness = (3.0 * (177.123 * t).sin()).clamp(0.7, 1.0) as f32;
    let m = f64::from(FILM_MAP);
    let texel = |v: f64| (v * m).floor().rem_euclid(m) as f32;
    let blip = [
        texel((313.744 * t).sin() + (122.337 * t).cos()),
        texel((73.435 * t).cos() + (170.773 * t).sin()),
    ];
    let scratch = [
        texel(0.01 * (171.578 * t).cos()),
        texel(0.2 * (213.4264 * t).sin()),
    ];
    FilterPush {
        a: [brightness, 0.0, 0.0, 0.0],
        b: [blip[0], blip[1], scratch[0], scratch[1]],
        m: [shudder[0], shudder[1], 0, 0],
        ..base
    }
}

/// Parses a chain "a,b,c" with `sets`: a key applies to every filter of the chain that has it,
/// `name.key` to that filter only; a key no filter takes is an error.
pub fn parse_chain(chain: &str, sets: &[(String, String)]) -> Result<Vec<Filter>> {
    let names: Vec<&str> = chain.split(',').map(str::trim).collect();
    if names.iter().any(|n| n.is_empty()) {
        return Err(Error::Parameter(format!(
            "bad filter chain '{chain}': expected name[,name...]"
        )));
    }
    if names.len() > 32 {
        return Err(Error::Parameter(format!(
            "a chain of {} filters; at most 32",
            names.len()
        )));
    }
    let infos = names
        .iter()
        .map(|n| find_filter(n))
        .collect::<Result<Vec<_>>>()?;
    for (k, _) in sets {
        let taken = match k.split_once('.') {
            Some((f, key)) => infos
                .iter()
                .any(|i| i.name == f && i.params.iter().any(|p| p.name == key)),
            None => infos.iter().any(|i| i.params.iter().any(|p| p.name == k)),
        };
        if !taken {
            return Err(Error::Parameter(format!(
                "no filter of '{chain}' takes parameter '{k}'"
            )));
        }
    }
    infos
        .iter()
        .map(|info| {
            let mine: Vec<(String, String)> = sets
                .iter()
                .filter_map(|(k, v)| match k.split_once('.') {
                    Some((f, key)) if f == info.name => Some((key.to_string(), v.clone())),
                    Some(_) => None,
                    None if info.params.iter().any(|p| p.name == k) => Some((k.clone(), v.clone())),
                    None => None,
                })
                .collect();
            Filter::parse(info, &mine)
        })
        .collect()
}
