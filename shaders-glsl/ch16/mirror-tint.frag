#version 450
// Sec. 16.1: the stencil mirror's tint, blended over the reflection the stencil let through
// (and, with colour writes off, the polygon that marks the stencil).
layout(set = 0, binding = 0) uniform Mirror {
    vec4 tint;   // rgb, a
    vec4 params; // x time (unused here)
} mirror;

layout(location = 0) in vec4 proj;
layout(location = 1) in vec3 obj;
layout(location = 0) out vec4 color;

void main() {
    color = mirror.tint;
}
