#version 450
// GPU check of common/npr.glsl against renderer::lighting::npr (tests/tests/npr_gpu.rs).
// args[i] = (n.l, n.h, n.v, noise); results[i*5 + k]:
//   0 (toonDiffuse(n.l), toonSpecular(n.h^50), 0, 0)
//   1 gooch, the book's weighting (c 0.6, alpha = beta = 0.45, p 70)
//   2 gooch, warm toward the light
//   3 watercolor      4 watercolor, soft variant
#include "npr.glsl"

layout(local_size_x = 64) in;

layout(set = 0, binding = 0, std430) readonly buffer Args {
    vec4 args[];
};
layout(set = 0, binding = 1, std430) writeonly buffer Results {
    vec4 results[];
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(args.length())) {
        return;
    }
    vec4 a = args[i];
    results[i * 5u + 0u] = vec4(toonDiffuse(a.x), toonSpecular(pow(max(a.y, 0.0), 50.0)), 0.0, 0.0);
    results[i * 5u + 1u] = vec4(gooch(a.x, a.y, vec3(0.6), 0.45, 0.45, 70.0, false), 0.0);
    results[i * 5u + 2u] = vec4(gooch(a.x, a.y, vec3(0.6), 0.45, 0.45, 70.0, true), 0.0);
    results[i * 5u + 3u] = vec4(watercolor(a.x, a.y, a.z, a.w, false), 0.0);
    results[i * 5u + 4u] = vec4(watercolor(a.x, a.y, a.z, a.w, true), 0.0);
}
