#version 450
// Sec. 16.4: the book's bump-mapping vertex shader. The vertex's tangent frame goes to eye space
// by the model-view's upper 3x3 (the model is a rotation, so it is its own normal matrix), and
// the unit vectors to the light and to the eye (at the eye-space origin) go into that tangent
// space (ch16/bump.glsl), interpolated for the fragment shader.
#include "transform.glsl"
#include "ch16/bump.glsl"

layout(location = 0) in vec3 pos;
layout(location = 1) in vec2 texCoord;
layout(location = 2) in vec3 normal;
layout(location = 3) in vec3 tangent;
layout(location = 4) in vec3 binormal;

layout(set = 0, binding = 0) uniform Bump {
    vec4 light;  // xyz eye-space light position
    vec4 params; // x specular power, y texture repeats
} bump;

layout(location = 0) out vec3 l;
layout(location = 1) out vec3 v;
layout(location = 2) out vec2 tex;

void main() {
    vec3 p = vec3(transform.mv * vec4(pos, 1.0));
    mat3 nm = mat3(transform.mv);
    tangent_light_view(p, bump.light.xyz, vec3(0.0), normalize(nm * tangent),
                       normalize(nm * binormal), normalize(nm * normal), l, v);
    tex = texCoord * bump.params.y;
    gl_Position = transform.mvp * vec4(pos, 1.0);
}
