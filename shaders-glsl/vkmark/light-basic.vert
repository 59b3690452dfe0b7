#version 450
// vkmark light-basic (Gouraud): per-vertex diffuse from a light fixed in eye space.
#include "vkmark/model.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec4 vColor;

void main() {
    vec3 n = normalize(mat3(frame.mv) * normal);
    vec3 l = normalize(vec3(20.0, -20.0, 10.0));
    vColor = vec4(max(dot(n, l), 0.0) * material.diffuse.rgb, material.diffuse.a);
    gl_Position = frame.mvp * vec4(position, 1.0);
}
