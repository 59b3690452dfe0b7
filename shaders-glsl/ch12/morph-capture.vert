#version 450
// The same blend, the object-space result written to a storage buffer instead of rasterized
// (rasterizer discard): the test reads it back and compares with the CPU blend.
#include "morph.glsl"

layout(set = 0, binding = 0) writeonly buffer Blended {
    vec4 positions[];
} blended;

void main() {
    blended.positions[gl_VertexIndex] = vec4(morphPosition(), 1.0);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
    gl_PointSize = 1.0;
}
