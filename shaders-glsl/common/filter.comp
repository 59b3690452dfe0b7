#version 450
// The compute twin of filter.frag: one invocation a pixel in 16x16 workgroups, the result
// stored into an RGBA32F storage image; the same filterAt, so both paths agree texel for texel.
layout(local_size_x = 16, local_size_y = 16) in;
#include "filter.glsl"

layout(set = 0, binding = 3, rgba32f) writeonly uniform image2D dst;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= p.size.x || q.y >= p.size.y) {
        return;
    }
    imageStore(dst, q, filterAt(q));
}
