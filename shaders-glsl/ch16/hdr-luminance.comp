#version 450
// Sec. 16.11: the first stage of the average-luminance reduction. Each 16x16 workgroup sums
// ln(delta + L) over its pixels of the HDR scene (L the book's luminance) in shared memory
// and writes one partial sum; hdr-adapt.comp adds the partials.
//
// Bindings: 0 sampler2D hdrScene (texelFetch); 1 writeonly buffer of float partials, one per
// workgroup (row-major over the dispatch). Dispatch (ceil(w / 16), ceil(h / 16), 1).
#include "ch16/tonemap.glsl"

layout(local_size_x = 16, local_size_y = 16) in;

layout(set = 0, binding = 0) uniform sampler2D hdrScene;
layout(set = 0, binding = 1) writeonly buffer Partials { float partials[]; };

shared float sums[256];

void main() {
    ivec2 size = textureSize(hdrScene, 0);
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    float v = 0.0;
    if (p.x < size.x && p.y < size.y) {
        vec3 c = texelFetch(hdrScene, p, 0).rgb;
        v = log(HDR_LOG_DELTA + max(hdr_luminance(c), 0.0));
    }
    uint i = gl_LocalInvocationIndex;
    sums[i] = v;
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1u) {
        if (i < s) {
            sums[i] += sums[i + s];
        }
        barrier();
    }
    if (i == 0u) {
        partials[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = sums[0];
    }
}
