// The interface shared by the lighting stages of deferred shading (16.13).
#include "deferred.glsl"

layout(std430, set = 0, binding = 4) readonly buffer Lights {
    Light lights[];
};

// mode 0: every light in one full-screen pass; 1: ambient (and background) only, the base of
// the light volumes; 2: light `light` alone, inside its volume (added by blending).
layout(push_constant) uniform Push {
    mat4 proj;
    uint mode;
    uint light;
    uint count;
    float pad;
} pc;
