#version 450
// 8.4, the z-pyramid on the GPU: one dispatch per level into one R32F atlas (level 0 at the
// origin, the coarser levels stacked to its right). Level 0 copies the occluders' depth (NaN
// stored as +inf: never occluding); level k stores the max of the up to 2x2 cells of level k-1
// under each cell (sizes ceil(n/2), no padding: the last odd row/column takes what exists),
// as raster::zpyramid does on the CPU.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D depth;
layout(set = 0, binding = 1, r32f) uniform image2D atlas;
layout(push_constant) uniform Level {
    ivec2 srcOffset;
    ivec2 srcSize;
    ivec2 dstOffset;
    ivec2 dstSize;
    int fromDepth;
} level;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= level.dstSize.x || p.y >= level.dstSize.y) {
        return;
    }
    float m;
    if (level.fromDepth != 0) {
        m = texelFetch(depth, p, 0).r;
        if (isnan(m)) {
            m = uintBitsToFloat(0x7f800000u);
        }
    } else {
        m = uintBitsToFloat(0xff800000u);
        for (int j = 0; j < 2; ++j) {
            for (int i = 0; i < 2; ++i) {
                ivec2 s = 2 * p + ivec2(i, j);
                if (s.x < level.srcSize.x && s.y < level.srcSize.y) {
                    m = max(m, imageLoad(atlas, level.srcOffset + s).r);
                }
            }
        }
    }
    imageStore(atlas, level.dstOffset + p, vec4(m));
}
