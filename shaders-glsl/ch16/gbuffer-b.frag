#version 450
// G-buffer B (Fig. 16.32): position, normal, and (diffuse colour, specular power).
#define LAYOUT_B
#include "ch16/gbuffer.glsl"
