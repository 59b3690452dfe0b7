#version 450
// Storage in every graphics stage, tessellation evaluation: the bilinear patch is moved by an
// offset read from a storage buffer.
layout(quads, equal_spacing, ccw) in;
layout(set = 0, binding = 2) readonly buffer Offset {
    vec4 offset;
} shift;

void main() {
    vec2 t = gl_TessCoord.xy;
    vec4 a = mix(gl_in[0].gl_Position, gl_in[1].gl_Position, t.x);
    vec4 b = mix(gl_in[3].gl_Position, gl_in[2].gl_Position, t.x);
    gl_Position = mix(a, b, t.y) + shift.offset;
}
