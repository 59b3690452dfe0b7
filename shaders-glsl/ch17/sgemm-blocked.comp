#version 450
// Register-blocked SGEMM (beyond the book's 17.4): each invocation computes an 8x8 block of C
// in 16 vec4 registers, reading 4 k at a time: one vec4 of each of its 8 rows of A and two
// vec4 of each of 4 rows of B (16-byte loads), then 256 fused multiply-adds. 4 flops a
// scalar loaded, against 1 for the naive kernel and 2 for the tiled one; the reuse between
// invocations is left to the caches (no shared memory, no barriers). An 8x8 workgroup covers
// a 64x64 block. N is a multiple of 16, so every block is whole or absent.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) readonly buffer A { vec4 a[]; };
layout(set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(set = 0, binding = 2) writeonly buffer C { vec4 c[]; };
layout(push_constant) uniform Push { uint n; } p;

void main() {
    uint n4 = p.n / 4;
    uint q = gl_GlobalInvocationID.x * 2; // vec4 columns q and q + 1: columns 4q .. 4q + 7
    uint row = gl_GlobalInvocationID.y * 8;
    if (q >= n4 || row >= p.n) {
        return;
    }
    vec4 lo[8], hi[8];
    for (int r = 0; r < 8; r++) {
        lo[r] = vec4(0.0);
        hi[r] = vec4(0.0);
    }
    for (uint k4 = 0; k4 < n4; k4++) {
        vec4 bl[4], bh[4];
        for (int j = 0; j < 4; j++) {
            bl[j] = b[(4 * k4 + j) * n4 + q];
            bh[j] = b[(4 * k4 + j) * n4 + q + 1];
        }
        for (int r = 0; r < 8; r++) {
            vec4 av = a[(row + r) * n4 + k4]; // A(row + r, 4k4 .. 4k4 + 3)
            for (int j = 0; j < 4; j++) {
                lo[r] = fma(vec4(av[j]), bl[j], lo[r]);
                hi[r] = fma(vec4(av[j]), bh[j], hi[r]);
            }
        }
    }
    for (int r = 0; r < 8; r++) {
        c[(row + r) * n4 + q] = lo[r];
        c[(row + r) * n4 + q + 1] = hi[r];
    }
}
