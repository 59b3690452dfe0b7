#version 450
// vkmark light-basic-tex: Gouraud diffuse (alpha forced to 1) and the texture coordinates.
#include "vkmark/model.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 texcoord;
layout(location = 0) out vec4 vColor;
layout(location = 1) out vec2 vTex;

void main() {
    vec3 n = normalize(mat3(frame.mv) * normal);
    vec3 l = normalize(vec3(20.0, -20.0, 10.0));
    vColor = vec4(max(dot(n, l), 0.0) * material.diffuse.rgb, 1.0);
    vTex = texcoord;
    gl_Position = frame.mvp * vec4(position, 1.0);
}
