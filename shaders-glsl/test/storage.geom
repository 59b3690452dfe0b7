#version 450
// Storage in every graphics stage, geometry: counts the primitives it passes through.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
layout(set = 0, binding = 3) buffer Counts {
    uint primitives;
    uint fragments;
} counts;

void main() {
    atomicAdd(counts.primitives, 1u);
    for (int i = 0; i < 3; i++) {
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
