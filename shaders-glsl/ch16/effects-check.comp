#version 450
// The `effects-check` kernel: runs the GLSL functions the chapter-16 techniques shade with on
// inputs from the host, one invocation per case, so renderer::effects (their f64 CPU twins)
// can check them. FUNC (constant_id 0) picks the function:
//   0 perez:      in[0].xyz view, in[1].xyz sun, in[1].w turbidity -> out[0].rgb sky RGB,
//                 out[1].xyz Yxy (before (16.19))
//   1 tangent:    in[0..5].xyz p, light, eye, t, b, n (eye space); in[6].xyz normal-map texel,
//                 in[6].w power, in[7].xyz diffuse -> out[0] l, out[1] v (tangent space),
//                 out[2] the book's bump shading
//   2 refraction: in[0].xyz incident, in[1].xyz n, in[2].xyz eta per channel ->
//                 out[0..2] refract per eta, out[3].xyz reflect, out[3].w fresnel_book
//   3 parallax:   in[0].xy tex, in[1].xyz v, in[2] (scale, bias, steps, method) ->
//                 out[0].xyz (u, v, height)
//   4 fog:        in[0].xyz A (eye space), in[1] (depth, near, far, density) ->
//                 out[0] (eye z of depth, (16.1) distance, linear alpha, exp alpha)
//   5 tonemap:    in[0] (x, k, operator) -> out[0].x
//
// Bindings (set 0): 0 readonly storage buffer of vec4 inputs, 8 per case; 1 storage buffer of
// vec4 outputs, 4 per case; 2 sampler2D height field (r32f), 3 sampler2D cone ratios (r32f),
// both read with texelFetch. Push constants: uint count. Dispatch ceil(count / 64) x 1 x 1.
#include "ch16/perez.glsl"
#include "ch16/bump.glsl"
#include "ch16/parallax.glsl"
#include "ch16/refraction.glsl"
#include "ch16/fog.glsl"
#include "ch16/tonemap.glsl"

layout(local_size_x = 64) in;
layout(constant_id = 0) const int FUNC = 0;

layout(set = 0, binding = 0) readonly buffer Inputs { vec4 inputs[]; };
layout(set = 0, binding = 1) writeonly buffer Outputs { vec4 outputs[]; };
layout(set = 0, binding = 2) uniform sampler2D heights;
layout(set = 0, binding = 3) uniform sampler2D cones;

layout(push_constant) uniform Push { uint count; } pc;

void main() {
    uint c = gl_GlobalInvocationID.x;
    if (c >= pc.count) {
        return;
    }
    vec4 i[8];
    for (int k = 0; k < 8; k++) {
        i[k] = inputs[8u * c + uint(k)];
    }
    vec4 o[4] = vec4[4](vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0));
    if (FUNC == 0) {
        o[0] = vec4(perez_sky_rgb(i[1].w, i[0].xyz, i[1].xyz), 0.0);
        o[1] = vec4(perez_sky_yxy(i[1].w, normalize(i[0].xyz), normalize(i[1].xyz)), 0.0);
    } else if (FUNC == 1) {
        vec3 l;
        vec3 v;
        tangent_light_view(i[0].xyz, i[1].xyz, i[2].xyz, i[3].xyz, i[4].xyz, i[5].xyz, l, v);
        o[0] = vec4(l, 0.0);
        o[1] = vec4(v, 0.0);
        o[2] = vec4(bump_shade(i[6].xyz, i[7].xyz, l, v, i[6].w), 0.0);
    } else if (FUNC == 2) {
        vec3 d = normalize(i[0].xyz);
        vec3 n = normalize(i[1].xyz);
        o[0] = vec4(refract(d, n, i[2].x), 0.0);
        o[1] = vec4(refract(d, n, i[2].y), 0.0);
        o[2] = vec4(refract(d, n, i[2].z), 0.0);
        o[3] = vec4(reflect(d, n), fresnel_book(-d, n));
    } else if (FUNC == 3) {
        o[0] = vec4(parallax_method(int(i[2].w), heights, cones, i[0].xy, i[1].xyz, i[2].x,
                                    i[2].y, int(i[2].z)), 0.0);
    } else if (FUNC == 4) {
        float z = fog_eye_z(i[1].x, i[1].y, i[1].z);
        float dist = fog_distance(i[0].xyz, z);
        o[0] = vec4(z, dist, fog_alpha(0, dist, i[1].w), fog_alpha(1, dist, i[1].w));
    } else {
        o[0] = vec4(hdr_tonemap(int(i[0].z), i[0].x, i[0].y), 0.0, 0.0, 0.0);
    }
    for (int k = 0; k < 4; k++) {
        outputs[4u * c + uint(k)] = o[k];
    }
}
