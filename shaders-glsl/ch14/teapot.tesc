#version 450
// 14.6: the teapot's control shader. 16 control points a patch, copied. Levels: LEVEL for all
// edges, or (ADAPTIVE) each outer level from its edge's length on screen, projected from the
// patch's corner points (P00, P30, P03, P33) in pixels / TARGET_PX, clamped to [1, 64]; two
// patches sharing an edge compute the same length from the same corners, so no cracks open.
// Inner levels: the larger of the two outer levels across each direction.
#include "transform.glsl"

layout(vertices = 16) out;

layout(constant_id = 1) const float LEVEL = 12.0;
layout(constant_id = 2) const int ADAPTIVE = 0;
layout(constant_id = 3) const float TARGET_PX = 12.0;
layout(constant_id = 4) const float VIEWPORT_W = 256.0;
layout(constant_id = 5) const float VIEWPORT_H = 256.0;

vec2 screen(int i) {
    vec4 c = transform.mvp * gl_in[i].gl_Position;
    return (c.xy / c.w * 0.5 + 0.5) * vec2(VIEWPORT_W, VIEWPORT_H);
}

float edgeLevel(int a, int b) {
    return clamp(distance(screen(a), screen(b)) / TARGET_PX, 1.0, 64.0);
}

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        vec4 outer = vec4(LEVEL);
        if (ADAPTIVE != 0) {
            // Edges u = 0 (P00-P03), v = 0 (P00-P30), u = 1 (P30-P33), v = 1 (P03-P33).
            outer = vec4(edgeLevel(0, 12), edgeLevel(0, 3), edgeLevel(3, 15), edgeLevel(12, 15));
        }
        gl_TessLevelOuter[0] = outer.x;
        gl_TessLevelOuter[1] = outer.y;
        gl_TessLevelOuter[2] = outer.z;
        gl_TessLevelOuter[3] = outer.w;
        gl_TessLevelInner[0] = max(outer.y, outer.w);
        gl_TessLevelInner[1] = max(outer.x, outer.z);
    }
}
