#version 450
// G-buffer C (Fig. 16.34): (z_eye, two-component normal, ks) and (diffuse colour, power).
#define LAYOUT_C
#include "ch16/gbuffer.glsl"
