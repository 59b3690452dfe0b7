//! `draw-calls` (9.2: commands are queued to the server and executed in issue order): the cost
//! of issuing draws. N small boxes (`draws`, default 10000) in a grid, each with its own place
//! and colour, given to the GPU four ways (`mode`):
//!
//! - `push-constants`: per draw, `vkCmdPushConstants` (32 bytes) then `vkCmdDrawIndexed`;
//! - `dynamic-offsets`: one UNIFORM_BUFFER_DYNAMIC descriptor; per draw,
//!   `vkCmdBindDescriptorSets` with the object's offset (a multiple of
//!   `minUniformBufferOffsetAlignment`) then `vkCmdDrawIndexed`;
//! - `instanced`: one `vkCmdDrawIndexed` of N instances, each reading its object from a storage
//!   buffer by `gl_InstanceIndex`;
//! - `indirect`: one `vkCmdDrawIndexedIndirect` over a buffer of N commands (`firstInstance` =
//!   the object; needs drawIndirectFirstInstance; in chunks of `maxDrawIndirectCount`, or one
//!   call a command where the device lacks multiDrawIndirect).
//!
//! Every mode draws the same picture (tests check it pixel for pixel, and the pipeline
//! statistics against 12 N triangles). `ashlar bench draw-calls` reports the CPU recording
//! time per draw; the same scene written against wgpu is `benches/wgpu-draw-calls`.
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{depth_attachment, depth_image, ColorTarget};
use crate::vk::{
    Buffer, Feature, Framebuffer, GraphicsPipelineDesc, Image, Pass, Pipeline, RenderPass,
    RenderPassDesc, VertexLayout,
};
use ash::vk;
use glam::Vec3;

/// Most objects.
pub const MAX_DRAWS: i64 = 100_000;

/// How each draw gets its object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    PushConstants,
    DynamicOffsets,
    Instanced,
    Indirect,
}

impl Mode {
    pub const NAMES: [&'static str; 4] =
        ["push-constants", "dynamic-offsets", "instanced", "indirect"];

    pub fn parse(s: &str) -> Result<Mode> {
        Ok(match s {
            "push-constants" => Mode::PushConstants,
            "dynamic-offsets" => Mode::DynamicOffsets,
            "instanced" => Mode::Instanced,
            "indirect" => Mode::Indirect,
            _ => {
                return Err(Error::Parameter(format!(
                    "draw-calls: unknown mode '{s}'; valid: {}",
                    Mode::NAMES.join(", ")
                )))
            }
        })
    }

    /// The vertex shader's SOURCE specialization constant.
    fn source(self) -> u32 {
        match self {
            Mode::PushConstants => 0,
            Mode::DynamicOffsets => 1,
            Mode::Instanced | Mode::Indirect => 2,
        }
    }
}

/// One object as the shaders read it (push constant, std140 uniform, std430 storage alike).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Object {
    /// Centre (x right, y up, -1..1 across the view) and the unit box's scale in x and y.
    pub place: [f32; 4],
    pub color: [f32; 4],
}

/// The grid of `n` objects on a `width`×`height` target: columns and rows chosen so the cells
/// are square in pixels, filled row by row from the top left; each box (a tilted unit cube,
/// ±0.866 across after the tilt) fills 80 % of its cell. Colours walk the hue circle.
pub fn layout(n: u32, width: u32, height: u32) -> Vec<Object> {
    let n = n.max(1);
    let aspect = width.max(1) as f64 / height.max(1) as f64;
    let cols = ((n as f64 * aspect).sqrt().ceil() as u32).clamp(1, n);
    let rows = n.div_ceil(cols);
    let (cw, ch) = (2.0 / cols as f32, 2.0 / rows as f32);
    // The cell's side in pixels, the smaller of the two.
    let side = (width as f32 / cols as f32).min(height as f32 / rows as f32);
    let (sx, sy) = (
        0.8 * side / 1.732 * 2.0 / width.max(1) as f32,
        0.8 * side / 1.732 * 2.0 / height.max(1) as f32,
    );
    (0..n)
        .map(|i| {
            let (c, r) = (i % cols, i / cols);
            let rgb = crate::color::hsv_degrees_to_rgb(i as f32 * 137.508, 0.65, 0.95);
            Object {
                place: [
                    -1.0 + (c as f32 + 0.5) * cw,
                    1.0 - (r as f32 + 0.5) * ch,
                    sx,
                    sy,
                ],
                color: [rgb.x, rgb.y, rgb.z, 1.0],
            }
        })
        .collect()
}

/// The draw calls one frame records in `mode` for `n` objects: the number of `vkCmdDraw*`.
pub fn calls_per_frame(mode: Mode, n: u32, multi_draw: bool, max_indirect: u32) -> u32 {
    match mode {
        Mode::PushConstants | Mode::DynamicOffsets => n,
        Mode::Instanced => 1,
        Mode::Indirect if multi_draw => n.div_ceil(max_indirect.max(1)),
        Mode::Indirect => n,
    }
}

struct DrawCalls {
    mode: Mode,
    objects: Vec<Object>,
    render_pass: RenderPass,
    framebuffers: Vec<Framebuffer>,
    color: ColorTarget,
    depth: Image,
    depth_output: bool,
    pipeline: Pipeline,
    sets: crate::vk::pipeline::DescriptorSets,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    /// Dynamic-offset stride (bytes).
    stride: u32,
    _uniforms: Buffer,
    _storage: Buffer,
    indirect: Option<Buffer>,
    multi_draw: bool,
    max_indirect: u32,
}

fn create_draw_calls(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "draw-calls";
    let ctx = setup.ctx;
    let p = setup.params;
    let mode = Mode::parse(p.text("mode"))?;
    let n = u32::try_from(p.int("draws").clamp(1, MAX_DRAWS)).unwrap_or(1);
    let features = ctx.features();
    if mode == Mode::Indirect && !features.has(Feature::DrawIndirectFirstInstance) {
        return Err(Error::Unsupported(
            "draw-calls mode=indirect: the device lacks drawIndirectFirstInstance".into(),
        ));
    }
    let objects = layout(n, setup.extent.width, setup.extent.height);
    let color = ColorTarget::new(setup, name)?;
    let clear = [0.08, 0.08, 0.1, 1.0];
    let render_pass = RenderPass::new(
        ctx,
        RenderPassDesc::single(
            name,
            color.attachments(setup, clear, Some(depth_attachment(setup))),
        ),
    )?;
    let depth = depth_image(setup, name)?;
    let framebuffers = color.framebuffers(setup, &render_pass, Some(&depth), name)?;
    let shade = u32::from(p.text("shade") == "id");
    let pipeline = Pipeline::graphics(
        ctx,
        &GraphicsPipelineDesc::new(name, &["ch09/draw-calls.vert", "ch09/draw-calls.frag"])
            .samples(setup.samples)
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .depth()
            .specialize(0, mode.source())
            .specialize(1, shade)
            .dynamic_uniform(0, 0),
        render_pass.raw,
        0,
    )?;
    let cube = Mesh::cube(Vec3::splat(-0.5), Vec3::ONE);
    let (vertices, indices, index_count) =
        crate::techniques::kit::index_buffers(ctx, cube.vertex_bytes(), &cube.indices, name)?;
    let object_size = std::mem::size_of::<Object>() as u64;
    // Dynamic offsets must be multiples of minUniformBufferOffsetAlignment (a power of two).
    let align = ctx.limits().min_uniform_buffer_offset_alignment.max(1);
    let stride = object_size.div_ceil(align) * align;
    let stride32 = u32::try_from(stride)
        .map_err(|_| Error::Unsupported(format!("{name}: uniform alignment {align}")))?;
    // Only the mode's own buffer holds the objects; the others are one object, so that every
    // descriptor the layout declares is valid.
    let count = |m: Mode| if m == mode { u64::from(n) } else { 1 };
    let mut uniform_bytes = vec![0u8; (stride * count(Mode::DynamicOffsets)) as usize];
    for (i, o) in objects
        .iter()
        .take(count(Mode::DynamicOffsets) as usize)
        .enumerate()
    {
        let at = i * stride as usize;
        uniform_bytes[at..at + object_size as usize].copy_from_slice(bytemuck::bytes_of(o));
    }
    let uniforms = Buffer::with_data(
        ctx,
        &uniform_bytes,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        &format!("{name}.objects.uniform"),
    )?;
    let storage_objects = if matches!(mode, Mode::Instanced | Mode::Indirect) {
        &objects[..]
    } else {
        &objects[..1]
    };
    let storage = Buffer::with_data(
        ctx,
        bytemuck::cast_slice(storage_objects),
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &format!("{name}.objects.storage"),
    )?;
    let sets = pipeline
        .layout
        .allocate_sets(0, 1, &format!("{name}.set0"))?;
    let ds = sets.first()?;
    pipeline
        .layout
        .write_buffer_range(ds, 0, 0, &uniforms, 0, object_size)?;
    pipeline.layout.write_buffer(ds, 0, 1, &storage)?;
    let indirect = if mode == Mode::Indirect {
        let commands: Vec<vk::DrawIndexedIndirectCommand> = (0..n)
            .map(|i| vk::DrawIndexedIndirectCommand {
                index_count,
                instance_count: 1,
                first_index: 0,
                vertex_offset: 0,
                first_instance: i,
            })
            .collect();
        // SAFETY: DrawIndexedIndirectCommand is five u32/i32 fields, no padding.
        let bytes = unsafe {
            std::slice::from_raw_parts(
                commands.as_ptr().cast::<u8>(),
                std::mem::size_of_val(commands.as_slice()),
            )
        };
        Some(Buffer::with_data(
            ctx,
            bytes,
            vk::BufferUsageFlags::INDIRECT_BUFFER,
            &format!("{name}.commands"),
        )?)
    } else {
        None
    };
    Ok(Box::new(DrawCalls {
        mode,
        objects,
        render_pass,
        framebuffers,
        color,
        depth,
        depth_output: setup.depth_output,
        pipeline,
        sets,
        vertices,
        indices,
        index_count,
        stride: stride32,
        _uniforms: uniforms,
        _storage: storage,
        indirect,
        multi_draw: features.has(Feature::MultiDrawIndirect),
        max_indirect: ctx.limits().max_draw_indirect_count,
    }))
}

impl Technique for DrawCalls {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        let cmd = frame.cmd;
        let fb = self.framebuffers.get(frame.slot).ok_or_else(|| {
            Error::Parameter(format!(
                "draw-calls: no framebuffer for slot {}",
                frame.slot
            ))
        })?;
        let output = frame.output;
        let images = self.color.images(output, Some(&self.depth));
        frame.begin(Pass::new("draws").render_pass(&self.render_pass, &images))?;
        self.render_pass.begin(cmd, fb);
        let set = self.sets.first()?;
        let layout = self.pipeline.layout.raw;
        let n = self.objects.len() as u32;
        // SAFETY: inside the render pass; every buffer and set lives as long as self, and the
        // offsets and ranges were sized for the objects at creation.
        unsafe {
            d.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.pipeline.raw);
            d.cmd_bind_vertex_buffers(cmd, 0, &[self.vertices.raw()], &[0]);
            d.cmd_bind_index_buffer(cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
            if self.mode != Mode::PushConstants {
                // The shader declares the push-constant block for every mode (the mode is a
                // specialization constant), and Vulkan wants it set before any draw.
                d.cmd_push_constants(
                    cmd,
                    layout,
                    vk::ShaderStageFlags::VERTEX,
                    0,
                    bytemuck::bytes_of(&self.objects[0]),
                );
            }
            match self.mode {
                Mode::PushConstants => {
                    d.cmd_bind_descriptor_sets(
                        cmd,
                        vk::PipelineBindPoint::GRAPHICS,
                        layout,
                        0,
                        &[set],
                        &[0],
                    );
                    for o in &self.objects {
                        d.cmd_push_constants(
                            cmd,
                            layout,
                            vk::ShaderStageFlags::VERTEX,
                            0,
                            bytemuck::bytes_of(o),
                        );
                        d.cmd_draw_indexed(cmd, self.index_count, 1, 0, 0, 0);
                    }
                }
                Mode::DynamicOffsets => {
                    for i in 0..n {
                        d.cmd_bind_descriptor_sets(
                            cmd,
                            vk::PipelineBindPoint::GRAPHICS,
                            layout,
                            0,
                            &[set],
                            &[i * self.stride],
                        );
                        d.cmd_draw_indexed(cmd, self.index_count, 1, 0, 0, 0);
                    }
                }
                Mode::Instanced => {
                    d.cmd_bind_descriptor_sets(
                        cmd,
                        vk::PipelineBindPoint::GRAPHICS,
                        layout,
                        0,
                        &[set],
                        &[0],
                    );
                    d.cmd_draw_indexed(cmd, self.index_count, n, 0, 0, 0);
                }
                Mode::Indirect => {
                    d.cmd_bind_descriptor_sets(
                        cmd,
                        vk::PipelineBindPoint::GRAPHICS,
                        layout,
                        0,
                        &[set],
                        &[0],
                    );
                    let buf = self.indirect.as_ref().map(Buffer::raw).unwrap_or_default();
                    let size = std::mem::size_of::<vk::DrawIndexedIndirectCommand>() as u32;
                    let chunk = if self.multi_draw {
                        self.max_indirect.max(1)
                    } else {
                        1
                    };
                    let mut first = 0;
                    while first < n {
                        let count = chunk.min(n - first);
                        d.cmd_draw_indexed_indirect(
                            cmd,
                            buf,
                            u64::from(first) * u64::from(size),
                            count,
                            size,
                        );
                        first += count;
                    }
                }
            }
        }
        self.render_pass.end(cmd);
        frame.end_pass();
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.depth_output.then_some(&self.depth)
    }

    fn draws_per_frame(&self) -> Option<u64> {
        Some(self.objects.len() as u64)
    }

    fn results(&self) -> Option<serde_json::Value> {
        let n = self.objects.len() as u32;
        Some(serde_json::json!({
            "mode": Mode::NAMES[self.mode as usize],
            "draws": n,
            "draw_calls_per_frame": calls_per_frame(self.mode, n, self.multi_draw, self.max_indirect),
            "triangles": u64::from(n) * u64::from(self.index_count / 3),
        }))
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "draw-calls",
    section: "9.2",
    description: "draw-call overhead: N boxes, each with its own state, by push constants, dynamic uniform offsets, instancing or one indirect draw",
    params: &[
        ParamSpec {
            name: "draws",
            kind: ParamKind::Int {
                min: 1,
                max: MAX_DRAWS,
            },
            default: "10000",
            help: "objects, one box each",
        },
        ParamSpec {
            name: "mode",
            kind: ParamKind::Choice(&Mode::NAMES),
            default: "push-constants",
            help: "how each draw gets its object's state",
        },
        ParamSpec {
            name: "shade",
            kind: ParamKind::Choice(&["lit", "id"]),
            default: "lit",
            help: "lit boxes, or each box in its flat colour (which identifies it)",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create: create_draw_calls,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_holds_every_object_inside_the_view_without_overlap() {
        for (n, w, h) in [
            (1, 64, 64),
            (7, 256, 128),
            (100, 256, 256),
            (10000, 1920, 1080),
        ] {
            let objs = layout(n, w, h);
            assert_eq!(objs.len(), n as usize);
            for o in &objs {
                let [x, y, sx, sy] = o.place;
                // The tilted unit box reaches 0.866 of its scale from its centre.
                let (hx, hy) = (0.866 * sx, 0.866 * sy);
                assert!(x - hx >= -1.0 && x + hx <= 1.0 && y - hy >= -1.0 && y + hy <= 1.0);
            }
            // Neighbours in a row are a cell apart, more than a box.
            if n > 1 {
                let (a, b) = (objs[0].place, objs[1].place);
                assert!((b[0] - a[0]) > 2.0 * 0.866 * a[2], "{n}: {a:?} {b:?}");
            }
        }
    }

    #[test]
    fn calls_per_frame_by_mode() {
        assert_eq!(
            calls_per_frame(Mode::PushConstants, 10000, true, 1 << 30),
            10000
        );
        assert_eq!(
            calls_per_frame(Mode::DynamicOffsets, 10000, true, 1 << 30),
            10000
        );
        assert_eq!(calls_per_frame(Mode::Instanced, 10000, true, 1 << 30), 1);
        assert_eq!(calls_per_frame(Mode::Indirect, 10000, true, 1 << 30), 1);
        assert_eq!(calls_per_frame(Mode::Indirect, 10000, true, 4096), 3);
        assert_eq!(
            calls_per_frame(Mode::Indirect, 10000, false, 1 << 30),
            10000
        );
        assert!(Mode::parse("immediate").is_err());
        for m in Mode::NAMES {
            assert_eq!(Mode::NAMES[Mode::parse(m).unwrap() as usize], m);
        }
    }
}
