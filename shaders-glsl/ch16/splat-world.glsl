// Splatting indirect illumination (16.17): the G-buffer point of a pixel in world space.
// Needs splat-common.glsl.
#include "gbuffer-kit.glsl"

layout(set = 0, binding = 0) uniform sampler2D normalDepth;

bool worldAt(ivec2 px, out vec3 p, out vec3 n) {
    vec4 g = texelFetch(normalDepth, px, 0);
    if (g.w >= 0.0) {
        return false;
    }
    vec3 e = eyeFromZ(vec2(px) + 0.5, splat.frustum.zw, g.w, splat.frustum.xy);
    p = (splat.invView * vec4(e, 1.0)).xyz;
    n = normalize(mat3(splat.invView) * g.xyz);
    return true;
}
