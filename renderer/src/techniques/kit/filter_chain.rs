//! A chain of ch. 15 filters on the GPU, without round trips: the input picture (an RGBA32F
//! texture) goes through one stage after another, each writing one of two RGBA32F images that
//! the next stage samples (ping-pong). Every stage is either a full-screen fragment pass (a
//! render pass whose one attachment is the stage's target: load DONT_CARE, every pixel
//! written; initial and final layout SHADER_READ_ONLY_OPTIMAL, so the next stage samples it
//! without another barrier from the render pass itself) or its compute twin (one dispatch of
//! 16×16 workgroups writing the target as a storage image in GENERAL). The tracker derives
//! each seam: fragment: color-attachment write → fragment sampled read; compute: shader write
//! → compute sampled read, with the layout changes GENERAL ↔ SHADER_READ_ONLY_OPTIMAL.
//! The input is an uploaded picture (the `filter-*` techniques, `ashlar filter`) or an image
//! a pass of the same frame renders ([`FilterChain::over`]: the bloom of `hdr`).
use crate::error::{Error, Result};
use crate::imgproc::{op, FilmMaps, Filter, FloatImage, Stage, FILM_MAP};
use crate::technique::Frame;
use crate::techniques::kit::fullscreen::nearest_sampler;
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    vk, Access, Attachment, Context, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, Readback, RenderPass, RenderPassDesc, Sampler,
};

/// The working format of every stage: float, so a chain loses nothing between stages.
pub const WORK_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// Where the stages run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterPath {
    Fragment,
    Compute,
}

impl FilterPath {
    pub fn parse(s: &str) -> Result<FilterPath> {
        match s {
            "fragment" => Ok(FilterPath::Fragment),
            "compute" => Ok(FilterPath::Compute),
            _ => Err(Error::Parameter(format!(
                "bad path '{s}': expected fragment or compute"
            ))),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            FilterPath::Fragment => "fragment",
            FilterPath::Compute => "compute",
        }
    }
}

/// The device's largest 2D image bounds a chain's picture.
fn check_size(ctx: &Context, w: u32, h: u32) -> Result<()> {
    let limit = ctx.limits().max_image_dimension2_d;
    if w > limit || h > limit {
        return Err(Error::Size(format!(
            "{w}x{h}: larger than this device's largest image, {limit}x{limit} (ashlar filter tiles larger pictures)"
        )));
    }
    Ok(())
}

/// A pass name for a stage (`gaussian.v`, `sobel`).
fn stage_name(filter: &str, s: &Stage, index: usize) -> String {
    let base = match s.op {
        op::GAUSS_1D if s.push.dir[1] != 0 => format!("{filter}.v"),
        op::GAUSS_1D => format!("{filter}.h"),
        _ => filter.to_string(),
    };
    format!("{index}.{base}")
}

struct StagePipeline {
    pipeline: Pipeline,
    sets: DescriptorSets,
}

/// The GPU objects of one chain on a `width`×`height` picture.
pub struct FilterChain {
    path: FilterPath,
    stages: Vec<Stage>,
    names: Vec<String>,
    extent: vk::Extent2D,
    /// The uploaded picture; `None` when the chain runs over an image a pass of the frame
    /// renders ([`FilterChain::over`]).
    input: Option<Image>,
    targets: Vec<Image>,
    maps: [Image; 2],
    render_pass: Option<RenderPass>,
    framebuffers: Vec<Framebuffer>,
    pipelines: Vec<StagePipeline>,
    _sampler: Sampler,
    uploaded: bool,
}

impl FilterChain {
    /// The chain `filters` over `src` on `path`, `time` seconds added to time-driven filters.
    pub fn new(
        ctx: &Context,
        name: &str,
        filters: &[Filter],
        src: &FloatImage,
        path: FilterPath,
        time: f32,
    ) -> Result<FilterChain> {
        let (w, h) = (src.width, src.height);
        check_size(ctx, w, h)?;
        let input = Texture::from_texels(
            ctx,
            ImageDesc::new_2d(w, h, WORK_FORMAT, vk::ImageUsageFlags::SAMPLED),
            bytemuck::cast_slice(&src.pixels),
            &format!("{name}.input"),
        )?
        .image;
        let view = input.view();
        Self::build(ctx, name, filters, (w, h), Some(input), view, path, time)
    }

    /// The chain over `source`, an image another pass of the frame renders (sampled, so it
    /// needs `SAMPLED` usage; any colour format): [`FilterChain::record_over`] declares the
    /// read, and the tracker derives the seam after the pass that wrote it (a bloom's blur).
    pub fn over(
        ctx: &Context,
        name: &str,
        filters: &[Filter],
        source: &Image,
        path: FilterPath,
    ) -> Result<FilterChain> {
        let e = source.extent();
        check_size(ctx, e.width, e.height)?;
        Self::build(
            ctx,
            name,
            filters,
            (e.width, e.height),
            None,
            source.view(),
            path,
            0.0,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        ctx: &Context,
        name: &str,
        filters: &[Filter],
        (w, h): (u32, u32),
        input: Option<Image>,
        input_view: vk::ImageView,
        path: FilterPath,
        time: f32,
    ) -> Result<FilterChain> {
        if filters.is_empty() {
            return Err(Error::Parameter("an empty filter chain".into()));
        }
        let mut stages = Vec::new();
        let mut names = Vec::new();
        for f in filters {
            for s in f.stages(w, h, time) {
                names.push(stage_name(f.name(), &s, stages.len()));
                stages.push(s);
            }
        }
        if stages.len() > MAX_STAGES {
            return Err(Error::Parameter(format!(
                "a chain of {} passes; at most {MAX_STAGES}",
                stages.len()
            )));
        }
        let fm = FilmMaps::new();
        let map = |values: &[f32], label: &str| {
            Texture::from_texels(
                ctx,
                ImageDesc::new_2d(
                    FILM_MAP as u32,
                    FILM_MAP as u32,
                    vk::Format::R32_SFLOAT,
                    vk::ImageUsageFlags::SAMPLED,
                ),
                bytemuck::cast_slice(values),
                &format!("{name}.{label}"),
            )
            .map(|t| t.image)
        };
        let maps = [map(&fm.scratch, "scratch-map")?, map(&fm.blip, "blip-map")?];
        let usage = vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::TRANSFER_SRC
            | match path {
                FilterPath::Fragment => vk::ImageUsageFlags::COLOR_ATTACHMENT,
                FilterPath::Compute => vk::ImageUsageFlags::STORAGE,
            };
        let n_targets = stages.len().min(2);
        let targets = (0..n_targets)
            .map(|i| {
                Image::new(
                    ctx,
                    ImageDesc::new_2d(w, h, WORK_FORMAT, usage),
                    &format!("{name}.target{i}"),
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let extent = vk::Extent2D {
            width: w,
            height: h,
        };
        let sampler = nearest_sampler(ctx, name)?;
        let (render_pass, framebuffers) = match path {
            FilterPath::Fragment => {
                let rp = RenderPass::new(
                    ctx,
                    RenderPassDesc::single(
                        &format!("{name}.stage"),
                        vec![Attachment::color("target", WORK_FORMAT, [0.0; 4])
                            .load(vk::AttachmentLoadOp::DONT_CARE)
                            .before(Access::FragmentShaderRead)
                            .after(Access::FragmentShaderRead)],
                    ),
                )?;
                let fbs = targets
                    .iter()
                    .enumerate()
                    .map(|(i, t)| rp.framebuffer(&[t.view()], extent, &format!("{name}.fb{i}")))
                    .collect::<Result<Vec<_>>>()?;
                (Some(rp), fbs)
            }
            FilterPath::Compute => (None, Vec::new()),
        };
        let mut pipelines = Vec::new();
        for (k, s) in stages.iter().enumerate() {
            let pname = format!("{name}.{}", names[k]);
            let pipeline = match (&render_pass, path) {
                (Some(rp), FilterPath::Fragment) => Pipeline::graphics(
                    ctx,
                    &GraphicsPipelineDesc::new(
                        &pname,
                        &["common/fullscreen.vert", "common/filter.frag"],
                    )
                    .specialize(0, s.op),
                    rp.raw,
                    0,
                )?,
                _ => {
                    Pipeline::compute_specialized(ctx, &pname, "common/filter.comp", &[(0, s.op)])?
                }
            };
            let sets = pipeline
                .layout
                .allocate_sets(0, 1, &format!("{pname}.set0"))?;
            let set = sets.first()?;
            let source = if k == 0 {
                input_view
            } else {
                targets[(k - 1) % 2].view()
            };
            for (binding, view) in [(0, source), (1, maps[0].view()), (2, maps[1].view())] {
                pipeline.layout.write_image(
                    set,
                    0,
                    binding,
                    view,
                    Some(&sampler),
                    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                )?;
            }
            if path == FilterPath::Compute {
                pipeline.layout.write_image(
                    set,
                    0,
                    3,
                    targets[k % 2].view(),
                    None,
                    vk::ImageLayout::GENERAL,
                )?;
            }
            pipelines.push(StagePipeline { pipeline, sets });
        }
        Ok(FilterChain {
            path,
            stages,
            names,
            extent,
            input,
            targets,
            maps,
            render_pass,
            framebuffers,
            pipelines,
            _sampler: sampler,
            uploaded: false,
        })
    }

    /// The image the last stage writes.
    pub fn result(&self) -> &Image {
        &self.targets[(self.stages.len() - 1) % 2]
    }

    /// [`FilterChain::record`] with the time-driven stages (old film) recomputed for `time`
    /// seconds; `filters` are the chain's own.
    pub fn record_at(&mut self, frame: &mut Frame, filters: &[Filter], time: f32) -> Result<()> {
        if filters.iter().any(|f| matches!(f, Filter::OldFilm { .. })) {
            let (w, h) = (self.extent.width, self.extent.height);
            let stages: Vec<Stage> = filters.iter().flat_map(|f| f.stages(w, h, time)).collect();
            if stages.len() != self.stages.len() {
                return Err(Error::Parameter(
                    "record_at: not the filters this chain was made for".into(),
                ));
            }
            self.stages = stages;
        }
        self.record(frame)
    }

    /// Records every stage; the result is left sampled-readable (fragment path) or in GENERAL
    /// after compute writes, the next pass's declaration deriving what it needs.
    pub fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.record_from(frame, None)
    }

    /// [`FilterChain::record`] for a chain made by [`FilterChain::over`]: `source` is the image
    /// it was made over.
    pub fn record_over(&mut self, frame: &mut Frame, source: &Image) -> Result<()> {
        self.record_from(frame, Some(source))
    }

    fn record_from(&mut self, frame: &mut Frame, external: Option<&Image>) -> Result<()> {
        if !self.uploaded {
            // Texture::from_texels ends with its own barrier to shader-readable.
            for img in self.input.iter().chain(&self.maps) {
                frame
                    .tracker()
                    .assume_image(img, Access::FragmentShaderRead);
            }
            self.uploaded = true;
        }
        let first = external.or(self.input.as_ref()).ok_or_else(|| {
            Error::Parameter("a filter chain over a frame's image records with record_over".into())
        })?;
        let d = frame.ctx.device();
        for k in 0..self.stages.len() {
            let stage = self.stages[k];
            let source = if k == 0 {
                first
            } else {
                &self.targets[(k - 1) % 2]
            };
            let target = &self.targets[k % 2];
            let sp = &self.pipelines[k];
            let name = &self.names[k];
            match (&self.render_pass, self.path) {
                (Some(rp), FilterPath::Fragment) => {
                    let mut pass = Pass::new(name).image(source, Access::FragmentShaderRead);
                    if stage.op == op::OLD_FILM {
                        pass = pass
                            .image(&self.maps[0], Access::FragmentShaderRead)
                            .image(&self.maps[1], Access::FragmentShaderRead);
                    }
                    frame.begin(pass.render_pass(rp, &[target]))?;
                    rp.begin(frame.cmd, &self.framebuffers[k % 2]);
                    sp.pipeline.bind(frame.cmd, &sp.sets.sets);
                    sp.pipeline.push(frame.cmd, &stage.push)?;
                    // SAFETY: inside the render pass; one full-screen triangle, no vertex buffer.
                    unsafe { d.cmd_draw(frame.cmd, 3, 1, 0, 0) };
                    rp.end(frame.cmd);
                    frame.end_pass();
                }
                _ => {
                    let mut pass = Pass::new(name)
                        .image(source, Access::ComputeShaderRead)
                        .image(target, Access::ComputeShaderWrite);
                    if stage.op == op::OLD_FILM {
                        pass = pass
                            .image(&self.maps[0], Access::ComputeShaderRead)
                            .image(&self.maps[1], Access::ComputeShaderRead);
                    }
                    frame.begin(pass)?;
                    sp.pipeline.bind(frame.cmd, &sp.sets.sets);
                    sp.pipeline.push(frame.cmd, &stage.push)?;
                    let groups = |n: u32| n.div_ceil(16);
                    // SAFETY: pipeline and sets bound; the images live as long as self.
                    unsafe {
                        d.cmd_dispatch(
                            frame.cmd,
                            groups(self.extent.width),
                            groups(self.extent.height),
                            1,
                        )
                    };
                    frame.end_pass();
                }
            }
        }
        Ok(())
    }

    /// Records the copy of the result into `readback` (a pass `readback`).
    pub fn record_readback(&self, frame: &mut Frame, readback: &Readback) -> Result<()> {
        let result = self.result();
        frame.begin(Pass::new("readback").image(result, Access::TransferRead))?;
        readback.record(frame.ctx, frame.cmd, result);
        frame.end_pass();
        if self.path == FilterPath::Fragment {
            // The stages' render pass starts from the sampled layout: the next run's first
            // write to this target must find it there.
            frame.sync(Pass::new("readback.done").image(result, Access::FragmentShaderRead))?;
        }
        Ok(())
    }

    /// A readback buffer for the result.
    pub fn readback(&self, ctx: &Context, name: &str) -> Result<Readback> {
        Readback::new(
            ctx,
            self.extent.width,
            self.extent.height,
            WORK_FORMAT,
            &format!("{name}.readback"),
        )
    }
}

/// The read-back result as a picture.
pub fn read_result(readback: &Readback) -> Result<FloatImage> {
    match readback.pixels()? {
        crate::vk::Pixels::Rgba32F(img) => FloatImage::from_rgba32f(img),
        _ => Err(Error::Unsupported(
            "the filter result was not read back as RGBA32F".into(),
        )),
    }
}

/// Most stages of one chain (a frame's passes: the stages, present or readback).
pub const MAX_STAGES: usize = 60;

/// A chain run outside the frame loop (`ashlar filter`, the benchmarks, the tests): each run
/// records the stages and the readback into one submission ([`crate::compute::KernelRunner`]).
pub struct FilterJob {
    pub chain: FilterChain,
    readback: Readback,
    filters: Vec<Filter>,
    time: f32,
}

impl FilterJob {
    pub fn new(
        ctx: &Context,
        name: &str,
        filters: &[Filter],
        src: &FloatImage,
        path: FilterPath,
        time: f32,
    ) -> Result<FilterJob> {
        let chain = FilterChain::new(ctx, name, filters, src, path, time)?;
        let readback = chain.readback(ctx, name)?;
        Ok(FilterJob {
            chain,
            readback,
            filters: filters.to_vec(),
            time,
        })
    }

    /// The result of the last run.
    pub fn result(&self) -> Result<FloatImage> {
        read_result(&self.readback)
    }
}

impl crate::kernel::Kernel for FilterJob {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        self.chain.record_at(frame, &self.filters, self.time)?;
        self.chain.record_readback(frame, &self.readback)
    }

    fn work(&self) -> crate::kernel::Work {
        let px = f64::from(self.chain.extent.width) * f64::from(self.chain.extent.height);
        // Each stage reads and writes an RGBA32F picture at least once.
        crate::kernel::Work {
            flops: 0.0,
            bytes: px * 32.0 * self.chain.stages.len() as f64,
        }
    }

    fn check(&mut self) -> Result<crate::kernel::Check> {
        Ok(crate::kernel::Check::exact("unchecked", 0, String::new()))
    }
}

/// Runs `filters` over `src` once on the GPU and returns the result and the pass timings.
pub fn run_chain(
    ctx: &Context,
    filters: &[Filter],
    src: &FloatImage,
    path: FilterPath,
    time: f32,
) -> Result<(FloatImage, Vec<crate::vk::PassTiming>)> {
    let mut job = FilterJob::new(ctx, "filter", filters, src, path, time)?;
    let mut runner = crate::compute::KernelRunner::new(ctx, "filter")?;
    let passes = runner.run(&mut job)?;
    Ok((job.result()?, passes))
}

/// Filters `img` on the GPU (`ashlar filter`): in one piece when it fits `max_tile` (the
/// device's largest image, or less), else in tiles, each cut with the chain's whole reach
/// (the sum of its filters' radii) as a halo inside the picture, so a tile's core is exactly
/// what the whole picture would give (at the picture's own edges the tile's clamp is the
/// picture's).
pub fn filter_picture(
    ctx: &Context,
    filters: &[Filter],
    img: &FloatImage,
    path: FilterPath,
    time: f32,
    max_tile: u32,
) -> Result<FloatImage> {
    let max_tile = max_tile.min(ctx.limits().max_image_dimension2_d);
    if img.width <= max_tile && img.height <= max_tile {
        return run_chain(ctx, filters, img, path, time).map(|(r, _)| r);
    }
    let mut halo = 0;
    for f in filters {
        halo += f.reach().ok_or_else(|| {
            Error::Unsupported(format!(
                "{} moves and marks the whole picture: a {}x{} picture is larger than one \
                 image ({max_tile}x{max_tile}) and {} cannot be tiled",
                f.name(),
                img.width,
                img.height,
                f.name()
            ))
        })?;
    }
    if max_tile <= 2 * halo {
        return Err(Error::Unsupported(format!(
            "the chain reaches {halo} pixels: tiles of {max_tile} leave no core"
        )));
    }
    let core = max_tile - 2 * halo;
    let mut out = FloatImage::new(img.width, img.height, [0.0; 4])?;
    for ty in (0..img.height).step_by(core as usize) {
        for tx in (0..img.width).step_by(core as usize) {
            let (cw, ch) = (core.min(img.width - tx), core.min(img.height - ty));
            let x0 = tx.saturating_sub(halo);
            let y0 = ty.saturating_sub(halo);
            let x1 = (tx + cw + halo).min(img.width);
            let y1 = (ty + ch + halo).min(img.height);
            let tile = img.crop(i64::from(x0), i64::from(y0), x1 - x0, y1 - y0)?;
            let (done, _) = run_chain(ctx, filters, &tile, path, time)?;
            let inner = done.crop(i64::from(tx - x0), i64::from(ty - y0), cw, ch)?;
            out.paste(&inner, tx, ty);
        }
    }
    Ok(out)
}
