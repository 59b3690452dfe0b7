//! Every technique, one folder per book chapter and one file per technique; each technique's
//! module doc names its book section and what the Vulkan code demonstrates. Shared scaffolding is
//! in [`kit`]. A chapter never imports another chapter.
//!
//! The registry is the concatenation of the chapters' lists, in book order; a test checks that
//! every `TechniqueInfo` defined under this folder is registered and has a golden image.
pub mod ch01;
pub mod ch05;
pub mod ch08;
pub mod ch09;
pub mod ch11;
pub mod ch12;
pub mod ch13;
pub mod ch14;
pub mod ch15;
pub mod ch16;
pub mod ch17;
pub mod ch18;
pub mod ch19;
pub mod kit;
pub mod vkmark;

pub use kit::model_at;

use crate::error::{Error, Result};
use crate::kernel::KernelInfo;
use crate::technique::TechniqueInfo;
use std::sync::LazyLock;

/// Each chapter's techniques, in book order.
const CHAPTERS: &[&[TechniqueInfo]] = &[
    ch01::TECHNIQUES,
    ch05::TECHNIQUES,
    ch08::TECHNIQUES,
    ch09::TECHNIQUES,
    ch11::TECHNIQUES,
    ch12::TECHNIQUES,
    ch13::TECHNIQUES,
    ch14::TECHNIQUES,
    ch15::TECHNIQUES,
    ch16::TECHNIQUES,
    ch17::TECHNIQUES,
    ch18::TECHNIQUES,
    ch19::TECHNIQUES,
    // vkmark's scenes (`bench --suite vkmark`), after the book's.
    vkmark::TECHNIQUES,
];

static ALL: LazyLock<Vec<TechniqueInfo>> =
    LazyLock::new(|| CHAPTERS.iter().flat_map(|c| c.iter().copied()).collect());

/// Each chapter's kernels (`ashlar compute`), in book order.
const KERNEL_CHAPTERS: &[&[KernelInfo]] = &[ch13::KERNELS, ch16::KERNELS, ch17::KERNELS];

static ALL_KERNELS: LazyLock<Vec<KernelInfo>> = LazyLock::new(|| {
    KERNEL_CHAPTERS
        .iter()
        .flat_map(|c| c.iter().copied())
        .collect()
});

/// Every registered kernel, in book order.
pub fn kernels() -> &'static [KernelInfo] {
    &ALL_KERNELS
}

/// Looks a kernel up by name; an unknown name lists the kernels.
pub fn find_kernel(name: &str) -> Result<&'static KernelInfo> {
    kernels().iter().find(|k| k.name == name).ok_or_else(|| {
        let names: Vec<&str> = kernels().iter().map(|k| k.name).collect();
        let near = kernels()
            .iter()
            .filter(|k| edit_distance(name, k.name) <= 2)
            .map(|k| k.name)
            .next();
        Error::Parameter(format!(
            "unknown kernel '{name}'{}; kernels: {}",
            near.map(|n| format!(" (did you mean {n}?)"))
                .unwrap_or_default(),
            names.join(", ")
        ))
    })
}

/// Every registered technique, in book order.
pub fn registry() -> &'static [TechniqueInfo] {
    &ALL
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Looks a technique up by name; an unknown name suggests the nearest ones.
pub fn find(name: &str) -> Result<&'static TechniqueInfo> {
    if let Some(t) = registry().iter().find(|t| t.name == name) {
        return Ok(t);
    }
    let mut near: Vec<(usize, &str)> = registry()
        .iter()
        .map(|t| (edit_distance(name, t.name), t.name))
        .filter(|(d, n)| *d <= 3 || n.contains(name))
        .collect();
    near.sort();
    let hint = if near.is_empty() {
        "; run `ashlar list` for the techniques".to_string()
    } else {
        format!(
            "; did you mean {}?",
            near.iter()
                .take(3)
                .map(|(_, n)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    Err(Error::UnknownTechnique {
        name: name.to_string(),
        hint,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::technique::{parse_set, Params};

    #[test]
    fn names_are_unique_kebab_case() {
        let mut seen = std::collections::HashSet::new();
        for t in registry() {
            assert!(seen.insert(t.name), "duplicate {}", t.name);
            assert!(t
                .name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'));
            assert!(!t.section.is_empty() && !t.description.is_empty());
            // Defaults must satisfy their own domain.
            Params::new(t, &[]).unwrap_or_else(|e| panic!("{}: {e}", t.name));
        }
    }

    #[test]
    fn kernel_names_are_unique_and_defaults_valid() {
        let mut seen = std::collections::HashSet::new();
        for k in kernels() {
            assert!(seen.insert(k.name), "duplicate {}", k.name);
            assert!(registry().iter().all(|t| t.name != k.name), "{}", k.name);
            k.params(&[]).unwrap_or_else(|e| panic!("{}: {e}", k.name));
        }
        for name in [
            "sine",
            "saxpy",
            "sgemm",
            "reduce",
            "scan",
            "histogram",
            "sort",
        ] {
            assert!(find_kernel(name).is_ok(), "{name}");
        }
        let e = find_kernel("sgem")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(
            e.contains("did you mean sgemm") && e.contains("kernels: "),
            "{e}"
        );
    }

    #[test]
    fn unknown_names_suggest_neighbours() {
        let e = find("trianlge")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("did you mean triangle"), "{e}");
    }

    #[test]
    fn bad_parameters_name_the_valid_ones() {
        let t = find("knot-textured").unwrap();
        let e = Params::new(t, &[("nope".into(), "1".into())])
            .unwrap_err()
            .to_string();
        assert!(e.contains("valid:") && e.contains("repeat-v"), "{e}");
        let e = Params::new(t, &[("repeat-v".into(), "abc".into())])
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected a number"), "{e}");
        let e = Params::new(t, &[("repeat-v".into(), "1e9".into())])
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected a number in"), "{e}");
        assert_eq!(
            Params::new(t, &[("repeat-v".into(), "2".into())])
                .unwrap()
                .f32("repeat-v"),
            2.0
        );
        assert!(parse_set("novalue").is_err());
        assert_eq!(parse_set("a=b=c").unwrap(), ("a".into(), "b=c".into()));
    }
}
