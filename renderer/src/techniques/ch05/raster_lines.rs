//! `raster-lines` (5.2–5.4): the same points, lines (five octants/directions, a horizontal,
//!   a vertical and a 45° one), a circle and two triangles sharing an edge, on a virtual raster of
//!   `grid`×`grid` pixels. Left: what the GPU rasterizes; right: [`crate::raster::line8`]
//!   (Bresenham, 5.2), [`crate::raster::circle`] (midpoint circle, 5.3) and
//!   [`crate::raster::fill_triangle`] (edge functions with the top-left rule at pixel centres,
//!   5.4). A virtual pixel where the two differ is magenta where it is lit, dark magenta where
//!   it is not.
//!
//! The Vulkan code shows: point topology (`POINT_LIST`, `gl_PointSize` 1), line topology (`LINE_LIST`, `lineWidth` 1, Vulkan's default line
//! rasterization, not `VK_EXT_line_rasterization`'s Bresenham mode) next to `TRIANGLE_LIST`
//! from one vertex buffer; the circle is the GPU-native equivalent, a closed polyline through
//! points on it; two passes in one frame: "gpu-raster" renders into a small offscreen
//! `R8G8B8A8_UNORM` image, an explicit image barrier (`ColorAttachmentWrite` →
//! `FragmentShaderRead`) makes it a sampled image, and "compose" draws a full-screen triangle
//! (no vertex buffer) into the output attachment, reading that image and the CPU raster
//! (uploaded once at setup) with `texelFetch` through a NEAREST sampler. The picture does not
//! depend on time.
use crate::error::{Error, Result};
use crate::raster::{circle, fill_triangle, line8, Pixel, PixelRect, SamplePoint};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::texture::Texture;
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    Access, Attachment, Buffer, Framebuffer, GraphicsPipelineDesc, Image, ImageDesc, Pass,
    Pipeline, RenderPass, RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::Vec2;

/// The grid size the scene coordinates are given for; other sizes scale them.
pub const SCENE_GRID: i32 = 32;

/// Format of the GPU's virtual raster (and of the CPU texture, so texels compare exactly).
const RASTER_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// Segments of the GPU's circle polyline.
const CIRCLE_SEGMENTS: usize = 64;

/// One primitive of the scene, in virtual-pixel coordinates of a [`SCENE_GRID`] raster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Line(Pixel, Pixel),
    /// Centre and radius.
    Circle(Pixel, i32),
    Triangle([Pixel; 3]),
    /// Single pixels: points on the GPU (`POINT_LIST`, size 1), plotted pixels on the CPU.
    Points([Pixel; 5]),
}

/// A named primitive and its colour (RGBA8; alpha 255 marks a lit pixel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    pub name: &'static str,
    pub shape: Shape,
    pub color: [u8; 4],
}

/// The scene at grid 32, drawn in this order on both sides; no two primitives share a pixel.
pub const SCENE: [Primitive; 9] = [
    Primitive {
        name: "shallow line (+x, +y)",
        shape: Shape::Line((1, 1), (14, 5)),
        color: [255, 255, 255, 255],
    },
    Primitive {
        name: "steep line (-x, -y)",
        shape: Shape::Line((8, 13), (4, 6)),
        color: [255, 224, 0, 255],
    },
    Primitive {
        name: "horizontal line",
        shape: Shape::Line((16, 2), (30, 2)),
        color: [0, 224, 255, 255],
    },
    Primitive {
        name: "vertical line",
        shape: Shape::Line((17, 5), (17, 13)),
        color: [160, 160, 255, 255],
    },
    Primitive {
        name: "45-degree line (+x, -y)",
        shape: Shape::Line((20, 13), (28, 5)),
        color: [255, 144, 0, 255],
    },
    Primitive {
        name: "circle",
        shape: Shape::Circle((22, 22), 7),
        color: [128, 255, 128, 255],
    },
    Primitive {
        name: "triangle with a top edge",
        shape: Shape::Triangle([(2, 17), (13, 17), (4, 29)]),
        color: [255, 64, 64, 255],
    },
    Primitive {
        name: "triangle sharing its left edge",
        shape: Shape::Triangle([(13, 17), (12, 29), (4, 29)]),
        color: [64, 128, 255, 255],
    },
    Primitive {
        name: "points",
        shape: Shape::Points([(30, 5), (30, 7), (30, 9), (30, 11), (31, 13)]),
        color: [255, 96, 96, 255],
    },
];

/// A scene coordinate scaled from [`SCENE_GRID`] to `grid`, rounded, kept inside the raster.
fn scale(v: i32, grid: i32) -> i32 {
    ((2 * v * grid + SCENE_GRID).div_euclid(2 * SCENE_GRID)).clamp(0, (grid - 1).max(0))
}

fn scale_pixel(p: Pixel, grid: i32) -> Pixel {
    (scale(p.0, grid), scale(p.1, grid))
}

/// The shape scaled to `grid` (a radius scales without clamping).
pub fn scaled(shape: Shape, grid: i32) -> Shape {
    match shape {
        Shape::Line(a, b) => Shape::Line(scale_pixel(a, grid), scale_pixel(b, grid)),
        Shape::Circle(c, r) => Shape::Circle(
            scale_pixel(c, grid),
            (2 * r * grid + SCENE_GRID).div_euclid(2 * SCENE_GRID),
        ),
        Shape::Triangle(t) => Shape::Triangle(t.map(|p| scale_pixel(p, grid))),
        Shape::Points(ps) => Shape::Points(ps.map(|p| scale_pixel(p, grid))),
    }
}

/// The pixel centres of a triangle's vertices.
fn centres(t: [Pixel; 3]) -> [Vec2; 3] {
    t.map(|(x, y)| Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
}

/// The CPU raster of [`SCENE`] at `grid`: unlit pixels are (0, 0, 0, 0).
pub fn cpu_raster(grid: u32) -> image::RgbaImage {
    let mut img = image::RgbaImage::new(grid, grid);
    let g = i32::try_from(grid).unwrap_or(i32::MAX);
    let bounds = PixelRect::of_size(grid, grid);
    for p in &SCENE {
        let mut put = |x: i32, y: i32| {
            if bounds.contains(x, y) {
                img.put_pixel(x as u32, y as u32, image::Rgba(p.color));
            }
        };
        match scaled(p.shape, g) {
            Shape::Line(a, b) => line8(a, b).into_iter().for_each(|(x, y)| put(x, y)),
            Shape::Circle(c, r) => circle(c, r).into_iter().for_each(|(x, y)| put(x, y)),
            Shape::Triangle(t) => {
                fill_triangle(centres(t), SamplePoint::PixelCenter, Some(bounds), put);
            }
            Shape::Points(ps) => ps.iter().for_each(|&(x, y)| put(x, y)),
        }
    }
    img
}

/// One GPU vertex: NDC position and colour.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct RasterVertex {
    position: [f32; 2],
    color: [f32; 4],
}

/// The GPU vertices of [`SCENE`] at `grid`: the line list (lines and circle segments), the
/// triangle list and the point list, each vertex at a pixel centre `(x + ½, y + ½)` except the
/// circle's, which lie on the circle through the centre pixel's centre.
fn gpu_vertices(grid: u32) -> [Vec<RasterVertex>; 3] {
    let g = i32::try_from(grid).unwrap_or(i32::MAX);
    let gf = grid as f32;
    let (mut lines, mut triangles, mut points) = (Vec::new(), Vec::new(), Vec::new());
    for p in &SCENE {
        let color = p.color.map(|c| c as f32 / 255.0);
        let v = |x: f32, y: f32| RasterVertex {
            position: [x / gf * 2.0 - 1.0, y / gf * 2.0 - 1.0],
            color,
        };
        let at = |(x, y): Pixel| v(x as f32 + 0.5, y as f32 + 0.5);
        match scaled(p.shape, g) {
            Shape::Line(a, b) => lines.extend([at(a), at(b)]),
            Shape::Circle((cx, cy), r) => {
                let (cx, cy, r) = (cx as f32 + 0.5, cy as f32 + 0.5, r as f32);
                let point = |i: usize| {
                    let t = i as f32 / CIRCLE_SEGMENTS as f32 * std::f32::consts::TAU;
                    v(cx + r * t.cos(), cy + r * t.sin())
                };
                for i in 0..CIRCLE_SEGMENTS {
                    lines.extend([point(i), point(i + 1)]);
                }
            }
            Shape::Triangle(t) => triangles.extend(t.map(at)),
            Shape::Points(ps) => points.extend(ps.map(at)),
        }
    }
    [lines, triangles, points]
}

struct RasterLines {
    raster_pass: RenderPass,
    raster_fb: Framebuffer,
    raster_image: Image,
    line_pipeline: Pipeline,
    triangle_pipeline: Pipeline,
    point_pipeline: Pipeline,
    vertices: Buffer,
    line_vertices: u32,
    triangle_vertices: u32,
    point_vertices: u32,
    compose_pass: RenderPass,
    compose_fbs: Vec<Framebuffer>,
    compose: Pipeline,
    sets: DescriptorSets,
    extent: [f32; 4],
    _cpu: Texture,
    _sampler: Sampler,
}

fn create_raster_lines(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "raster-lines";
    let ctx = setup.ctx;
    let grid = u32::try_from(setup.params.int("grid"))
        .ok()
        .filter(|g| (8..=64).contains(g))
        .ok_or_else(|| Error::Parameter(format!("{name}: grid must be 8..=64")))?;
    let grid_extent = vk::Extent2D {
        width: grid,
        height: grid,
    };

    // Pass 1: the GPU's raster, cleared to transparent black. The previous frame's compose
    // read it last; this frame's barrier moves it to FragmentShaderRead after the pass.
    let raster_image = Image::new(
        ctx,
        ImageDesc::new_2d(
            grid,
            grid,
            RASTER_FORMAT,
            vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        ),
        &format!("{name}.gpu-raster"),
    )?;
    let raster_attachment = Attachment::color("gpu-raster", RASTER_FORMAT, [0.0; 4])
        .before(Access::FragmentShaderRead)
        .after(Access::ColorAttachmentWrite);
    let raster_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(&format!("{name}.gpu-raster"), vec![raster_attachment]),
    )?;
    let raster_fb = raster_pass.framebuffer(
        &[raster_image.view()],
        grid_extent,
        &format!("{name}.gpu-raster.fb"),
    )?;
    let layout = VertexLayout {
        stride: std::mem::size_of::<RasterVertex>() as u32,
        attributes: vec![
            (0, vk::Format::R32G32_SFLOAT, 0),
            (1, vk::Format::R32G32B32A32_SFLOAT, 8),
        ],
    };
    let shaders = ["ch05/raster.vert", "ch05/raster.frag"];
    let line_pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.lines"), &shaders)
            .vertex(layout.clone())
            .topology(vk::PrimitiveTopology::LINE_LIST),
        raster_pass.raw,
        0,
    )?;
    let triangle_pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.triangles"), &shaders)
            .vertex(layout.clone())
            .topology(vk::PrimitiveTopology::TRIANGLE_LIST),
        raster_pass.raw,
        0,
    )?;
    let point_pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(&format!("{name}.points"), &shaders)
            .vertex(layout)
            .topology(vk::PrimitiveTopology::POINT_LIST),
        raster_pass.raw,
        0,
    )?;
    let [lines, triangles, points] = gpu_vertices(grid);
    let count = |v: &[RasterVertex]| {
        u32::try_from(v.len()).map_err(|_| Error::Parameter(format!("{name}: too many vertices")))
    };
    let (line_vertices, triangle_vertices, point_vertices) =
        (count(&lines)?, count(&triangles)?, count(&points)?);
    let all: Vec<RasterVertex> = lines.into_iter().chain(triangles).chain(points).collect();
    let vertices = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(&all),
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &format!("{name}.vertices"),
    )?;

    // The CPU raster, uploaded once (left in FragmentShaderRead; only mip 0 is read).
    let cpu = Texture::from_rgba8(ctx, &cpu_raster(grid), false, &format!("{name}.cpu-raster"))?;
    let sampler = Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(vk::Filter::NEAREST)
            .address(vk::SamplerAddressMode::CLAMP_TO_EDGE),
        &format!("{name}.sampler"),
    )?;

    // Pass 2: compose both rasters into the output.
    let compose_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            &format!("{name}.compose"),
            vec![setup.output_attachment([0.0, 0.0, 0.0, 1.0])],
        ),
    )?;
    let compose_fbs = setup
        .outputs
        .iter()
        .enumerate()
        .map(|(i, o)| {
            compose_pass.framebuffer(&[o.view()], setup.extent, &format!("{name}.compose.fb{i}"))
        })
        .collect::<Result<Vec<_>>>()?;
    let compose = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(
            &format!("{name}.compose"),
            &["common/fullscreen.vert", "ch05/compose.frag"],
        ),
        compose_pass.raw,
        0,
    )?;
    let sets = compose
        .layout
        .allocate_sets(0, 1, &format!("{name}.compose.set0"))?;
    let ds = sets.first()?;
    for (binding, view) in [(0, raster_image.view()), (1, cpu.image.view())] {
        compose.layout.write_image(
            ds,
            0,
            binding,
            view,
            Some(&sampler),
            vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        )?;
    }
    Ok(Box::new(RasterLines {
        raster_pass,
        raster_fb,
        raster_image,
        line_pipeline,
        triangle_pipeline,
        point_pipeline,
        vertices,
        line_vertices,
        triangle_vertices,
        point_vertices,
        compose_pass,
        compose_fbs,
        compose,
        sets,
        extent: [
            setup.extent.width as f32,
            setup.extent.height as f32,
            0.0,
            0.0,
        ],
        _cpu: cpu,
        _sampler: sampler,
    }))
}

impl Technique for RasterLines {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.compose_fbs.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "raster-lines: no framebuffer for slot {}",
                frame.slot
            ))
        })?;
        let d = frame.ctx.device();

        // The tracker checks the attachment's before state (the previous frame's compose read
        // it) against what it knows, and derives the barrier into compose below.
        frame
            .begin(Pass::new("gpu-raster").render_pass(&self.raster_pass, &[&self.raster_image]))?;
        self.raster_pass.begin(frame.cmd, &self.raster_fb);
        // SAFETY: inside the render pass; the buffer lives as long as self.
        unsafe { d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]) };
        self.line_pipeline.bind(frame.cmd, &[]);
        // SAFETY: as above; the vertex counts match the buffer's contents.
        unsafe { d.cmd_draw(frame.cmd, self.line_vertices, 1, 0, 0) };
        self.triangle_pipeline.bind(frame.cmd, &[]);
        // SAFETY: as above.
        unsafe { d.cmd_draw(frame.cmd, self.triangle_vertices, 1, self.line_vertices, 0) };
        self.point_pipeline.bind(frame.cmd, &[]);
        let first = self.line_vertices + self.triangle_vertices;
        // SAFETY: as above.
        unsafe { d.cmd_draw(frame.cmd, self.point_vertices, 1, first, 0) };
        self.raster_pass.end(frame.cmd);
        frame.end_pass();

        // The offscreen target becomes a sampled image: the tracker derives that barrier
        // (ColorAttachmentWrite -> FragmentShaderRead, COLOR_ATTACHMENT_OPTIMAL ->
        // SHADER_READ_ONLY_OPTIMAL) from this declaration.
        let output = frame.output;
        frame.begin(
            Pass::new("compose")
                .image(&self.raster_image, Access::FragmentShaderRead)
                .render_pass(&self.compose_pass, &[output]),
        )?;
        self.compose_pass.begin(frame.cmd, fb);
        self.compose.bind(frame.cmd, &self.sets.sets);
        self.compose.push(frame.cmd, &self.extent)?;
        // SAFETY: inside the render pass; three vertices from gl_VertexIndex.
        unsafe { d.cmd_draw(frame.cmd, 3, 1, 0, 0) };
        self.compose_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "raster-lines",
    section: "5.2-5.4",
    description: "GPU rasterization of points, lines, a circle and two triangles (left) next to Bresenham, the midpoint circle and top-left fill on the CPU (right); differences in magenta",
    params: &[ParamSpec {
        name: "grid",
        kind: ParamKind::Int { min: 8, max: 64 },
        default: "32",
        help: "size of the virtual raster in pixels (the scene is given for 32 and scaled)",
    }],
    msaa: Msaa::No("it compares the GPU's single-sample rasterization rules with the CPU's, pixel by pixel"),
    features: &[],
    create: create_raster_lines,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_primitives_do_not_overlap_at_grid_32() {
        let mut owner = vec![None; (SCENE_GRID * SCENE_GRID) as usize];
        for (i, p) in SCENE.iter().enumerate() {
            let mut pixels = Vec::new();
            match p.shape {
                Shape::Line(a, b) => pixels = line8(a, b),
                Shape::Circle(c, r) => pixels = circle(c, r),
                Shape::Triangle(t) => {
                    fill_triangle(centres(t), SamplePoint::PixelCenter, None, |x, y| {
                        pixels.push((x, y))
                    });
                }
                Shape::Points(ps) => pixels = ps.to_vec(),
            }
            for (x, y) in pixels {
                assert!((0..SCENE_GRID).contains(&x) && (0..SCENE_GRID).contains(&y));
                let o = &mut owner[(y * SCENE_GRID + x) as usize];
                assert!(o.is_none() || *o == Some(i), "{} overlaps", p.name);
                *o = Some(i);
            }
        }
    }

    #[test]
    fn scaling_keeps_grid_32_and_stays_inside() {
        for p in &SCENE {
            assert_eq!(scaled(p.shape, SCENE_GRID), p.shape);
        }
        for g in [8, 13, 64] {
            let img = cpu_raster(g as u32);
            assert_eq!(img.dimensions(), (g as u32, g as u32));
            assert!(img.pixels().any(|p| p.0[3] == 255));
        }
    }
}
