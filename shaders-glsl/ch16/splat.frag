#version 450
// Splatting indirect illumination (16.17): this light's (16.35) irradiance at the pixel's
// G-buffer point, added by blending (ONE, ONE) into the indirect buffer; alpha counts the
// splats covering the pixel.
#include "ch16/splat-common.glsl"
#include "ch16/splat-world.glsl"

layout(location = 0) flat in uint vLight;
layout(location = 0) out vec4 outIrradiance;

void main() {
    vec3 p, n;
    if (!worldAt(ivec2(gl_FragCoord.xy), p, n)) {
        outIrradiance = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    Vpl v = vpls[vLight];
    vec3 d = p - v.position.xyz;
    float d2 = max(dot(d, d), splat.params.y);
    float e = max(dot(d, v.normal.xyz), 0.0) * max(dot(-d, n), 0.0) / (d2 * d2);
    outIrradiance = vec4(v.flux.rgb * e, 1.0);
}
