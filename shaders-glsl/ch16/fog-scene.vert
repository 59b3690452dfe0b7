#version 450
// Sec. 16.2: the scene under the fog. Each draw's gl_InstanceIndex (its firstInstance) picks
// its colour in the uniform block; object-space xy for the ground's checker.
#include "transform.glsl"

layout(location = 0) in vec3 pos;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 n;
layout(location = 1) out vec3 p;
layout(location = 2) flat out int object;
layout(location = 3) out vec2 ground;

void main() {
    p = vec3(transform.mv * vec4(pos, 1.0));
    n = mat3(transform.mv) * normal;
    object = gl_InstanceIndex;
    ground = pos.xy;
    gl_Position = transform.mvp * vec4(pos, 1.0);
}
