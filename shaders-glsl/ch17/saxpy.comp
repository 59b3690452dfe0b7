#version 450
// SAXPY, y = a*x + y (BLAS level 1): one invocation an element, one workgroup 256 elements.
// Memory-bound: 8 bytes read and 4 written for 2 flops.
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) readonly buffer X { float x[]; };
layout(set = 0, binding = 1) buffer Y { float y[]; };
layout(push_constant) uniform Push { uint n; float a; } p;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < p.n) {
        y[i] = p.a * x[i] + y[i];
    }
}
