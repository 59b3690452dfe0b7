#version 450
// Lighting pass, G-buffer C, z_eye from its channel x, G-buffer read as input attachments.
#define LAYOUT_C
#define SUBPASS

#include "ch16/light.glsl"
