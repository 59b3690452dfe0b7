// The uniform block `View` of deferred.rs (ViewBlock), shared by the lighting pass and the
// transparent surface's G-buffer writer, and the transparent material of the transparency trick
// (16.13, deferred.rs "Transparency").
#ifndef ASHLAR_CH16_VIEW_GLSL
#define ASHLAR_CH16_VIEW_GLSL
#include "deferred.glsl"

layout(set = 0, binding = 5) uniform View {
    mat4 invProj;
    vec4 params;      // near, far, width, height
    vec4 transparent; // the transparent surface: rgb = diffuse colour, a = alpha (opacity)
} view;

// The transparent surface's k_s and power (twins of TRANSPARENT_KS and TRANSPARENT_POWER in
// deferred.rs). Layout C has no channel left for alpha: on the transparent surface its k_s
// channel carries -alpha, so the surface's k_s is this constant.
const float TRANSPARENT_KS = DEFERRED_KS;
const float TRANSPARENT_POWER = DEFERRED_POWER;

#endif
