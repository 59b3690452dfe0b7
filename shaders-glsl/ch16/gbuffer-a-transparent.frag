#version 450
// G-buffer A, the transparent surface (16.13 transparency trick): alpha in the normal's w.
#define LAYOUT_A
#define TRANSPARENT
#include "ch16/gbuffer.glsl"
