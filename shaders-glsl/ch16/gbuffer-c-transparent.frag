#version 450
// G-buffer C, the transparent surface (16.13 transparency trick): -alpha in the k_s channel.
#define LAYOUT_C
#define TRANSPARENT
#include "ch16/gbuffer.glsl"
