#version 450
// Reflective shadow maps (16.16), the composite: direct light from the directional light with
// the kit's PCF shadow, a small ambient, and the indirect light. Of the 4 nearest texels of
// the low-resolution gather, those whose point lies within `check.x` of this pixel's and whose
// normal is within `check.y` (cosine) of its normal pass; with 3 or 4 passing, the indirect
// irradiance is their bilinear interpolation (weights renormalised over those that pass),
// otherwise the pixel is marked and gathered in full here. Diffuse: albedo * E / pi.
// SHOW: 0 the image, 1 the indirect light alone, 2 the full gather's irradiance E at every
// pixel (the check's), 3 the marked pixels in red over the image, 4 the direct light alone.
#include "ch16/rsm-common.glsl"
#include "shadow.glsl"

layout(constant_id = 0) const int SHOW = 0;
layout(set = 0, binding = 1) uniform sampler2D albedo;
layout(set = 0, binding = 5) uniform sampler2D lowIndirect;

layout(location = 0) out vec4 outColor;

const vec3 BACKGROUND = vec3(0.55, 0.6, 0.68);
const float PI = 3.14159265358979;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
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
        outColor = vec4(gatherIndirect(p, n), 1.0);
        return;
    }
    vec3 a = texelFetch(albedo, px, 0).rgb;
    vec3 l = rsm.light.xyz;
    // Looked up from the point moved along its normal by shading.w (1.5 map texels): the
    // normal offset that keeps a surface from shadowing itself at grazing light.
    float lit = shadowPcf(rsmDepth, rsm.lightViewProj, p + n * rsm.shading.w, rsm.shading.x,
                          int(rsm.shading.y));
    vec3 direct = a * rsm.light.w * max(dot(n, l), 0.0) * lit;

    vec2 t = (vec2(px) + 0.5) / rsm.frustum.zw * rsm.low.xy - 0.5;
    ivec2 i0 = ivec2(floor(t));
    vec2 f = t - vec2(i0);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    int passed = 0;
    for (int k = 0; k < 4; k++) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 q = clamp(i0 + o, ivec2(0), ivec2(rsm.low.xy) - 1);
        vec3 pk, nk;
        if (!worldAt(lowPixel(q), pk, nk)) {
            continue;
        }
        if (distance(p, pk) < rsm.check.x && dot(n, nk) > rsm.check.y) {
            float w = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
            sum += w * texelFetch(lowIndirect, q, 0).rgb;
            weight += w;
            passed++;
        }
    }
    bool marked = passed < 3 || weight <= 0.0;
    vec3 e = marked ? gatherIndirect(p, n) : sum / weight;
    vec3 indirect = a * e / PI * rsm.gather.w;
    vec3 c = a * rsm.shading.z + direct + indirect;
    if (SHOW == 1) {
        c = indirect;
    } else if (SHOW == 3 && marked) {
        c = vec3(1.0, 0.0, 0.0);
    } else if (SHOW == 4) {
        c = direct;
    }
    outColor = vec4(c, 1.0);
}
