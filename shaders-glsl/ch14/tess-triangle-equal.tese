#version 450
// 14.6: triangles, equal_spacing, counter-clockwise.
layout(triangles, equal_spacing, ccw) in;
#include "tess-triangle.glsl"
