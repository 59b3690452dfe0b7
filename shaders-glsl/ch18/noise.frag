#version 450
// 18.4 (Figs. 18.13-18.15): Perlin noise, fBm (18.3) and turbulence (18.4) as grey tones over
// the window, from the book's gradient-lattice tables (common/noise.glsl). DIMS 2 or 3 (a slice
// at z = speed * time) or 4 (time the fourth axis: the slice changes without drifting).
layout(constant_id = 0) const int SHOW = 0;   // 0 noise, 1 fBm, 2 turbulence
layout(constant_id = 1) const int DIMS = 3;

#include "ch18/tables.glsl"
#include "noise.glsl"

layout(set = 0, binding = 2) uniform Settings {
    vec4 params;   // x: lattice cells across the window height, y: octaves, z: speed
} settings;
layout(push_constant) uniform Push {
    vec4 time;     // x: seconds; yz: the window size
} push;

layout(location = 0) out vec4 color;

float sampleAt(vec2 uv, float f) {
    float t = push.time.x * settings.params.z;
    if (DIMS == 2) {
        return noise2(uv * f);
    }
    if (DIMS == 4) {
        return noise4(vec4(uv * f, 0.5, t));
    }
    return noise3(vec3(uv * f, t));
}

void main() {
    vec2 uv = gl_FragCoord.xy / push.time.z;   // the height spans 1
    float cells = settings.params.x;
    int octaves = SHOW == 0 ? 1 : int(settings.params.y);
    float sum = 0.0;
    float f = 1.0;
    for (int i = 0; i < octaves; i++) {
        float n = sampleAt(uv, cells * f);
        sum += (SHOW == 2 ? abs(n) : n) / f;
        f *= 2.0;
    }
    // noise and fBm are signed: 0.5 + 0.5 v; turbulence is not: v.
    float g = SHOW == 2 ? sum : 0.5 + 0.5 * sum;
    color = vec4(vec3(clamp(g, 0.0, 1.0)), 1.0);
}
