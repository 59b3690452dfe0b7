// Sec. 16.5: environment reflection and chromatic refraction with the book's Fresnel term,
// GLSL twin of renderer::effects::refraction (GLSL's own reflect and refract).
#ifndef REFRACTION_GLSL
#define REFRACTION_GLSL

// The book's per-channel eta = n1/n2 (R, G, B).
const vec3 CHROMATIC_ETA = vec3(0.9, 0.92, 0.94);

// f = max(0, v.n)^5: weights the refraction, 1 - f the reflection.
float fresnel_book(vec3 v, vec3 n) {
    return pow(max(dot(v, n), 0.0), 5.0);
}

// Schlick: F = F0 + (1 - F0)(1 - v.n)^5, F0 = ((1 - eta)/(1 + eta))^2; weights the reflection.
float fresnel_schlick(vec3 v, vec3 n, float eta) {
    float f0 = (1.0 - eta) / (1.0 + eta);
    f0 *= f0;
    return f0 + (1.0 - f0) * pow(1.0 - clamp(dot(v, n), 0.0, 1.0), 5.0);
}

#endif
