#version 450
// 14.6: triangles, fractional_odd_spacing, counter-clockwise.
layout(triangles, fractional_odd_spacing, ccw) in;
#include "tess-triangle.glsl"
