#version 450
// Sec. 16.6: shell k (gl_InstanceIndex, 0 the skin) of the fur: the surface pushed out along
// its normal by length * k / N, its texture coordinates shifted by dtex * (k / N)^2 (combed:
// the hairs bend more towards their tips). Eye-space l, v and the
// tangent frame for the hair lighting.
#include "transform.glsl"

layout(location = 0) in vec3 pos;
layout(location = 1) in vec2 texCoord;
layout(location = 2) in vec3 normal;
layout(location = 3) in vec3 tangent;
layout(location = 4) in vec3 binormal;

layout(set = 0, binding = 0) uniform Fur {
    vec4 light;  // xyz eye-space light position
    vec4 params; // x shells N, y hair length, z kd, w ks
    vec4 dtex;   // xy texture offset at the tips, zw texture repeats
} fur;

layout(location = 0) out vec3 l;
layout(location = 1) out vec3 v;
layout(location = 2) out vec3 t;
layout(location = 3) out vec3 b;
layout(location = 4) out vec3 n;
layout(location = 5) out vec2 tex;
layout(location = 6) flat out float shell;

void main() {
    shell = float(gl_InstanceIndex) / fur.params.x;
    vec3 q = pos + normal * fur.params.y * shell;
    vec3 p = vec3(transform.mv * vec4(q, 1.0));
    mat3 nm = mat3(transform.mv);
    l = fur.light.xyz - p;
    v = -p;
    t = nm * tangent;
    b = nm * binormal;
    n = nm * normal;
    tex = texCoord * fur.dtex.zw + fur.dtex.xy * shell * shell;
    gl_Position = transform.mvp * vec4(q, 1.0);
}
