#version 450
// Sec. 16.3, variant B: one vertex a particle, turned; the geometry shader builds the quad.
#include "ch16/particle.glsl"

layout(location = 0) in vec3 pos;
layout(location = 2) in float size;
layout(location = 3) in vec4 tint;

layout(location = 0) out float vSize;
layout(location = 1) out vec4 vTint;

void main() {
    vSize = size;
    vTint = tint;
    gl_Position = vec4(particle_corner(particle_turn(pos), size), 1.0);
}
