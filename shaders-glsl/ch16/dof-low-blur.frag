#version 450
// Depth of field (16.10): the low map, step 2: a 3x3 tent ([1 2 1] / 4 on each axis) over the
// 4x4-downsampled image, clamped at the edge.
layout(set = 0, binding = 0) uniform sampler2D low;

layout(location = 0) out vec4 outColor;

void main() {
    ivec2 size = textureSize(low, 0);
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 sum = vec4(0.0);
    for (int y = -1; y <= 1; y++) {
        for (int x = -1; x <= 1; x++) {
            float w = float((2 - abs(x)) * (2 - abs(y)));
            sum += w * texelFetch(low, clamp(p + ivec2(x, y), ivec2(0), size - 1), 0);
        }
    }
    outColor = sum / 16.0;
}
