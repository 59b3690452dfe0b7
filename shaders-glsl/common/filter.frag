#version 450
// Chapter 15's filters as a full-screen fragment pass: one fragment a pixel, its integer
// coordinate from gl_FragCoord (Vulkan's origin is the top-left, row 0 of the picture).
#include "filter.glsl"

layout(location = 0) out vec4 color;

void main() {
    color = filterAt(ivec2(gl_FragCoord.xy));
}
