#version 450
// pn.tese with every generated point stored (tri-capture.glsl) for the CPU check.
layout(triangles, equal_spacing, ccw) in;
#include "pn-eval.glsl"
#include "tri-capture.glsl"
