#version 450
// The mesh vertex of 9.9 that also hands the fragment shader the untransformed object-space
// position (9.10's 3D and cube textures are indexed by it).
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;
layout(location = 3) out vec3 vPosObject;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vPosEye = p.xyz;
    vTex = texcoord;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    vPosObject = position;
    gl_Position = transform.mvp * vec4(position, 1.0);
}
