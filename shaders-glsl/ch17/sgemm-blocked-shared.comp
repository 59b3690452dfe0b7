#version 450
// Register-blocked SGEMM with shared memory: a 16x16 workgroup computes a 64x64 block
// of C, each invocation a 4x4 sub-block held in 16 registers. Per step of 16 along k the
// workgroup stages a 64x16 strip of A (transposed, so four rows of one column are one vec4)
// and a 16x64 strip of B in shared memory with one vec4 load from memory each; the inner
// loop then does 16 fused multiply-adds per two vec4 shared-memory reads (the tiled kernel:
// one per two scalar reads). N is a multiple of 16; rows and columns past N read as 0 and
// are not written.
layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) readonly buffer A { vec4 a[]; };
layout(set = 0, binding = 1) readonly buffer B { vec4 b[]; };
layout(set = 0, binding = 2) writeonly buffer C { vec4 c[]; };
layout(push_constant) uniform Push { uint n; } p;

const uint TILE = 64; // C block edge
const uint KSTEP = 16;
shared vec4 at[KSTEP][TILE / 4]; // at[k][r].i = A(row0 + 4r + i, k0 + k)
shared vec4 bt[KSTEP][TILE / 4]; // bt[k][c]   = B(k0 + k, col0 + 4c .. 4c + 3)

void main() {
    uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y;
    uint t = ty * 16 + tx; // 0..255
    uint n = p.n, n4 = p.n / 4;
    uint row0 = gl_WorkGroupID.y * TILE, col0 = gl_WorkGroupID.x * TILE;
    vec4 acc0 = vec4(0.0), acc1 = vec4(0.0), acc2 = vec4(0.0), acc3 = vec4(0.0);
    // Invocation t stages A(row0 + t/4, k0 + 4(t%4) ..) and B(k0 + t/16, col0 + 4(t%16) ..).
    uint ar = t / 4, aq = t % 4;
    uint br = t / 16, bq = t % 16;
    for (uint k0 = 0; k0 < n; k0 += KSTEP) {
        uint arow = row0 + ar;
        vec4 av = arow < n ? a[arow * n4 + (k0 / 4) + aq] : vec4(0.0);
        at[4 * aq + 0][ar / 4][ar % 4] = av.x;
        at[4 * aq + 1][ar / 4][ar % 4] = av.y;
        at[4 * aq + 2][ar / 4][ar % 4] = av.z;
        at[4 * aq + 3][ar / 4][ar % 4] = av.w;
        uint bcol = col0 + 4 * bq;
        bt[br][bq] = bcol < n ? b[(k0 + br) * n4 + bcol / 4] : vec4(0.0);
        barrier();
        for (uint k = 0; k < KSTEP; k++) {
            vec4 av4 = at[k][ty];
            vec4 bv4 = bt[k][tx];
            acc0 = fma(vec4(av4.x), bv4, acc0);
            acc1 = fma(vec4(av4.y), bv4, acc1);
            acc2 = fma(vec4(av4.z), bv4, acc2);
            acc3 = fma(vec4(av4.w), bv4, acc3);
        }
        barrier();
    }
    uint row = row0 + 4 * ty, col = col0 + 4 * tx;
    if (col < n) {
        uint q = col / 4;
        if (row + 0 < n) c[(row + 0) * n4 + q] = acc0;
        if (row + 1 < n) c[(row + 1) * n4 + q] = acc1;
        if (row + 2 < n) c[(row + 2) * n4 + q] = acc2;
        if (row + 3 < n) c[(row + 3) * n4 + q] = acc3;
    }
}
