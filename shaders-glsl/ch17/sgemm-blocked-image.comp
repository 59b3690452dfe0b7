#version 450
// The blocked kernel reading A and B as storage images instead of storage buffers: each
// matrix is an RGBA32F image N/4 texels wide, texel (k4, row) of A = A(row, 4k4 .. 4k4 + 3),
// texel (q, k) of B = B(k, 4q .. 4q + 3), read with imageLoad (in GENERAL layout; no sampler,
// no filtering, no level). Each invocation computes R rows by 4Q columns of C (specialization
// constants), 4 k a step. On a CPU implementation an image load is a vectorised gather where
// storage-buffer loads may go a lane at a time (llvmpipe). C is a storage buffer.
layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const int R = 32; // rows of C an invocation
layout(constant_id = 1) const int Q = 8;  // vec4 columns of C an invocation
layout(set = 0, binding = 0, rgba32f) readonly uniform image2D a;
layout(set = 0, binding = 1, rgba32f) readonly uniform image2D b;
layout(set = 0, binding = 2) writeonly buffer C { vec4 c[]; };
layout(push_constant) uniform Push { uint n; } p;

void main() {
    int n4 = int(p.n / 4);
    int q = int(gl_GlobalInvocationID.x) * Q;
    int row = int(gl_GlobalInvocationID.y) * R;
    if (q >= n4 || row >= int(p.n)) {
        return;
    }
    vec4 acc[R][Q];
    for (int r = 0; r < R; r++) {
        for (int j = 0; j < Q; j++) {
            acc[r][j] = vec4(0.0);
        }
    }
    for (int k4 = 0; k4 < n4; k4++) {
        vec4 bv[4][Q];
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < Q; j++) {
                // Columns past N (a block wider than what is left) read column 0, unstored.
                bv[i][j] = imageLoad(b, ivec2(q + j < n4 ? q + j : 0, 4 * k4 + i));
            }
        }
        for (int r = 0; r < R; r++) {
            vec4 av = imageLoad(a, ivec2(k4, min(row + r, int(p.n) - 1)));
            for (int i = 0; i < 4; i++) {
                for (int j = 0; j < Q; j++) {
                    acc[r][j] = fma(vec4(av[i]), bv[i][j], acc[r][j]);
                }
            }
        }
    }
    uint un4 = p.n / 4;
    for (int r = 0; r < R; r++) {
        for (int j = 0; j < Q; j++) {
            if (row + r < int(p.n) && q + j < n4) {
                c[uint(row + r) * un4 + uint(q + j)] = acc[r][j];
            }
        }
    }
}
