#version 450
// Sec. 16.7: the parallax methods (ch16/parallax.glsl; METHOD, constant_id 0: 0 parallax,
// 1 offset-limited, 2 steep, 3 POM, 4 cone step) find the texture coordinates the view ray
// reaches in the relief; the relief is shaded there with the normal of its height field
// (central differences) and coloured by height. SHOW (constant_id 1): 0 shaded, 1 the height
// reached as grey.
#include "ch16/parallax.glsl"

layout(constant_id = 0) const int METHOD = 3;
layout(constant_id = 1) const int SHOW = 0;

layout(set = 0, binding = 0) uniform Relief {
    vec4 light;
    vec4 params; // x scale, y bias, z steps
} relief;
layout(set = 0, binding = 1) uniform sampler2D heights;
layout(set = 0, binding = 2) uniform sampler2D cones;

layout(location = 0) in vec3 l;
layout(location = 1) in vec3 v;
layout(location = 2) in vec2 tex;
layout(location = 0) out vec4 color;

void main() {
    float scale = relief.params.x;
    vec3 hit = parallax_method(METHOD, heights, cones, tex, normalize(v), scale,
                               relief.params.y, int(relief.params.z));
    if (SHOW == 1) {
        color = vec4(vec3(hit.z), 1.0);
        return;
    }
    vec2 e = 1.0 / vec2(textureSize(heights, 0));
    float dx = height_at(heights, hit.xy + vec2(e.x, 0.0)) - height_at(heights, hit.xy - vec2(e.x, 0.0));
    float dy = height_at(heights, hit.xy + vec2(0.0, e.y)) - height_at(heights, hit.xy - vec2(0.0, e.y));
    vec3 n = normalize(vec3(-dx * scale / (2.0 * e.x), -dy * scale / (2.0 * e.y), 1.0));
    vec3 ln = normalize(l);
    vec3 h = normalize(ln + normalize(v));
    float height = height_at(heights, hit.xy);
    vec3 albedo = mix(vec3(0.35, 0.2, 0.12), vec3(0.9, 0.78, 0.55), height);
    vec3 c = albedo * (0.15 + max(dot(n, ln), 0.0)) + vec3(0.4 * pow(max(dot(n, h), 0.0), 40.0));
    color = vec4(c, 1.0);
}
