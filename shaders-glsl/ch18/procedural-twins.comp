#version 450
// GPU check of common/noise.glsl and common/cellular.glsl against renderer::procedural
// (tests/tests/procedural_gpu.rs). args[i] = (x, y, z, w); results[i*SLOTS + k]:
//   0 (noise2(xy), noise3(xyz), noise4(xyzw), fbm3(xyz, 6))
//   1 (turbulence3(xyz, 6), 0, 0, 0)
//   2 noise4c(xyz)
//   3 cellular(xy) Euclidean (F1, F2, F3)      4 Manhattan      5 Minkowski s = 3
#include "ch18/tables.glsl"
#include "noise.glsl"
#include "cellular.glsl"

layout(local_size_x = 64) in;
layout(set = 0, binding = 2, std430) readonly buffer Args {
    vec4 args[];
};
layout(set = 0, binding = 3, std430) writeonly buffer Results {
    vec4 results[];
};

const uint SLOTS = 6u;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(args.length())) {
        return;
    }
    vec4 a = args[i];
    results[i * SLOTS + 0u] = vec4(noise2(a.xy), noise3(a.xyz), noise4(a), fbm3(a.xyz, 6));
    results[i * SLOTS + 1u] = vec4(turbulence3(a.xyz, 6), 0.0, 0.0, 0.0);
    results[i * SLOTS + 2u] = noise4c(a.xyz);
    results[i * SLOTS + 3u] = vec4(cellular(a.xy, 0, 2.0), 0.0);
    results[i * SLOTS + 4u] = vec4(cellular(a.xy, 1, 1.0), 0.0);
    results[i * SLOTS + 5u] = vec4(cellular(a.xy, 2, 3.0), 0.0);
}
