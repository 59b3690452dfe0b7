// Whole-mesh key frames (12.3): four key shapes of one topology arrive as separate vertex
// streams (positions at locations 0-3, normals at 4-7); the host pushes each shape's weight
// with the transforms. To stay within the 128 bytes every device guarantees, mv is pushed as
// its first three rows (its last is 0 0 0 1).
layout(push_constant) uniform Morph {
    mat4 mvp;
    vec4 mvRows[3];
    vec4 weights;
} morph;

mat4 morphMv() {
    return transpose(mat4(morph.mvRows[0], morph.mvRows[1], morph.mvRows[2], vec4(0.0, 0.0, 0.0, 1.0)));
}

layout(location = 0) in vec3 position0;
layout(location = 1) in vec3 position1;
layout(location = 2) in vec3 position2;
layout(location = 3) in vec3 position3;
layout(location = 4) in vec3 normal0;
layout(location = 5) in vec3 normal1;
layout(location = 6) in vec3 normal2;
layout(location = 7) in vec3 normal3;

// The blend P = sum_k w_k P_k, in the same order as the CPU's (renderer::animation::morph).
vec3 morphPosition() {
    vec4 w = morph.weights;
    return w.x * position0 + w.y * position1 + w.z * position2 + w.w * position3;
}

vec3 morphNormal() {
    vec4 w = morph.weights;
    vec3 n = w.x * normal0 + w.y * normal1 + w.z * normal2 + w.w * normal3;
    float l = length(n);
    return l > 1e-12 ? n / l : normal0;
}
