#version 450
// 17.5: the particles drawn with GL_POINTS from the buffer the compute pass just wrote (here:
// one VkBuffer with STORAGE and VERTEX usage, a barrier between the dispatch and the draw).
layout(location = 0) in vec3 pos;
layout(location = 0) out vec3 boxPos;
layout(push_constant) uniform Push { mat4 mvp; } p;

void main() {
    gl_Position = p.mvp * vec4(pos, 1.0);
    gl_PointSize = 1.0;
    boxPos = pos;
}
