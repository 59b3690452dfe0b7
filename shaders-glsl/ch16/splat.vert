#version 450
// Splatting indirect illumination (16.17): one quad per secondary light (instance), covering
// the screen rectangle of the sphere within which its contribution exceeds epsilon: the
// bounds of the sphere's bounding box's 8 corners in clip space (the whole screen if one is
// behind the eye; nothing if the light is off). A triangle strip of 4 vertices, no buffers.
#include "ch16/splat-common.glsl"

layout(location = 0) flat out uint vLight;

void main() {
    Vpl v = vpls[gl_InstanceIndex];
    vLight = uint(gl_InstanceIndex);
    vec2 corner = vec2(gl_VertexIndex & 1, gl_VertexIndex >> 1);
    if (v.position.w <= 0.0) {
        gl_Position = vec4(2.0, 2.0, 0.5, 1.0);
        return;
    }
    vec2 lo = vec2(1.0);
    vec2 hi = vec2(-1.0);
    bool behind = false;
    for (int c = 0; c < 8; c++) {
        vec3 o = vec3(c & 1, (c >> 1) & 1, c >> 2) * 2.0 - 1.0;
        vec4 q = splat.viewProj * vec4(v.position.xyz + o * v.position.w, 1.0);
        if (q.w <= 1e-4) {
            behind = true;
            break;
        }
        lo = min(lo, q.xy / q.w);
        hi = max(hi, q.xy / q.w);
    }
    if (behind) {
        lo = vec2(-1.0);
        hi = vec2(1.0);
    }
    lo = clamp(lo, -1.0, 1.0);
    hi = clamp(hi, -1.0, 1.0);
    gl_Position = vec4(mix(lo, hi, corner), 0.5, 1.0);
}
