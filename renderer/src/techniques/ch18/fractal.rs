//! `mandelbrot` (18.1, Figs. 18.4–18.5) and `julia` (18.2, Fig. 18.6): the book's shaders —
//! up to `iterations` (the book's 100) of z ← z² + c, escape when |z|² ≥ `bound`² (the book's
//! 2), colour palette(i/iterations) from a 1D palette texture, black inside — plus smooth
//! colouring (`colouring=smooth`, ν = i + 1 − log₂ ln|z|), `colouring=count` (R = the escape
//! index plus 1, 0 inside, for checks) and `colouring=difference` (the float and double orbits side
//! by side: red where their escape indices differ). Pan and zoom by `centre-x`, `centre-y`
//! and `span` (the plane's height in the window). The book states no Julia c; the default is
//! c = −0.8 + 0.156i ([`DEFAULT_JULIA_C`]).
//!
//! `precision=float|double`: double needs `shaderFloat64` (lavapipe has it); the centre and
//! the pixel size reach the shader as float pairs hi + lo, so double keeps ~48 bits of them.
//! Every shader operation is `precise` (no fused multiply-add), so the GPU's orbits are
//! [`crate::procedural::fractal`]'s operation for operation; at a deep zoom the float image
//! collapses to a few plane points and the two differ (a test counts it).
//!
//! The Vulkan code: `path=fragment` is one full-screen triangle into the output; `path=compute`
//! a dispatch of 8×8 workgroups writing an RGBA32F storage image (imageStore, GENERAL layout),
//! then a full-screen pass reading it texel for texel — the compute-write → fragment-read seam
//! a derived barrier. The iteration count, the set and the colouring are specialization
//! constants; the float and double variants are separate SPIR-V modules (a module that
//! declares Float64 cannot be created on a device without it).
use super::float;
use crate::error::{Error, Result};
use crate::procedural::fractal::{split, PlaneView};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{uniform_buffer, OutputPass};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{Access, Buffer, Feature, Image, ImageDesc, Pass, Pipeline, Sampler, SamplerDesc};
use ash::vk;

/// Julia's c when `c-x`, `c-y` are not given (the book gives none).
pub const DEFAULT_JULIA_C: (f64, f64) = (-0.8, 0.156);
const COLOURINGS: [&str; 4] = ["banded", "smooth", "count", "difference"];

/// The palette: 256 texels of a smooth cosine cycle (a + b·cos 2π(c·t + d), blue to gold to
/// white), t = 0 dark blue.
pub fn palette() -> image::RgbaImage {
    image::RgbaImage::from_fn(256, 1, |x, _| {
        let t = x as f32 / 256.0;
        let ch = |d: f32| {
            let v = 0.5 + 0.5 * (std::f32::consts::TAU * (t + d)).cos();
            (v.clamp(0.0, 1.0) * 255.0).round() as u8
        };
        image::Rgba([ch(0.5), ch(0.6), ch(0.75), 255])
    })
}

struct ComputePath {
    pipeline: Pipeline,
    sets: DescriptorSets,
    target: Image,
    groups: (u32, u32),
}

enum Path {
    Fragment,
    Compute(Box<ComputePath>),
}

struct Fractal {
    path: Path,
    present: OutputPass,
    _palette: Texture,
    _sampler: Sampler,
    _view: Buffer,
}

impl Technique for Fractal {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        match &self.path {
            Path::Fragment => self.present.record::<u8>(frame, "fractal", &[], None),
            Path::Compute(c) => {
                let ComputePath {
                    pipeline,
                    sets,
                    target,
                    groups,
                } = c.as_ref();
                frame.begin(Pass::new("fractal").image(target, Access::ComputeShaderWrite))?;
                pipeline.bind(frame.cmd, &sets.sets);
                // SAFETY: recording, the compute pipeline and its set bound.
                unsafe {
                    frame
                        .ctx
                        .device()
                        .cmd_dispatch(frame.cmd, groups.0, groups.1, 1)
                };
                frame.end_pass();
                self.present.record::<u8>(frame, "present", &[target], None)
            }
        }
    }
}

fn create(setup: &Setup, julia: bool) -> Result<Box<dyn Technique>> {
    let name = if julia { "julia" } else { "mandelbrot" };
    let ctx = setup.ctx;
    let p = setup.params;
    let colouring = COLOURINGS
        .iter()
        .position(|c| *c == p.text("colouring"))
        .unwrap_or(0) as u32;
    let double = p.text("precision") == "double" || colouring == 3;
    if double && !ctx.features().has(Feature::ShaderFloat64) {
        return Err(Error::Unsupported(format!(
            "{name}: precision=double (and colouring=difference) needs shaderFloat64, which '{}' lacks",
            ctx.device_name()
        )));
    }
    let iterations = u32::try_from(p.int("iterations"))
        .ok()
        .filter(|n| (1..=100_000).contains(n))
        .ok_or_else(|| Error::Parameter(format!("{name}: iterations must be 1..=100000")))?;
    let bound = p.f64("bound");
    let view = PlaneView {
        centre: (p.f64("centre-x"), p.f64("centre-y")),
        span: p.f64("span"),
    };
    if view.span.is_nan() || view.span <= 0.0 {
        return Err(Error::Parameter(format!("{name}: span must be positive")));
    }
    let (w, h) = (setup.extent.width, setup.extent.height);
    let (cxh, cxl) = split(view.centre.0);
    let (cyh, cyl) = split(view.centre.1);
    let (sh, sl) = split(view.scale(h));
    let (jxh, jxl) = split(p.f64("c-x"));
    let (jyh, jyl) = split(p.f64("c-y"));
    let block: [f32; 16] = [
        cxh,
        cyh,
        cxl,
        cyl,
        sh,
        sl,
        (bound * bound) as f32,
        h as f32,
        jxh,
        jyh,
        jxl,
        jyl,
        w as f32,
        h as f32,
        0.0,
        0.0,
    ];
    let view_buffer = uniform_buffer(ctx, &block, &format!("{name}.view"))?;
    let palette =
        Texture::from_rgba8_levels(ctx, &palette(), false, false, &format!("{name}.palette"))?;
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::LINEAR)
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .address(vk::SamplerAddressMode::REPEAT),
        &format!("{name}.palette"),
    )?;
    let spec = [(0, u32::from(julia)), (1, colouring), (2, iterations)];
    let suffix = if double { "-double" } else { "" };
    let (path, present) = if p.text("path") == "compute" {
        let pipeline = Pipeline::compute_specialized(
            ctx,
            &format!("{name}.compute"),
            &format!("ch18/fractal{suffix}.comp"),
            &spec,
        )?;
        let target = Image::new(
            ctx,
            ImageDesc::new_2d(
                w,
                h,
                vk::Format::R32G32B32A32_SFLOAT,
                vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED,
            ),
            &format!("{name}.target"),
        )?;
        let sets = pipeline
            .layout
            .allocate_sets(0, 1, &format!("{name}.compute.set0"))?;
        let set = sets.first()?;
        pipeline.layout.write_image(
            set,
            0,
            0,
            palette.image.view(),
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
        pipeline.layout.write_buffer(set, 0, 1, &view_buffer)?;
        pipeline
            .layout
            .write_image(set, 0, 2, target.view(), None, vk::ImageLayout::GENERAL)?;
        let present = OutputPass::new(
            setup,
            &format!("{name}.present"),
            "ch18/fractal-present.frag",
            &[&target],
        )?;
        let groups = (w.div_ceil(8), h.div_ceil(8));
        (
            Path::Compute(Box::new(ComputePath {
                pipeline,
                sets,
                target,
                groups,
            })),
            present,
        )
    } else {
        let present = OutputPass::new_specialized(
            setup,
            name,
            &format!("ch18/fractal{suffix}.frag"),
            &[],
            &spec,
        )?;
        present.bind_sampled(0, &palette.image, &sampler)?;
        present.bind_buffer(1, &view_buffer)?;
        (Path::Fragment, present)
    };
    Ok(Box::new(Fractal {
        path,
        present,
        _palette: palette,
        _sampler: sampler,
        _view: view_buffer,
    }))
}

const COMMON: [ParamSpec; 6] = [
    ParamSpec {
        name: "path",
        kind: ParamKind::Choice(&["fragment", "compute"]),
        default: "fragment",
        help: "a full-screen fragment pass, or a compute dispatch into a storage image then presented",
    },
    ParamSpec {
        name: "precision",
        kind: ParamKind::Choice(&["float", "double"]),
        default: "float",
        help: "the orbit's arithmetic: 32-bit, or 64-bit (shaderFloat64)",
    },
    ParamSpec {
        name: "colouring",
        kind: ParamKind::Choice(&COLOURINGS),
        default: "banded",
        help: "banded (the book's palette(i/iterations)), smooth, count (R = index + 1, for checks), difference (red where float and double disagree)",
    },
    ParamSpec {
        name: "iterations",
        kind: ParamKind::Int { min: 1, max: 100_000 },
        default: "100",
        help: "the most iterations (the book's 100)",
    },
    float("bound", 1.0, 1e6, "2", "escape when |z| reaches it (the book's 2)"),
    float("span", 1e-15, 100.0, "2.6", "the height of the window in the plane (zoom; double resolves to about 1e-13)"),
];

pub(crate) const MANDELBROT: TechniqueInfo = TechniqueInfo {
    name: "mandelbrot",
    section: "18.1 (Figs. 18.4-18.5)",
    description: "the Mandelbrot set by the book's shader (100 iterations, |z|^2 >= 4, palette(i/100)), fragment or compute, float or double, banded or smooth colouring, pan and zoom",
    params: &[
        COMMON[0],
        COMMON[1],
        COMMON[2],
        COMMON[3],
        COMMON[4],
        COMMON[5],
        float("centre-x", -10.0, 10.0, "-0.6", "the window centre's real part (pan)"),
        float("centre-y", -10.0, 10.0, "0", "the window centre's imaginary part (pan)"),
        float("c-x", -10.0, 10.0, "0", "unused (Julia's c)"),
        float("c-y", -10.0, 10.0, "0", "unused (Julia's c)"),
    ],
    msaa: Msaa::No("one colour per pixel centre, as the book's shader"),
    features: &[],
    create: |s| create(s, false),
};

pub(crate) const JULIA: TechniqueInfo = TechniqueInfo {
    name: "julia",
    section: "18.1 (Fig. 18.6)",
    description: "a Julia set z <- z^2 + c (18.2) by the book's shader, c a parameter (default -0.8 + 0.156i), fragment or compute, float or double",
    params: &[
        COMMON[0],
        COMMON[1],
        COMMON[2],
        COMMON[3],
        COMMON[4],
        ParamSpec {
            default: "3",
            ..COMMON[5]
        },
        float("centre-x", -10.0, 10.0, "0", "the window centre's real part (pan)"),
        float("centre-y", -10.0, 10.0, "0", "the window centre's imaginary part (pan)"),
        float("c-x", -10.0, 10.0, "-0.8", "c's real part"),
        float("c-y", -10.0, 10.0, "0.156", "c's imaginary part"),
    ],
    msaa: Msaa::No("one colour per pixel centre, as the book's shader"),
    features: &[],
    create: |s| create(s, true),
};
