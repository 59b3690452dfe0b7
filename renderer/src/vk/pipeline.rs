//! Pipeline layouts (from reflection), descriptor sets, and graphics/compute pipeline builders.
//! Pipelines go through the context's `VkPipelineCache`, which persists on disk: on lavapipe
//! every pipeline is an LLVM compile.
use super::context::{Context, Deferred};
use super::reflect::{self, Interface};
use super::shader::{self, Module, Spirv};
use crate::error::{Error, Result, VkCall};
use ash::vk;

/// A pipeline layout built from the shaders' reflected interface.
pub struct PipelineLayout {
    ctx: Context,
    pub raw: vk::PipelineLayout,
    pub set_layouts: Vec<vk::DescriptorSetLayout>,
    pub interface: Interface,
}

impl PipelineLayout {
    pub fn from_interface(ctx: &Context, interface: Interface, name: &str) -> Result<Self> {
        let mut layout = PipelineLayout {
            ctx: ctx.clone(),
            raw: vk::PipelineLayout::null(),
            set_layouts: Vec::new(),
            interface,
        };
        let max_set = layout.interface.sets.keys().next_back().copied();
        if let Some(max_set) = max_set {
            for set in 0..=max_set {
                let bindings: Vec<vk::DescriptorSetLayoutBinding> = layout
                    .interface
                    .sets
                    .get(&set)
                    .map(|b| {
                        b.iter()
                            .map(|b| {
                                vk::DescriptorSetLayoutBinding::default()
                                    .binding(b.binding)
                                    .descriptor_type(b.ty)
                                    .descriptor_count(b.count)
                                    .stage_flags(b.stages)
                            })
                            .collect()
                    })
                    .unwrap_or_default();
                let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
                // SAFETY: valid create info; created layouts are freed by Drop on error.
                let sl = unsafe { ctx.device().create_descriptor_set_layout(&info, None) }
                    .call("vkCreateDescriptorSetLayout")?;
                ctx.set_name(sl, &format!("{name}.set{set}"));
                layout.set_layouts.push(sl);
            }
        }
        let ranges: Vec<vk::PushConstantRange> =
            layout.interface.push_constants.into_iter().collect();
        let info = vk::PipelineLayoutCreateInfo::default()
            .set_layouts(&layout.set_layouts)
            .push_constant_ranges(&ranges);
        layout.raw = unsafe { ctx.device().create_pipeline_layout(&info, None) }
            .call("vkCreatePipelineLayout")?;
        ctx.set_name(layout.raw, &format!("{name}.layout"));
        Ok(layout)
    }

    /// Allocates `count` descriptor sets of layout `set` from a pool sized for exactly them.
    pub fn allocate_sets(&self, set: u32, count: u32, name: &str) -> Result<DescriptorSets> {
        let bindings = self.interface.sets.get(&set).ok_or_else(|| {
            Error::Pipeline(format!(
                "{name}: the shaders declare no descriptor set {set}"
            ))
        })?;
        let mut sizes: Vec<vk::DescriptorPoolSize> = Vec::new();
        for b in bindings {
            match sizes.iter_mut().find(|s| s.ty == b.ty) {
                Some(s) => s.descriptor_count += b.count * count,
                None => sizes.push(vk::DescriptorPoolSize {
                    ty: b.ty,
                    descriptor_count: b.count * count,
                }),
            }
        }
        let ctx = &self.ctx;
        let info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(count)
            .pool_sizes(&sizes);
        // SAFETY: valid create info.
        let pool = unsafe { ctx.device().create_descriptor_pool(&info, None) }
            .call("vkCreateDescriptorPool")?;
        ctx.set_name(pool, &format!("{name}.pool"));
        let mut sets = DescriptorSets {
            ctx: ctx.clone(),
            pool,
            sets: Vec::new(),
        };
        let layouts = vec![self.set_layouts[set as usize]; count as usize];
        let ainfo = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(pool)
            .set_layouts(&layouts);
        let raw = unsafe { ctx.device().allocate_descriptor_sets(&ainfo) }
            .call("vkAllocateDescriptorSets")?;
        for (i, s) in raw.iter().enumerate() {
            ctx.set_name(*s, &format!("{name}[{i}]"));
        }
        sets.sets = raw;
        Ok(sets)
    }

    /// Binding info for `set`/`binding`, for writes that check against the shader's declaration.
    fn binding(&self, set: u32, binding: u32) -> Option<&reflect::BindingInfo> {
        self.interface
            .sets
            .get(&set)?
            .iter()
            .find(|b| b.binding == binding)
    }

    /// Writes a uniform/storage buffer to a descriptor set, typed by the reflected declaration.
    pub fn write_buffer(
        &self,
        ds: vk::DescriptorSet,
        set: u32,
        binding: u32,
        buffer: &super::buffer::Buffer,
    ) -> Result<()> {
        let b = self
            .binding(set, binding)
            .ok_or_else(|| Error::Pipeline(format!("no binding {binding} in set {set}")))?;
        let info = [vk::DescriptorBufferInfo::default()
            .buffer(buffer.raw())
            .offset(0)
            .range(vk::WHOLE_SIZE)];
        let write = [vk::WriteDescriptorSet::default()
            .dst_set(ds)
            .dst_binding(binding)
            .descriptor_type(b.ty)
            .buffer_info(&info)];
        // SAFETY: set and buffer are alive.
        unsafe { self.ctx.device().update_descriptor_sets(&write, &[]) };
        Ok(())
    }

    /// Writes `range` bytes of `buffer` from `offset` (a dynamic uniform buffer's window).
    pub fn write_buffer_range(
        &self,
        ds: vk::DescriptorSet,
        set: u32,
        binding: u32,
        buffer: &super::buffer::Buffer,
        offset: u64,
        range: u64,
    ) -> Result<()> {
        let b = self
            .binding(set, binding)
            .ok_or_else(|| Error::Pipeline(format!("no binding {binding} in set {set}")))?;
        let info = [vk::DescriptorBufferInfo::default()
            .buffer(buffer.raw())
            .offset(offset)
            .range(range)];
        let write = [vk::WriteDescriptorSet::default()
            .dst_set(ds)
            .dst_binding(binding)
            .descriptor_type(b.ty)
            .buffer_info(&info)];
        // SAFETY: set and buffer are alive.
        unsafe { self.ctx.device().update_descriptor_sets(&write, &[]) };
        Ok(())
    }

    /// Writes a sampled image (combined with `sampler`) or input attachment.
    pub fn write_image(
        &self,
        ds: vk::DescriptorSet,
        set: u32,
        binding: u32,
        view: vk::ImageView,
        sampler: Option<&super::image::Sampler>,
        layout: vk::ImageLayout,
    ) -> Result<()> {
        let b = self
            .binding(set, binding)
            .ok_or_else(|| Error::Pipeline(format!("no binding {binding} in set {set}")))?;
        let info = [vk::DescriptorImageInfo::default()
            .image_view(view)
            .image_layout(layout)
            .sampler(sampler.map(|s| s.raw()).unwrap_or_default())];
        let write = [vk::WriteDescriptorSet::default()
            .dst_set(ds)
            .dst_binding(binding)
            .descriptor_type(b.ty)
            .image_info(&info)];
        // SAFETY: set, view and sampler are alive.
        unsafe { self.ctx.device().update_descriptor_sets(&write, &[]) };
        Ok(())
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        if self.raw != vk::PipelineLayout::null() {
            self.ctx.defer(Deferred::PipelineLayout(self.raw));
        }
        for l in self.set_layouts.drain(..) {
            self.ctx.defer(Deferred::SetLayout(l));
        }
    }
}

/// Descriptor sets and the pool they came from.
pub struct DescriptorSets {
    ctx: Context,
    pool: vk::DescriptorPool,
    pub sets: Vec<vk::DescriptorSet>,
}

impl DescriptorSets {
    /// The first set (most techniques allocate exactly one).
    pub fn first(&self) -> Result<vk::DescriptorSet> {
        self.sets
            .first()
            .copied()
            .ok_or_else(|| Error::Pipeline("no descriptor set allocated".into()))
    }
}

impl Drop for DescriptorSets {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::DescriptorPool(self.pool));
    }
}

/// Vertex input: one interleaved binding (binding 0, per vertex; a pipeline may add a
/// per-instance one with [`GraphicsPipelineDesc::instanced`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct VertexLayout {
    pub stride: u32,
    /// (location, format, offset)
    pub attributes: Vec<(u32, vk::Format, u32)>,
}

impl VertexLayout {
    /// The book's vertex (9.9): position, texcoord, normal, tangent, binormal at locations 0..4.
    pub fn mesh() -> Self {
        let fmt = |n: u32| match n {
            2 => vk::Format::R32G32_SFLOAT,
            3 => vk::Format::R32G32B32_SFLOAT,
            _ => vk::Format::R32G32B32A32_SFLOAT,
        };
        VertexLayout {
            stride: crate::mesh::Vertex::STRIDE,
            attributes: crate::mesh::Vertex::ATTRIBUTES
                .iter()
                .map(|&(loc, off, n)| (loc, fmt(n), off))
                .collect(),
        }
    }
}

/// Blending of one color attachment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Blend {
    #[default]
    Opaque,
    /// src·α + dst·(1−α)
    Alpha,
    Additive,
    /// No color writes (a stencil-only pass).
    NoColor,
}

/// Everything a graphics pipeline is made of, as plain data.
#[derive(Clone, Debug)]
pub struct GraphicsPipelineDesc {
    pub name: String,
    /// Shader files under `shaders-glsl/`, one per stage.
    pub shaders: Vec<String>,
    pub vertex: VertexLayout,
    pub topology: vk::PrimitiveTopology,
    pub polygon_mode: vk::PolygonMode,
    pub cull_mode: vk::CullModeFlags,
    pub front_face: vk::FrontFace,
    pub line_width: f32,
    pub depth_test: bool,
    pub depth_write: bool,
    pub depth_compare: vk::CompareOp,
    pub blend: Vec<Blend>,
    pub patch_control_points: u32,
    /// (constant factor, slope factor) of the rasterizer's depth bias; None disables it.
    pub depth_bias: Option<(f32, f32)>,
    /// Discard primitives before rasterization (vertex work only, e.g. capturing its results).
    pub rasterizer_discard: bool,
    /// Stencil test and ops for (front, back) faces; None disables the stencil test.
    pub stencil: Option<(vk::StencilOpState, vk::StencilOpState)>,
    /// Per-instance attributes: binding 1, advanced once per instance
    /// (VK_VERTEX_INPUT_RATE_INSTANCE). Its locations must differ from the per-vertex ones.
    pub instance: Option<VertexLayout>,
    /// Rasterization samples; must equal the sample count of the subpass's attachments.
    pub samples: vk::SampleCountFlags,
    /// Alpha to coverage: the fragment's alpha decides how many samples it covers (MSAA).
    pub alpha_to_coverage: bool,
    /// Specialization constants `(constant_id, value)`, given to every stage (an id a stage
    /// does not declare has no effect there).
    pub specialization: Vec<(u32, u32)>,
    /// `(set, binding)` of uniform buffers the layout declares DYNAMIC: SPIR-V cannot say
    /// so, the offset is given when the set is bound.
    pub dynamic_uniforms: Vec<(u32, u32)>,
    /// Non-interleaved vertices: each attribute of `vertex` in its own binding (its index in
    /// `vertex.attributes`), tightly packed (stride = the attribute's size, offset 0).
    pub planar: bool,
}

impl GraphicsPipelineDesc {
    pub fn new(name: &str, shaders: &[&str]) -> Self {
        Self {
            name: name.to_string(),
            shaders: shaders.iter().map(|s| s.to_string()).collect(),
            vertex: VertexLayout::default(),
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            polygon_mode: vk::PolygonMode::FILL,
            cull_mode: vk::CullModeFlags::NONE,
            front_face: vk::FrontFace::COUNTER_CLOCKWISE,
            line_width: 1.0,
            depth_test: false,
            depth_write: false,
            depth_compare: vk::CompareOp::LESS,
            blend: vec![Blend::Opaque],
            patch_control_points: 0,
            depth_bias: None,
            rasterizer_discard: false,
            stencil: None,
            instance: None,
            samples: vk::SampleCountFlags::TYPE_1,
            alpha_to_coverage: false,
            specialization: Vec::new(),
            dynamic_uniforms: Vec::new(),
            planar: false,
        }
    }
    /// Non-interleaved vertex data: attribute i of the layout comes from binding i, one
    /// tightly packed array an attribute (bind one buffer offset per attribute).
    pub fn planar(mut self) -> Self {
        self.planar = true;
        self
    }
    /// Declares the uniform buffer at `set`/`binding` UNIFORM_BUFFER_DYNAMIC: one descriptor,
    /// a window of [`PipelineLayout::write_buffer_range`]'s size, moved by the dynamic offset
    /// given to `vkCmdBindDescriptorSets`.
    pub fn dynamic_uniform(mut self, set: u32, binding: u32) -> Self {
        self.dynamic_uniforms.push((set, binding));
        self
    }
    /// Sets specialization constant `constant_id` (`layout(constant_id = N) const int/uint/bool`)
    /// to `value`. A choice fixed for the pipeline's life belongs here, not in a uniform: the
    /// driver compiles only the branch taken, and a uniform that steers control flow can make
    /// a driver recompile per draw (lavapipe's uniform inlining; see
    /// tests/tests/driver_inline_uniforms.rs).
    pub fn specialize(mut self, constant_id: u32, value: u32) -> Self {
        self.specialization.retain(|&(id, _)| id != constant_id);
        self.specialization.push((constant_id, value));
        self
    }
    /// Adds a per-instance vertex binding (binding 1, input rate INSTANCE): bind its buffer
    /// with `cmd_bind_vertex_buffers(cmd, 1, ..)` and draw with `instance_count` > 1. Only the
    /// attributes the vertex shader reads are enabled, as for binding 0.
    pub fn instanced(mut self, per_instance: VertexLayout) -> Self {
        self.instance = Some(per_instance);
        self
    }
    /// Rasterizes with `n` samples per pixel (MSAA); the subpass's attachments must have `n`
    /// samples too.
    pub fn samples(mut self, n: u32) -> Self {
        self.samples = vk::SampleCountFlags::from_raw(n);
        self
    }
    /// Turns alpha to coverage on (meaningful with [`GraphicsPipelineDesc::samples`] > 1).
    pub fn alpha_to_coverage(mut self) -> Self {
        self.alpha_to_coverage = true;
        self
    }
    /// Enables the stencil test with these (front, back) states.
    pub fn stencil(mut self, front: vk::StencilOpState, back: vk::StencilOpState) -> Self {
        self.stencil = Some((front, back));
        self
    }
    pub fn vertex(mut self, v: VertexLayout) -> Self {
        self.vertex = v;
        self
    }
    pub fn topology(mut self, t: vk::PrimitiveTopology) -> Self {
        self.topology = t;
        self
    }
    pub fn cull(mut self, c: vk::CullModeFlags) -> Self {
        self.cull_mode = c;
        self
    }
    pub fn polygon_mode(mut self, m: vk::PolygonMode) -> Self {
        self.polygon_mode = m;
        self
    }
    /// Depth test with LESS and depth writes (the book's z-buffer rule).
    pub fn depth(mut self) -> Self {
        self.depth_test = true;
        self.depth_write = true;
        self
    }
    /// Depth test with `op` but no depth writes (overlays drawn over a depth-tested scene).
    pub fn depth_test_only(mut self, op: vk::CompareOp) -> Self {
        self.depth_test = true;
        self.depth_write = false;
        self.depth_compare = op;
        self
    }
    /// Pushes the primitives' depth back by `constant` units plus `slope` times their slope.
    pub fn depth_bias(mut self, constant: f32, slope: f32) -> Self {
        self.depth_bias = Some((constant, slope));
        self
    }
    pub fn rasterizer_discard(mut self) -> Self {
        self.rasterizer_discard = true;
        self
    }
    pub fn blend(mut self, b: Vec<Blend>) -> Self {
        self.blend = b;
        self
    }
    pub fn patches(mut self, control_points: u32) -> Self {
        self.topology = vk::PrimitiveTopology::PATCH_LIST;
        self.patch_control_points = control_points;
        self
    }
}

/// The vertex bindings and attributes of `desc`: binding 0 per vertex (when its stride is not
/// 0), binding 1 per instance (when [`GraphicsPipelineDesc::instanced`]); only the attributes
/// at locations in `consumed` (what the vertex shader reads).
pub fn vertex_input(
    desc: &GraphicsPipelineDesc,
    consumed: &[u32],
) -> Result<(
    Vec<vk::VertexInputBindingDescription>,
    Vec<vk::VertexInputAttributeDescription>,
)> {
    let mut bindings = Vec::new();
    let mut attrs: Vec<vk::VertexInputAttributeDescription> = Vec::new();
    if desc.planar {
        if desc.instance.is_some() {
            return Err(Error::Pipeline(format!(
                "{}: planar vertices with per-instance attributes are not supported",
                desc.name
            )));
        }
        for (binding, &(location, format, _)) in (0u32..).zip(&desc.vertex.attributes) {
            let stride = format_bytes(format).ok_or_else(|| {
                Error::Pipeline(format!("{}: planar attribute format {format:?}", desc.name))
            })?;
            bindings.push(vk::VertexInputBindingDescription {
                binding,
                stride,
                input_rate: vk::VertexInputRate::VERTEX,
            });
            if consumed.contains(&location) {
                attrs.push(vk::VertexInputAttributeDescription {
                    location,
                    binding,
                    format,
                    offset: 0,
                });
            }
        }
        return Ok((bindings, attrs));
    }
    let layouts = [
        (0, vk::VertexInputRate::VERTEX, Some(&desc.vertex)),
        (1, vk::VertexInputRate::INSTANCE, desc.instance.as_ref()),
    ];
    for (binding, input_rate, layout) in layouts {
        let Some(layout) = layout.filter(|l| l.stride > 0) else {
            continue;
        };
        bindings.push(vk::VertexInputBindingDescription {
            binding,
            stride: layout.stride,
            input_rate,
        });
        for &(location, format, offset) in &layout.attributes {
            if attrs.iter().any(|a| a.location == location) {
                return Err(Error::Pipeline(format!(
                    "{}: vertex attribute location {location} is declared twice (per-vertex \
                     and per-instance locations must differ)",
                    desc.name
                )));
            }
            if consumed.contains(&location) {
                attrs.push(vk::VertexInputAttributeDescription {
                    location,
                    binding,
                    format,
                    offset,
                });
            }
        }
    }
    Ok((bindings, attrs))
}

/// Bytes of one vertex attribute of `format` (the 32-bit float formats vertices use).
fn format_bytes(format: vk::Format) -> Option<u32> {
    Some(match format {
        vk::Format::R32_SFLOAT => 4,
        vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32G32B32_SFLOAT => 12,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        _ => return None,
    })
}

/// A pipeline with the layout reflected from its shaders.
pub struct Pipeline {
    ctx: Context,
    pub raw: vk::Pipeline,
    pub layout: PipelineLayout,
    pub bind_point: vk::PipelineBindPoint,
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        self.ctx.defer(Deferred::Pipeline(self.raw));
    }
}

fn blend_state(b: Blend) -> vk::PipelineColorBlendAttachmentState {
    let s = vk::PipelineColorBlendAttachmentState::default()
        .color_write_mask(vk::ColorComponentFlags::RGBA);
    match b {
        Blend::Opaque => s,
        Blend::Alpha => s
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
            .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ONE)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .alpha_blend_op(vk::BlendOp::ADD),
        Blend::NoColor => s.color_write_mask(vk::ColorComponentFlags::empty()),
        Blend::Additive => s
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::ONE)
            .dst_color_blend_factor(vk::BlendFactor::ONE)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ONE)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE)
            .alpha_blend_op(vk::BlendOp::ADD),
    }
}

/// The map entries and data of a stage's `VkSpecializationInfo`: 4-byte values, packed.
struct Specialization {
    entries: Vec<vk::SpecializationMapEntry>,
    data: Vec<u8>,
}

impl Specialization {
    fn new(constants: &[(u32, u32)]) -> Self {
        let entries = (0u32..)
            .zip(constants)
            .map(|(i, &(id, _))| vk::SpecializationMapEntry {
                constant_id: id,
                offset: i * 4,
                size: 4,
            })
            .collect();
        let data = constants
            .iter()
            .flat_map(|&(_, v)| v.to_ne_bytes())
            .collect();
        Specialization { entries, data }
    }

    fn info(&self) -> vk::SpecializationInfo<'_> {
        vk::SpecializationInfo::default()
            .map_entries(&self.entries)
            .data(&self.data)
    }
}

impl Pipeline {
    /// Builds a graphics pipeline for `subpass` of `render_pass`. Viewport and scissor are dynamic.
    pub fn graphics(
        ctx: &Context,
        desc: &GraphicsPipelineDesc,
        render_pass: vk::RenderPass,
        subpass: u32,
    ) -> Result<Pipeline> {
        let spirv: Vec<Spirv> = desc
            .shaders
            .iter()
            .map(|s| shader::load(ctx, s))
            .collect::<Result<_>>()?;
        let stages_present = spirv
            .iter()
            .fold(vk::ShaderStageFlags::empty(), |a, s| a | s.stage);
        if stages_present.contains(vk::ShaderStageFlags::GEOMETRY)
            && !ctx.features().geometry_shader
        {
            return Err(Error::Unsupported(format!(
                "{}: the device has no geometry shaders",
                desc.name
            )));
        }
        if stages_present.intersects(
            vk::ShaderStageFlags::TESSELLATION_CONTROL
                | vk::ShaderStageFlags::TESSELLATION_EVALUATION,
        ) && !ctx.features().tessellation_shader
        {
            return Err(Error::Unsupported(format!(
                "{}: the device has no tessellation shaders",
                desc.name
            )));
        }
        let mut interface = reflect::reflect(&spirv)?;
        for &(set, binding) in &desc.dynamic_uniforms {
            let b = interface
                .sets
                .get_mut(&set)
                .and_then(|bs| bs.iter_mut().find(|b| b.binding == binding))
                .filter(|b| b.ty == vk::DescriptorType::UNIFORM_BUFFER)
                .ok_or_else(|| {
                    Error::Pipeline(format!(
                        "{}: no uniform buffer at set {set} binding {binding} to make dynamic",
                        desc.name
                    ))
                })?;
            b.ty = vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC;
        }
        let layout = PipelineLayout::from_interface(ctx, interface, &desc.name)?;
        let modules: Vec<Module> = spirv
            .iter()
            .map(|s| Module::new(ctx, s))
            .collect::<Result<_>>()?;
        let spec = Specialization::new(&desc.specialization);
        let spec_info = spec.info();
        let stages: Vec<vk::PipelineShaderStageCreateInfo> = spirv
            .iter()
            .zip(&modules)
            .map(|(s, m)| {
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(s.stage)
                    .module(m.raw)
                    .name(c"main")
                    .specialization_info(&spec_info)
            })
            .collect();
        // Only the attributes the vertex shader declares (a mesh carries more than most use).
        let consumed = spirv
            .iter()
            .find(|s| s.stage == vk::ShaderStageFlags::VERTEX)
            .map(reflect::input_locations)
            .unwrap_or_default();
        let (bindings, attrs) = vertex_input(desc, &consumed)?;
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&bindings)
            .vertex_attribute_descriptions(&attrs);
        let input_assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
        let tess = vk::PipelineTessellationStateCreateInfo::default()
            .patch_control_points(desc.patch_control_points);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let line_width = if ctx.features().wide_lines {
            desc.line_width
        } else {
            1.0
        };
        let mut raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(desc.polygon_mode)
            .cull_mode(desc.cull_mode)
            .front_face(desc.front_face)
            .line_width(line_width)
            .rasterizer_discard_enable(desc.rasterizer_discard);
        if let Some((constant, slope)) = desc.depth_bias {
            raster = raster
                .depth_bias_enable(true)
                .depth_bias_constant_factor(constant)
                .depth_bias_slope_factor(slope);
        }
        let samples = desc.samples.as_raw();
        if !samples.is_power_of_two() || samples > 64 {
            return Err(Error::Pipeline(format!(
                "{}: {samples} rasterization samples (1, 2, 4, ..., 64)",
                desc.name
            )));
        }
        if !ctx.framebuffer_sample_counts().contains(desc.samples) {
            return Err(Error::Unsupported(format!(
                "{}: the device cannot rasterize {samples} samples (max {})",
                desc.name,
                ctx.max_sample_count().as_raw()
            )));
        }
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(desc.samples)
            .alpha_to_coverage_enable(desc.alpha_to_coverage);
        let mut depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth_test)
            .depth_write_enable(desc.depth_write)
            .depth_compare_op(desc.depth_compare);
        if let Some((front, back)) = desc.stencil {
            depth = depth.stencil_test_enable(true).front(front).back(back);
        }
        let attachments: Vec<_> = desc.blend.iter().map(|&b| blend_state(b)).collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let mut info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw)
            .render_pass(render_pass)
            .subpass(subpass);
        if desc.patch_control_points > 0 {
            info = info.tessellation_state(&tess);
        }
        // SAFETY: every pointer in `info` references locals alive for the call.
        let raw = unsafe {
            ctx.device()
                .create_graphics_pipelines(ctx.shared.pipeline_cache, &[info], None)
        }
        .call("vkCreateGraphicsPipelines")?[0];
        ctx.set_name(raw, &desc.name);
        Ok(Pipeline {
            ctx: ctx.clone(),
            raw,
            layout,
            bind_point: vk::PipelineBindPoint::GRAPHICS,
        })
    }

    /// Builds a compute pipeline from one `.comp` shader.
    pub fn compute(ctx: &Context, name: &str, shader_name: &str) -> Result<Pipeline> {
        Pipeline::compute_specialized(ctx, name, shader_name, &[])
    }

    /// A compute pipeline with specialization constants `(constant_id, value)`: workgroup
    /// sizes (`layout(local_size_x_id = N)`), tile sizes and shared-array lengths fixed at
    /// pipeline creation.
    pub fn compute_specialized(
        ctx: &Context,
        name: &str,
        shader_name: &str,
        constants: &[(u32, u32)],
    ) -> Result<Pipeline> {
        let spirv = shader::load(ctx, shader_name)?;
        if spirv.stage != vk::ShaderStageFlags::COMPUTE {
            return Err(Error::Pipeline(format!(
                "{shader_name} is not a compute shader"
            )));
        }
        let layout = PipelineLayout::from_interface(
            ctx,
            reflect::reflect(std::slice::from_ref(&spirv))?,
            name,
        )?;
        let module = Module::new(ctx, &spirv)?;
        let spec = Specialization::new(constants);
        let spec_info = spec.info();
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(c"main")
            .specialization_info(&spec_info);
        let info = vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(layout.raw);
        // SAFETY: as above.
        let raw = unsafe {
            ctx.device()
                .create_compute_pipelines(ctx.shared.pipeline_cache, &[info], None)
        }
        .call("vkCreateComputePipelines")?[0];
        ctx.set_name(raw, name);
        Ok(Pipeline {
            ctx: ctx.clone(),
            raw,
            layout,
            bind_point: vk::PipelineBindPoint::COMPUTE,
        })
    }

    /// Binds the pipeline and its descriptor sets starting at set 0.
    pub fn bind(&self, cmd: vk::CommandBuffer, sets: &[vk::DescriptorSet]) {
        let d = self.ctx.device();
        // SAFETY: cmd is recording; sets match the layout.
        unsafe {
            d.cmd_bind_pipeline(cmd, self.bind_point, self.raw);
            if !sets.is_empty() {
                d.cmd_bind_descriptor_sets(cmd, self.bind_point, self.layout.raw, 0, sets, &[]);
            }
        }
    }

    /// Pushes constants covering the reflected push-constant range.
    pub fn push<T: bytemuck::Pod>(&self, cmd: vk::CommandBuffer, value: &T) -> Result<()> {
        let range = self
            .layout
            .interface
            .push_constants
            .ok_or_else(|| Error::Pipeline("the shaders declare no push constants".into()))?;
        let bytes = bytemuck::bytes_of(value);
        if bytes.len() as u32 > range.offset + range.size {
            return Err(Error::Pipeline(format!(
                "{} bytes of push constants exceed the shaders' {} bytes",
                bytes.len(),
                range.offset + range.size
            )));
        }
        let start = range.offset as usize;
        // SAFETY: range validated against the layout.
        unsafe {
            self.ctx.device().cmd_push_constants(
                cmd,
                self.layout.raw,
                range.stage_flags,
                range.offset,
                &bytes[start..],
            )
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout(stride: u32, locations: &[u32]) -> VertexLayout {
        VertexLayout {
            stride,
            attributes: locations
                .iter()
                .enumerate()
                .map(|(i, &l)| (l, vk::Format::R32G32B32A32_SFLOAT, 16 * i as u32))
                .collect(),
        }
    }

    #[test]
    fn per_instance_attributes_are_binding_1_at_instance_rate() {
        let desc = GraphicsPipelineDesc::new("i", &[])
            .vertex(layout(32, &[0, 1]))
            .instanced(layout(48, &[2, 3, 4]));
        // The shader reads locations 0, 2 and 4 only.
        let (bindings, attrs) = vertex_input(&desc, &[0, 2, 4]).expect("valid");
        assert_eq!(bindings.len(), 2);
        assert_eq!(
            (
                bindings[0].binding,
                bindings[0].stride,
                bindings[0].input_rate
            ),
            (0, 32, vk::VertexInputRate::VERTEX)
        );
        assert_eq!(
            (
                bindings[1].binding,
                bindings[1].stride,
                bindings[1].input_rate
            ),
            (1, 48, vk::VertexInputRate::INSTANCE)
        );
        let got: Vec<(u32, u32, u32)> = attrs
            .iter()
            .map(|a| (a.location, a.binding, a.offset))
            .collect();
        assert_eq!(got, vec![(0, 0, 0), (2, 1, 0), (4, 1, 32)]);
    }

    #[test]
    fn without_instancing_nothing_changes() {
        let desc = GraphicsPipelineDesc::new("v", &[]).vertex(layout(16, &[0, 1]));
        let (bindings, attrs) = vertex_input(&desc, &[0]).expect("valid");
        assert_eq!(bindings.len(), 1);
        assert_eq!(attrs.len(), 1);
        // No vertex buffer at all (positions from gl_VertexIndex).
        let none = GraphicsPipelineDesc::new("n", &[]);
        let (bindings, attrs) = vertex_input(&none, &[]).expect("valid");
        assert!(bindings.is_empty() && attrs.is_empty());
        // Per-instance data only.
        let only = GraphicsPipelineDesc::new("o", &[]).instanced(layout(16, &[3]));
        let (bindings, attrs) = vertex_input(&only, &[3]).expect("valid");
        assert_eq!(bindings.len(), 1);
        assert_eq!(bindings[0].binding, 1);
        assert_eq!(attrs[0].binding, 1);
    }

    #[test]
    fn clashing_locations_are_refused() {
        let desc = GraphicsPipelineDesc::new("c", &[])
            .vertex(layout(16, &[0, 1]))
            .instanced(layout(16, &[1]));
        assert!(vertex_input(&desc, &[0, 1]).is_err());
    }

    #[test]
    fn samples_default_to_one() {
        let d = GraphicsPipelineDesc::new("s", &[]);
        assert_eq!(d.samples, vk::SampleCountFlags::TYPE_1);
        assert_eq!(d.samples(4).samples, vk::SampleCountFlags::TYPE_4);
    }
}
