#version 450
// The mesh vertex of the 18.5 solid textures: common/mesh.vert's eye-space outputs plus the
// object-space position, which the shaders texture by (the texture moves with the object).
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;
layout(location = 3) out vec3 vObject;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vPosEye = p.xyz;
    vTex = texcoord;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    vObject = position;
    gl_Position = transform.mvp * vec4(position, 1.0);
}
