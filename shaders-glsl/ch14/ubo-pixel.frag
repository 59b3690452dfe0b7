#version 450
// 14.5, program 1: the Lighting block read per fragment (Blinn-Phong per pixel).
#include "lighting-block.glsl"

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) n = -n;
    color = vec4(shade(n, vPosEye), 1.0);
}
