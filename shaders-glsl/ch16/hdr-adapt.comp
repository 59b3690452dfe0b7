#version 450
// Sec. 16.11: the second stage: one workgroup adds the partial sums, L_avg = exp(sum / N) (the
// log average), and adapts the eye's luminance towards it, L <- L + (L_avg - L)(1 - exp(-tau dt))
// (L = L_avg on the first frame); exposure = key / L.
//
// Bindings: 0 readonly buffer of partials; 1 buffer State { L_avg, L_adapted, exposure, N }.
// Push constants: uint partials, uint first, float dt, float tau, float key, float pixels.
// Dispatch (1, 1, 1).
layout(local_size_x = 256) in;

layout(set = 0, binding = 0) readonly buffer Partials { float partials[]; };
layout(set = 0, binding = 1) buffer State { vec4 state; };

layout(push_constant) uniform Push {
    uint count;
    uint first;
    float dt;
    float tau;
    float key;
    float pixels;
} pc;

shared float sums[256];

void main() {
    uint i = gl_LocalInvocationIndex;
    float v = 0.0;
    for (uint k = i; k < pc.count; k += 256u) {
        v += partials[k];
    }
    sums[i] = v;
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1u) {
        if (i < s) {
            sums[i] += sums[i + s];
        }
        barrier();
    }
    if (i == 0u) {
        float avg = exp(sums[0] / pc.pixels);
        float adapted = pc.first != 0u ? avg : state.y + (avg - state.y) * (1.0 - exp(-pc.tau * pc.dt));
        state = vec4(avg, adapted, pc.key / adapted, pc.pixels);
    }
}
