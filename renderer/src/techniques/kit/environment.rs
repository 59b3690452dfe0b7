//! The environment shared by `ibl` and `sh-lighting` (13.16, 13.17), computed entirely by
//! compute shaders: the procedural sky into a cube map (ch13/sky-cubemap.comp), its mip chain
//! by 2×2 box filtering (ch13/cube-downsample.comp), the diffuse irradiance cube map
//! (ch13/irradiance.comp), the spherical-harmonic projection (ch13/sh-project.comp; workgroup
//! partial sums added on the host in f64) and the GGX pre-filtered specular mip chain
//! (ch13/prefilter.comp).
//!
//! The Vulkan code shows cube images (CUBE_COMPATIBLE, six layers), `CUBE` views for sampling
//! and per-mip `2D_ARRAY` views for `imageStore`, the images kept in `GENERAL` while compute
//! passes write and read them (a global compute-write → compute-read barrier between passes),
//! then one transition each to `SHADER_READ_ONLY_OPTIMAL` for the fragment shaders.
use crate::error::{Error, Result};
use crate::vk::sync::global_barrier;
use crate::vk::{
    Access, Buffer, BufferDesc, Context, Image, ImageDesc, MemoryLocation, Pipeline, Sampler,
    SamplerDesc,
};
use ash::vk;
use glam::Vec3;
use std::time::Instant;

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
    /// Radiance SH coefficients (rgb), index l·l + l + m, `bands`² of them.
    pub sh: Vec<Vec3>,
    pub bands: u32,
    /// (pass, wall milliseconds of its submission) in order.
    pub timings: Vec<(&'static str, f64)>,
}

fn groups(size: u32) -> u32 {
    size.div_ceil(GROUP)
}

/// One compute pass of the precomputation.
struct Pass {
    name: &'static str,
    pipeline: Pipeline,
}

impl Pass {
    fn new(ctx: &Context, name: &'static str, shader: &str) -> Result<Pass> {
        Ok(Pass {
            name,
            pipeline: Pipeline::compute(ctx, name, shader)?,
        })
    }

    /// One descriptor set per dispatch: (sampled view or none, storage image or buffer).
    fn sets(&self, count: u32) -> Result<crate::vk::pipeline::DescriptorSets> {
        self.pipeline
            .layout
            .allocate_sets(0, count, &format!("{}.set0", self.name))
    }
}

impl Environment {
    /// Computes everything for an environment of `size`² faces (a power of two ≥ 16) and
    /// `bands` SH bands (1..=5).
    pub fn new(ctx: &Context, size: u32, bands: u32) -> Result<Environment> {
        if !(16..=1024).contains(&size) || !size.is_power_of_two() {
            return Err(Error::Parameter(format!(
                "environment size must be a power of two in 16..=1024, got {size}"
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
        let mut timings = Vec::new();
        let mut timed = |name: &'static str, f: &mut dyn FnMut(vk::CommandBuffer) -> Result<()>| {
            let t0 = Instant::now();
            ctx.one_shot(name, &mut *f)?;
            timings.push((name, t0.elapsed().as_secs_f64() * 1e3));
            Ok::<(), Error>(())
        };

        // 1. The sky into mip 0; every image starts in GENERAL.
        let sky = Pass::new(ctx, "sky-cubemap", "ch13/sky-cubemap.comp")?;
        let sky_sets = sky.sets(1)?;
        let level0 = environment.level_view(0)?;
        sky.pipeline
            .layout
            .write_image(sky_sets.first()?, 0, 0, level0, None, general)?;
        timed("sky", &mut |cmd| {
            for img in [&environment, &irradiance, &prefiltered] {
                img.barrier(cmd, Access::Nothing, Access::ComputeShaderWrite);
            }
            sky.pipeline.bind(cmd, &sky_sets.sets);
            sky.pipeline.push(cmd, &size)?;
            // SAFETY: recording; the set's image is in GENERAL.
            unsafe {
                ctx.device()
                    .cmd_dispatch(cmd, groups(size), groups(size), 6)
            };
            Ok(())
        })?;

        // 2. The mip chain, level by level.
        let down = Pass::new(ctx, "cube-downsample", "ch13/cube-downsample.comp")?;
        let down_sets = down.sets(levels.saturating_sub(1).max(1))?;
        for k in 1..levels {
            let ds = down_sets.sets[(k - 1) as usize];
            down.pipeline
                .layout
                .write_image(ds, 0, 0, all_mips, Some(&sampler), general)?;
            down.pipeline.layout.write_image(
                ds,
                0,
                1,
                environment.level_view(k)?,
                None,
                general,
            )?;
        }
        timed("mips", &mut |cmd| {
            down.pipeline.bind(cmd, &[]);
            for k in 1..levels {
                global_barrier(
                    ctx,
                    cmd,
                    Access::ComputeShaderWrite,
                    Access::ComputeShaderRead,
                );
                let dst = (size >> k).max(1);
                let ds = down_sets.sets[(k - 1) as usize];
                down.pipeline.bind(cmd, &[ds]);
                down.pipeline.push(cmd, &[dst, k - 1])?;
                // SAFETY: recording; level k-1 is complete (barrier above).
                unsafe { ctx.device().cmd_dispatch(cmd, groups(dst), groups(dst), 6) };
            }
            Ok(())
        })?;

        // 3. Irradiance from a small mip.
        let src_lod = (size / IRRADIANCE_SOURCE_FACE).trailing_zeros();
        let irr = Pass::new(ctx, "irradiance", "ch13/irradiance.comp")?;
        let irr_sets = irr.sets(1)?;
        irr.pipeline.layout.write_image(
            irr_sets.first()?,
            0,
            0,
            all_mips,
            Some(&sampler),
            general,
        )?;
        irr.pipeline.layout.write_image(
            irr_sets.first()?,
            0,
            1,
            irradiance.level_view(0)?,
            None,
            general,
        )?;
        timed("irradiance", &mut |cmd| {
            global_barrier(
                ctx,
                cmd,
                Access::ComputeShaderWrite,
                Access::ComputeShaderRead,
            );
            irr.pipeline.bind(cmd, &irr_sets.sets);
            irr.pipeline.push(cmd, &[IRRADIANCE_SIZE, src_lod])?;
            let g = groups(IRRADIANCE_SIZE);
            // SAFETY: recording; the environment's mips are complete.
            unsafe { ctx.device().cmd_dispatch(cmd, g, g, 6) };
            Ok(())
        })?;

        // 4. SH projection of mip 0: per-workgroup partial sums, added here.
        let shp = Pass::new(ctx, "sh-project", "ch13/sh-project.comp")?;
        let sh_sets = shp.sets(1)?;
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
        shp.pipeline.layout.write_image(
            sh_sets.first()?,
            0,
            0,
            all_mips,
            Some(&sampler),
            general,
        )?;
        shp.pipeline
            .layout
            .write_buffer(sh_sets.first()?, 0, 1, &partials)?;
        timed("sh-project", &mut |cmd| {
            global_barrier(
                ctx,
                cmd,
                Access::ComputeShaderWrite,
                Access::ComputeShaderRead,
            );
            shp.pipeline.bind(cmd, &sh_sets.sets);
            shp.pipeline.push(cmd, &[bands, 0])?;
            // SAFETY: recording; mip 0 is complete.
            unsafe {
                ctx.device()
                    .cmd_dispatch(cmd, groups(size), groups(size), 6)
            };
            global_barrier(ctx, cmd, Access::ComputeShaderWrite, Access::HostRead);
            Ok(())
        })?;
        let sh = sum_partials(&partials, group_count, bands)?;

        // 5. The pre-filtered specular chain, one mip per dispatch, then everything becomes
        // readable by fragment shaders.
        let pre = Pass::new(ctx, "prefilter", "ch13/prefilter.comp")?;
        let pre_sets = pre.sets(PREFILTER_LEVELS)?;
        for k in 0..PREFILTER_LEVELS {
            let ds = pre_sets.sets[k as usize];
            pre.pipeline.layout.write_image(
                ds,
                0,
                0,
                environment.view(),
                Some(&sampler),
                general,
            )?;
            pre.pipeline
                .layout
                .write_image(ds, 0, 1, prefiltered.level_view(k)?, None, general)?;
        }
        let base = size / 2;
        timed("prefilter", &mut |cmd| {
            for k in 0..PREFILTER_LEVELS {
                let dst = (base >> k).max(1);
                pre.pipeline.bind(cmd, &[pre_sets.sets[k as usize]]);
                pre.pipeline
                    .push(cmd, &[dst, k, PREFILTER_LEVELS, PREFILTER_SAMPLES])?;
                // SAFETY: recording; the environment is complete.
                unsafe { ctx.device().cmd_dispatch(cmd, groups(dst), groups(dst), 6) };
            }
            for img in [&environment, &irradiance, &prefiltered] {
                img.barrier(cmd, Access::ComputeShaderWrite, Access::FragmentShaderRead);
            }
            Ok(())
        })?;
        Ok(Environment {
            environment,
            irradiance,
            prefiltered,
            sampler,
            sh,
            bands,
            timings,
        })
    }

    /// The costs, one line per pass, for a technique's report.
    pub fn timing_report(&self) -> String {
        let mut s = String::from("precompute (wall ms per submission):\n");
        for (name, ms) in &self.timings {
            s.push_str(&format!("  {name:<12} {ms:8.2}\n"));
        }
        s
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
