#version 450
// 18.5 clouds: fBm of the noise volume with two thresholds v1 < v2 - below v1 full cloud,
// above v2 sky, linear in between - and a second fBm component darkening the clouds' undersides;
// the field drifts with the wind. One full-screen pass over a sky gradient.
layout(constant_id = 0) const int SOURCE = 0;

layout(set = 0, binding = 0) uniform sampler3D noiseVolume;
layout(set = 0, binding = 1) uniform Settings {
    vec4 params;   // x: v1, y: v2, z: volume repeats across the window height, w: period
    vec4 wind;     // xy: drift in volume units a second, z: darkening, w: octaves
} settings;
#define NOISE_TABLES_BINDING 2
#define CELL_POINTS_BINDING 3
#include "ch18/tables.glsl"
#include "noise.glsl"
#define NOISE_PERIOD int(settings.params.w)
#include "ch18/noise-volume.glsl"

layout(push_constant) uniform Push {
    vec4 time;     // x: seconds; yz: the window size
} push;

layout(location = 0) out vec4 color;

void main() {
    vec2 uv = gl_FragCoord.xy / push.time.z;
    vec3 t = vec3(uv * settings.params.z / 4.0 + push.time.x * settings.wind.xy, 0.37);
    vec4 v = fbmN(t, int(settings.wind.w));
    float v1 = settings.params.x;
    float v2 = settings.params.y;
    float cloud = clamp((v2 - v.x) / max(v2 - v1, 1e-6), 0.0, 1.0);
    // Window y grows downward: the sky is deeper blue at the top.
    float height = 1.0 - gl_FragCoord.y / push.time.z;
    vec3 sky = mix(vec3(0.55, 0.72, 0.92), vec3(0.20, 0.42, 0.80), height);
    float dark = settings.wind.z * clamp(0.5 + 0.5 * v.y, 0.0, 1.0);
    vec3 white = vec3(1.0) * (1.0 - dark);
    color = vec4(mix(sky, white, cloud), 1.0);
}
