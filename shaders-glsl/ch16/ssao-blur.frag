#version 450
// SSAO (16.9): "blur it afterwards to hide noise": a BLUR x BLUR box over the AO buffer
// (offsets -BLUR/2 .. BLUR/2 - 1, clamped to the edge), which for BLUR = 4 averages exactly one
// period of the 4x4 plane-vector tile. BLUR <= 1 copies.
layout(constant_id = 0) const int BLUR = 4;
layout(set = 0, binding = 0) uniform sampler2D ao;

layout(location = 0) out vec4 outAo;

void main() {
    ivec2 size = textureSize(ao, 0);
    ivec2 p = ivec2(gl_FragCoord.xy);
    if (BLUR <= 1) {
        outAo = texelFetch(ao, p, 0);
        return;
    }
    float sum = 0.0;
    for (int y = 0; y < BLUR; y++) {
        for (int x = 0; x < BLUR; x++) {
            ivec2 q = clamp(p + ivec2(x, y) - BLUR / 2, ivec2(0), size - 1);
            sum += texelFetch(ao, q, 0).r;
        }
    }
    outAo = vec4(sum / float(BLUR * BLUR), 0.0, 0.0, 1.0);
}
