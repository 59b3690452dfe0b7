#version 450
// 14.2's sun-bisector quads: the quad spans f = normalize(v + sun) * size and
// g = normalize(f x sun) * size (clip space, as the book), so it lies in the plane bisecting the
// directions to the camera and to the sun. ERRATUM: the book declares `in float size [0]`; the
// inputs of a points-in geometry shader are arrays of one, `size[]`.
#include "sprites.glsl"

layout(points) in;
layout(triangle_strip, max_vertices = 6) out;

layout(location = 0) in float size[];
layout(location = 1) in vec3 v[];
layout(location = 0) out vec2 uv;
layout(location = 1) flat out uint id;

void corner(vec3 p, float w, vec3 g, vec3 f, vec2 c) {
    gl_Position = vec4(p + c.x * f + c.y * g, w);
    uv = c;
    id = uint(gl_PrimitiveIDIn);
    EmitVertex();
}

void main() {
    vec3 sun = sprites.a.xyz;
    vec3 p = gl_in[0].gl_Position.xyz;
    vec3 f = normalize(v[0] + sun) * size[0];
    vec3 g = normalize(cross(f, sun)) * size[0];
    float w = gl_in[0].gl_Position.w;
    // (p - g - f, p - g + f, p + g + f), then (p + g + f, p + g - f, p - g - f).
    corner(p, w, g, f, vec2(-1.0, -1.0));
    corner(p, w, g, f, vec2(1.0, -1.0));
    corner(p, w, g, f, vec2(1.0, 1.0));
    EndPrimitive();
    corner(p, w, g, f, vec2(1.0, 1.0));
    corner(p, w, g, f, vec2(-1.0, 1.0));
    corner(p, w, g, f, vec2(-1.0, -1.0));
    EndPrimitive();
}
