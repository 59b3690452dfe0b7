#version 450
// The kit's reflective shadow map pass (kit/shadow.rs, 16.16): mvp is the light's
// view-projection times the model, mv the model (world space).
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vNormalWorld;
layout(location = 1) out vec3 vObject;
layout(location = 2) flat out uint vMaterial;

void main() {
    vNormalWorld = transpose(inverse(mat3(transform.mv))) * normal;
    vObject = position;
    vMaterial = uint(gl_InstanceIndex);
    gl_Position = transform.mvp * vec4(position, 1.0);
}
