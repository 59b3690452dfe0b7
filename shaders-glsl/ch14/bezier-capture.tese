#version 450
// bezier.tese with every generated point appended to a storage buffer, (u, v) and the
// object-space position, for the CPU check (the pipeline discards rasterization).
layout(quads, equal_spacing, ccw) in;
#include "bezier-eval.glsl"

layout(set = 0, binding = 0) buffer Captured {
    uint count;
    uint capacity;
    uint pad0;
    uint pad1;
    vec4 points[];   // pairs: (u, v, 0, 0), (x, y, z, 1)
} captured;

void main() {
    vec3 p = bezierPatch(gl_TessCoord.xy);
    uint i = atomicAdd(captured.count, 1u);
    if (i < captured.capacity) {
        captured.points[2u * i] = vec4(gl_TessCoord.xy, 0.0, 0.0);
        captured.points[2u * i + 1u] = vec4(p, 1.0);
    }
    gl_Position = tess.mvp * vec4(p, 1.0);
}
