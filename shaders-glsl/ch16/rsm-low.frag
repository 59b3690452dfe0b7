#version 450
// Reflective shadow maps (16.16): indirect irradiance with the full sample count on the
// downsampled image (the book's 32x32 or 64x64), at the pixel each texel stands for; alpha 1
// where there is a surface.
#include "ch16/rsm-common.glsl"

layout(location = 0) out vec4 outIndirect;

void main() {
    vec3 p, n;
    if (!worldAt(lowPixel(ivec2(gl_FragCoord.xy)), p, n)) {
        outIndirect = vec4(0.0);
        return;
    }
    outIndirect = vec4(gatherIndirect(p, n), 1.0);
}
