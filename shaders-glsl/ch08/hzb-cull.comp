#version 450
// 8.4 on the GPU: each instance's bounding box against the z-pyramid. The box's 8 corners
// are projected; one behind the eye plane (w <= 0) makes it visible. Otherwise the screen
// rectangle [x0, x1] x [y0, y1] (pixels, clamped) and the nearest depth z_min (min z/w) pick
// the finest level L at which the rectangle spans at most 2x2 cells; the box is hidden iff
// z_min > the max of every cell it overlaps there (ERRATUM 8.4: not the reverse). A box off
// the screen is hidden. Survivors append a VkDrawIndexedIndirectCommand (firstInstance = the
// instance) at an atomic counter (compact) or write their own slot with instanceCount 1/0.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, r32f) uniform readonly image2D atlas;
layout(set = 0, binding = 1) uniform Cull {
    mat4 viewProj;
    ivec4 info;      // width, height, levels, instances
    uvec4 draw;      // index count, cull (0: draw all), compact, 0
    ivec4 levels[16]; // offset.xy, size.xy of each level in the atlas
} cull;
layout(std430, set = 0, binding = 2) readonly buffer Instances {
    vec4 sphere[]; // centre, radius: the box is centre +- radius
} instances;
struct Command {
    uint indexCount;
    uint instanceCount;
    uint firstIndex;
    int vertexOffset;
    uint firstInstance;
};
layout(std430, set = 0, binding = 3) writeonly buffer Commands {
    Command commands[];
};
layout(std430, set = 0, binding = 4) buffer Count {
    uint drawCount;
};
layout(std430, set = 0, binding = 5) writeonly buffer Visible {
    uint visible[];
};

bool hidden(vec3 lo, vec3 hi) {
    precise vec3 nlo = vec3(1e30);
    precise vec3 nhi = vec3(-1e30);
    for (int k = 0; k < 8; ++k) {
        vec3 c = vec3((k & 1) == 0 ? lo.x : hi.x, (k & 2) == 0 ? lo.y : hi.y,
                      (k & 4) == 0 ? lo.z : hi.z);
        precise vec4 q = cull.viewProj * vec4(c, 1.0);
        if (q.w <= 0.0) {
            return false;
        }
        precise vec3 n = q.xyz / q.w;
        nlo = min(nlo, n);
        nhi = max(nhi, n);
    }
    ivec2 size = cull.info.xy;
    precise vec2 f0 = (nlo.xy + 1.0) * 0.5 * vec2(size);
    precise vec2 f1 = (nhi.xy + 1.0) * 0.5 * vec2(size);
    if (f1.x < 0.0 || f1.y < 0.0 || f0.x >= float(size.x) || f0.y >= float(size.y)) {
        return true;
    }
    ivec2 p0 = clamp(ivec2(floor(f0)), ivec2(0), size - 1);
    ivec2 p1 = clamp(ivec2(floor(f1)), ivec2(0), size - 1);
    int l = 0;
    while (l + 1 < cull.info.z && ((p1.x >> l) - (p0.x >> l) > 1 || (p1.y >> l) - (p0.y >> l) > 1)) {
        ++l;
    }
    ivec4 r = cull.levels[l];
    for (int y = p0.y >> l; y <= (p1.y >> l); ++y) {
        for (int x = p0.x >> l; x <= (p1.x >> l); ++x) {
            if (!(nlo.z > imageLoad(atlas, r.xy + ivec2(x, y)).r)) {
                return false;
            }
        }
    }
    return true;
}

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= uint(cull.info.w)) {
        return;
    }
    vec4 s = instances.sphere[id];
    bool show = cull.draw.y == 0u || !hidden(s.xyz - s.w, s.xyz + s.w);
    visible[id] = show ? 1u : 0u;
    if (cull.draw.z != 0u) {
        if (show) {
            uint slot = atomicAdd(drawCount, 1u);
            commands[slot] = Command(cull.draw.x, 1u, 0u, 0, id);
        }
    } else {
        commands[id] = Command(cull.draw.x, show ? 1u : 0u, 0u, 0, id);
    }
}
