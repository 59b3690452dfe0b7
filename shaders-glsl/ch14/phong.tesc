#version 450
// 14.6, Phong tessellation: the control shader copies each corner's position and normal.
#include "tri-levels.glsl"

layout(vertices = 3) out;
layout(location = 0) in vec3 vPos[];
layout(location = 1) in vec3 vNormal[];
layout(location = 0) out vec3 tPos[];
layout(location = 1) out vec3 tNormal[];

void main() {
    tPos[gl_InvocationID] = vPos[gl_InvocationID];
    tNormal[gl_InvocationID] = vNormal[gl_InvocationID];
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    setLevels();
}
