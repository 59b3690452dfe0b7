#version 450
// Sec. 16.3, variant A: four vertices a sprite, all at the particle's position with their own
// corner (0..1)^2; pos += corner.x right + corner.y up.
#include "ch16/particle.glsl"

layout(location = 0) in vec3 pos;
layout(location = 1) in vec2 corner;
layout(location = 2) in float size;
layout(location = 3) in vec4 tint;

layout(location = 0) out vec2 tex;
layout(location = 1) out vec4 color;
layout(location = 2) out float eyeZ;

void main() {
    vec3 p = particle_corner(particle_turn(pos), size);
    p += size * (corner.x * particles.right.xyz + corner.y * particles.up.xyz);
    tex = corner;
    color = tint;
    gl_Position = particles.vp * vec4(p, 1.0);
    eyeZ = -gl_Position.w; // w of a perspective projection is the eye distance along -z
}
