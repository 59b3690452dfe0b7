#version 450
// 14.3: the particle system by transform feedback. The vertex shader reads a particle (pos at
// location 0, vel at 1, two bindings), outputs its old position for drawing and its new state
// to two transform-feedback buffers (the book's GL_SEPARATE_ATTRIBS: buffer 0 positions,
// buffer 1 velocities, 12 bytes a particle each); rasterization stays on, so the same draw
// both advances and draws the particles.
#include "particles.glsl"
#include "particle-rule.glsl"

layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 vel;
layout(location = 0, xfb_buffer = 0, xfb_offset = 0, xfb_stride = 12) out vec3 newPos;
layout(location = 1, xfb_buffer = 1, xfb_offset = 0, xfb_stride = 12) out vec3 newVel;

void main() {
    gl_Position = particles.mvp * vec4(pos, 1.0);
    gl_PointSize = 1.0;
    particleStep(pos, vel, particles.dt, particles.box.xyz, particles.cornerFix != 0, newPos, newVel);
}
