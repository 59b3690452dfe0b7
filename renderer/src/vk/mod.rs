//! The explicit Vulkan layer: one module per Vulkan concept. It knows nothing of techniques.
pub mod block_layout;
pub mod buffer;
pub mod context;
pub mod glsl;
pub mod image;
pub mod memory;
pub mod passes;
pub mod pipeline;
pub mod query;
pub mod readback;
pub mod reflect;
pub mod render_pass;
pub mod shader;
pub mod study;
pub mod swapchain;
pub mod sync;
pub mod transform_feedback;

pub use ash::vk;
pub use buffer::{Buffer, BufferDesc};
pub use context::{
    enumerate_devices, Context, ContextOptions, DeviceReport, Feature, Features, Subgroup,
    WindowHandles,
};
pub use image::{format_texel_size, Image, ImageDesc, Sampler, SamplerDesc};
pub use memory::{AllocatorKind, MemoryLocation};
pub use passes::{Pass, Seam, Tracker};
pub use pipeline::{Blend, GraphicsPipelineDesc, Pipeline, PipelineLayout, VertexLayout};
pub use query::{GpuTimer, OcclusionQueries, PassTiming, PipelineStats};
pub use readback::{FileFormat, Pixels, Readback};
pub use render_pass::{
    Attachment, Framebuffer, RenderPass, RenderPassDesc, Subpass, SubpassDependency,
};
pub use swapchain::{Acquired, PresentMode, Presented, Swapchain};
pub use sync::Access;
pub use transform_feedback::TransformFeedback;
