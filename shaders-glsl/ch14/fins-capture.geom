#version 450
// The contour rule of fins.geom with its results stored instead of drawn: per triangle
// (gl_PrimitiveIDIn) the count of contour points and the first two points and fin vectors, in
// eye space, for the CPU check. Nothing is emitted (the pipeline discards rasterization).
#include "contour.glsl"

layout(triangles) in;
layout(points, max_vertices = 1) out;

layout(location = 0) in vec3 n[];
layout(location = 1) in vec3 v[];

struct Record {
    vec4 p0;  // w: points found
    vec4 p1;
    vec4 n0;
    vec4 n1;
};
layout(set = 0, binding = 0) writeonly buffer Records {
    Record records[];
} captured;

void main() {
    vec3 pos[3] = vec3[3](gl_in[0].gl_Position.xyz, gl_in[1].gl_Position.xyz, gl_in[2].gl_Position.xyz);
    vec3 nrm[3] = vec3[3](n[0], n[1], n[2]);
    vec3 view[3] = vec3[3](v[0], v[1], v[2]);
    vec4 points[4];
    vec3 normals[4];
    int count = contourPoints(pos, nrm, view, points, normals);
    Record r;
    r.p0 = vec4(points[0].xyz, float(count));
    r.p1 = vec4(points[1].xyz, 0.0);
    r.n0 = vec4(normals[0], 0.0);
    r.n1 = vec4(normals[1], 0.0);
    captured.records[gl_PrimitiveIDIn] = r;
}
