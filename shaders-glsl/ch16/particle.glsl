// Sec. 16.3: the particle system's animation and billboard, shared by the 4-vertex and the
// geometry-shader variants: the system turns about the vertical axis by spin * time (the
// book rotates about its y, the up axis: x' = x c - z s, z' = x s + z c), and a billboard spans
// right * size and up * size (the camera's world-space axes) from its lower-left corner.
#ifndef PARTICLE_GLSL
#define PARTICLE_GLSL

layout(push_constant) uniform Particles {
    mat4 vp;     // clip from world
    vec4 right;  // xyz camera right (world), w time
    vec4 up;     // xyz camera up (world), w spin
} particles;

vec3 particle_turn(vec3 p) {
    float a = particles.up.w * particles.right.w;
    float c = cos(a);
    float s = sin(a);
    return vec3(p.x * c - p.y * s, p.x * s + p.y * c, p.z);
}

// The lower-left corner of a billboard centred on p.
vec3 particle_corner(vec3 p, float size) {
    return p - 0.5 * size * (particles.right.xyz + particles.up.xyz);
}

#endif
