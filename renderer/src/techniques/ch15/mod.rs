//! Chapter 15, GPU image processing: every filter of the chapter as a full-screen fragment pass
//! and as its compute twin over RGBA32F images (the kit's `filter_chain`), shown by the `filter-<name>`
//! techniques and run on the user's own pictures by `ashlar filter`; the CPU reference is
//! `crate::imgproc`. 15.1's aliasing demonstration is `aliasing`.
mod aliasing;
mod filters;

pub use crate::techniques::kit::filter_chain::{
    filter_picture, read_result, run_chain, FilterChain, FilterJob, FilterPath, MAX_STAGES,
    WORK_FORMAT,
};
pub use aliasing::{PLATE, REPEATS};
pub use filters::{technique_input, INPUT, PATH};

use crate::technique::TechniqueInfo;

/// The techniques of chapter 15, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[
    aliasing::INFO,
    filters::T_SEPIA,
    filters::T_SELECTIVE_SATURATION,
    filters::T_CENTRAL_DIFF,
    filters::T_PREWITT,
    filters::T_SOBEL,
    filters::T_LAPLACIAN,
    filters::T_LAPLACIAN8,
    filters::T_EMBOSS,
    filters::T_BOX,
    filters::T_GAUSSIAN,
    filters::T_OLD_FILM,
    filters::T_SHARPEN,
    filters::T_BILATERAL,
    filters::T_BILATERAL_BOOK,
];
