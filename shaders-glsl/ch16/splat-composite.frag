#version 450
// Splatting indirect illumination (16.17), the composite on top of the deferred G-buffer:
// direct light with the kit's PCF shadow, ambient, and the splatted irradiance E as diffuse
// albedo * E / pi * scale. SHOW: 0 the image, 1 the indirect light, 2 the irradiance E (the
// check's), 3 the fraction of the splats that cover each pixel (grey).
#include "ch16/splat-common.glsl"
#include "ch16/splat-world.glsl"
#include "shadow.glsl"

layout(constant_id = 0) const int SHOW = 0;
layout(set = 0, binding = 1) uniform sampler2D albedo;
layout(set = 0, binding = 2) uniform sampler2D rsmDepth;
layout(set = 0, binding = 5) uniform sampler2D indirect;

layout(location = 0) out vec4 outColor;

const vec3 BACKGROUND = vec3(0.55, 0.6, 0.68);
const float PI = 3.14159265358979;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 e = texelFetch(indirect, px, 0);
    if (SHOW == 3) {
        outColor = vec4(vec3(e.a / (splat.params.w * splat.params.w)), 1.0);
        return;
    }
    vec3 p, n;
    if (!worldAt(px, p, n)) {
        // Not `SHOW == 2 ? vec3(0.0) : BACKGROUND`: with a specialization constant and two
        // constants glslang folds that into a spec-constant OpSelect of a scalar condition on
        // vectors, which Mesa applies to the first component only.
        outColor = vec4(BACKGROUND, 1.0);
        if (SHOW == 2) {
            outColor = vec4(0.0, 0.0, 0.0, 1.0);
        }
        return;
    }
    if (SHOW == 2) {
        outColor = vec4(e.rgb, 1.0);
        return;
    }
    vec3 a = texelFetch(albedo, px, 0).rgb;
    float lit = shadowPcf(rsmDepth, splat.lightViewProj, p + n * splat.shading.w,
                          splat.shading.x, int(splat.shading.y));
    vec3 direct = a * splat.light.w * max(dot(n, splat.light.xyz), 0.0) * lit;
    vec3 ind = a * e.rgb / PI * splat.params.x;
    outColor = vec4(SHOW == 1 ? ind : a * splat.shading.z + direct + ind, 1.0);
}
