#version 450
// Lighting pass, G-buffer C, z_eye from the depth buffer by (16.31), G-buffer read as input attachments.
#define LAYOUT_C
#define SUBPASS
#define DEPTH_Z
#include "ch16/light.glsl"
