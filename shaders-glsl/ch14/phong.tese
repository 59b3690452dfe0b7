#version 450
// 14.6: triangles, equal spacing; see phong-eval.glsl for the evaluation. Winding cw: counter-clockwise
// corners (seen from outside) then give front faces under the y-flipping projection.
layout(triangles, equal_spacing, cw) in;
#include "phong-eval.glsl"
#include "tri-draw.glsl"
