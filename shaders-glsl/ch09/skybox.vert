#version 450
// 9.10, the inside of the cube-mapped cube: the cube [-1,1]^3 around the eye, turned by the
// view's rotation only (so it never gets nearer), its object-space position the lookup
// direction. z = w puts it on the far plane, behind everything.
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 0) out vec3 vDir;

void main() {
    vDir = position;
    gl_Position = (transform.mvp * vec4(position, 1.0)).xyww;
}
