#version 450
// 17.4's tiled kernel, (17.2) C' = sum_i A'_i*B'_i over 16x16 tiles: each workgroup walks a
// 16-row strip of A and a 16-column strip of B a tile at a time through shared memory (the
// book's __local `as` and `bs`), so each element of A and B is read from memory once a
// workgroup instead of 16 times. N is a multiple of 16.
layout(local_size_x = 16, local_size_y = 16) in;
layout(set = 0, binding = 0) readonly buffer A { float a[]; };
layout(set = 0, binding = 1) readonly buffer B { float b[]; };
layout(set = 0, binding = 2) writeonly buffer C { float c[]; };
layout(push_constant) uniform Push { uint n; } p;

const uint BLOCK = 16;
shared float as_[BLOCK][BLOCK]; // AS(i, j) = as[j + i*16]
shared float bs[BLOCK][BLOCK];

void main() {
    uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y;
    uint bx = gl_WorkGroupID.x, by = gl_WorkGroupID.y;
    uint n = p.n;
    // The book's loop: aStart = n*16*by, aEnd = aStart + n - 1, aStep = 16; bStart = 16*bx,
    // bStep = 16*n; each invocation loads the element at offs = n*ty + tx of both tiles.
    uint aStart = n * BLOCK * by;
    uint aEnd = aStart + n - 1;
    uint bStart = BLOCK * bx;
    uint offs = n * ty + tx;
    float sum = 0.0;
    for (uint ai = aStart, bi = bStart; ai <= aEnd; ai += BLOCK, bi += BLOCK * n) {
        as_[ty][tx] = a[ai + offs];
        bs[ty][tx] = b[bi + offs];
        barrier(); // the tiles are complete (barrier() orders shared memory in compute)
        for (uint k = 0; k < BLOCK; k++) {
            sum += as_[ty][k] * bs[k][tx];
        }
        barrier(); // everyone is done with these tiles before the next load
    }
    c[gl_GlobalInvocationID.y * n + gl_GlobalInvocationID.x] = sum;
}
