// Reflective shadow maps (16.16): the bindings the low-resolution gather and the composite
// share, and the G-buffer point in world space.
#include "gbuffer-kit.glsl"

layout(set = 0, binding = 0) uniform sampler2D normalDepth;
layout(set = 0, binding = 2) uniform sampler2D rsmDepth;
layout(set = 0, binding = 3) uniform sampler2D rsmNormal;
layout(set = 0, binding = 4) uniform sampler2D rsmFlux;
layout(set = 0, binding = 6) uniform Rsm {
    mat4 lightViewProj;
    mat4 invLightViewProj;
    mat4 invView;    // eye -> world
    vec4 frustum;    // tanHalf.xy, image size
    vec4 light;      // xyz unit direction to the light (world), w irradiance E
    vec4 gather;     // radius (map uv), sample count, disc area in texels R^2, indirect scale
    vec4 check;      // distance threshold (world), normal cosine threshold, unused, min d^2
    vec4 shading;    // shadow bias, PCF radius, ambient, normal offset (world)
    vec4 low;        // low-resolution size xy, unused
} rsm;
layout(std430, set = 0, binding = 7) readonly buffer Samples {
    vec4 samples[];  // xy offset in the unit disc, z weight
};

#include "ch16/rsm-gather.glsl"

// The world point and normal the G-buffer holds at pixel `px`; false for background.
bool worldAt(ivec2 px, out vec3 p, out vec3 n) {
    vec4 g = texelFetch(normalDepth, px, 0);
    if (g.w >= 0.0) {
        return false;
    }
    vec3 e = eyeFromZ(vec2(px) + 0.5, rsm.frustum.zw, g.w, rsm.frustum.xy);
    p = (rsm.invView * vec4(e, 1.0)).xyz;
    n = normalize(mat3(rsm.invView) * g.xyz);
    return true;
}

// The full-resolution pixel a low-resolution texel stands for: the one at its centre.
ivec2 lowPixel(ivec2 q) {
    return min(ivec2((vec2(q) + 0.5) * rsm.frustum.zw / rsm.low.xy), ivec2(rsm.frustum.zw) - 1);
}
