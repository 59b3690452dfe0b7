#version 450
// Light pre-pass (16.14): the vertex stage of both geometry passes. Both pipelines run this one
// module on the same vertices, so the second pass's depth test (EQUAL against the first pass's
// depth) passes exactly on the surfaces the first one stored. (`invariant gl_Position` would
// say so to the compiler, but glslang decorates the gl_PerVertex member, which Mesa's SPIR-V
// front end rejects with a warning and ignores.)
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vNormalEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) flat out uint vMaterial;
layout(location = 3) out vec3 vPosEye;

void main() {
    vec4 p = transform.mv * vec4(position, 1.0);
    vPosEye = p.xyz;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    vTex = texcoord;
    vMaterial = uint(gl_InstanceIndex);
    gl_Position = transform.mvp * vec4(position, 1.0);
}
