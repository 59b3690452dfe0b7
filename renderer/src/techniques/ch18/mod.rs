//! Chapter 18, procedural texturing and modelling, on the GPU: one file per technique over
//! the CPU references of [`crate::procedural`].
mod fractal;

pub use fractal::{palette, DEFAULT_JULIA_C};

use crate::technique::{ParamKind, ParamSpec, TechniqueInfo};

/// A number parameter in `min..=max`.
const fn float(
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

/// The techniques of chapter 18, in book order.
pub(crate) const TECHNIQUES: &[TechniqueInfo] = &[fractal::MANDELBROT, fractal::JULIA];
