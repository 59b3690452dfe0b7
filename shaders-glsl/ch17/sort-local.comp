#version 450
// Bitonic sort (Batcher), the stages that stay inside one block of 512 keys, in shared
// memory: with k = 0, the whole network for k = 2 ... 512 (each block sorted, alternate blocks
// descending); with k >= 1024, the tail j = 256 ... 1 of stage k (after sort-global.comp's
// j >= 512). Invocation t of step (k, j) compares lo = 2jfloor(t/j) + t mod j with lo + j,
// ascending where (global lo) & k = 0 (renderer::gpgpu::sort, the same arithmetic).
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) buffer Data { uint d[]; };
layout(push_constant) uniform Push { uint k; } p;

const uint L = 256;
shared uint s[2 * L];

void main() {
    uint t = gl_LocalInvocationID.x;
    uint base = gl_WorkGroupID.x * 2 * L;
    s[t] = d[base + t];
    s[t + L] = d[base + t + L];
    uint kfirst = p.k == 0u ? 2u : p.k;
    uint klast = p.k == 0u ? 2u * L : p.k;
    for (uint k = kfirst; k <= klast; k <<= 1) {
        for (uint j = min(k / 2u, L); j > 0u; j >>= 1) {
            barrier();
            uint lo = 2u * j * (t / j) + t % j;
            uint hi = lo + j;
            bool ascending = ((base + lo) & k) == 0u;
            uint a = s[lo], b = s[hi];
            if ((a > b) == ascending) {
                s[lo] = b;
                s[hi] = a;
            }
        }
    }
    barrier();
    d[base + t] = s[t];
    d[base + t + L] = s[t + L];
}
