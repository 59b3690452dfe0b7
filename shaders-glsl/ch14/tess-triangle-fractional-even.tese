#version 450
// 14.6: triangles, fractional_even_spacing, counter-clockwise.
layout(triangles, fractional_even_spacing, ccw) in;
#include "tess-triangle.glsl"
