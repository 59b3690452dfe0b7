#version 450
// Sum/min/max reduction, shared-memory tree: each workgroup reduces L*K = 2048 elements to
// one (K sequentially an invocation, then log2(L) = 8 halving steps in shared memory with a
// barrier between), written to y[workgroup]; the host repeats on the partials until one is
// left. Depth of the sum: K + log2(L) additions a level.
#include "reduce.glsl"

shared float s[L];

void main() {
    uint t = gl_LocalInvocationID.x;
    s[t] = sequential();
    for (uint m = L / 2; m > 0; m >>= 1) {
        barrier();
        if (t < m) {
            s[t] = combine(s[t], s[t + m]);
        }
    }
    if (t == 0) {
        y[gl_WorkGroupID.x] = s[0];
    }
}
