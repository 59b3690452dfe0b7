#version 450
// 14.6 (Fig. 14.22): quads, equal spacing; each generated (u, v) evaluated on the patch.
layout(quads, equal_spacing, ccw) in;
#include "bezier-eval.glsl"

void main() {
    gl_Position = tess.mvp * vec4(bezierPatch(gl_TessCoord.xy), 1.0);
}
