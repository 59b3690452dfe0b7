#version 450
// Sec. 16.12: a grid in z = 0 moved up and down by the noise octaves (ch16/water.glsl).
#include "ch16/water.glsl"

layout(push_constant) uniform Transform {
    mat4 vp;     // clip from world
    vec4 params; // x time, y wave height
} pc;

layout(set = 0, binding = 1) uniform sampler3D noise;

layout(location = 0) in vec3 pos;
layout(location = 0) out vec3 p;

void main() {
    p = vec3(pos.xy, water_height(noise, pos.xy, pc.params.x, pc.params.y));
    gl_Position = pc.vp * vec4(p, 1.0);
}
