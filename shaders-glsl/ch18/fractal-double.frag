#version 450
// 18.1 Mandelbrot and Julia sets, fragment version, in double precision (shaderFloat64): one full-screen triangle, the
// orbit per fragment (ch18/fractal.glsl).
#extension GL_ARB_gpu_shader_fp64 : require
#define FRACTAL_DOUBLE 1
layout(constant_id = 0) const int JULIA = 0;
layout(constant_id = 1) const int COLOURING = 0;
layout(constant_id = 2) const int MAX_ITER = 100;

layout(set = 0, binding = 0) uniform sampler2D palette;
layout(set = 0, binding = 1) uniform View {
    vec4 centre;
    vec4 scale;
    vec4 c;
    vec4 size;
} view;

#include "ch18/fractal.glsl"

layout(location = 0) out vec4 color;

void main() {
    color = fractalColour(gl_FragCoord.xy);
}
