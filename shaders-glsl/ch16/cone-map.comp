#version 450
// Sec. 16.7: the cone map of a height field, one invocation per texel p: the tangent of the
// widest cone with its apex on p that holds no part of the relief,
//   c(p) = min over texels q with H(q) > H(p) of (dist(p, q) - r) / (H(q) - H(p)),
// capped at tan(pi/4) = 1; distances in texture units, wrapping; r = half a texel's diagonal
// makes the cone safe for an apex anywhere in the texel. Twin of renderer::effects::parallax::
// cone_map. O(N^2) texel pairs: this is the precompute cone step mapping pays for.
//
// Bindings: set 0 binding 0 sampler2D heights (r32f, texelFetch); binding 1 writeonly storage
// buffer of floats, row-major.
// Push constants: uvec2 size (texels). Dispatch (ceil(w / 8), ceil(h / 8), 1); workgroup 8x8.
layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0) uniform sampler2D heights;
layout(set = 0, binding = 1) writeonly buffer Cones { float cones[]; };

layout(push_constant) uniform Push { uvec2 size; } pc;

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.size.x || p.y >= pc.size.y) {
        return;
    }
    ivec2 n = ivec2(pc.size);
    vec2 texel = 1.0 / vec2(pc.size);
    float r = 0.5 * length(texel);
    float hp = texelFetch(heights, ivec2(p), 0).r;
    float c2 = 1.0;
    for (int y = 0; y < n.y; y++) {
        for (int x = 0; x < n.x; x++) {
            float dh = texelFetch(heights, ivec2(x, y), 0).r - hp;
            if (dh <= 0.0) {
                continue;
            }
            ivec2 d = abs(ivec2(x, y) - ivec2(p));
            vec2 w = vec2(min(d, n - d)) * texel;
            float dist = max(length(w) - r, 0.0);
            c2 = min(c2, dist * dist / (dh * dh));
        }
    }
    cones[p.y * pc.size.x + p.x] = sqrt(c2);
}
