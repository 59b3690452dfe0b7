#version 450
// Sec. 16.3, variant B: a point in, two triangles out (max_vertices 6 as the book's):
// (0,0)-(1,0)-(1,1) and (0,0)-(1,1)-(0,1), corners p, p + right, p + up + right and p,
// p + up + right, p + up, projected here (the book keeps the point's w).
#include "ch16/particle.glsl"

layout(points) in;
layout(triangle_strip, max_vertices = 6) out;

layout(location = 0) in float vSize[];
layout(location = 1) in vec4 vTint[];
layout(location = 0) out vec2 tex;
layout(location = 1) out vec4 color;
layout(location = 2) out float eyeZ;

void corner(vec3 p, vec2 c) {
    vec3 q = p + vSize[0] * (c.x * particles.right.xyz + c.y * particles.up.xyz);
    gl_Position = particles.vp * vec4(q, 1.0);
    eyeZ = -gl_Position.w;
    tex = c;
    color = vTint[0];
    EmitVertex();
}

void main() {
    vec3 p = gl_in[0].gl_Position.xyz;
    corner(p, vec2(0.0, 0.0));
    corner(p, vec2(1.0, 0.0));
    corner(p, vec2(1.0, 1.0));
    EndPrimitive();
    corner(p, vec2(0.0, 0.0));
    corner(p, vec2(1.0, 1.0));
    corner(p, vec2(0.0, 1.0));
    EndPrimitive();
}
