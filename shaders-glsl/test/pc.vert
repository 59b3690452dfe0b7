#version 450
// Up to six vertices straight from push constants (clip space x, y, z, w), one color:
// the small test fixture of tests/tests/vk_layer_gpu.rs (no vertex buffers).
layout(push_constant) uniform Push {
    vec4 v[6];
    vec4 color;
} pc;
layout(location = 0) out vec4 v_color;

void main() {
    gl_Position = pc.v[gl_VertexIndex];
    v_color = pc.color;
}
