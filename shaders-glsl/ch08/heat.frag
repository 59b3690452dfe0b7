#version 450
// 8.1.2: the per-pixel count as a heat map (0 black, 1 blue, 2 cyan, 3 green, 4 yellow,
// 5 orange, 6 red, 8 and more white), or (raw != 0) the count itself in every channel for a
// float readback.
layout(set = 0, binding = 0) uniform sampler2D counts;
layout(push_constant) uniform Show {
    int raw;
} show;
layout(location = 0) out vec4 color;

const vec3 RAMP[9] = vec3[](
    vec3(0.0), vec3(0.0, 0.1, 0.8), vec3(0.0, 0.6, 0.8), vec3(0.1, 0.75, 0.1),
    vec3(0.95, 0.9, 0.1), vec3(1.0, 0.55, 0.0), vec3(0.9, 0.1, 0.05), vec3(0.85, 0.3, 0.6),
    vec3(1.0));

void main() {
    float n = texelFetch(counts, ivec2(gl_FragCoord.xy), 0).r;
    if (show.raw != 0) {
        color = vec4(n, n, n, 1.0);
    } else {
        color = vec4(RAMP[min(int(n + 0.5), 8)], 1.0);
    }
}
