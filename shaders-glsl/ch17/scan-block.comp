#version 450
// Work-efficient (Blelloch) prefix sum of one block of 2L = 512 u32 in shared memory: an
// up-sweep builds partial sums in a balanced tree (L, L/2, ..., 1 additions), the root is
// saved as the block's total and cleared, and a down-sweep turns the tree into the exclusive
// scan. 2*(2L - 1) additions for 2L elements: O(n), unlike the O(n log n) naive scan. The
// block totals go to `sums`, which the host scans the same way (multi-level), and
// scan-add.comp adds back.
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) buffer Data { uint d[]; };
layout(set = 0, binding = 1) writeonly buffer Sums { uint sums[]; };
layout(push_constant) uniform Push { uint n; uint inclusive; } p;

const uint L = 256;
const uint B = 2 * L;
shared uint s[B];

void main() {
    uint t = gl_LocalInvocationID.x;
    uint base = gl_WorkGroupID.x * B;
    uint i0 = base + t, i1 = base + t + L;
    uint v0 = i0 < p.n ? d[i0] : 0u;
    uint v1 = i1 < p.n ? d[i1] : 0u;
    s[t] = v0;
    s[t + L] = v1;
    uint offset = 1;
    for (uint m = L; m > 0; m >>= 1) {
        barrier();
        if (t < m) {
            s[offset * (2 * t + 2) - 1] += s[offset * (2 * t + 1) - 1];
        }
        offset <<= 1;
    }
    barrier();
    if (t == 0) {
        sums[gl_WorkGroupID.x] = s[B - 1];
        s[B - 1] = 0u;
    }
    for (uint m = 1; m < B; m <<= 1) {
        offset >>= 1;
        barrier();
        if (t < m) {
            uint ai = offset * (2 * t + 1) - 1;
            uint bi = offset * (2 * t + 2) - 1;
            uint left = s[ai];
            s[ai] = s[bi];
            s[bi] += left;
        }
    }
    barrier();
    bool inc = p.inclusive != 0u;
    if (i0 < p.n) {
        d[i0] = s[t] + (inc ? v0 : 0u);
    }
    if (i1 < p.n) {
        d[i1] = s[t + L] + (inc ? v1 : 0u);
    }
}
