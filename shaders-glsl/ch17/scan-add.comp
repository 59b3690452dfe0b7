#version 450
// The second half of a multi-level scan: block b of 512 elements gets the exclusive scan of
// the block totals, sums[b] (everything in the blocks before it), added to each element.
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) buffer Data { uint d[]; };
layout(set = 0, binding = 1) readonly buffer Sums { uint sums[]; };
layout(push_constant) uniform Push { uint n; } p;

void main() {
    uint base = gl_WorkGroupID.x * 512u;
    uint add = sums[gl_WorkGroupID.x];
    for (uint i = base + gl_LocalInvocationID.x; i < min(base + 512u, p.n); i += 256u) {
        d[i] += add;
    }
}
