//! `uniform-blocks` (14.5): one uniform buffer shared by two pipelines. The book's `Lighting`
//! block (std140: diffColor, specColor, specPower) is declared by a per-pixel program (left
//! half: Blinn–Phong in the fragment shader) and a per-vertex one (right half: the same model
//! in the vertex shader, Gouraud-interpolated). The buffer is filled as the book's `setupUbo`
//! does, at the member offsets read back from the compiled program (here from the SPIR-V's
//! `Offset` decorations, [`crate::vk::block_layout`], in place of `glGetActiveUniformsiv`);
//! creation fails if the two programs disagree on them. Each pipeline gets its own descriptor
//! set (their set layouts differ in stage bits) pointing at the same buffer; the two draws set
//! the dynamic viewport to their half.
use crate::error::{Error, Result};
use crate::scene::Camera;
use crate::technique::{Frame, Msaa, ParamKind, ParamSpec, Setup, Technique, TechniqueInfo};
use crate::techniques::kit::{book_knot, model_at, Transform};
use crate::vk::block_layout::{block_layout, Block};
use crate::vk::pipeline::DescriptorSets;
use crate::vk::{
    shader, Buffer, BufferDesc, GraphicsPipelineDesc, Image, MemoryLocation, Pipeline, VertexLayout,
};
use ash::vk;

/// The programs' files: (vertex, fragment) of the per-pixel and per-vertex pipelines; the
/// second file of each declares the block.
pub const UNIFORM_BLOCK_PROGRAMS: [[&str; 2]; 2] = [
    ["common/mesh.vert", "ch14/ubo-pixel.frag"],
    ["ch14/ubo-vertex.vert", "ch14/ubo-vertex.frag"],
];

/// The file of each program whose stage reads the block.
pub const UNIFORM_BLOCK_READERS: [&str; 2] = ["ch14/ubo-pixel.frag", "ch14/ubo-vertex.vert"];

struct UniformBlocks {
    pass: super::DepthPass,
    pipelines: [Pipeline; 2],
    sets: [DescriptorSets; 2],
    _lighting: Buffer,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    extent: vk::Extent2D,
    layout: Block,
}

fn create(setup: &Setup) -> Result<Box<dyn Technique>> {
    let name = "uniform-blocks";
    let ctx = setup.ctx;
    let pass = super::DepthPass::new(setup, name, [0.1, 0.1, 0.1, 1.0])?;
    let pipelines = [0, 1].map(|i| {
        Pipeline::graphics(
            ctx,
            &GraphicsPipelineDesc::new(
                &format!("{name}.{}", ["per-pixel", "per-vertex"][i]),
                &UNIFORM_BLOCK_PROGRAMS[i],
            )
            .vertex(VertexLayout::mesh())
            .cull(vk::CullModeFlags::BACK)
            .samples(setup.samples)
            .depth(),
            pass.render_pass.raw,
            0,
        )
    });
    let [a, b] = pipelines;
    let pipelines = [a?, b?];
    // The offsets each program's compiled code uses; std140 makes them one layout.
    let layouts = UNIFORM_BLOCK_READERS
        .iter()
        .map(|f| block_layout(&shader::load(ctx, f)?, 0, 0))
        .collect::<Result<Vec<_>>>()?;
    if layouts[0] != layouts[1] {
        return Err(Error::Pipeline(format!(
            "{name}: the programs lay the Lighting block out differently: {:?} vs {:?}",
            layouts[0], layouts[1]
        )));
    }
    let layout = layouts[0].clone();
    let p = setup.params;
    let diff = [p.f32("r"), p.f32("g"), p.f32("b"), 1.0f32];
    let spec = [0.8f32, 0.8, 0.8, 1.0];
    let power = p.f32("spec-power");
    let size = layout
        .members
        .iter()
        .map(|m| m.offset + crate::vk::block_layout::std140_align_size(&m.ty).1)
        .max()
        .unwrap_or(0);
    // Zero-filled, then each member written at its reflected offset (the book's setupUbo).
    let lighting = Buffer::new(
        ctx,
        BufferDesc::new(
            u64::from(size.max(16)),
            vk::BufferUsageFlags::UNIFORM_BUFFER,
        )
        .location(MemoryLocation::CpuToGpu),
        &format!("{name}.lighting"),
    )?;
    lighting.write(0, &vec![0u8; size.max(16) as usize])?;
    lighting.write(
        u64::from(layout.offset_of("diffColor")?),
        bytemuck::cast_slice(&diff),
    )?;
    lighting.write(
        u64::from(layout.offset_of("specColor")?),
        bytemuck::cast_slice(&spec),
    )?;
    lighting.write(
        u64::from(layout.offset_of("specPower")?),
        bytemuck::bytes_of(&power),
    )?;
    let sets = [0, 1].map(|i| {
        let s = pipelines[i]
            .layout
            .allocate_sets(0, 1, &format!("{name}.set{i}"))?;
        pipelines[i]
            .layout
            .write_buffer(s.first()?, 0, 0, &lighting)?;
        Ok::<_, Error>(s)
    });
    let [s0, s1] = sets;
    let mesh = book_knot();
    let (vertices, indices, index_count) = super::mesh_buffers(ctx, &mesh, name)?;
    Ok(Box::new(UniformBlocks {
        pass,
        pipelines,
        sets: [s0?, s1?],
        _lighting: lighting,
        vertices,
        indices,
        index_count,
        extent: setup.extent,
        layout,
    }))
}

impl Technique for UniformBlocks {
    fn record(&mut self, frame: &mut Frame) -> Result<()> {
        let d = frame.ctx.device();
        self.pass.begin(frame, "draw")?;
        let half = (self.extent.width / 2).max(1);
        // The knot's camera of 9.9 moved back (eye (9,9,9)): each half is half as wide.
        let camera = Camera::book(9.0, 1.0, 40.0);
        let mv = frame.view(&camera) * model_at(frame.time);
        let aspect = half as f32 / self.extent.height as f32;
        let transform = Transform {
            mvp: camera.projection_vulkan(aspect) * mv,
            mv,
        };
        for (i, pipeline) in self.pipelines.iter().enumerate() {
            let x = i as u32 * half;
            let width = if i == 0 {
                half
            } else {
                self.extent.width - half
            };
            let viewport = vk::Viewport {
                x: x as f32,
                y: 0.0,
                width: width as f32,
                height: self.extent.height as f32,
                min_depth: 0.0,
                max_depth: 1.0,
            };
            let scissor = vk::Rect2D {
                offset: vk::Offset2D { x: x as i32, y: 0 },
                extent: vk::Extent2D {
                    width,
                    height: self.extent.height,
                },
            };
            pipeline.bind(frame.cmd, &self.sets[i].sets);
            pipeline.push(frame.cmd, &transform)?;
            // SAFETY: inside the render pass; viewport and scissor are dynamic states of both
            // pipelines; the buffers live as long as self.
            unsafe {
                d.cmd_set_viewport(frame.cmd, 0, &[viewport]);
                d.cmd_set_scissor(frame.cmd, 0, &[scissor]);
                d.cmd_bind_vertex_buffers(frame.cmd, 0, &[self.vertices.raw()], &[0]);
                d.cmd_bind_index_buffer(frame.cmd, self.indices.raw(), 0, vk::IndexType::UINT32);
                d.cmd_draw_indexed(frame.cmd, self.index_count, 1, 0, 0, 0);
            }
        }
        self.pass.end(frame);
        Ok(())
    }

    fn depth(&self) -> Option<&Image> {
        self.pass.depth()
    }

    fn report(&self) -> Option<String> {
        let members: Vec<String> = self
            .layout
            .members
            .iter()
            .map(|m| format!("{} {} at {}", m.ty.glsl(), m.name, m.offset))
            .collect();
        Some(format!(
            "uniform block {} (std140), one buffer for both programs: {}\nleft: per-pixel (fragment shader reads the block); right: per-vertex (vertex shader reads it)",
            self.layout.name,
            members.join(", ")
        ))
    }
}

const fn unit(name: &'static str, default: &'static str, help: &'static str) -> ParamSpec {
    ParamSpec {
        name,
        kind: ParamKind::Float { min: 0.0, max: 1.0 },
        default,
        help,
    }
}

pub(crate) const INFO: TechniqueInfo = TechniqueInfo {
    name: "uniform-blocks",
    section: "14.5",
    description: "the book's Lighting block (std140) in one buffer shared by a per-pixel and a per-vertex program, side by side; offsets reflected from SPIR-V",
    params: &[
        unit("r", "0.2", "red of diffColor"),
        unit("g", "0.55", "green of diffColor"),
        unit("b", "0.9", "blue of diffColor"),
        ParamSpec {
            name: "spec-power",
            kind: ParamKind::Float {
                min: 1.0,
                max: 512.0,
            },
            default: "30",
            help: "specPower, the Blinn-Phong exponent",
        },
    ],
    msaa: Msaa::Yes,
    features: &[],
    create,
};
