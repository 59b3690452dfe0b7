#version 450
// SSAO (16.9): the G-buffer lit by one point light plus an ambient term scaled by the
// (blurred, possibly half-resolution and then bilinearly upsampled) AO. SHOW: 0 the lit image,
// 1 the AO alone (grey), 2 the lit image without AO (to compare).
#include "gbuffer-kit.glsl"

layout(constant_id = 0) const int SHOW = 0;
layout(set = 0, binding = 0) uniform sampler2D normalDepth;
layout(set = 0, binding = 1) uniform sampler2D albedo;
layout(set = 0, binding = 2) uniform sampler2D ao;
layout(set = 0, binding = 3) uniform View {
    vec4 light;    // xyz eye-space light position, w intensity
    vec4 frustum;  // tanHalf.xy, image size
    vec4 ambient;  // rgb ambient light
} view;

layout(location = 0) out vec4 outColor;

const vec3 BACKGROUND = vec3(0.55, 0.6, 0.68);

void main() {
    vec2 size = view.frustum.zw;
    float occlusion = texture(ao, gl_FragCoord.xy / size).r;
    if (SHOW == 1) {
        outColor = vec4(vec3(occlusion), 1.0);
        return;
    }
    vec4 g = texelFetch(normalDepth, ivec2(gl_FragCoord.xy), 0);
    if (g.w >= 0.0) {
        outColor = vec4(BACKGROUND, 1.0);
        return;
    }
    vec4 a = texelFetch(albedo, ivec2(gl_FragCoord.xy), 0);
    vec3 p = eyeFromZ(gl_FragCoord.xy, size, g.w, view.frustum.xy);
    vec3 n = normalize(g.xyz);
    float k = SHOW == 2 ? 1.0 : occlusion;
    vec3 c = a.rgb * view.ambient.rgb * k
        + pointLight(p, n, a.rgb, a.a, view.light.xyz, vec3(view.light.w));
    outColor = vec4(c, 1.0);
}
