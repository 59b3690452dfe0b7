#version 450
// 17.2's first kernel, `test`: a[idx] = sin(idx*3.1415926/1024) for idx < n. The OpenCL
// work-item's get_global_id(0) is gl_GlobalInvocationID.x; the book's localSize (512) is the
// workgroup size, fixed at pipeline creation by a specialization constant.
layout(local_size_x_id = 0) in;
layout(set = 0, binding = 0) writeonly buffer Out { float a[]; };
layout(push_constant) uniform Push { uint n; } p;

void main() {
    uint idx = gl_GlobalInvocationID.x;
    if (idx < p.n) {
        a[idx] = sin(float(idx) * 3.1415926 / 1024.0);
    }
}
