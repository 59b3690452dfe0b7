#version 450
// Sec. 16.5: the environment reflected and refracted by the object, in world space. MODE
// (constant_id 0): 0 reflection, r = reflect(-v, n); 1 refraction with one index eta;
// 2 the book's chromatic refraction, refract(-v, n, eta_c) per channel (0.9, 0.92, 0.94), mixed
// with the reflection by the Fresnel term; 3 EMBM, the reflection of the normal perturbed by
// a tangent-space normal map (n = 2 (map - 0.5)). FRESNEL (constant_id 1): 0 the book's
// f = max(0, v.n)^5 (refraction * f + reflection * (1 - f)), 1 Schlick's F (reflection * F +
// refraction * (1 - F)), 2 none (the refraction alone).
#include "ch16/refraction.glsl"
#include "ch16/bump.glsl"

layout(constant_id = 0) const int MODE = 2;
layout(constant_id = 1) const int FRESNEL = 0;

layout(set = 0, binding = 0) uniform Env {
    vec4 eye;    // xyz world-space eye
    vec4 params; // x eta (refraction), y bump repeats
} env;
layout(set = 0, binding = 1) uniform samplerCube environment;
layout(set = 0, binding = 2) uniform sampler2D normalMap;

layout(location = 0) in vec3 p;
layout(location = 1) in vec3 n_in;
layout(location = 2) in vec3 t_in;
layout(location = 3) in vec3 b_in;
layout(location = 4) in vec2 tex;
layout(location = 0) out vec4 color;

vec3 env_at(vec3 d) {
    return texture(environment, d).rgb;
}

void main() {
    vec3 v = normalize(env.eye.xyz - p);
    vec3 n = normalize(n_in);
    if (MODE == 3) {
        vec3 m = decode_normal(texture(normalMap, tex * env.params.y).rgb);
        n = normalize(m.x * normalize(t_in) + m.y * normalize(b_in) + m.z * n);
    }
    vec3 reflected = env_at(reflect(-v, n));
    if (MODE == 0 || MODE == 3) {
        color = vec4(reflected, 1.0);
        return;
    }
    vec3 refracted;
    float eta = env.params.x;
    if (MODE == 1) {
        refracted = env_at(refract(-v, n, eta));
    } else {
        refracted = vec3(env_at(refract(-v, n, CHROMATIC_ETA.r)).r,
                         env_at(refract(-v, n, CHROMATIC_ETA.g)).g,
                         env_at(refract(-v, n, CHROMATIC_ETA.b)).b);
        eta = CHROMATIC_ETA.g;
    }
    if (FRESNEL == 2) {
        color = vec4(refracted, 1.0);
    } else if (FRESNEL == 0) {
        float f = fresnel_book(v, n);
        color = vec4(reflected * (1.0 - f) + refracted * f, 1.0);
    } else {
        float F = fresnel_schlick(v, n, eta);
        color = vec4(reflected * F + refracted * (1.0 - F), 1.0);
    }
}
