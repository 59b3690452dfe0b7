#version 450
// vkmark light-advanced / light-phong vertex stage: the eye-space normal and position.
#include "vkmark/model.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 vNormal;
layout(location = 1) out vec4 vPos;

void main() {
    vNormal = normalize(mat3(frame.mv) * normal);
    vPos = frame.mv * vec4(position, 1.0);
    gl_Position = frame.mvp * vec4(position, 1.0);
}
