#version 450
// 18.1 Mandelbrot and Julia sets, compute version: one invocation per pixel
// in 8x8 workgroups, imageStore into an RGBA32F storage image (ch18/fractal.glsl).

layout(local_size_x = 8, local_size_y = 8) in;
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
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2D target;

#include "ch18/fractal.glsl"

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= int(view.size.x) || p.y >= int(view.size.y)) {
        return;
    }
    imageStore(target, p, fractalColour(vec2(p) + 0.5));
}
