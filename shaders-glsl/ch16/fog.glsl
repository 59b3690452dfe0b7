// Sec. 16.2: layered fog, GLSL twin of renderer::effects::fog.
#ifndef FOG_GLSL
#define FOG_GLSL

// (16.20): eye-space z (negative) of window depth d in [0, 1].
float fog_eye_z(float d, float near, float far) {
    return far * near / (d * (far - near) - far);
}

// (16.1) with the absolute value the book drops: |A| |1 - Bz/Az| (B beyond A on the ray).
float fog_distance(vec3 a, float b_z) {
    return length(a) * abs(1.0 - b_z / a.z);
}

// law 0: the book's code, distance * density (clamped as a UNORM target clamps it);
// law 1: the exponential law of its text, 1 - exp(-density * distance).
float fog_alpha(int law, float distance, float density) {
    return law == 0 ? clamp(distance * density, 0.0, 1.0)
                    : 1.0 - exp(-density * max(distance, 0.0));
}

#endif
