// The capturing evaluation shader of 14.6's triangle patches: every generated point appended
// to a storage buffer, ((u, v, w), patch), position, normal, for the CPU check; the pipeline
// discards rasterization.
layout(set = 0, binding = 0) buffer Captured {
    uint count;
    uint capacity;
    uint pad0;
    uint pad1;
    vec4 points[];   // triples: (u, v, w, primitive), (x, y, z, 1), (nx, ny, nz, 0)
} captured;

void main() {
    vec3 p;
    vec3 n;
    evaluate(gl_TessCoord, p, n);
    uint i = atomicAdd(captured.count, 1u);
    if (i < captured.capacity) {
        captured.points[3u * i] = vec4(gl_TessCoord, float(gl_PrimitiveID));
        captured.points[3u * i + 1u] = vec4(p, 1.0);
        captured.points[3u * i + 2u] = vec4(n, 0.0);
    }
    gl_Position = vec4(p, 1.0);
}
