#version 450
// One step (k, j) of the bitonic network with j >= 512, whose pairs span blocks: one
// invocation a pair, straight from and to the buffer (a barrier between steps is the host's).
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) buffer Data { uint d[]; };
layout(push_constant) uniform Push { uint k; uint j; } p;

void main() {
    uint t = gl_GlobalInvocationID.x;
    uint lo = 2u * p.j * (t / p.j) + t % p.j;
    uint hi = lo + p.j;
    bool ascending = (lo & p.k) == 0u;
    uint a = d[lo], b = d[hi];
    if ((a > b) == ascending) {
        d[lo] = b;
        d[hi] = a;
    }
}
