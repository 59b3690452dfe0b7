#version 450
// 14.2's contour-line extrusion (Fig. 14.12): every triangle is emitted projected; one that
// the contour line crosses also emits a quad (two triangles) standing on the contour segment
// along the interpolated normals: (P0, P0 + N0, P1) and (P0 + N0, P1 + N1, P1).
#include "contour.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 9) out;

layout(location = 0) in vec3 n[];
layout(location = 1) in vec3 v[];
layout(location = 0) out vec3 gPosEye;
layout(location = 1) out vec3 gNormalEye;
layout(location = 2) flat out float gFin;

void emit(vec4 p, vec3 normal, float fin) {
    gl_Position = fins.proj * p;
    gPosEye = p.xyz;
    gNormalEye = normal;
    gFin = fin;
    EmitVertex();
}

void main() {
    vec3 pos[3] = vec3[3](gl_in[0].gl_Position.xyz, gl_in[1].gl_Position.xyz, gl_in[2].gl_Position.xyz);
    vec3 nrm[3] = vec3[3](n[0], n[1], n[2]);
    vec3 view[3] = vec3[3](v[0], v[1], v[2]);
    for (int i = 0; i < 3; i++) {
        emit(gl_in[i].gl_Position, nrm[i], 0.0);
    }
    EndPrimitive();
    vec4 points[4];
    vec3 normals[4];
    if (contourPoints(pos, nrm, view, points, normals) >= 2) {
        vec4 a = points[0] + vec4(normals[0], 0.0);
        vec4 b = points[1] + vec4(normals[1], 0.0);
        vec3 side = normalize(normals[0] + normals[1]);
        emit(points[0], side, 1.0);
        emit(a, side, 1.0);
        emit(points[1], side, 1.0);
        EndPrimitive();
        emit(a, side, 1.0);
        emit(b, side, 1.0);
        emit(points[1], side, 1.0);
        EndPrimitive();
    }
}
