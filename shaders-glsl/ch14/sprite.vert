#version 450
// 14.2's billboard vertex shader: a point and its size (xyz, w) to clip space, size halved;
// v = -normalize(clip xyz), the direction the sun-quad shader bisects with the sun.
#include "sprites.glsl"

layout(location = 0) in vec4 posSize;
layout(location = 0) out float size;
layout(location = 1) out vec3 v;

void main() {
    gl_Position = sprites.mvp * vec4(posSize.xyz, 1.0);
    size = 0.5 * posSize.w;
    v = -normalize(gl_Position.xyz);
}
