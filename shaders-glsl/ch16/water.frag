#version 450
// Sec. 16.12, (16.26): C = c_w(theta)(1 - F) + F c_sky + max(r.l, 0)^k, in world space (z up).
// The normal is the gradient of the same noise height (central differences, plus a finer
// octave of ripples); theta the angle between it and v; c_w = c1 cos(theta) + c2 (1 - cos(theta))
// the water's own colour (c1 deep blue looking down, c2 lighter green-blue at grazing angles,
// the refracted light of the water body); F Schlick's Fresnel term for water (eta = 1/1.33);
// c_sky the environment cube along the reflected ray r; the sun's glint with exponent k.
#include "ch16/water.glsl"
#include "ch16/refraction.glsl"

layout(push_constant) uniform Transform {
    mat4 vp;
    vec4 params; // x time, y wave height
} pc;

layout(set = 0, binding = 0) uniform Water {
    vec4 eye;   // xyz world eye
    vec4 sun;   // xyz unit direction to the sun, w glint exponent k
    vec4 deep;  // c1
    vec4 grazing; // c2
} water;
layout(set = 0, binding = 1) uniform sampler3D noise;
layout(set = 0, binding = 2) uniform samplerCube sky;

layout(location = 0) in vec3 p;
layout(location = 0) out vec4 color;

void main() {
    float e = 0.05;
    float t = pc.params.x;
    float w = pc.params.y;
    float hx = water_height(noise, p.xy + vec2(e, 0.0), t, w) - water_height(noise, p.xy - vec2(e, 0.0), t, w);
    float hy = water_height(noise, p.xy + vec2(0.0, e), t, w) - water_height(noise, p.xy - vec2(0.0, e), t, w);
    // Ripples: a finer octave for the normal only.
    vec3 r3 = texture(noise, vec3(p.xy * 0.9 + vec2(0.05, 0.03) * t, 0.15 * t)).rgb - 0.5;
    vec3 n = normalize(vec3(-hx / (2.0 * e) + 0.15 * r3.x, -hy / (2.0 * e) + 0.15 * r3.y, 1.0));
    vec3 v = normalize(water.eye.xyz - p);
    float c = clamp(dot(n, v), 0.0, 1.0);
    vec3 cw = water.deep.rgb * c + water.grazing.rgb * (1.0 - c);
    float F = fresnel_schlick(v, n, 1.0 / 1.33);
    vec3 r = reflect(-v, n);
    r.z = abs(r.z); // a reflection below the horizon (a wave's back) sees the sky, not the ground
    vec3 csky = texture(sky, r).rgb;
    vec3 glint = vec3(pow(max(dot(r, water.sun.xyz), 0.0), water.sun.w));
    color = vec4(cw * (1.0 - F) + F * csky + glint, 1.0);
}
