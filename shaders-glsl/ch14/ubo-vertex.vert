#version 450
// 14.5, program 2: the same Lighting block read per vertex (Gouraud: the colour computed at the
// vertices and interpolated), bound from the same buffer.
#include "transform.glsl"
#include "lighting-block.glsl"

layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;
layout(location = 0) out vec3 vColor;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vec3 n = normalize(transpose(inverse(mat3(transform.mv))) * normal);
    vColor = shade(n, p.xyz);
    gl_Position = transform.mvp * vec4(position, 1.0);
}
