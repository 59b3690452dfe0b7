#version 450
// vkmark effect2d: a convolution of the background, one tap a kernel weight (zeros included,
// as vkmark's generated shaders do). KERNEL: 0 none, 1 edge (3x3), 2 blur (5x3, all 1/15).
layout(constant_id = 0) const int KERNEL = 1;

layout(push_constant) uniform Quad {
    vec4 place;
    vec2 step;
} quad;
layout(set = 0, binding = 1) uniform sampler2D tex;
layout(location = 0) in vec2 vTex;
layout(location = 0) out vec4 outColor;

vec3 tap(int dx, int dy) {
    return texture(tex, vTex + vec2(float(dx) * quad.step.x, float(dy) * quad.step.y)).xyz;
}

void main() {
    if (KERNEL == 0) {
        outColor = texture(tex, vTex);
        return;
    }
    vec3 sum = vec3(0.0);
    if (KERNEL == 1) {
        const float edge[9] = float[9](0.0, 0.25, 0.0, 0.25, -1.0, 0.25, 0.0, 0.25, 0.0);
        for (int dy = -1; dy <= 1; dy++) {
            for (int dx = -1; dx <= 1; dx++) {
                sum += edge[(dy + 1) * 3 + dx + 1] * tap(dx, dy);
            }
        }
    } else {
        for (int dy = -1; dy <= 1; dy++) {
            for (int dx = -2; dx <= 2; dx++) {
                sum += 0.066667 * tap(dx, dy);
            }
        }
    }
    outColor = vec4(sum, 1.0);
}
