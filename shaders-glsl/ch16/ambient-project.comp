#version 450
// Ambient cubes (16.15), the update's downsampling to 1x1: for cube `gl_WorkGroupID.x` and
// face k = `gl_WorkGroupID.y`, C_k = (1/pi) * sum over all six faces' texels of
// L * max(d . axis_k, 0) * dOmega (d the texel's direction, dOmega its exact solid angle:
// common/cubemap.glsl), the cosine-weighted hemisphere integral of renderer::lighting::env's
// AmbientCube, so a constant radiance gives itself on every face. 64 threads stride the
// texels; shared memory sums them.
#include "cubemap.glsl"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform sampler2DArray radiance;
layout(std430, set = 0, binding = 1) buffer Faces {
    vec4 faces[];  // [cube * 6 + k]: rgb
};

shared vec3 partial[64];

const float PI = 3.14159265358979;
const vec3 AXES[6] = vec3[6](vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0),
                             vec3(0, 0, 1), vec3(0, 0, -1));

void main() {
    uint cube = gl_WorkGroupID.x;
    uint k = gl_WorkGroupID.y;
    uint size = uint(textureSize(radiance, 0).x);
    uint texels = 6u * size * size;
    vec3 sum = vec3(0.0);
    for (uint idx = gl_LocalInvocationID.x; idx < texels; idx += 64u) {
        uint face = idx / (size * size);
        uvec2 ij = uvec2(idx % size, (idx / size) % size);
        vec3 d = cube_texel_dir(face, ij, size);
        float c = max(dot(d, AXES[k]), 0.0);
        if (c > 0.0) {
            vec3 L = texelFetch(radiance, ivec3(ij, int(cube * 6u + face)), 0).rgb;
            sum += L * (c * cube_texel_solid_angle(ij, size));
        }
    }
    partial[gl_LocalInvocationID.x] = sum;
    barrier();
    for (uint s = 32u; s > 0u; s >>= 1) {
        if (gl_LocalInvocationID.x < s) {
            partial[gl_LocalInvocationID.x] += partial[gl_LocalInvocationID.x + s];
        }
        barrier();
    }
    if (gl_LocalInvocationID.x == 0u) {
        faces[cube * 6u + k] = vec4(partial[0] / PI, 0.0);
    }
}
