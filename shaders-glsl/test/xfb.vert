#version 450
// Three vertices from constants, scaled and moved by push constants; the position is also
// captured by transform feedback (buffer 0, 16 bytes per vertex).
layout(push_constant) uniform Push {
    vec2 scale;
    vec2 offset;
} pc;
layout(location = 0, xfb_buffer = 0, xfb_offset = 0, xfb_stride = 16) out vec4 captured;

const vec2 BASE[3] = vec2[3](vec2(-1.0, -1.0), vec2(1.0, -0.5), vec2(-0.25, 1.0));

void main() {
    vec2 p = BASE[gl_VertexIndex] * pc.scale + pc.offset;
    captured = vec4(p, 0.125 * float(gl_VertexIndex), 1.0);
    gl_Position = captured;
}
