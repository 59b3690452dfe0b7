#version 450
// Lighting pass, G-buffer C, z_eye from its channel x, G-buffer read as sampled images.
#define LAYOUT_C


#include "ch16/light.glsl"
