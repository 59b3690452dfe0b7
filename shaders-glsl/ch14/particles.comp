#version 450
// 14.3's particle rule as a compute shader (the twin of the transform-feedback technique):
// one invocation a particle, state ping-ponged between two pairs of storage buffers of packed
// xyz floats (the layout the vertex stage then reads as R32G32B32 at a 12-byte stride).
#include "particles.glsl"
#include "particle-rule.glsl"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) readonly buffer PosIn { float p[]; } posIn;
layout(set = 0, binding = 1) readonly buffer VelIn { float v[]; } velIn;
layout(set = 0, binding = 2) writeonly buffer PosOut { float p[]; } posOut;
layout(set = 0, binding = 3) writeonly buffer VelOut { float v[]; } velOut;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= particles.count) {
        return;
    }
    vec3 pos = vec3(posIn.p[3u * i], posIn.p[3u * i + 1u], posIn.p[3u * i + 2u]);
    vec3 vel = vec3(velIn.v[3u * i], velIn.v[3u * i + 1u], velIn.v[3u * i + 2u]);
    vec3 np;
    vec3 nv;
    particleStep(pos, vel, particles.dt, particles.box.xyz, particles.cornerFix != 0, np, nv);
    for (uint c = 0u; c < 3u; c++) {
        posOut.p[3u * i + c] = np[c];
        velOut.v[3u * i + c] = nv[c];
    }
}
