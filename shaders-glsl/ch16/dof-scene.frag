#version 450
// Depth of field (16.10), the scene pass: the G-buffer lit by one point light and an ambient
// term, and in alpha the book's signed, biased blur factor (16.24) as its shader computes it,
// clamp(0.5 + (focalDistance + z) / focalRange, 0, 1) with z the (negative) eye z: 0.5 in
// focus, above in front of the focal plane, below behind it. Background is infinitely far: 0.
#include "gbuffer-kit.glsl"

layout(set = 0, binding = 0) uniform sampler2D normalDepth;
layout(set = 0, binding = 1) uniform sampler2D albedo;
layout(set = 0, binding = 2) uniform View {
    vec4 light;    // xyz eye-space light position, w intensity
    vec4 frustum;  // tanHalf.xy, image size
    vec4 ambient;  // rgb ambient light
    vec4 focus;    // focalDistance, focalRange
} view;

layout(location = 0) out vec4 outColor;

const vec3 BACKGROUND = vec3(0.55, 0.6, 0.68);

void main() {
    vec4 g = texelFetch(normalDepth, ivec2(gl_FragCoord.xy), 0);
    if (g.w >= 0.0) {
        outColor = vec4(BACKGROUND, 0.0);
        return;
    }
    vec4 a = texelFetch(albedo, ivec2(gl_FragCoord.xy), 0);
    vec3 p = eyeFromZ(gl_FragCoord.xy, view.frustum.zw, g.w, view.frustum.xy);
    vec3 c = a.rgb * view.ambient.rgb
        + pointLight(p, normalize(g.xyz), a.rgb, a.a, view.light.xyz, vec3(view.light.w));
    float blur = clamp(0.5 + (view.focus.x + g.w) / view.focus.y, 0.0, 1.0);
    outColor = vec4(c, blur);
}
