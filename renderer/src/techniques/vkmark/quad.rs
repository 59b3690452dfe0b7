//! vkmark's 2D scenes: `effect2d` (a convolution of the background over the whole window),
//! `desktop` (the background and four alpha-blended windows bouncing around) and `clear`
//! (`vkCmdClearColorImage` of a hue-cycling colour, no render pass).
use super::data;
use crate::error::{Error, Result};
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::texture::Texture;
use crate::vk::{
    Access, Blend, Buffer, Framebuffer, GraphicsPipelineDesc, Pass, Pipeline, RenderPass,
    RenderPassDesc, Sampler, SamplerDesc, VertexLayout,
};
use ash::vk;
use glam::Vec2;

/// vkmark's quad: clip-space position and texture coordinates, 6 vertices.
const QUAD: [f32; 24] = [
    -1.0, -1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, //
    -1.0, -1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, -1.0, 1.0, 0.0,
];

/// Push constants of vkmark/quad.vert and effect2d.frag.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct QuadPush {
    place: [f32; 4],
    step: [f32; 2],
}

/// One draw of the quad: its pipeline, its descriptor set (texture) and where it is.
struct QuadDraw {
    pipeline: usize,
    set: usize,
}

struct QuadScene {
    name: &'static str,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    pipelines: Vec<Pipeline>,
    sets: Vec<crate::vk::pipeline::DescriptorSets>,
    draws: Vec<QuadDraw>,
    vertices: Buffer,
    step: [f32; 2],
    /// Where each draw is at a time (centre, half size), in clip space.
    places: fn(f32, Vec2) -> Vec<[f32; 4]>,
    aspect: f32,
    _textures: Vec<(Texture, Sampler)>,
}

impl QuadScene {
    #[allow(clippy::too_many_arguments)]
    fn new(
        setup: &Setup,
        name: &'static str,
        pipelines: Vec<GraphicsPipelineDesc>,
        textures: Vec<(Texture, Sampler)>,
        draws: Vec<QuadDraw>,
        places: fn(f32, Vec2) -> Vec<[f32; 4]>,
    ) -> Result<QuadScene> {
        let ctx = setup.ctx;
        // The quad covers every pixel: vkmark does not clear (DONT_CARE).
        let output = setup
            .output_attachment([0.0; 4])
            .load(vk::AttachmentLoadOp::DONT_CARE);
        let render_pass = RenderPass::new(ctx, RenderPassDesc::single(name, vec![output]))?;
        let framebuffers = setup
            .outputs
            .iter()
            .enumerate()
            .map(|(i, o)| {
                render_pass.framebuffer(&[o.view()], setup.extent, &format!("{name}.fb{i}"))
            })
            .collect::<Result<Vec<_>>>()?;
        let pipelines = pipelines
            .iter()
            .map(|d| Pipeline::graphics(ctx, d, render_pass.raw, 0))
            .collect::<Result<Vec<_>>>()?;
        let mut sets = Vec::new();
        for (i, (t, s)) in textures.iter().enumerate() {
            let p = &pipelines[0];
            let ds = p.layout.allocate_sets(0, 1, &format!("{name}.set{i}"))?;
            p.layout.write_image(
                ds.first()?,
                0,
                1,
                t.image.view(),
                Some(s),
                vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            )?;
            sets.push(ds);
        }
        let vertices = Buffer::with_data(
            ctx,
            bytemuck::cast_slice(&QUAD),
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &format!("{name}.quad"),
        )?;
        Ok(QuadScene {
            name,
            render_pass,
            framebuffers,
            pipelines,
            sets,
            draws,
            vertices,
            step: [
                1.0 / setup.extent.width as f32,
                1.0 / setup.extent.height as f32,
            ],
            places,
            aspect: setup.aspect(),
            _textures: textures,
        })
    }
}

impl Technique for QuadScene {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "{}: no framebuffer for slot {}",
                self.name, frame.slot
            ))
        })?;
        let output = frame.output;
        frame.begin(Pass::new("draw").render_pass(&self.render_pass, &[output]))?;
        self.render_pass.begin(frame.cmd, fb);
        let places = (self.places)(frame.time, window_size(self.aspect));
        // SAFETY: inside the render pass; the quad buffer lives as long as self.
        unsafe {
            frame
                .ctx
                .device()
                .cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
        }
        for (draw, place) in self.draws.iter().zip(places) {
            let p = &self.pipelines[draw.pipeline];
            p.bind(frame.cmd, &[self.sets[draw.set].first()?]);
            p.push(
                frame.cmd,
                &QuadPush {
                    place,
                    step: self.step,
                },
            )?;
            // SAFETY: as above.
            unsafe { frame.ctx.device().cmd_draw(frame.cmd, 6, 1, 0, 0) };
        }
        self.render_pass.end(frame.cmd);
        frame.end_pass();
        Ok(())
    }
}

/// vkmark's window half size for `windows-size` 0.35: square windows of 0.35 min(W, H) pixels.
fn window_size(aspect: f32) -> Vec2 {
    let f = 0.35;
    Vec2::new(
        f * if aspect > 1.0 { 1.0 / aspect } else { 1.0 },
        f * if aspect < 1.0 { aspect } else { 1.0 },
    )
}

fn full_screen(_t: f32, _size: Vec2) -> Vec<[f32; 4]> {
    vec![[0.0, 0.0, 1.0, 1.0]]
}

/// The background, then the 4 windows where vkmark's update rule has moved them by `t`: from
/// the centre at speed (cos, sin)(0.1 + i pi/6) 2/3 per second, a step a frame (1/60 s here),
/// bouncing off the edges (a bouncing step does not move).
pub fn desktop_places(t: f32, size: Vec2) -> Vec<[f32; 4]> {
    let mut out = vec![[0.0, 0.0, 1.0, 1.0]];
    let steps = (t.max(0.0) * 60.0).round() as u32;
    let dt = 1.0 / 60.0;
    for i in 0..4 {
        let a = 0.1 + i as f32 * std::f32::consts::PI / 6.0;
        let mut speed = Vec2::new(a.cos(), a.sin()) * (2.0 / 3.0);
        let mut pos = Vec2::ZERO;
        for _ in 0..steps {
            let new = pos + speed * dt;
            let mut moved = true;
            if new.x - size.x < -1.0 || new.x + size.x > 1.0 {
                speed.x = -speed.x;
                moved = false;
            }
            if new.y - size.y < -1.0 || new.y + size.y > 1.0 {
                speed.y = -speed.y;
                moved = false;
            }
            if moved {
                pos = new;
            }
        }
        out.push([pos.x, pos.y, size.x, size.y]);
    }
    out
}

fn nearest_or_linear(ctx: &crate::vk::Context, filter: vk::Filter, name: &str) -> Result<Sampler> {
    Sampler::new(
        ctx,
        SamplerDesc::default()
            .filter(filter)
            .mipmap(vk::SamplerMipmapMode::NEAREST)
            .max_lod(0.25),
        name,
    )
}

fn quad_layout() -> VertexLayout {
    VertexLayout {
        stride: 16,
        attributes: vec![
            (0, vk::Format::R32G32_SFLOAT, 0),
            (1, vk::Format::R32G32_SFLOAT, 8),
        ],
    }
}

fn create_effect2d(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "vkmark-effect2d";
    let kernel = match setup.params.text("kernel") {
        "none" => 0,
        "edge" => 1,
        _ => 2,
    };
    let texture = data::texture_or(
        setup,
        "texture",
        data::desktop_background,
        "vkmark.background",
    )?;
    let sampler = nearest_or_linear(setup.ctx, vk::Filter::NEAREST, "vkmark-effect2d.sampler")?;
    let desc = GraphicsPipelineDesc::new(name, &["vkmark/quad.vert", "vkmark/effect2d.frag"])
        .vertex(quad_layout())
        .cull(vk::CullModeFlags::BACK)
        .specialize(0, kernel);
    Ok(Box::new(QuadScene::new(
        setup,
        name,
        vec![desc],
        vec![(texture, sampler)],
        vec![QuadDraw {
            pipeline: 0,
            set: 0,
        }],
        full_screen,
    )?))
}

fn create_desktop(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "vkmark-desktop";
    let ctx = setup.ctx;
    let background = data::texture_or(
        setup,
        "texture",
        data::desktop_background,
        "vkmark.background",
    )?;
    let window = data::texture_or(setup, "window", data::desktop_window, "vkmark.window")?;
    let shaders = ["vkmark/quad.vert", "vkmark/desktop.frag"];
    let opaque = GraphicsPipelineDesc::new(&format!("{name}.opaque"), &shaders)
        .vertex(quad_layout())
        .cull(vk::CullModeFlags::BACK);
    let blended = GraphicsPipelineDesc::new(&format!("{name}.blend"), &shaders)
        .vertex(quad_layout())
        .cull(vk::CullModeFlags::BACK)
        .blend(vec![Blend::Alpha]);
    let mut draws = vec![QuadDraw {
        pipeline: 0,
        set: 0,
    }];
    draws.extend((0..4).map(|_| QuadDraw {
        pipeline: 1,
        set: 1,
    }));
    Ok(Box::new(QuadScene::new(
        setup,
        name,
        vec![opaque, blended],
        vec![
            (
                background,
                nearest_or_linear(ctx, vk::Filter::LINEAR, "vkmark-desktop.bg")?,
            ),
            (
                window,
                nearest_or_linear(ctx, vk::Filter::LINEAR, "vkmark-desktop.window")?,
            ),
        ],
        draws,
        desktop_places,
    )?))
}

/// vkmark's clear colour at `t` seconds: the hue circle once every 5 s, full saturation and
/// value, starting at red.
pub fn clear_color(t: f32) -> [f32; 4] {
    let h = 6.0 * (t.max(0.0) % 5.0) / 5.0;
    let x = 1.0 - ((h % 2.0) - 1.0).abs();
    let (r, g, b) = match h as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        3 => (0.0, x, 1.0),
        4 => (x, 0.0, 1.0),
        _ => (1.0, 0.0, x),
    };
    [r, g, b, 1.0]
}

struct ClearScene {
    output_state: Access,
}

impl Technique for ClearScene {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let output = frame.output;
        frame.begin(Pass::new("clear").image(output, Access::TransferWrite))?;
        let range = vk::ImageSubresourceRange {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            base_mip_level: 0,
            level_count: 1,
            base_array_layer: 0,
            layer_count: 1,
        };
        let color = vk::ClearColorValue {
            float32: clear_color(frame.time),
        };
        // SAFETY: the tracker put the output in TRANSFER_DST_OPTIMAL; it has TRANSFER_DST usage.
        unsafe {
            frame.ctx.device().cmd_clear_color_image(
                frame.cmd,
                output.raw(),
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &color,
                &[range],
            );
        }
        frame.end_pass();
        // Hand the output over in the state the frame loop reads it in (no GPU work).
        frame.begin(Pass::new("handover").image(output, self.output_state))?;
        frame.end_pass();
        Ok(())
    }
}

fn create_clear(setup: &Setup) -> Result<Box<dyn Technique>> {
    Ok(Box::new(ClearScene {
        output_state: setup.output_state,
    }))
}

const BACKGROUND: ParamSpec = ParamSpec {
    name: "texture",
    kind: ParamKind::Path,
    default: "",
    help: "background image used instead of the 800x600 stand-in (vkmark's desktop-background-800x600.png)",
};

pub(crate) const EFFECT2D: TechniqueInfo = TechniqueInfo {
    name: "vkmark-effect2d",
    section: "vkmark",
    description: "vkmark's effect2d scene: a 3x3 edge or 5x3 blur convolution of an 800x600 background over the window",
    params: &[
        ParamSpec {
            name: "kernel",
            kind: ParamKind::Choice(&["edge", "blur", "none"]),
            default: "edge",
            help: "vkmark's kernel option",
        },
        BACKGROUND,
    ],
    msaa: Msaa::No("vkmark's 2D scenes draw single-sampled"),
    features: &[],
    create: create_effect2d,
};

pub(crate) const DESKTOP: TechniqueInfo = TechniqueInfo {
    name: "vkmark-desktop",
    section: "vkmark",
    description:
        "vkmark's desktop scene: a background and 4 alpha-blended windows bouncing off the edges",
    params: &[
        BACKGROUND,
        ParamSpec {
            name: "window",
            kind: ParamKind::Path,
            default: "",
            help: "window image used instead of the 512x512 stand-in (vkmark's desktop-window.png)",
        },
    ],
    msaa: Msaa::No("vkmark's 2D scenes draw single-sampled"),
    features: &[],
    create: create_desktop,
};

pub(crate) const CLEAR: TechniqueInfo = TechniqueInfo {
    name: "vkmark-clear",
    section: "vkmark",
    description:
        "vkmark's clear scene: vkCmdClearColorImage of the output, the hue cycling every 5 s",
    params: &[],
    msaa: Msaa::No("a transfer clear, no rasterization"),
    features: &[],
    create: create_clear,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clear_colour_cycles_the_hue_every_five_seconds() {
        assert_eq!(clear_color(0.0), [1.0, 0.0, 0.0, 1.0]);
        let g = clear_color(5.0 / 3.0);
        assert!((g[0]).abs() < 1e-5 && (g[1] - 1.0).abs() < 1e-6, "{g:?}");
        assert_eq!(clear_color(5.0), clear_color(0.0));
    }

    #[test]
    fn windows_stay_inside_and_start_in_the_centre() {
        let size = window_size(800.0 / 600.0);
        assert!((size.x - 0.2625).abs() < 1e-6 && (size.y - 0.35).abs() < 1e-6);
        assert_eq!(desktop_places(0.0, size)[1], [0.0, 0.0, size.x, size.y]);
        for t in [0.5, 3.0, 10.0, 33.3] {
            let p = desktop_places(t, size);
            assert_eq!(p.len(), 5);
            for w in &p[1..] {
                assert!(
                    w[0].abs() + size.x <= 1.0 + 1e-5 && w[1].abs() + size.y <= 1.0 + 1e-5,
                    "{t}: {w:?}"
                );
            }
        }
        // Window 0 moves right at 0.663336 per second before its first bounce.
        let x = desktop_places(0.5, size)[1][0];
        assert!((x - 0.5 * 0.663336).abs() < 1e-3, "{x}");
    }
}
