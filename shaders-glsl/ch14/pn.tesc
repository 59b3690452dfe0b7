#version 450
// 14.6, curved PN triangles (Fig. 14.23): invocation 0 computes the ten position
// coefficients b_ijk and six normal coefficients n_ijk as per-patch outputs from the corners
// and their normals: w_ij = (P_j - P_i, n_i), b_ij = (2 P_i + P_j - w_ij n_i) / 3,
// b111 = 1.5 E - 0.5 V (E the mean of the six edge coefficients, V of the corners);
// n_ij = normalize(n_i + n_j - v_ij (P_j - P_i)), v_ij = 2 (P_j - P_i, n_i + n_j) / |P_j - P_i|^2.
// ERRATUM: the listing defines the normal helper as `nm` but calls `nn`, and writes the dot
// product of v_ij as `( dv, n[i]+n[j] )`; here one helper, dot().
#include "tri-levels.glsl"

layout(vertices = 3) out;
layout(location = 0) in vec3 vPos[];
layout(location = 1) in vec3 vNormal[];
layout(location = 0) out vec3 tPos[];
layout(location = 1) out vec3 tNormal[];
layout(location = 2) patch out vec3 b210;
layout(location = 3) patch out vec3 b120;
layout(location = 4) patch out vec3 b021;
layout(location = 5) patch out vec3 b012;
layout(location = 6) patch out vec3 b102;
layout(location = 7) patch out vec3 b201;
layout(location = 8) patch out vec3 b111;
layout(location = 9) patch out vec3 n110;
layout(location = 10) patch out vec3 n011;
layout(location = 11) patch out vec3 n101;

vec3 edge(int i, int j) {
    float w = dot(vPos[j] - vPos[i], vNormal[i]);
    return (2.0 * vPos[i] + vPos[j] - w * vNormal[i]) / 3.0;
}

vec3 midNormal(int i, int j) {
    vec3 d = vPos[j] - vPos[i];
    float len2 = dot(d, d);
    float v = len2 > 0.0 ? 2.0 * dot(d, vNormal[i] + vNormal[j]) / len2 : 0.0;
    return normalize(vNormal[i] + vNormal[j] - v * d);
}

void main() {
    tPos[gl_InvocationID] = vPos[gl_InvocationID];
    tNormal[gl_InvocationID] = vNormal[gl_InvocationID];
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        b210 = edge(0, 1);
        b120 = edge(1, 0);
        b021 = edge(1, 2);
        b012 = edge(2, 1);
        b102 = edge(2, 0);
        b201 = edge(0, 2);
        vec3 e = (b210 + b120 + b021 + b012 + b102 + b201) / 6.0;
        vec3 v = (vPos[0] + vPos[1] + vPos[2]) / 3.0;
        b111 = e + 0.5 * (e - v);
        n110 = midNormal(0, 1);
        n011 = midNormal(1, 2);
        n101 = midNormal(2, 0);
    }
    setLevels();
}
