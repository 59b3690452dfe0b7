#version 450
// Sum/min/max reduction with subgroup operations (GL_KHR_shader_subgroup_arithmetic): each
// subgroup reduces its invocations' sequential results in registers (subgroupAdd/Min/Max),
// one value a subgroup goes through shared memory, and the first subgroup reduces those.
// One barrier instead of log2(L).
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "reduce.glsl"

shared float s[L]; // one a subgroup (at most L of them)

float subgroup_op(float v) {
    return OP == 0u ? subgroupAdd(v) : (OP == 1u ? subgroupMin(v) : subgroupMax(v));
}

void main() {
    float r = subgroup_op(sequential());
    if (subgroupElect()) {
        s[gl_SubgroupID] = r;
    }
    barrier();
    if (gl_SubgroupID == 0) {
        float w = identity();
        for (uint i = gl_SubgroupInvocationID; i < gl_NumSubgroups; i += gl_SubgroupSize) {
            w = combine(w, s[i]);
        }
        w = subgroup_op(w);
        if (subgroupElect()) {
            y[gl_WorkGroupID.x] = w;
        }
    }
}
