//! `filter-<name>` (15.2–15.9): each filter of chapter 15 on the built-in test picture (or
//! `--set input=FILE`, resized to the output), as a chain of full-screen fragment passes or
//! their compute twins (`--set path=fragment|compute`), then a `present` pass that copies the
//! RGBA32F result into the output. What the Vulkan code shows: specialization constants
//! selecting one filter's code from a shared shader (common/filter.glsl), ping-pong render
//! targets sampled texel for texel, the same stage as a fragment pass and as a compute dispatch
//! writing a storage image, and the seams the tracker derives between them.
use crate::error::{Error, Result};
use crate::imgproc::{
    find_filter, load, test_picture, Filter, FloatImage, BILATERAL_PARAMS, EDGE_OUTPUT,
    FILM_PARAMS, FILTERS, GAUSS_PARAMS, K1, K2, LAPLACIAN_OUTPUT, RADIUS_BOX, SEL_PARAMS,
};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::filter_chain::{FilterChain, FilterPath};
use crate::techniques::kit::fullscreen::OutputPass;
use crate::vk::vk;

pub const INPUT: ParamSpec = ParamSpec {
    name: "input",
    kind: ParamKind::Path,
    default: "",
    help: "picture file (PNG, JPEG, EXR) filtered instead of the built-in test picture, resized to the output",
};
pub const PATH: ParamSpec = ParamSpec {
    name: "path",
    kind: ParamKind::Choice(&["fragment", "compute"]),
    default: "fragment",
    help: "full-screen fragment passes, or their compute-shader twins",
};

/// The picture a filter technique shows at `w`×`h`: the built-in one, or the file resized
/// (bilinear).
pub fn technique_input(input: &str, w: u32, h: u32) -> Result<FloatImage> {
    if input.is_empty() {
        return test_picture(w, h);
    }
    let img = load(std::path::Path::new(input))?;
    if img.width == w && img.height == h {
        return Ok(img);
    }
    let r = image::imageops::resize(
        &img.to_rgba32f()?,
        w,
        h,
        image::imageops::FilterType::Triangle,
    );
    FloatImage::from_rgba32f(r)
}

struct FilterTechnique {
    filters: Vec<Filter>,
    chain: FilterChain,
    present: OutputPass,
    srgb: i32,
}

fn create<const F: usize>(setup: &Setup) -> Result<Box<dyn Technique>> {
    let info = FILTERS
        .get(F)
        .ok_or_else(|| Error::Parameter(format!("no filter {F}")))?;
    let info = find_filter(info.name)?;
    let filter = Filter::from_params(info.name, setup.params)?;
    let path = FilterPath::parse(setup.params.text("path"))?;
    let (w, h) = (setup.extent.width, setup.extent.height);
    let src = technique_input(setup.params.text("input"), w, h)?;
    let name = format!("filter-{}", info.name);
    let filters = vec![filter];
    let chain = FilterChain::new(setup.ctx, &name, &filters, &src, path, 0.0)?;
    let present = OutputPass::new(
        setup,
        &format!("{name}.present"),
        "ch15/present.frag",
        &[chain.result()],
    )?;
    let srgb = matches!(
        setup.color_format,
        vk::Format::R8G8B8A8_SRGB | vk::Format::B8G8R8A8_SRGB
    );
    Ok(Box::new(FilterTechnique {
        filters,
        chain,
        present,
        srgb: i32::from(srgb),
    }))
}

impl Technique for FilterTechnique {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let t = frame.time;
        self.chain.record_at(frame, &self.filters, t)?;
        let result = self.chain.result();
        self.present
            .record(frame, "present", &[result], Some(&self.srgb))
    }
}

const MSAA: Msaa = Msaa::No("a filter writes every output pixel from texel-for-texel reads");

pub(crate) const T_SEPIA: TechniqueInfo = TechniqueInfo {
    name: "filter-sepia",
    section: "15.2",
    description: "the built-in picture (or --set input=FILE) through the sepia filter, fragment pass or compute twin",
    params: &[INPUT, PATH],
    msaa: MSAA,
    features: &[],
    create: create::<0>,
};

pub(crate) const T_SELECTIVE_SATURATION: TechniqueInfo = TechniqueInfo {
    name: "filter-selective-saturation",
    section: "15.3",
    description: "HSV selective saturation: reds and yellows boosted, other hues desaturated",
    params: &[INPUT, PATH, SEL_PARAMS[0], SEL_PARAMS[1], SEL_PARAMS[2]],
    msaa: MSAA,
    features: &[],
    create: create::<1>,
};

pub(crate) const T_CENTRAL_DIFF: TechniqueInfo = TechniqueInfo {
    name: "filter-central-diff",
    section: "15.4",
    description: "edge magnitude from central differences of the grey image",
    params: &[INPUT, PATH, EDGE_OUTPUT],
    msaa: MSAA,
    features: &[],
    create: create::<2>,
};

pub(crate) const T_PREWITT: TechniqueInfo = TechniqueInfo {
    name: "filter-prewitt",
    section: "15.4",
    description: "edge magnitude from Prewitt's kernels",
    params: &[INPUT, PATH, EDGE_OUTPUT],
    msaa: MSAA,
    features: &[],
    create: create::<3>,
};

pub(crate) const T_SOBEL: TechniqueInfo = TechniqueInfo {
    name: "filter-sobel",
    section: "15.4",
    description: "edge magnitude from Sobel's kernels",
    params: &[INPUT, PATH, EDGE_OUTPUT],
    msaa: MSAA,
    features: &[],
    create: create::<4>,
};

pub(crate) const T_LAPLACIAN: TechniqueInfo = TechniqueInfo {
    name: "filter-laplacian",
    section: "15.4",
    description: "|L1| of the grey image (the book's signed value with output=signed)",
    params: &[INPUT, PATH, LAPLACIAN_OUTPUT],
    msaa: MSAA,
    features: &[],
    create: create::<5>,
};

pub(crate) const T_LAPLACIAN8: TechniqueInfo = TechniqueInfo {
    name: "filter-laplacian8",
    section: "15.4",
    description: "|L2| of the grey image (the book's signed value with output=signed)",
    params: &[INPUT, PATH, LAPLACIAN_OUTPUT],
    msaa: MSAA,
    features: &[],
    create: create::<6>,
};

pub(crate) const T_EMBOSS: TechniqueInfo = TechniqueInfo {
    name: "filter-emboss",
    section: "15.5",
    description: "the emboss kernel with its 0.5 grey bias",
    params: &[INPUT, PATH],
    msaa: MSAA,
    features: &[],
    create: create::<7>,
};

pub(crate) const T_BOX: TechniqueInfo = TechniqueInfo {
    name: "filter-box",
    section: "15.6",
    description: "3×3 box blur (radius N for (2N+1)²)",
    params: &[INPUT, PATH, RADIUS_BOX],
    msaa: MSAA,
    features: &[],
    create: create::<8>,
};

pub(crate) const T_GAUSSIAN: TechniqueInfo = TechniqueInfo {
    name: "filter-gaussian",
    section: "15.6",
    description: "separable Gaussian blur, k = 7, s = 3 (passes=2d for the direct 2D kernel)",
    params: &[
        INPUT,
        PATH,
        GAUSS_PARAMS[0],
        GAUSS_PARAMS[1],
        GAUSS_PARAMS[2],
    ],
    msaa: MSAA,
    features: &[],
    create: create::<9>,
};

pub(crate) const T_OLD_FILM: TechniqueInfo = TechniqueInfo {
    name: "filter-old-film",
    section: "15.7",
    description:
        "the old-film effect animated by the frame time: shudder, flicker, scratches, blips",
    params: &[INPUT, PATH, FILM_PARAMS[0]],
    msaa: MSAA,
    features: &[],
    create: create::<10>,
};

pub(crate) const T_SHARPEN: TechniqueInfo = TechniqueInfo {
    name: "filter-sharpen",
    section: "15.8",
    description: "the 3×3 sharpen kernel on RGBA (the book's ninth-tap erratum fixed)",
    params: &[INPUT, PATH],
    msaa: MSAA,
    features: &[],
    create: create::<11>,
};

pub(crate) const T_BILATERAL: TechniqueInfo = TechniqueInfo {
    name: "filter-bilateral",
    section: "15.9",
    description: "2D bilateral denoise over a 7×7 window",
    params: &[INPUT, PATH, BILATERAL_PARAMS[0], K1, K2],
    msaa: MSAA,
    features: &[],
    create: create::<12>,
};

pub(crate) const T_BILATERAL_BOOK: TechniqueInfo = TechniqueInfo {
    name: "filter-bilateral-book",
    section: "15.9",
    description: "the book's one-sided 4-tap bilateral",
    params: &[INPUT, PATH, K1, K2],
    msaa: MSAA,
    features: &[],
    create: create::<13>,
};
