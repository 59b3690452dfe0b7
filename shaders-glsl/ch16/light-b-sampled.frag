#version 450
// Lighting pass, G-buffer B, G-buffer read as sampled images.
#define LAYOUT_B

#include "ch16/light.glsl"
