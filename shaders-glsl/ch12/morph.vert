#version 450
// `morph` (12.3): the vertex shader blends the four key shapes by the pushed weights.
#include "morph.glsl"

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void main() {
    vec4 p = vec4(morphPosition(), 1.0);
    mat4 mv = morphMv();
    vec4 e = mv * p;
    vPosEye = e.xyz;
    vTex = vec2(0.0);
    vNormalEye = transpose(inverse(mat3(mv))) * morphNormal();
    gl_Position = morph.mvp * p;
}
