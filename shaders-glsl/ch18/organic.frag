#version 450
// 18.6's two organic shaders (Figs. 18.20-18.21) on a tangent-space plane filling the window
// (tex = the window coordinates, n = (0, 0, 1), t = (1, 0, 0), b = (0, 1, 0) as the book's):
// VARIANT 1: cel = F1(tx) + 0.5 F1(2 tx), tx = (1, 3) tex, bumped by the finite differences
//   dn = 4 (F1(+x)^2 - F1(-x)^2, F1(+y)^2 - F1(-y)^2) at step 0.01; colour
//   (1 - cel)^2 diffuse red + spec white, diffuse = 0.4 + max(0, n.l), spec = max(0, n.h)^30.
// VARIANT 2: f(t) = F1(t)^2 on t = (1, 3) tex + 0.015 noise(pp + 4 time (0.1, 0.0831, 0.119)).xy,
//   normal (0, 0, 1) - 7 (|f(t + (0.01, 0)) - f(t)|, |f(t + (0, 0.01)) - f(t)|, 0); colour
//   (f(t) + f(2t), 0, 0) diffuse + 0.5 spec (1, 1, 0).
// F1 in cell units, as ch18/cellular.frag; the noise is the book's 3D noise3D.
layout(constant_id = 0) const int VARIANT = 1;

#include "ch18/tables.glsl"
#include "noise.glsl"
#include "cellular.glsl"

layout(set = 0, binding = 2) uniform Settings {
    vec4 light;    // xyz: the light direction in tangent space (normalised)
    vec4 params;   // x: tiles of tex across the window height
} settings;
layout(push_constant) uniform Push {
    vec4 time;     // x: seconds; yz: the window size
} push;

layout(location = 0) out vec4 color;

float F1(vec2 t) {
    return cellular(t, 0, 2.0).x * float(cellPoints.cells);
}

void main() {
    vec2 tex = gl_FragCoord.xy / push.time.z * settings.params.x;
    vec3 l = normalize(settings.light.xyz);
    vec3 v = vec3(0.0, 0.0, 1.0);
    vec3 h = normalize(l + v);
    if (VARIANT == 1) {
        vec2 tx = vec2(1.0, 3.0) * tex;
        float cel = F1(tx) + 0.5 * F1(2.0 * tx);
        const float e = 0.01;
        vec2 dn = 4.0 * vec2(pow(F1(tx + vec2(e, 0.0)), 2.0) - pow(F1(tx - vec2(e, 0.0)), 2.0),
                             pow(F1(tx + vec2(0.0, e)), 2.0) - pow(F1(tx - vec2(0.0, e)), 2.0));
        vec3 nn = normalize(vec3(0.0, 0.0, 1.0) + dn.x * vec3(1.0, 0.0, 0.0) + dn.y * vec3(0.0, 1.0, 0.0));
        float diffuse = 0.4 + max(0.0, dot(nn, l));
        float spec = pow(max(0.0, dot(nn, h)), 30.0);
        color = vec4(pow(1.0 - cel, 2.0) * diffuse * vec3(1.0, 0.0, 0.0) + spec * vec3(1.0), 1.0);
    } else {
        vec3 pp = vec3(tex, 0.0);
        vec3 ns = vec3(noise3(pp + 4.0 * push.time.x * vec3(0.1, 0.0831, 0.119) - NOISE_LARGE),
                       noise3(pp + 4.0 * push.time.x * vec3(0.1, 0.0831, 0.119)), 0.0);
        vec2 t = vec2(1.0, 3.0) * tex + 0.015 * ns.xy;
        float f0 = pow(F1(t), 2.0);
        float d1 = abs(pow(F1(t + vec2(0.01, 0.0)), 2.0) - f0);
        float d2 = abs(pow(F1(t + vec2(0.0, 0.01)), 2.0) - f0);
        vec3 n = normalize(vec3(0.0, 0.0, 1.0) - 7.0 * vec3(d1, d2, 0.0));
        float diffuse = 0.4 + max(0.0, dot(n, l));
        float spec = 0.5 * pow(max(0.0, dot(n, h)), 30.0);
        color = vec4(vec3(f0 + pow(F1(2.0 * t), 2.0), 0.0, 0.0) * diffuse + spec * vec3(1.0, 1.0, 0.0), 1.0);
    }
}
