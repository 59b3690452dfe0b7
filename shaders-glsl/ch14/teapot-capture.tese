#version 450
// teapot.tese with every generated point stored, ((u, v), patch), position, normal, for the
// check against curves::teapot's patches; the pipeline discards rasterization.
layout(quads, equal_spacing, cw) in;
#include "transform.glsl"
#include "teapot-eval.glsl"

layout(set = 0, binding = 0) buffer Captured {
    uint count;
    uint capacity;
    uint pad0;
    uint pad1;
    vec4 points[];   // triples: (u, v, 0, patch), (x, y, z, 1), (nx, ny, nz, 0)
} captured;

void main() {
    vec3 p;
    vec3 n;
    patchPoint(gl_TessCoord.xy, p, n);
    uint i = atomicAdd(captured.count, 1u);
    if (i < captured.capacity) {
        captured.points[3u * i] = vec4(gl_TessCoord.xy, 0.0, float(gl_PrimitiveID));
        captured.points[3u * i + 1u] = vec4(p, 1.0);
        captured.points[3u * i + 2u] = vec4(n, 0.0);
    }
    gl_Position = transform.mvp * vec4(p, 1.0);
}
