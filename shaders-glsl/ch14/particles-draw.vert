#version 450
// 14.3's compute twin: the particles drawn from the buffers the compute shader wrote.
#include "particles.glsl"

layout(location = 0) in vec3 pos;

void main() {
    gl_Position = particles.mvp * vec4(pos, 1.0);
    gl_PointSize = 1.0;
}
