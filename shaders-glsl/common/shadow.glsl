// Shadow-map lookups (kit/shadow.rs). Included only; needs #version 450.
#ifndef ASHLAR_SHADOW_GLSL
#define ASHLAR_SHADOW_GLSL

// Percentage-closer filtering: the fraction of the (2r+1)^2 map texels around world point
// `world`'s projection by `lightViewProj` whose stored depth is at least its own minus `bias`
// (lit). Outside the map: lit.
float shadowPcf(sampler2D map, mat4 lightViewProj, vec3 world, float bias, int r) {
    vec4 c = lightViewProj * vec4(world, 1.0);
    vec3 ndc = c.xyz / c.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) {
        return 1.0;
    }
    ivec2 size = textureSize(map, 0);
    ivec2 centre = min(ivec2(uv * vec2(size)), size - 1);
    float lit = 0.0;
    for (int y = -r; y <= r; y++) {
        for (int x = -r; x <= r; x++) {
            ivec2 q = clamp(centre + ivec2(x, y), ivec2(0), size - 1);
            lit += texelFetch(map, q, 0).r >= ndc.z - bias ? 1.0 : 0.0;
        }
    }
    return lit / float((2 * r + 1) * (2 * r + 1));
}

#endif
