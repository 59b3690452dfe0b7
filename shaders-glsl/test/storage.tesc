#version 450
// Storage in every graphics stage, tessellation control: the levels come from a storage buffer.
layout(vertices = 4) out;
layout(set = 0, binding = 1) readonly buffer Levels {
    float inner;
    float outer;
} levels;

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        gl_TessLevelInner[0] = levels.inner;
        gl_TessLevelInner[1] = levels.inner;
        gl_TessLevelOuter[0] = levels.outer;
        gl_TessLevelOuter[1] = levels.outer;
        gl_TessLevelOuter[2] = levels.outer;
        gl_TessLevelOuter[3] = levels.outer;
    }
}
