#version 450
// Geometry pass (16.13): the book's mesh vertex plus a material index taken from the draw's
// firstInstance (0 the knot, 1 the ground), passed flat to the G-buffer writers.
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;
layout(location = 3) flat out uint vMaterial;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vPosEye = p.xyz;
    vTex = texcoord;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    vMaterial = uint(gl_InstanceIndex);
    gl_Position = transform.mvp * vec4(position, 1.0);
}
