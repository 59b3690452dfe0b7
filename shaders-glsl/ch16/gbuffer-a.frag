#version 450
// G-buffer A (Fig. 16.31): eye-space position and normal, two RGBA16F targets.
#define LAYOUT_A
#include "ch16/gbuffer.glsl"
