#version 450
// Lighting pass, G-buffer A, G-buffer read as sampled images.
#define LAYOUT_A

#include "ch16/light.glsl"
