#version 450
// Splatting indirect illumination (16.17), selecting the secondary lights: one per stratum of
// a k x k grid over the reflective shadow map (at most 64: the book's "64 or less", spread
// evenly over the map's image of the lit surfaces), the texel at the stratum's centre standing
// for all of it: its position rebuilt from the depth, its normal, and the flux of its texel
// times the stratum's texel count. Its splat radius is where its largest possible
// contribution, max(flux) * scale / (pi d^2), falls to epsilon; 0 where the texel saw nothing.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 2) uniform sampler2D rsmDepth;
layout(set = 0, binding = 3) uniform sampler2D rsmNormal;
layout(set = 0, binding = 4) uniform sampler2D rsmFlux;
#define VPL_WRITER
#include "ch16/splat-common.glsl"

const float PI = 3.14159265358979;

void main() {
    int k = int(splat.params.w);
    ivec2 s = ivec2(gl_GlobalInvocationID.xy);
    if (s.x >= k || s.y >= k) {
        return;
    }
    uint i = uint(s.y * k + s.x);
    ivec2 size = textureSize(rsmDepth, 0);
    ivec2 stratum = size / k;
    ivec2 t = s * stratum + stratum / 2;
    vec4 nr = texelFetch(rsmNormal, t, 0);
    if (nr.w == 0.0) {
        vpls[i].position = vec4(0.0);
        vpls[i].normal = vec4(0.0);
        vpls[i].flux = vec4(0.0);
        return;
    }
    vec2 tuv = (vec2(t) + 0.5) / vec2(size);
    vec4 w = splat.invLightViewProj * vec4(tuv * 2.0 - 1.0, texelFetch(rsmDepth, t, 0).r, 1.0);
    vec3 flux = texelFetch(rsmFlux, t, 0).rgb * float(stratum.x * stratum.y);
    float peak = max(flux.r, max(flux.g, flux.b)) * splat.params.x / PI;
    float radius = sqrt(peak / splat.params.z);
    vpls[i].position = vec4(w.xyz / w.w, radius);
    vpls[i].normal = vec4(nr.xyz, 0.0);
    vpls[i].flux = vec4(flux, 0.0);
}
