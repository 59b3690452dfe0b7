#version 450
// Storage in every graphics stage, fragment: counts the fragments (same buffer as the geometry
// shader) and marks each covered pixel in a storage image.
layout(set = 0, binding = 3) buffer Counts {
    uint primitives;
    uint fragments;
} counts;
layout(set = 0, binding = 4, r32f) writeonly uniform image2D marks;
layout(location = 0) out vec4 o_color;

void main() {
    atomicAdd(counts.fragments, 1u);
    imageStore(marks, ivec2(gl_FragCoord.xy), vec4(1.0));
    o_color = vec4(0.0, 1.0, 0.0, 1.0);
}
