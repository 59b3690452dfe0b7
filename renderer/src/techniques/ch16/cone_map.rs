//! `cone-map` (16.7): the cone step map of the `parallax` technique's height field on the GPU
//! (ch16/cone-map.comp: every texel against every texel, the precompute cone step mapping
//! pays for), read back and checked against [`crate::effects::parallax::cone_map`].
use super::parallax::ConeMapper;
use crate::effects::parallax::{cone_map, HeightField};
use crate::error::Result;
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::HostCopy;

struct ConeMap {
    mapper: ConeMapper,
    host: HostCopy,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let n = setup.params.int("size") as u32;
    let field = HeightField::bumps(n, setup.params.int("cells") as u32);
    let mapper = ConeMapper::new(setup.ctx, field, "cone-map")?;
    let host = HostCopy::new(setup.ctx, "cone-map.cones", u64::from(n * n) * 4)?;
    Ok(Box::new(ConeMap { mapper, host }))
}

impl Kernel for ConeMap {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.mapper.record(frame)?;
        let bytes = self.mapper.cones.size();
        self.host.record(frame, &self.mapper.cones, bytes)
    }

    fn work(&self) -> Work {
        let n = f64::from(self.mapper.field.w * self.mapper.field.h);
        Work {
            // Per pair: a fetch, a compare, and for the higher half ~10 flops.
            flops: n * n * 6.0,
            bytes: n * 8.0,
        }
    }

    fn check(&mut self) -> Result<Check> {
        let f = &self.mapper.field;
        let got: Vec<f32> = self.host.read((f.w * f.h) as usize)?;
        let want = cone_map(f);
        let mut worst = (0.0f64, 0usize);
        for (i, (g, w)) in got.iter().zip(&want.data).enumerate() {
            let e = (f64::from(*g) - f64::from(*w)).abs();
            if e.is_nan() || e > worst.0 {
                worst = (e, i);
            }
        }
        Ok(Check::within(
            "max |c_gpu − c_cpu| (cone ratio)",
            worst.0,
            1e-5,
            format!("{}×{} texels; worst at texel {}", f.w, f.h, worst.1),
        ))
    }

    fn results(&self) -> serde_json::Value {
        let got: Vec<f32> = self.host.read(4).unwrap_or_default();
        serde_json::json!({ "first_cones": got })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "cone-map",
    section: "16.7",
    description: "the cone step map of a height field (every texel against every texel) vs the CPU",
    params: &[
        ParamSpec {
            name: "size",
            kind: ParamKind::Int { min: 2, max: 256 },
            default: "64",
            help: "texels per side of the height field",
        },
        ParamSpec {
            name: "cells",
            kind: ParamKind::Int { min: 1, max: 32 },
            default: "3",
            help: "periods of the relief across",
        },
    ],
    features: &[],
    create,
};
