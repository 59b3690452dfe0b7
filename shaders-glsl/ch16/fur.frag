#version 450
// Sec. 16.6: a fur shell. The shell map holds each hair's colour and, in alpha, its length
// (0: no hair); a shell at height s keeps alpha - s and is discarded below 0.01 as the book's
// shader does. Lighting as printed: the hair tangent bent by the texture offset,
// t = normalize(n + dtex.x t + dtex.y b); c sqrt(1 - (t.l)^2) kd + (1 - (t.h)^2)^35 ks, darker
// towards the roots (self-shadowing of the lower shells).
layout(set = 0, binding = 0) uniform Fur {
    vec4 light;
    vec4 params; // x shells N, y hair length, z kd, w ks
    vec4 dtex;
} fur;
layout(set = 0, binding = 1) uniform sampler2D shellMap;

layout(location = 0) in vec3 l;
layout(location = 1) in vec3 v;
layout(location = 2) in vec3 t;
layout(location = 3) in vec3 b;
layout(location = 4) in vec3 n;
layout(location = 5) in vec2 tex;
layout(location = 6) flat in float shell;
layout(location = 0) out vec4 color;

void main() {
    vec4 c = texture(shellMap, tex);
    float alpha = shell == 0.0 ? 1.0 : c.a - shell;
    if (alpha < 0.01) {
        discard;
    }
    vec3 t2 = normalize(normalize(n) + fur.dtex.x * normalize(t) + fur.dtex.y * normalize(b));
    vec3 l2 = normalize(l);
    vec3 h2 = normalize(l2 + normalize(v));
    float t1 = dot(t2, l2);
    float th = dot(t2, h2);
    float shade = 0.35 + 0.65 * shell;
    vec3 rgb = c.rgb * sqrt(max(1.0 - t1 * t1, 0.0)) * fur.params.z * shade
             + vec3(pow(max(1.0 - th * th, 0.0), 35.0)) * fur.params.w * shade;
    color = vec4(rgb, shell == 0.0 ? 1.0 : clamp(alpha * 4.0, 0.0, 1.0));
}
