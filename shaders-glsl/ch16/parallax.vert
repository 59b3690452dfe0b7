#version 450
// Sec. 16.7: the vectors to the eye and to the light in the tangent space of the quad (as the
// bump-mapping vertex shader, ch16/bump.glsl), for the parallax methods of the fragment shader.
#include "transform.glsl"
#include "ch16/bump.glsl"

layout(location = 0) in vec3 pos;
layout(location = 1) in vec2 texCoord;
layout(location = 2) in vec3 normal;
layout(location = 3) in vec3 tangent;
layout(location = 4) in vec3 binormal;

layout(set = 0, binding = 0) uniform Relief {
    vec4 light;  // xyz eye-space light position
    vec4 params; // x scale, y bias, z steps, w texture repeats
} relief;

layout(location = 0) out vec3 l;
layout(location = 1) out vec3 v;
layout(location = 2) out vec2 tex;

void main() {
    vec3 p = vec3(transform.mv * vec4(pos, 1.0));
    mat3 nm = mat3(transform.mv);
    tangent_light_view(p, relief.light.xyz, vec3(0.0), normalize(nm * tangent),
                       normalize(nm * binormal), normalize(nm * normal), l, v);
    tex = texCoord * relief.params.w;
    gl_Position = transform.mvp * vec4(pos, 1.0);
}
