#version 450
// Light pre-pass (16.14), the light pass (16.32): for every light, with the falloff and gating
// of deferred.glsl's shadeLight,
//   L_rgb += I * att * max(n.l, 0)
//   L_a   += lum(I) * att * max(n.l, 0) * max(n.h, 0)^power      (SPECULAR 0, the book's)
//   L_a   += lum(I) * att * max(n.h, 0)^power   where n.l > 0     (SPECULAR 1, deferred's)
// lum = (0.27, 0.67, 0.06) (16.11). The point is rebuilt from z_eye on the pixel's ray
// (Fig. 16.33). SPECULAR 1 makes the image match `deferred`'s Blinn-Phong exactly for one
// light (the chromaticity of (16.34) is then the light's own).
#include "deferred.glsl"

layout(constant_id = 0) const int SPECULAR = 0;
layout(set = 0, binding = 0) uniform sampler2D gbuffer;
layout(std430, set = 0, binding = 1) readonly buffer Lights {
    Light lights[];
};
layout(set = 0, binding = 2) uniform View {
    mat4 invProj;
    vec4 params;  // near, far, width, height
} view;
layout(push_constant) uniform Push {
    uint count;
} pc;

layout(location = 0) out vec4 outLight;

const vec3 LUM = vec3(0.27, 0.67, 0.06);

void main() {
    vec4 g = texelFetch(gbuffer, ivec2(gl_FragCoord.xy), 0);
    if (g.x >= 0.0) {
        outLight = vec4(0.0);
        return;
    }
    vec3 n = decodeNormal(g.yz);
    vec2 ndc = gl_FragCoord.xy / view.params.zw * 2.0 - 1.0;
    vec4 r = view.invProj * vec4(ndc, 1.0, 1.0);
    vec3 p = positionFromRay(r.xyz / r.w, g.x);
    float power = g.w;
    vec3 v = deferredSafeNormalize(-p);
    vec4 sum = vec4(0.0);
    for (uint i = 0u; i < pc.count; ++i) {
        Light L = lights[i];
        vec3 toLight = L.positionRadius.xyz - p;
        float radius = L.positionRadius.w;
        float d = length(toLight);
        if (radius <= 0.0 || d <= 0.0) {
            continue;
        }
        float x = d / radius;
        float w = clamp(1.0 - x * x, 0.0, 1.0);
        float att = w * w;
        vec3 l = toLight * (1.0 / d);
        float nl = dot(n, l);
        if (att <= 0.0 || nl <= 0.0) {
            continue;
        }
        vec3 h = deferredSafeNormalize(l + v);
        float nh = max(dot(n, h), 0.0);
        float spec = nh > 0.0 ? pow(nh, power) : 0.0;
        sum.rgb += L.color.rgb * (att * nl);
        sum.a += dot(L.color.rgb, LUM) * att * spec * (SPECULAR == 0 ? nl : 1.0);
    }
    outLight = sum;
}
