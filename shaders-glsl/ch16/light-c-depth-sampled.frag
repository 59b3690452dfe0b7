#version 450
// Lighting pass, G-buffer C, z_eye from the depth buffer by (16.31), G-buffer read as sampled images.
#define LAYOUT_C

#define DEPTH_Z
#include "ch16/light.glsl"
