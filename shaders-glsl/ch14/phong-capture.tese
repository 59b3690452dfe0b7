#version 450
// phong.tese with every generated point stored (tri-capture.glsl) for the CPU check.
layout(triangles, equal_spacing, ccw) in;
#include "phong-eval.glsl"
#include "tri-capture.glsl"
