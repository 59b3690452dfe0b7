#version 450
// 14.6 (Fig. 14.22): the bicubic patch's control shader: 16 control points copied, both inner
// levels and all four outer levels from the push constants.
#include "tess.glsl"

layout(vertices = 16) out;

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        gl_TessLevelInner[0] = tess.inner.x;
        gl_TessLevelInner[1] = tess.inner.y;
        gl_TessLevelOuter[0] = tess.outer.x;
        gl_TessLevelOuter[1] = tess.outer.y;
        gl_TessLevelOuter[2] = tess.outer.z;
        gl_TessLevelOuter[3] = tess.outer.w;
    }
}
