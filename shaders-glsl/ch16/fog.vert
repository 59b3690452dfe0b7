#version 450
// Sec. 16.2: the fog polygon (the top face of the fog slab), its eye-space position A for
// (16.1).
#include "transform.glsl"

layout(location = 0) in vec3 pos;
layout(location = 0) out vec3 a;

void main() {
    a = vec3(transform.mv * vec4(pos, 1.0));
    gl_Position = transform.mvp * vec4(pos, 1.0);
}
