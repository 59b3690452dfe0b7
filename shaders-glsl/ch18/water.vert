#version 450
// 18.5 procedural water: a flat grid displaced in z by the turbulence of the noise volume
// (its first component), drifting with time; the normal from the height's gradient by
// central differences (step e in grid units), n = normalize(-dh/dx, -dh/dy, 1).
#include "transform.glsl"

layout(constant_id = 0) const int SOURCE = 0;

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 params;     // x: amplitude, y: frequency (volume units per grid unit), z: e, w: period
    vec4 drift;      // xy: volume units a second
} material;
layout(set = 0, binding = 1) uniform sampler3D noiseVolume;
layout(set = 0, binding = 2) uniform Slot {
    vec4 time;       // x: seconds
} slot;
#define NOISE_TABLES_BINDING 3
#define CELL_POINTS_BINDING 4
#include "ch18/tables.glsl"
#include "noise.glsl"
#define NOISE_PERIOD int(material.params.w)
#include "ch18/noise-volume.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

float height(vec2 xy) {
    vec3 t = vec3(xy * material.params.y + slot.time.x * material.drift.xy, 0.21 + 0.05 * slot.time.x);
    return material.params.x * turbulence(t).x;
}

void main() {
    float e = material.params.z;
    vec3 p = vec3(position.xy, height(position.xy));
    float dx = (height(position.xy + vec2(e, 0.0)) - height(position.xy - vec2(e, 0.0))) / (2.0 * e);
    float dy = (height(position.xy + vec2(0.0, e)) - height(position.xy - vec2(0.0, e))) / (2.0 * e);
    vec3 n = normalize(vec3(-dx, -dy, 1.0));
    vec4 pe = transform.mv * vec4(p, 1.0);
    vPosEye = pe.xyz;
    vTex = texcoord;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * n;
    gl_Position = transform.mvp * vec4(p, 1.0);
}
