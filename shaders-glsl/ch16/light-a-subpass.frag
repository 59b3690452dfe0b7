#version 450
// Lighting pass, G-buffer A, G-buffer read as input attachments.
#define LAYOUT_A
#define SUBPASS
#include "ch16/light.glsl"
