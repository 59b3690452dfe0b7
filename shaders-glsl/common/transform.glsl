// Per-draw transforms, pushed as constants (128 bytes: the minimum every device guarantees).
// mvp: clip from object space (Vulkan clip: y down, z in 0..1); mv: eye from object space.
layout(push_constant) uniform Transform {
    mat4 mvp;
    mat4 mv;
} transform;
