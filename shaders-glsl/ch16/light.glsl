// The lighting pass of deferred shading (16.13): reads one G-buffer layout (LAYOUT_A/B/C) as
// input attachments (SUBPASS: the same render pass) or as sampled images (separate passes),
// rebuilds the eye-space point and shades it with common/deferred.glsl. The output's alpha is
// the surface's alpha from the G-buffer (1 but on the transparent surface of the transparency
// trick), which the composite pass reads back from the lit image (deferred.rs, "Transparency").
#include "ch16/light-common.glsl"
#include "ch16/view.glsl"

#ifdef SUBPASS
layout(input_attachment_index = 0, set = 0, binding = 0) uniform subpassInput g0;
layout(input_attachment_index = 1, set = 0, binding = 1) uniform subpassInput g1;
#ifdef LAYOUT_B
layout(input_attachment_index = 2, set = 0, binding = 2) uniform subpassInput g2;
#endif
#ifdef DEPTH_Z
layout(input_attachment_index = 2, set = 0, binding = 3) uniform subpassInput gDepth;
#endif
#define FETCH(t) subpassLoad(t)
#else
layout(set = 0, binding = 0) uniform sampler2D g0;
layout(set = 0, binding = 1) uniform sampler2D g1;
#ifdef LAYOUT_B
layout(set = 0, binding = 2) uniform sampler2D g2;
#endif
#ifdef DEPTH_Z
layout(set = 0, binding = 3) uniform sampler2D gDepth;
#endif
#define FETCH(t) texelFetch(t, ivec2(gl_FragCoord.xy), 0)
#endif

layout(location = 0) out vec4 outColor;

const vec3 BACKGROUND = vec3(0.02, 0.025, 0.04);

void main() {
    vec3 p, n, albedo;
    float ks, power, alpha;
    bool covered;
#if defined(LAYOUT_A)
    vec4 a = FETCH(g0);
    vec4 b = FETCH(g1);
    // Layout A stores no material: the book shades it grey. Alpha is in the normal's w; below 1
    // it also marks the transparent material, whose colour comes from the View block.
    covered = a.w > 0.5;
    p = a.xyz;
    n = normalize(b.xyz);
    alpha = b.w;
    albedo = alpha < 1.0 ? view.transparent.rgb : vec3(0.8);
    ks = DEFERRED_KS;
    power = 40.0;
#elif defined(LAYOUT_B)
    vec4 a = FETCH(g0);
    vec4 b = FETCH(g1);
    vec4 c = FETCH(g2);
    covered = a.w > 0.5;
    p = a.xyz;
    n = normalize(b.xyz);
    alpha = b.w;
    albedo = c.rgb;
    ks = DEFERRED_KS;
    power = c.a;
#else
    vec4 a = FETCH(g0);
    vec4 c = FETCH(g1);
    covered = c.a > 0.5;
    n = decodeNormal(a.yz);
    // The k_s channel: k_s >= 0 on opaque surfaces, -alpha on the transparent one.
    alpha = a.w < 0.0 ? -a.w : 1.0;
    ks = a.w < 0.0 ? TRANSPARENT_KS : a.w;
    albedo = c.rgb;
    power = c.a;
    // The ray through this pixel to the far plane (Fig. 16.33); the point is ray * z / ray.z.
    vec2 ndc = gl_FragCoord.xy / view.params.zw * 2.0 - 1.0;
    vec4 r = view.invProj * vec4(ndc, 1.0, 1.0);
#ifdef DEPTH_Z
    float z = zEyeFromDepth(FETCH(gDepth).r, view.params.x, view.params.y);
#else
    float z = a.x;
#endif
    p = positionFromRay(r.xyz / r.w, z);
#endif
    if (pc.mode == 2u) {
        if (!covered) {
            discard;
        }
        outColor = vec4(shadeLight(p, n, albedo, ks, power, lights[pc.light]), 0.0);
        return;
    }
    if (!covered) {
        outColor = vec4(BACKGROUND, 1.0);
        return;
    }
    vec3 sum = DEFERRED_AMBIENT * albedo;
    if (pc.mode == 0u) {
        for (uint i = 0u; i < pc.count; ++i) {
            sum += shadeLight(p, n, albedo, ks, power, lights[i]);
        }
    }
    outColor = vec4(sum, alpha);
}
