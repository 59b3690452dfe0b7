#version 450
// Storage in every graphics stage, vertex: the patch corners come from a storage buffer.
layout(set = 0, binding = 0) readonly buffer Corners {
    vec4 corner[4];
} corners;

void main() {
    gl_Position = corners.corner[gl_VertexIndex];
}
