#version 450
// Lighting pass, G-buffer B, G-buffer read as input attachments.
#define LAYOUT_B
#define SUBPASS
#include "ch16/light.glsl"
