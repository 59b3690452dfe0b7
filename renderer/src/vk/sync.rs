//! The one table that turns an access *state* into pipeline stages, access masks and an image
//! layout (the idea of vk-sync and kajiya's barrier module). Technique code names states such as
//! `ColorAttachmentWrite` or `FragmentShaderRead`; it never writes raw masks.
use super::context::Context;
use ash::vk;

/// How a resource is (about to be) used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Access {
    /// Contents undefined / don't care (only as a "before" state).
    Nothing,
    ColorAttachmentWrite,
    DepthAttachmentWrite,
    DepthAttachmentRead,
    /// Sampled or input-attachment read in a fragment shader.
    FragmentShaderRead,
    InputAttachmentRead,
    VertexShaderRead,
    /// Storage-buffer writes from a vertex shader (needs vertexPipelineStoresAndAtomics).
    VertexShaderWrite,
    /// Sampled, uniform-texel or storage read in a tessellation control shader.
    TessellationControlShaderRead,
    /// Sampled, uniform-texel or storage read in a tessellation evaluation shader (displacement
    /// maps).
    TessellationEvaluationShaderRead,
    GeometryShaderRead,
    /// Storage-buffer/image writes from a geometry shader (needs vertexPipelineStoresAndAtomics;
    /// images in GENERAL).
    GeometryShaderWrite,
    /// Storage-buffer/image writes from a fragment shader (needs fragmentStoresAndAtomics;
    /// images in GENERAL).
    FragmentShaderWrite,
    /// A buffer captured into by transform feedback (VK_EXT_transform_feedback).
    TransformFeedbackWrite,
    /// A transform-feedback counter buffer read by `vkCmdBeginTransformFeedbackEXT` (resuming a
    /// capture) or by `vkCmdDrawIndirectByteCountEXT` (drawing what was captured).
    TransformFeedbackCounterRead,
    /// A transform-feedback counter buffer written by `vkCmdEndTransformFeedbackEXT`.
    TransformFeedbackCounterWrite,
    /// A depth/stencil image that is only read while it is bound: depth/stencil tests without
    /// writes, and in the same subpass an input-attachment or sampled read in the fragment shader
    /// (layout DEPTH_STENCIL_READ_ONLY_OPTIMAL). `DepthAttachmentRead` covers the tests only.
    DepthStencilReadOnly,
    /// Depth tested read-only while stencil is written (the stencil pass of light volumes):
    /// layout DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL.
    StencilAttachmentWrite,
    ComputeShaderRead,
    ComputeShaderWrite,
    /// A storage image (or buffer) only read by a compute shader: `imageLoad` needs the
    /// GENERAL layout, where `ComputeShaderRead` is sampled (SHADER_READ_ONLY_OPTIMAL).
    ComputeStorageRead,
    VertexBufferRead,
    IndexBufferRead,
    UniformRead,
    IndirectRead,
    TransferRead,
    TransferWrite,
    HostRead,
    HostWrite,
    /// Any read by any stage (after an upload).
    AnyRead,
    /// Image left in GENERAL for any use.
    General,
    /// A swapchain image handed to (or just acquired from) the presentation engine, in
    /// PRESENT_SRC_KHR. Its stage is COLOR_ATTACHMENT_OUTPUT, the stage the frame's submission
    /// waits for the acquire semaphore at: a barrier or render-pass dependency out of this state
    /// then chains after the acquisition (whatever stage its writes are in), and one into it is
    /// followed by the present semaphore's signal, which waits for all commands. No access:
    /// presentation's reads are made visible by the semaphore.
    Present,
}

/// Stage mask, access mask and image layout of an [`Access`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AccessInfo {
    pub stage: vk::PipelineStageFlags,
    pub access: vk::AccessFlags,
    pub layout: vk::ImageLayout,
}

impl Access {
    pub fn info(self) -> AccessInfo {
        use vk::AccessFlags as A;
        use vk::ImageLayout as L;
        use vk::PipelineStageFlags as S;
        let (stage, access, layout) = match self {
            Access::Nothing => (S::TOP_OF_PIPE, A::empty(), L::UNDEFINED),
            Access::ColorAttachmentWrite => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_WRITE | A::COLOR_ATTACHMENT_READ,
                L::COLOR_ATTACHMENT_OPTIMAL,
            ),
            Access::DepthAttachmentWrite => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
            ),
            Access::DepthAttachmentRead => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            ),
            Access::FragmentShaderRead => (
                S::FRAGMENT_SHADER,
                A::SHADER_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::InputAttachmentRead => (
                S::FRAGMENT_SHADER,
                A::INPUT_ATTACHMENT_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::VertexShaderRead => (
                S::VERTEX_SHADER,
                A::SHADER_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::VertexShaderWrite => (
                S::VERTEX_SHADER,
                A::SHADER_WRITE | A::SHADER_READ,
                L::GENERAL,
            ),
            Access::TessellationControlShaderRead => (
                S::TESSELLATION_CONTROL_SHADER,
                A::SHADER_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::TessellationEvaluationShaderRead => (
                S::TESSELLATION_EVALUATION_SHADER,
                A::SHADER_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::GeometryShaderRead => (
                S::GEOMETRY_SHADER,
                A::SHADER_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::GeometryShaderWrite => (
                S::GEOMETRY_SHADER,
                A::SHADER_WRITE | A::SHADER_READ,
                L::GENERAL,
            ),
            Access::FragmentShaderWrite => (
                S::FRAGMENT_SHADER,
                A::SHADER_WRITE | A::SHADER_READ,
                L::GENERAL,
            ),
            Access::TransformFeedbackWrite => (
                S::TRANSFORM_FEEDBACK_EXT,
                A::TRANSFORM_FEEDBACK_WRITE_EXT,
                L::UNDEFINED,
            ),
            // Begin reads the counter in TRANSFORM_FEEDBACK (or DRAW_INDIRECT, the spec allows
            // both); a byte-count draw reads it as indirect data in DRAW_INDIRECT.
            Access::TransformFeedbackCounterRead => (
                S::TRANSFORM_FEEDBACK_EXT | S::DRAW_INDIRECT,
                A::TRANSFORM_FEEDBACK_COUNTER_READ_EXT | A::INDIRECT_COMMAND_READ,
                L::UNDEFINED,
            ),
            Access::TransformFeedbackCounterWrite => (
                S::TRANSFORM_FEEDBACK_EXT,
                A::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT | A::TRANSFORM_FEEDBACK_COUNTER_READ_EXT,
                L::UNDEFINED,
            ),
            Access::DepthStencilReadOnly => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS | S::FRAGMENT_SHADER,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::INPUT_ATTACHMENT_READ | A::SHADER_READ,
                L::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
            ),
            Access::StencilAttachmentWrite => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL,
            ),
            Access::ComputeShaderRead => (
                S::COMPUTE_SHADER,
                A::SHADER_READ,
                L::SHADER_READ_ONLY_OPTIMAL,
            ),
            Access::ComputeShaderWrite => (
                S::COMPUTE_SHADER,
                A::SHADER_WRITE | A::SHADER_READ,
                L::GENERAL,
            ),
            Access::ComputeStorageRead => (S::COMPUTE_SHADER, A::SHADER_READ, L::GENERAL),
            Access::VertexBufferRead => (S::VERTEX_INPUT, A::VERTEX_ATTRIBUTE_READ, L::UNDEFINED),
            Access::IndexBufferRead => (S::VERTEX_INPUT, A::INDEX_READ, L::UNDEFINED),
            Access::UniformRead => (
                S::ALL_GRAPHICS | S::COMPUTE_SHADER,
                A::UNIFORM_READ,
                L::UNDEFINED,
            ),
            Access::IndirectRead => (S::DRAW_INDIRECT, A::INDIRECT_COMMAND_READ, L::UNDEFINED),
            Access::TransferRead => (S::TRANSFER, A::TRANSFER_READ, L::TRANSFER_SRC_OPTIMAL),
            Access::TransferWrite => (S::TRANSFER, A::TRANSFER_WRITE, L::TRANSFER_DST_OPTIMAL),
            Access::HostRead => (S::HOST, A::HOST_READ, L::GENERAL),
            Access::HostWrite => (S::HOST, A::HOST_WRITE, L::GENERAL),
            Access::AnyRead => (S::ALL_COMMANDS, A::MEMORY_READ, L::SHADER_READ_ONLY_OPTIMAL),
            Access::General => (
                S::ALL_COMMANDS,
                A::MEMORY_READ | A::MEMORY_WRITE,
                L::GENERAL,
            ),
            Access::Present => (S::COLOR_ATTACHMENT_OUTPUT, A::empty(), L::PRESENT_SRC_KHR),
        };
        AccessInfo {
            stage,
            access,
            layout,
        }
    }

    pub fn layout(self) -> vk::ImageLayout {
        self.info().layout
    }

    /// True when the state writes (so a later access needs a memory dependency on it).
    pub fn writes(self) -> bool {
        self.info().access.intersects(WRITE_ACCESS)
    }

    /// Every state, in declaration order (for tables and tests).
    pub const ALL: [Access; 32] = [
        Access::Nothing,
        Access::ColorAttachmentWrite,
        Access::DepthAttachmentWrite,
        Access::DepthAttachmentRead,
        Access::FragmentShaderRead,
        Access::InputAttachmentRead,
        Access::VertexShaderRead,
        Access::VertexShaderWrite,
        Access::TessellationControlShaderRead,
        Access::TessellationEvaluationShaderRead,
        Access::GeometryShaderRead,
        Access::GeometryShaderWrite,
        Access::FragmentShaderWrite,
        Access::TransformFeedbackWrite,
        Access::TransformFeedbackCounterRead,
        Access::TransformFeedbackCounterWrite,
        Access::DepthStencilReadOnly,
        Access::StencilAttachmentWrite,
        Access::ComputeShaderRead,
        Access::ComputeShaderWrite,
        Access::ComputeStorageRead,
        Access::VertexBufferRead,
        Access::IndexBufferRead,
        Access::UniformRead,
        Access::IndirectRead,
        Access::TransferRead,
        Access::TransferWrite,
        Access::HostRead,
        Access::HostWrite,
        Access::AnyRead,
        Access::General,
        Access::Present,
    ];
}

/// Every access bit that writes memory: the source half of a dependency makes exactly these
/// available (the tracker in `passes.rs` uses the same mask).
pub(crate) const WRITE_ACCESS: vk::AccessFlags = vk::AccessFlags::from_raw(
    vk::AccessFlags::COLOR_ATTACHMENT_WRITE.as_raw()
        | vk::AccessFlags::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw()
        | vk::AccessFlags::SHADER_WRITE.as_raw()
        | vk::AccessFlags::TRANSFER_WRITE.as_raw()
        | vk::AccessFlags::HOST_WRITE.as_raw()
        | vk::AccessFlags::MEMORY_WRITE.as_raw()
        | vk::AccessFlags::TRANSFORM_FEEDBACK_WRITE_EXT.as_raw()
        | vk::AccessFlags::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT.as_raw(),
);

/// Source half of a dependency: only writes need to be made available.
pub(crate) fn src_masks(prev: Access) -> (vk::PipelineStageFlags, vk::AccessFlags) {
    let i = prev.info();
    (i.stage, i.access & WRITE_ACCESS)
}

/// An image layout transition / memory dependency between two states.
pub fn image_barrier(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    from: Access,
    to: Access,
) {
    let (src_stage, src_access) = src_masks(from);
    let dst = to.info();
    let barrier = [vk::ImageMemoryBarrier::default()
        .image(image)
        .subresource_range(range)
        .old_layout(from.layout())
        .new_layout(dst.layout)
        .src_access_mask(src_access)
        .dst_access_mask(dst.access)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)];
    // SAFETY: cmd is recording; image is alive for the command buffer's lifetime.
    unsafe {
        ctx.device().cmd_pipeline_barrier(
            cmd,
            src_stage,
            dst.stage,
            vk::DependencyFlags::empty(),
            &[],
            &[],
            &barrier,
        )
    };
}

/// A global memory dependency (buffers, or all resources at once).
pub fn global_barrier(ctx: &Context, cmd: vk::CommandBuffer, from: Access, to: Access) {
    let (src_stage, src_access) = src_masks(from);
    let dst = to.info();
    let barrier = [vk::MemoryBarrier::default()
        .src_access_mask(src_access)
        .dst_access_mask(dst.access)];
    // SAFETY: cmd is recording.
    unsafe {
        ctx.device().cmd_pipeline_barrier(
            cmd,
            src_stage,
            dst.stage,
            vk::DependencyFlags::empty(),
            &barrier,
            &[],
            &[],
        )
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use vk::AccessFlags as A;
    use vk::PipelineStageFlags as S;

    /// The combined masks, bit for bit (found by mutation testing: turning one `|` of them into
    /// `&` left every other test green). A storage write in a shader is read-modify-write;
    /// transform feedback's counter is read at TRANSFORM_FEEDBACK (begin) and DRAW_INDIRECT (a
    /// byte-count draw); `General` is every memory access; WRITE_ACCESS has every write bit and
    /// no read bit.
    #[test]
    fn combined_masks_hold_every_bit() {
        let i = Access::VertexShaderWrite.info();
        assert_eq!(
            i.access,
            A::from_raw(A::SHADER_WRITE.as_raw() + A::SHADER_READ.as_raw())
        );
        let i = Access::TransformFeedbackCounterRead.info();
        assert_eq!(
            i.stage.as_raw(),
            S::TRANSFORM_FEEDBACK_EXT.as_raw() + S::DRAW_INDIRECT.as_raw()
        );
        assert_eq!(
            i.access.as_raw(),
            A::TRANSFORM_FEEDBACK_COUNTER_READ_EXT.as_raw() + A::INDIRECT_COMMAND_READ.as_raw()
        );
        let i = Access::General.info();
        assert_eq!(
            i.access.as_raw(),
            A::MEMORY_READ.as_raw() + A::MEMORY_WRITE.as_raw()
        );
        let writes = [
            A::COLOR_ATTACHMENT_WRITE,
            A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            A::SHADER_WRITE,
            A::TRANSFER_WRITE,
            A::HOST_WRITE,
            A::MEMORY_WRITE,
            A::TRANSFORM_FEEDBACK_WRITE_EXT,
            A::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT,
        ];
        assert_eq!(
            WRITE_ACCESS.as_raw(),
            writes.iter().map(|w| w.as_raw()).sum::<u32>()
        );
        // Every access whose mask writes has exactly its write bits in WRITE_ACCESS.
        for a in Access::ALL {
            let m = a.info().access;
            let w: u32 = writes
                .iter()
                .filter(|w| m.contains(**w))
                .map(|w| w.as_raw())
                .sum();
            assert_eq!((m & WRITE_ACCESS).as_raw(), w, "{a:?}");
        }
    }

    #[test]
    fn layouts_follow_use() {
        assert_eq!(
            Access::ColorAttachmentWrite.layout(),
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL
        );
        assert_eq!(
            Access::TransferRead.layout(),
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL
        );
        assert_eq!(Access::Nothing.layout(), vk::ImageLayout::UNDEFINED);
        assert!(Access::TransferWrite.writes());
        assert!(!Access::FragmentShaderRead.writes());
        // A read-only source contributes no access mask, only an execution dependency.
        assert_eq!(src_masks(Access::TransferRead).1, vk::AccessFlags::empty());
    }

    /// `Access::ALL` lists every variant exactly once (the match fails to compile when a
    /// variant is added without a place in the table).
    #[test]
    fn all_lists_every_state_once() {
        for (i, a) in Access::ALL.iter().enumerate() {
            let listed = match a {
                Access::Nothing
                | Access::ColorAttachmentWrite
                | Access::DepthAttachmentWrite
                | Access::DepthAttachmentRead
                | Access::FragmentShaderRead
                | Access::InputAttachmentRead
                | Access::VertexShaderRead
                | Access::VertexShaderWrite
                | Access::TessellationControlShaderRead
                | Access::TessellationEvaluationShaderRead
                | Access::GeometryShaderRead
                | Access::GeometryShaderWrite
                | Access::FragmentShaderWrite
                | Access::TransformFeedbackWrite
                | Access::TransformFeedbackCounterRead
                | Access::TransformFeedbackCounterWrite
                | Access::DepthStencilReadOnly
                | Access::StencilAttachmentWrite
                | Access::ComputeShaderRead
                | Access::ComputeShaderWrite
                | Access::ComputeStorageRead
                | Access::VertexBufferRead
                | Access::IndexBufferRead
                | Access::UniformRead
                | Access::IndirectRead
                | Access::TransferRead
                | Access::TransferWrite
                | Access::HostRead
                | Access::HostWrite
                | Access::AnyRead
                | Access::General
                | Access::Present => true,
            };
            assert!(listed);
            assert!(
                !Access::ALL[..i].contains(a),
                "{a:?} is listed twice in Access::ALL"
            );
        }
    }

    /// The stages that can perform each access (the table "Supported access types" of the
    /// Vulkan specification), for the pipelines ashlar builds.
    fn supported_stages(bit: A) -> S {
        let shaders = S::VERTEX_SHADER
            | S::TESSELLATION_CONTROL_SHADER
            | S::TESSELLATION_EVALUATION_SHADER
            | S::GEOMETRY_SHADER
            | S::FRAGMENT_SHADER
            | S::COMPUTE_SHADER;
        match bit {
            A::INDIRECT_COMMAND_READ => S::DRAW_INDIRECT,
            A::INDEX_READ | A::VERTEX_ATTRIBUTE_READ => S::VERTEX_INPUT,
            A::UNIFORM_READ | A::SHADER_READ | A::SHADER_WRITE => shaders,
            A::INPUT_ATTACHMENT_READ => S::FRAGMENT_SHADER,
            A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE => S::COLOR_ATTACHMENT_OUTPUT,
            A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE => {
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS
            }
            A::TRANSFER_READ | A::TRANSFER_WRITE => S::TRANSFER,
            A::HOST_READ | A::HOST_WRITE => S::HOST,
            A::MEMORY_READ | A::MEMORY_WRITE => S::from_raw(!0),
            A::TRANSFORM_FEEDBACK_WRITE_EXT | A::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT => {
                S::TRANSFORM_FEEDBACK_EXT
            }
            A::TRANSFORM_FEEDBACK_COUNTER_READ_EXT => S::TRANSFORM_FEEDBACK_EXT | S::DRAW_INDIRECT,
            other => panic!("access bit {other:?} is not in the test's table"),
        }
    }

    /// ALL_GRAPHICS / ALL_COMMANDS spelled out as the stages they stand for.
    fn expand(stage: S) -> S {
        let graphics = S::DRAW_INDIRECT
            | S::VERTEX_INPUT
            | S::VERTEX_SHADER
            | S::TESSELLATION_CONTROL_SHADER
            | S::TESSELLATION_EVALUATION_SHADER
            | S::GEOMETRY_SHADER
            | S::FRAGMENT_SHADER
            | S::EARLY_FRAGMENT_TESTS
            | S::LATE_FRAGMENT_TESTS
            | S::COLOR_ATTACHMENT_OUTPUT
            | S::TRANSFORM_FEEDBACK_EXT;
        let mut out = stage;
        if stage.contains(S::ALL_GRAPHICS) {
            out |= graphics;
        }
        if stage.contains(S::ALL_COMMANDS) {
            out = S::from_raw(!0);
        }
        out
    }

    /// Every access bit of every state can be performed by one of its stages, as
    /// vkCmdPipelineBarrier and VkSubpassDependency require (VUID-...-srcAccessMask-02815).
    #[test]
    fn every_access_bit_is_supported_by_its_stages() {
        for a in Access::ALL {
            let i = a.info();
            assert!(!i.stage.is_empty(), "{a:?} has no stage");
            for bit in (0..32).map(|b| A::from_raw(1 << b)) {
                if i.access.contains(bit) {
                    assert!(
                        expand(i.stage).intersects(supported_stages(bit)),
                        "{a:?}: {bit:?} is not supported by {:?}",
                        i.stage
                    );
                }
            }
        }
    }

    #[test]
    fn stages_of_the_shader_states() {
        let cases = [
            (
                Access::TessellationControlShaderRead,
                S::TESSELLATION_CONTROL_SHADER,
            ),
            (
                Access::TessellationEvaluationShaderRead,
                S::TESSELLATION_EVALUATION_SHADER,
            ),
            (Access::GeometryShaderRead, S::GEOMETRY_SHADER),
            (Access::GeometryShaderWrite, S::GEOMETRY_SHADER),
            (Access::FragmentShaderWrite, S::FRAGMENT_SHADER),
            (Access::TransformFeedbackWrite, S::TRANSFORM_FEEDBACK_EXT),
            (
                Access::TransformFeedbackCounterWrite,
                S::TRANSFORM_FEEDBACK_EXT,
            ),
        ];
        for (a, stage) in cases {
            assert_eq!(a.info().stage, stage, "{a:?}");
        }
        assert!(Access::TransformFeedbackCounterRead
            .info()
            .stage
            .contains(S::TRANSFORM_FEEDBACK_EXT | S::DRAW_INDIRECT));
    }

    #[test]
    fn layouts_of_the_new_states() {
        use vk::ImageLayout as L;
        // Shader reads of images are sampled reads; storage writes need GENERAL.
        for a in [
            Access::TessellationControlShaderRead,
            Access::TessellationEvaluationShaderRead,
            Access::GeometryShaderRead,
        ] {
            assert_eq!(a.layout(), L::SHADER_READ_ONLY_OPTIMAL, "{a:?}");
        }
        for a in [Access::GeometryShaderWrite, Access::FragmentShaderWrite] {
            assert_eq!(a.layout(), L::GENERAL, "{a:?}");
        }
        // Buffer-only states have no layout (the tracker refuses them for images).
        for a in [
            Access::TransformFeedbackWrite,
            Access::TransformFeedbackCounterRead,
            Access::TransformFeedbackCounterWrite,
        ] {
            assert_eq!(a.layout(), L::UNDEFINED, "{a:?}");
        }
        assert_eq!(
            Access::DepthStencilReadOnly.layout(),
            L::DEPTH_STENCIL_READ_ONLY_OPTIMAL
        );
        assert_eq!(
            Access::StencilAttachmentWrite.layout(),
            L::DEPTH_READ_ONLY_STENCIL_ATTACHMENT_OPTIMAL
        );
        // The read-only depth state also covers the fragment shader's input-attachment read,
        // which DepthAttachmentRead (the tests only) does not.
        let ro = Access::DepthStencilReadOnly.info();
        assert!(ro.stage.contains(S::FRAGMENT_SHADER));
        assert!(ro.access.contains(A::INPUT_ATTACHMENT_READ));
        assert!(!Access::DepthAttachmentRead
            .info()
            .stage
            .contains(S::FRAGMENT_SHADER));
    }

    #[test]
    fn writes_know_the_new_write_bits() {
        let writers = [
            Access::GeometryShaderWrite,
            Access::FragmentShaderWrite,
            Access::TransformFeedbackWrite,
            Access::TransformFeedbackCounterWrite,
            Access::StencilAttachmentWrite,
        ];
        for a in writers {
            assert!(a.writes(), "{a:?} writes");
            let (stage, access) = src_masks(a);
            assert_eq!(stage, a.info().stage);
            assert!(!access.is_empty(), "{a:?} makes its writes available");
            assert_eq!(access & !WRITE_ACCESS, A::empty(), "{a:?}: only write bits");
        }
        assert_eq!(
            src_masks(Access::TransformFeedbackWrite).1,
            A::TRANSFORM_FEEDBACK_WRITE_EXT
        );
        assert_eq!(
            src_masks(Access::TransformFeedbackCounterWrite).1,
            A::TRANSFORM_FEEDBACK_COUNTER_WRITE_EXT
        );
        for a in [
            Access::TessellationControlShaderRead,
            Access::TessellationEvaluationShaderRead,
            Access::GeometryShaderRead,
            Access::TransformFeedbackCounterRead,
            Access::DepthStencilReadOnly,
            Access::DepthAttachmentRead,
        ] {
            assert!(!a.writes(), "{a:?} only reads");
            assert_eq!(src_masks(a).1, A::empty(), "{a:?}");
        }
        // Every state either writes or has no write bit at all: writes() and src_masks agree.
        for a in Access::ALL {
            assert_eq!(a.writes(), !src_masks(a).1.is_empty(), "{a:?}");
        }
    }
}
