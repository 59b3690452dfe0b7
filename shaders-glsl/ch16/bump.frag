#version 450
// Sec. 16.4: the book's bump-mapping fragment shader: the normal from the normal map (16.3),
// diffuse * max(n.l, 0) + max(n.h, 0)^p in tangent space (ch16/bump.glsl). SHOW (constant_id
// 0): 0 bump-mapped, 1 the same lighting with the unperturbed normal (0, 0, 1), 2 the decoded
// normal as a colour (16.2).
#include "ch16/bump.glsl"

layout(constant_id = 0) const int SHOW = 0;

layout(set = 0, binding = 0) uniform Bump {
    vec4 light;
    vec4 params; // x specular power
} bump;
layout(set = 0, binding = 1) uniform sampler2D normalMap;
layout(set = 0, binding = 2) uniform sampler2D diffuseMap;

layout(location = 0) in vec3 l;
layout(location = 1) in vec3 v;
layout(location = 2) in vec2 tex;
layout(location = 0) out vec4 color;

void main() {
    vec3 map = SHOW == 1 ? vec3(0.5, 0.5, 1.0) : texture(normalMap, tex).rgb;
    if (SHOW == 2) {
        color = vec4(0.5 * decode_normal(map) + 0.5, 1.0);
        return;
    }
    vec3 diffuse = texture(diffuseMap, tex).rgb;
    color = vec4(bump_shade(map, diffuse, l, v, bump.params.x), 1.0);
}
