#version 450
// The book's mesh vertex (9.9): locations 0 position, 1 texcoord, 2 normal (3/4 tangent frame).
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vPosEye = p.xyz;
    vTex = texcoord;
    // Normal matrix: inverse transpose of the upper 3x3 of mv (9.10).
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    gl_Position = transform.mvp * vec4(position, 1.0);
}
