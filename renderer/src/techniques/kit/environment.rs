//! The environment shared by `ibl` and `sh-lighting` (13.16, 13.17), computed entirely by
//! compute shaders: the procedural sky into a cube map (ch13/sky-cubemap.comp), its mip chain
//! by 2×2 box filtering (ch13/cube-downsample.comp), the diffuse irradiance cube map
//! (ch13/irradiance.comp), the spherical-harmonic projection (ch13/sh-project.comp; workgroup
//! partial sums added on the host in f64) and the GGX pre-filtered specular mip chain
//! (ch13/prefilter.comp).
//!
//! It is a kernel of the technique's set-up: [`Environment::new`] creates the images,
//! pipelines and descriptor sets, [`Environment::record`] records the compute passes from the
//! technique's `Technique::prepare` (timed by timestamps like any pass, barriers derived by the
//! pass tracker), and [`Environment::finish`] reads the SH sums back once they completed.
//!
//! The Vulkan code shows cube images (CUBE_COMPATIBLE, six layers), `CUBE` views for sampling
//! and per-mip `2D_ARRAY` views for `imageStore`, the images kept in `GENERAL` while compute
//! passes write and read them (declared as compute-shader writes and reads: the tracker puts a
//! compute-write → compute-read barrier between dispatches), then one transition each to
//! `SHADER_READ_ONLY_OPTIMAL` for the fragment shaders.
use crate::error::{Error, Result};
use crate::kernel::{Check, Kernel, Work};
use crate::technique::Frame;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Buffer, BufferDesc, Context, Image, ImageDesc, MemoryLocation, Pass, PassTiming,
    Pipeline, Sampler, SamplerDesc,
};
use ash::vk;
use glam::Vec3;

pub const ENV_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// Face size of the irradiance cube map (irradiance varies slowly).
pub const IRRADIANCE_SIZE: u32 = 32;
/// The mip of the environment the irradiance pass sums (16×16 faces for a 128 environment).
const IRRADIANCE_SOURCE_FACE: u32 = 16;
/// Mip levels of the pre-filtered specular cube map (roughness 0, 0.25, …, 1).
pub const PREFILTER_LEVELS: u32 = 5;
pub const PREFILTER_SAMPLES: u32 = 128;
/// Workgroup edge of the cube compute shaders (8×8×1).
const GROUP: u32 = 8;
/// Coefficient slots per workgroup in sh-project.comp's partial buffer.
const SH_SLOTS: u64 = 25;

/// The precomputed environment and what each pass cost.
pub struct Environment {
    pub environment: Image,
    pub irradiance: Image,
    pub prefiltered: Image,
    pub sampler: Sampler,
    /// Radiance SH coefficients (rgb), index l·l + l + m, `bands`² of them (after `finish`).
    pub sh: Vec<Vec3>,
    pub bands: u32,
    /// The GPU time of each compute pass, from its timestamps (after `finish`).
    pub timings: Vec<PassTiming>,
    size: u32,
    partials: Buffer,
    group_count: u64,
    kernels: Kernels,
}

/// The compute pipelines and their descriptor sets.
struct Kernels {
    sky: (Pipeline, DescriptorSets),
    down: (Pipeline, DescriptorSets),
    irradiance: (Pipeline, DescriptorSets),
    sh: (Pipeline, DescriptorSets),
    prefilter: (Pipeline, DescriptorSets),
}

fn groups(size: u32) -> u32 {
    size.div_ceil(GROUP)
}

fn kernel(
    ctx: &Context,
    name: &str,
    shader: &str,
    sets: u32,
) -> Result<(Pipeline, DescriptorSets)> {
    let pipeline = Pipeline::compute(ctx, name, shader)?;
    let sets = pipeline
        .layout
        .allocate_sets(0, sets, &format!("{name}.set0"))?;
    Ok((pipeline, sets))
}

impl Environment {
    /// Creates everything for an environment of `size`² faces (a power of two ≥ 16) and
    /// `bands` SH bands (1..=5); nothing is computed until [`Environment::record`] runs.
    pub fn new(ctx: &Context, size: u32, bands: u32) -> Result<Environment> {
        if !(32..=1024).contains(&size) || !size.is_power_of_two() {
            return Err(Error::Parameter(format!(
                "environment size must be a power of two in 32..=1024, got {size}"
            )));
        }
        if !(1..=5).contains(&bands) {
            return Err(Error::Parameter(format!(
                "SH bands must be 1..=5, got {bands}"
            )));
        }
        let storage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
        let environment = Image::new(
            ctx,
            ImageDesc::new_cube(size, ENV_FORMAT, storage).full_mip_chain(),
            "environment",
        )?;
        let irradiance = Image::new(
            ctx,
            ImageDesc::new_cube(IRRADIANCE_SIZE, ENV_FORMAT, storage),
            "environment.irradiance",
        )?;
        let prefiltered = Image::new(
            ctx,
            ImageDesc::new_cube(size / 2, ENV_FORMAT, storage).mip_levels(PREFILTER_LEVELS),
            "environment.prefiltered",
        )?;
        let sampler = Sampler::new(
            ctx,
            SamplerDesc::default().address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
            "environment.sampler",
        )?;
        let levels = environment.desc().mip_levels;
        let all_mips = environment.array_view()?;
        let general = vk::ImageLayout::GENERAL;

        // 1. The sky into mip 0.
        let sky = kernel(ctx, "sky-cubemap", "ch13/sky-cubemap.comp", 1)?;
        sky.0.layout.write_image(
            sky.1.first()?,
            0,
            0,
            environment.level_view(0)?,
            None,
            general,
        )?;
        // 2. The mip chain: one set per level, reading all mips, writing level k.
        let down = kernel(
            ctx,
            "cube-downsample",
            "ch13/cube-downsample.comp",
            levels.saturating_sub(1).max(1),
        )?;
        for k in 1..levels {
            let ds = down.1.sets[(k - 1) as usize];
            down.0
                .layout
                .write_image(ds, 0, 0, all_mips, Some(&sampler), general)?;
            down.0
                .layout
                .write_image(ds, 0, 1, environment.level_view(k)?, None, general)?;
        }
        // 3. Irradiance from a small mip.
        let irr = kernel(ctx, "irradiance", "ch13/irradiance.comp", 1)?;
        let ds = irr.1.first()?;
        // After the mips the environment is only read: sampled in SHADER_READ_ONLY_OPTIMAL.
        let read_only = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        irr.0
            .layout
            .write_image(ds, 0, 0, all_mips, Some(&sampler), read_only)?;
        irr.0
            .layout
            .write_image(ds, 0, 1, irradiance.level_view(0)?, None, general)?;
        // 4. SH projection of mip 0: per-workgroup partial sums, added on the host.
        let shp = kernel(ctx, "sh-project", "ch13/sh-project.comp", 1)?;
        let group_count = (groups(size) * groups(size) * 6) as u64;
        let partials = Buffer::new(
            ctx,
            BufferDesc::new(
                group_count * SH_SLOTS * 16,
                vk::BufferUsageFlags::STORAGE_BUFFER,
            )
            .location(MemoryLocation::GpuToCpu),
            "environment.sh-partials",
        )?;
        let ds = shp.1.first()?;
        shp.0
            .layout
            .write_image(ds, 0, 0, all_mips, Some(&sampler), read_only)?;
        shp.0.layout.write_buffer(ds, 0, 1, &partials)?;
        // 5. The pre-filtered specular chain, one mip per dispatch.
        let pre = kernel(ctx, "prefilter", "ch13/prefilter.comp", PREFILTER_LEVELS)?;
        for k in 0..PREFILTER_LEVELS {
            let ds = pre.1.sets[k as usize];
            pre.0
                .layout
                .write_image(ds, 0, 0, environment.view(), Some(&sampler), read_only)?;
            pre.0
                .layout
                .write_image(ds, 0, 1, prefiltered.level_view(k)?, None, general)?;
        }
        Ok(Environment {
            environment,
            irradiance,
            prefiltered,
            sampler,
            sh: Vec::new(),
            bands,
            timings: Vec::new(),
            size,
            partials,
            group_count,
            kernels: Kernels {
                sky,
                down,
                irradiance: irr,
                sh: shp,
                prefilter: pre,
            },
        })
    }

    /// Records the five compute passes (each timed and labelled); the tracker derives the
    /// barriers from what each declares. Every image ends readable by fragment shaders.
    pub fn record(&self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let cmd = frame.cmd;
        let size = self.size;
        let (env, irr, pre) = (&self.environment, &self.irradiance, &self.prefiltered);
        let k = &self.kernels;

        frame.begin(
            Pass::new("env.sky")
                .image(env, Access::ComputeShaderWrite)
                .image(irr, Access::ComputeShaderWrite)
                .image(pre, Access::ComputeShaderWrite),
        )?;
        k.sky.0.bind(cmd, &k.sky.1.sets);
        k.sky.0.push(cmd, &size)?;
        // SAFETY: recording; the set's image is in GENERAL.
        unsafe { d.cmd_dispatch(cmd, groups(size), groups(size), 6) };
        frame.end_pass();

        let levels = env.desc().mip_levels;
        frame.begin_pass("env.mips")?;
        for level in 1..levels {
            // Level k-1 must be complete before level k reads it (whole-image tracking: a
            // compute write -> compute read|write barrier between the dispatches).
            frame.sync(Pass::new("env.mips").image(env, Access::ComputeShaderWrite))?;
            let dst = (size >> level).max(1);
            k.down.0.bind(cmd, &[k.down.1.sets[(level - 1) as usize]]);
            k.down.0.push(cmd, &[dst, level - 1])?;
            // SAFETY: recording; level k-1 is complete (barrier above).
            unsafe { d.cmd_dispatch(cmd, groups(dst), groups(dst), 6) };
        }
        frame.end_pass();

        let src_lod = (size / IRRADIANCE_SOURCE_FACE).trailing_zeros();
        frame.begin(
            Pass::new("env.irradiance")
                .image(env, Access::ComputeShaderRead)
                .image(irr, Access::ComputeShaderWrite),
        )?;
        k.irradiance.0.bind(cmd, &k.irradiance.1.sets);
        k.irradiance.0.push(cmd, &[IRRADIANCE_SIZE, src_lod])?;
        let g = groups(IRRADIANCE_SIZE);
        // SAFETY: recording; the environment's mips are complete.
        unsafe { d.cmd_dispatch(cmd, g, g, 6) };
        frame.end_pass();

        frame.begin(
            Pass::new("env.sh-project")
                .image(env, Access::ComputeShaderRead)
                .buffer(&self.partials, Access::ComputeShaderWrite),
        )?;
        k.sh.0.bind(cmd, &k.sh.1.sets);
        k.sh.0.push(cmd, &[self.bands, 0])?;
        // SAFETY: recording; mip 0 is complete.
        unsafe { d.cmd_dispatch(cmd, groups(size), groups(size), 6) };
        frame.end_pass();

        frame.begin(
            Pass::new("env.prefilter")
                .image(env, Access::ComputeShaderRead)
                .image(pre, Access::ComputeShaderWrite),
        )?;
        let base = size / 2;
        for level in 0..PREFILTER_LEVELS {
            let dst = (base >> level).max(1);
            k.prefilter
                .0
                .bind(cmd, &[k.prefilter.1.sets[level as usize]]);
            k.prefilter
                .0
                .push(cmd, &[dst, level, PREFILTER_LEVELS, PREFILTER_SAMPLES])?;
            // SAFETY: recording; the environment is complete; each dispatch writes its own mip.
            unsafe { d.cmd_dispatch(cmd, groups(dst), groups(dst), 6) };
        }
        frame.end_pass();

        // Everything becomes readable by fragment shaders; the partial sums by the host.
        frame.sync(
            Pass::new("env.done")
                .image(env, Access::FragmentShaderRead)
                .image(irr, Access::FragmentShaderRead)
                .image(pre, Access::FragmentShaderRead)
                .buffer(&self.partials, Access::HostRead),
        )?;
        Ok(())
    }

    /// After the recorded work completed: adds the SH partial sums and keeps the timings of
    /// the `env.*` passes.
    pub fn finish(&mut self, passes: &[PassTiming]) -> Result<()> {
        self.sh = sum_partials(&self.partials, self.group_count, self.bands)?;
        self.timings = passes
            .iter()
            .filter(|p| p.name.starts_with("env."))
            .cloned()
            .collect();
        Ok(())
    }

    /// Creates the environment and computes it at once, through the kernel path
    /// ([`crate::compute::KernelRunner`]: one timed submission), for tests and tools that want
    /// the maps outside a frame loop.
    pub fn compute(ctx: &Context, size: u32, bands: u32) -> Result<Environment> {
        let mut env = Environment::new(ctx, size, bands)?;
        crate::compute::KernelRunner::new(ctx, "environment")?.run(&mut env)?;
        Ok(env)
    }

    /// The costs, one line per pass, for a technique's report.
    pub fn timing_report(&self) -> String {
        let mut s = String::from("precompute (GPU ms per pass, timestamps):\n");
        for p in &self.timings {
            s.push_str(&format!("  {:<16} {:8.3}\n", p.name, p.gpu_ns / 1e6));
        }
        s
    }

    /// The kernel's results as JSON: the SH coefficients and each pass's GPU time.
    pub fn results(&self) -> serde_json::Value {
        serde_json::json!({
            "sh_bands": self.bands,
            "sh_index": "l*l + l + m",
            "sh_rgb": self.sh.iter().map(|c| [c.x, c.y, c.z]).collect::<Vec<_>>(),
            "passes": self.timings.iter().map(|p| serde_json::json!({
                "name": p.name, "gpu_ms": p.gpu_ns / 1e6,
            })).collect::<Vec<_>>(),
        })
    }

    /// The SH coefficients, one line each.
    pub fn sh_report(&self) -> String {
        let mut s = format!(
            "radiance SH coefficients, {} bands (index l*l + l + m; rgb):\n",
            self.bands
        );
        for (i, c) in self.sh.iter().enumerate() {
            let l = (i as f64).sqrt().floor() as i64;
            let m = i as i64 - l * l - l;
            s.push_str(&format!(
                "  l={l} m={m:+}  {:+.6} {:+.6} {:+.6}\n",
                c.x, c.y, c.z
            ));
        }
        s
    }
}

/// The environment as a kernel (`ashlar compute environment`, and the set-up work of `ibl` and
/// `sh-lighting`): its passes as [`Environment::record`] records them; after a run the SH sums
/// and timings as [`Environment::finish`] keeps them. Its check is the projection's: see
/// [`Environment::check_projection`].
impl Kernel for Environment {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        Environment::record(self, frame)
    }
    fn work(&self) -> Work {
        Work::default()
    }
    fn completed(&mut self, passes: &[PassTiming]) -> Result<()> {
        self.finish(passes)
    }
    fn check(&mut self) -> Result<Check> {
        self.check_projection()
    }
    fn results(&self) -> serde_json::Value {
        Environment::results(self)
    }
}

impl Environment {
    /// The GPU's SH coefficients against the CPU projection (`lighting::sh::project_cubemap`)
    /// of the same sky (`lighting::env::sky`) stored as half floats — rounded to nearest or
    /// toward zero, which Vulkan leaves to the implementation: the closer of the two, relative
    /// to the largest coefficient (bound 1e-4: f32 sums of 6·size² terms).
    pub fn check_projection(&self) -> Result<Check> {
        use crate::lighting::{env, sh};
        let size = self.size as usize;
        let bands = self.bands as usize;
        let project = |nearest: bool| -> Result<Vec<glam::DVec3>> {
            let texels = env::cubemap_from_fn(size, |d| {
                let s = env::sky(d.as_vec3());
                let h = |v: f32| f64::from(crate::gpgpu::half_round(v, nearest));
                glam::DVec3::new(h(s.x), h(s.y), h(s.z))
            })
            .map_err(|e| Error::Parameter(format!("environment check: {e}")))?;
            sh::project_cubemap(&texels, size, bands)
                .map_err(|e| Error::Parameter(format!("environment check: {e}")))
        };
        let mut best = f64::INFINITY;
        for nearest in [false, true] {
            let cpu = project(nearest)?;
            let scale = cpu
                .iter()
                .map(|c| c.abs().max_element())
                .fold(0.0, f64::max);
            let worst = self
                .sh
                .iter()
                .zip(&cpu)
                .map(|(g, c)| (g.as_dvec3() - *c).abs().max_element())
                .fold(0.0, f64::max);
            best = best.min(worst / scale.max(1e-30));
        }
        Ok(Check::within(
            "max |sh_gpu − sh_cpu| / max |sh_cpu|",
            best,
            1e-4,
            format!("{} coefficients, {size}² faces", self.sh.len()),
        ))
    }
}

/// Adds sh-project.comp's per-workgroup partial sums in increasing group order, in f64.
fn sum_partials(partials: &Buffer, groups: u64, bands: u32) -> Result<Vec<Vec3>> {
    let bytes = partials
        .mapped()
        .ok_or_else(|| Error::Pipeline("sh-project: partial sums are not host-visible".into()))?;
    let n = (bands * bands) as usize;
    let mut sum = vec![glam::DVec3::ZERO; n];
    for g in 0..groups as usize {
        for (c, s) in sum.iter_mut().enumerate() {
            let at = (g * SH_SLOTS as usize + c) * 16;
            let v: [f32; 4] = bytemuck::pod_read_unaligned(&bytes[at..at + 16]);
            *s += glam::DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64);
        }
    }
    Ok(sum.into_iter().map(|v| v.as_vec3()).collect())
}
