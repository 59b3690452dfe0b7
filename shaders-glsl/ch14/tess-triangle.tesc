#version 450
// 14.6's simplest control shader: copy the 3 control points; invocation 0 sets the levels.
#include "tess.glsl"

layout(vertices = 3) out;

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        gl_TessLevelInner[0] = tess.inner.x;
        gl_TessLevelOuter[0] = tess.outer.x;
        gl_TessLevelOuter[1] = tess.outer.y;
        gl_TessLevelOuter[2] = tess.outer.z;
    }
}
