#version 450
// Depth of field (16.10): the low map, step 1: the mean of each 4x4 block of the scene pass
// (colour and blur factor), clamped at the image's edge.
layout(set = 0, binding = 0) uniform sampler2D scene;

layout(location = 0) out vec4 outColor;

void main() {
    ivec2 size = textureSize(scene, 0);
    ivec2 base = ivec2(gl_FragCoord.xy) * 4;
    vec4 sum = vec4(0.0);
    for (int y = 0; y < 4; y++) {
        for (int x = 0; x < 4; x++) {
            sum += texelFetch(scene, min(base + ivec2(x, y), size - 1), 0);
        }
    }
    outColor = sum / 16.0;
}
