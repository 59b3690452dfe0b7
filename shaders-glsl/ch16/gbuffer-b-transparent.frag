#version 450
// G-buffer B, the transparent surface (16.13 transparency trick): alpha in the normal's w.
#define LAYOUT_B
#define TRANSPARENT
#include "ch16/gbuffer.glsl"
