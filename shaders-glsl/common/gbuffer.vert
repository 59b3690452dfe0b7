#version 450
// The kit's G-buffer geometry pass (kit/gbuffer.rs): eye-space position and normal, the
// object-space position (for the checker) and the draw's material, its firstInstance.
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec3 vNormalEye;
layout(location = 2) out vec3 vObject;
layout(location = 3) flat out uint vMaterial;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vPosEye = p.xyz;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    vObject = position;
    vMaterial = uint(gl_InstanceIndex);
    gl_Position = transform.mvp * vec4(position, 1.0);
}
