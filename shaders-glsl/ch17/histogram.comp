#version 450
// Histogram of u32 keys with atomics. PRIVATE (default): each workgroup counts into its own
// copy in shared memory (atomicAdd on `shared`, contention only inside the workgroup) and
// adds its non-zero bins to the global histogram at the end; otherwise every key is one
// atomicAdd on the global buffer (all keys equal: every invocation on one address). The
// invocations stride over the keys (a fixed grid covers any n).
layout(local_size_x = 256) in;
layout(constant_id = 0) const uint BINS = 256;
layout(constant_id = 1) const bool PRIVATE = true;
layout(set = 0, binding = 0) readonly buffer Keys { uint keys[]; };
layout(set = 0, binding = 1) buffer Hist { uint h[]; };
layout(push_constant) uniform Push { uint n; } p;

shared uint lh[BINS];

void main() {
    uint t = gl_LocalInvocationID.x;
    if (PRIVATE) {
        for (uint i = t; i < BINS; i += 256u) {
            lh[i] = 0u;
        }
        barrier();
    }
    uint stride = gl_NumWorkGroups.x * 256u;
    for (uint i = gl_GlobalInvocationID.x; i < p.n; i += stride) {
        uint k = keys[i];
        if (k < BINS) {
            if (PRIVATE) {
                atomicAdd(lh[k], 1u);
            } else {
                atomicAdd(h[k], 1u);
            }
        }
    }
    if (PRIVATE) {
        barrier();
        for (uint i = t; i < BINS; i += 256u) {
            uint c = lh[i];
            if (c != 0u) {
                atomicAdd(h[i], c);
            }
        }
    }
}
