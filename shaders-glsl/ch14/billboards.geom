#version 450
// 14.2's billboards: one point in, two triangles out (6 vertices): p -+ u -+ r with
// u = up * size, r = right * size added to the clip-space xyz, w kept.
#include "sprites.glsl"

layout(points) in;
layout(triangle_strip, max_vertices = 6) out;

layout(location = 0) in float size[];
layout(location = 0) out vec2 uv;
layout(location = 1) flat out uint id;

void corner(vec3 p, float w, vec3 u, vec3 r, vec2 c) {
    gl_Position = vec4(p + c.x * r + c.y * u, w);
    uv = c;
    id = uint(gl_PrimitiveIDIn);
    EmitVertex();
}

void main() {
    vec3 u = sprites.a.xyz * size[0];
    vec3 r = sprites.b.xyz * size[0];
    vec3 p = gl_in[0].gl_Position.xyz;
    float w = gl_in[0].gl_Position.w;
    // (p - u - r, p - u + r, p + u + r), then (p + u + r, p + u - r, p - u - r).
    corner(p, w, u, r, vec2(-1.0, -1.0));
    corner(p, w, u, r, vec2(1.0, -1.0));
    corner(p, w, u, r, vec2(1.0, 1.0));
    EndPrimitive();
    corner(p, w, u, r, vec2(1.0, 1.0));
    corner(p, w, u, r, vec2(-1.0, 1.0));
    corner(p, w, u, r, vec2(-1.0, -1.0));
    EndPrimitive();
}
