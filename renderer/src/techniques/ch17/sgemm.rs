//! `sgemm` (17.4): C = A·B for N×N row-major matrices, N a multiple of 16, in five kernels:
//! `naive` (the book's first: one invocation an element, 2N memory reads each), `tiled` (the
//! book's 16×16 tiles through shared memory, (17.2)), `blocked` (each invocation an 8×8 block
//! of C in registers, vec4 loads, the reuse between invocations left to the caches),
//! `blocked-shared` (4×4 an invocation, a workgroup's 64×64 block staged through shared
//! memory, the layout a discrete GPU's shared memory favours) and `blocked-image` (32×64 an
//! invocation, 32×32 below N = 512; A and B read as RGBA32F storage images by `imageLoad`: lavapipe's
//! storage-buffer loads go a lane at a time, its image loads are vector gathers — 20× faster
//! here than `blocked`, and imageLoad 1.25× faster than `texelFetch` from sampled images).
//! The result is checked against the CPU SGEMM of the `matrixmultiply` crate, which is also timed after every GPU
//! run as the peer: on lavapipe both run on the same cores, so the ratio compares llvmpipe's
//! code generation with a hand-tuned CPU kernel.
//!
//! The check: both products accumulate N terms in fp32 in some order, so each element is
//! within γ_N (|A||B|)_ij of the exact product (Higham, §3.5) and the two within twice that;
//! the bound is 2γ_N(1 + γ_{N+1}) relative to (|A||B|)_ij. `input=book` runs the book's host
//! test instead (A = 2I, b[k] = i + j, so c[k] = 2(i + j) exactly).
//!
//! The Vulkan code shows a 2D dispatch (the book's 2D ND-range: x the column, y the row),
//! three storage buffers in one set, shared memory and `barrier()` (the book's `__local`
//! tiles and `barrier(CLK_LOCAL_MEM_FENCE)`), and storage buffers declared as `vec4[]` for
//! 16-byte loads.
use crate::error::{Error, Result};
use crate::gpgpu::linalg::{
    abs_product, book_expected, book_inputs, sgemm, sgemm_bound, sgemm_threads, worst_relative,
};
use crate::gpgpu::{floats, Pattern};
use crate::kernel::{Check, Kernel, KernelInfo, KernelSetup, PeerRun, Work};
use crate::technique::{Frame, ParamKind, ParamSpec};
use crate::techniques::kit::compute::{
    assume_uploaded, dispatch, groups, storage, upload, HostCopy,
};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{vk, Access, Buffer, Image, ImageDesc, Pass, Pipeline};

/// blocked-image's block of C an invocation for an N×N product: (rows, vec4 columns), its
/// specialization constants, with an 8×8 workgroup. 32 rows by 64 columns (512 vec4
/// accumulators, mostly spilled to the stack on a CPU) from N = 512, so an 8-wide row of
/// invocations spans 512 columns with every lane in range; 32×32 below that. On lavapipe
/// at N = 1024 (GPU/CPU medians of six alternating runs): 32×32 0.38×, 32×64 0.44×, 32×128
/// 0.435×; 4×4 to 16×16 reached at most 16 GFLOP/s, and 40 or 64 rows fall to ~1 GFLOP/s
/// (the accumulator array no longer unrolls). The image loads, not the spills, cost most,
/// so the most reuse a load wins; 32×256 came back wrong from lavapipe (the check caught
/// it). llvmpipe compiles the unrolled block on first use: ~30 s for 32×32, ~105 s for
/// 32×64 on two cores (Mesa's shader cache keeps it after that; `--warmup` keeps it out of
/// the timings). A GPU would want a smaller block (registers).
fn image_block(n: u32) -> (u32, u32) {
    if n >= 512 {
        (32, 16)
    } else {
        (32, 8)
    }
}

/// Largest N (three 64 MiB matrices).
pub const MAX_N: i64 = 4096;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "n",
        kind: ParamKind::Int { min: 16, max: MAX_N },
        default: "1024",
        help: "matrix size N (a multiple of 16)",
    },
    ParamSpec {
        name: "variant",
        kind: ParamKind::Choice(&["naive", "tiled", "blocked", "blocked-shared", "blocked-image"]),
        default: "blocked",
        help: "naive (one element an invocation), tiled (the book's 16×16 shared tiles), blocked (8×8 an invocation in registers, vec4 loads), blocked-shared (4×4 an invocation, 64×64 staged in shared memory), blocked-image (32×64 an invocation, A and B read as RGBA32F storage images by imageLoad)",
    },
    ParamSpec {
        name: "input",
        kind: ParamKind::Choice(&["random", "book"]),
        default: "random",
        help: "random entries in [-1, 1] (seeded), or the book's host test (A = 2I, b = i + j)",
    },
];

/// A and B: storage buffers, or (blocked-image) RGBA32F storage images N/4 × N, read by imageLoad.
enum Inputs {
    Buffers { a: Buffer, b: Buffer },
    Images { a: Image, b: Image },
}

struct Sgemm {
    pipeline: Pipeline,
    sets: DescriptorSets,
    inputs: Inputs,
    c: Buffer,
    host: HostCopy,
    n: u32,
    /// The pass, `sgemm-<variant>`.
    name: String,
    book: bool,
    groups: (u32, u32),
    av: Vec<f32>,
    bv: Vec<f32>,
    /// The peer's last product (reused by the check).
    cpu: Option<Vec<f32>>,
    uploaded: bool,
}

fn create(setup: &KernelSetup) -> Result<Box<dyn Kernel>> {
    let ctx = setup.ctx;
    let n = setup.params.int("n") as u32;
    if n % 16 != 0 {
        return Err(Error::Parameter(format!(
            "kernel 'sgemm': n = {n} is not a multiple of 16 (the book's tile size)"
        )));
    }
    let variant = setup.params.text("variant").to_string();
    let book = setup.params.text("input") == "book";
    let nn = (n as usize) * (n as usize);
    let (av, bv) = if book {
        book_inputs(n as usize)
    } else {
        (
            floats(nn, Pattern::Random, 0x5_6E_4D_41),
            floats(nn, Pattern::Random, 0x5_6E_4D_42),
        )
    };
    // The block of C a workgroup covers, (columns, rows): square but for blocked-image's.
    let (r, q) = image_block(n);
    let (shader, (per_x, per_y)) = match variant.as_str() {
        "naive" => ("ch17/sgemm-naive.comp", (16, 16)),
        "tiled" => ("ch17/sgemm-tiled.comp", (16, 16)),
        "blocked-shared" => ("ch17/sgemm-blocked-shared.comp", (64, 64)),
        "blocked-image" => (
            "ch17/sgemm-blocked-image.comp",
            (u64::from(8 * 4 * q), u64::from(8 * r)),
        ),
        _ => ("ch17/sgemm-blocked.comp", (64, 64)),
    };
    let name = format!("sgemm-{variant}");
    let pipeline = if variant == "blocked-image" {
        Pipeline::compute_specialized(ctx, &name, shader, &[(0, r), (1, q)])?
    } else {
        Pipeline::compute(ctx, &name, shader)?
    };
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let bytes = nn as u64 * 4;
    let c = storage(ctx, "sgemm.c", bytes)?;
    let inputs = if variant == "blocked-image" {
        let image = |name: &str, m: &[f32]| {
            let desc = ImageDesc::new_2d(
                n / 4,
                n,
                vk::Format::R32G32B32A32_SFLOAT,
                vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::STORAGE,
            );
            Texture::from_texels(ctx, desc, bytemuck::cast_slice(m), name).map(|t| t.image)
        };
        let (a, b) = (image("sgemm.a", &av)?, image("sgemm.b", &bv)?);
        for (i, img) in [&a, &b].into_iter().enumerate() {
            pipeline.layout.write_image(
                sets.first()?,
                0,
                i as u32,
                img.view(),
                None,
                vk::ImageLayout::GENERAL,
            )?;
        }
        Inputs::Images { a, b }
    } else {
        let a = upload(ctx, "sgemm.a", &av)?;
        let b = upload(ctx, "sgemm.b", &bv)?;
        pipeline.layout.write_buffer(sets.first()?, 0, 0, &a)?;
        pipeline.layout.write_buffer(sets.first()?, 0, 1, &b)?;
        Inputs::Buffers { a, b }
    };
    pipeline.layout.write_buffer(sets.first()?, 0, 2, &c)?;
    let g = (
        groups(ctx, "sgemm", n.into(), per_x, 0)?,
        groups(ctx, "sgemm", n.into(), per_y, 1)?,
    );
    Ok(Box::new(Sgemm {
        host: HostCopy::new(ctx, "sgemm.c", bytes)?,
        pipeline,
        sets,
        inputs,
        c,
        n,
        name,
        book,
        groups: g,
        av,
        bv,
        cpu: None,
        uploaded: false,
    }))
}

impl Kernel for Sgemm {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let name = &self.name;
        let pass = match &self.inputs {
            Inputs::Buffers { a, b } => {
                assume_uploaded(frame, &[a, b], &mut self.uploaded);
                Pass::new(name)
                    .buffer(a, Access::ComputeShaderRead)
                    .buffer(b, Access::ComputeShaderRead)
            }
            Inputs::Images { a, b, .. } => {
                if !self.uploaded {
                    // Texture::from_texels leaves them shader-readable, its barrier done; the
                    // tracker moves them to GENERAL for imageLoad.
                    for img in [a, b] {
                        frame
                            .tracker()
                            .assume_image(img, Access::FragmentShaderRead);
                    }
                    self.uploaded = true;
                }
                Pass::new(name)
                    .image(a, Access::ComputeStorageRead)
                    .image(b, Access::ComputeStorageRead)
            }
        };
        frame.begin(pass.buffer(&self.c, Access::ComputeShaderWrite))?;
        dispatch(
            frame,
            &self.pipeline,
            &self.sets.sets,
            &self.n,
            [self.groups.0, self.groups.1, 1],
        )?;
        frame.end_pass();
        self.host.record(frame, &self.c, self.c.size())
    }

    fn work(&self) -> Work {
        let n = f64::from(self.n);
        Work {
            flops: 2.0 * n * n * n,
            bytes: 12.0 * n * n,
        }
    }

    fn peer(&mut self) -> Result<Option<PeerRun>> {
        let n = self.n as usize;
        let mut c = self.cpu.take().unwrap_or_else(|| vec![0.0; n * n]);
        let t = std::time::Instant::now();
        sgemm(n, &self.av, &self.bv, &mut c);
        let seconds = t.elapsed().as_secs_f64();
        self.cpu = Some(c);
        Ok(Some(PeerRun {
            name: format!("matrixmultiply::sgemm ({} threads)", sgemm_threads()),
            seconds,
        }))
    }

    fn check(&mut self) -> Result<Check> {
        let n = self.n as usize;
        let c: Vec<f32> = self.host.read(n * n)?;
        if self.book {
            // Exact: every product is 2·(i + j) or 0, every sum exact in fp32 for N ≤ 4096.
            let bad: Vec<usize> = (0..n * n)
                .filter(|k| c[*k] != book_expected(n, *k))
                .collect();
            let detail = match bad.first() {
                Some(k) => format!(
                    "N = {n}, the book's A = 2I, b = i + j; first mismatch c[{k}] = {} (want {})",
                    c[*k],
                    book_expected(n, *k)
                ),
                None => {
                    format!("N = {n}, the book's A = 2I, b = i + j: c[k] = 2(i + j) everywhere")
                }
            };
            return Ok(Check::exact("c[k] ≠ 2(i + j) elements", bad.len(), detail));
        }
        let cpu = match self.cpu.take() {
            Some(d) => d,
            None => {
                let mut d = vec![0.0; n * n];
                sgemm(n, &self.av, &self.bv, &mut d);
                d
            }
        };
        let scale = abs_product(n, &self.av, &self.bv);
        let (worst, at) = worst_relative(n, &c, &cpu, &scale);
        self.cpu = Some(cpu);
        Ok(Check::within(
            "max |c − c_cpu| / (|A||B|)",
            worst,
            sgemm_bound(n),
            format!(
                "N = {n}, random entries in [-1, 1]; worst at row {}, column {} (bound 2γ_N)",
                at / n,
                at % n
            ),
        ))
    }

    fn results(&self) -> serde_json::Value {
        let n = self.n as usize;
        serde_json::json!({
            "c[0][0]": self.host.at::<f32>(0),
            "c[N-1][N-1]": self.host.at::<f32>(n * n - 1),
        })
    }
}

pub(crate) const KERNEL: KernelInfo = KernelInfo {
    name: "sgemm",
    section: "17.4",
    description: "C = A·B, N×N fp32: naive, the book's 16×16 shared tiles, or register-blocked; vs matrixmultiply",
    params: PARAMS,
    features: &[],
    create,
};
