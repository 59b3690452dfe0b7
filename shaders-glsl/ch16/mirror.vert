#version 450
// Sec. 16.1: the mirror polygon. Its projective texture coordinates are the book's
// mirrorMat = T(0.5) S(0.5) Proj MV of the reflected camera times the vertex (divided by w in
// the fragment shader); its object-space position feeds the ripple noise.
layout(push_constant) uniform Transform {
    mat4 mvp;
    mat4 mirror;
} transform;

layout(location = 0) in vec3 pos;
layout(location = 0) out vec4 proj;
layout(location = 1) out vec3 obj;

void main() {
    proj = transform.mirror * vec4(pos, 1.0);
    obj = pos;
    gl_Position = transform.mvp * vec4(pos, 1.0);
}
