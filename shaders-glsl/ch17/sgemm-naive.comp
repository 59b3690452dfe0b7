#version 450
// 17.4's naive kernel, (17.1) c_yx = sum_i a_yi*b_ix, row-major: one invocation an element of C,
// 16x16 workgroups (the book's localSize). 2N reads from memory for 2N flops: memory-bound.
layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) readonly buffer A { float a[]; };
layout(set = 0, binding = 1) readonly buffer B { float b[]; };
layout(set = 0, binding = 2) writeonly buffer C { float c[]; };
layout(push_constant) uniform Push { uint n; } p;

void main() {
    uint x = gl_GlobalInvocationID.x; // column
    uint y = gl_GlobalInvocationID.y; // row
    if (x >= p.n || y >= p.n) {
        return;
    }
    float sum = 0.0;
    for (uint i = 0; i < p.n; i++) {
        sum += a[y * p.n + i] * b[i * p.n + x];
    }
    c[y * p.n + x] = sum;
}
