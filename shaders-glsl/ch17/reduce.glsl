// Shared part of the reductions: the operation (a specialization constant: 0 sum, 1 min,
// 2 max), its identity, and each invocation's sequential pass over K elements, strided by
// the workgroup size so that neighbouring invocations read neighbouring elements.
layout(local_size_x = 256) in;
layout(constant_id = 0) const uint OP = 0;
layout(set = 0, binding = 0) readonly buffer In { float x[]; };
layout(set = 0, binding = 1) writeonly buffer Out { float y[]; };
layout(push_constant) uniform Push { uint n; } p;

const uint L = 256; // invocations a workgroup
const uint K = 8;   // elements an invocation reduces before the tree

float identity() {
    // +inf for min, -inf for max: the result of an empty min/max, and harmless padding.
    return OP == 0u ? 0.0 : (OP == 1u ? uintBitsToFloat(0x7f800000u) : uintBitsToFloat(0xff800000u));
}

float combine(float a, float b) {
    return OP == 0u ? a + b : (OP == 1u ? min(a, b) : max(a, b));
}

float sequential() {
    uint base = gl_WorkGroupID.x * L * K + gl_LocalInvocationID.x;
    float v = identity();
    for (uint j = 0; j < K; j++) {
        uint i = base + j * L;
        if (i < p.n) {
            v = combine(v, x[i]);
        }
    }
    return v;
}
